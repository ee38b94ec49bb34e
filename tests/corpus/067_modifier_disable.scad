// * removes the instantiation entirely.
*cube(1);
*echo("never printed");
cube(2);
* translate([1, 0, 0]) { sphere(1); echo("not printed either"); }
*if (true) cube(3);
union() { *cube(4); sphere(4); }
module m() { *children(); cube(5); }
m() sphere(5);
