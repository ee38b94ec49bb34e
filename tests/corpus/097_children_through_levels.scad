// children() passed down through several module levels.
module a() { echo("a children", $children); b() children(); }
module b() { echo("b children", $children); c() { children(); sphere(1); } }
module c() { echo("c children", $children); for (i = [0:$children - 1]) translate([i * 5, 0, 0]) children(i); }
a() cube(2);
module frame(n) {
    for (i = [0:n - 1]) rotate([0, 0, i * 360 / n]) translate([3, 0, 0]) children();
}
frame(3) cylinder(h = 1, r = 0.5);
module double() { children(); translate([0, 0, 2]) children(); }
double() double() cube(1);
module select_last() children($children - 1);
select_last() { cube(1); sphere(1); cylinder(h = 2, r = 1); }
