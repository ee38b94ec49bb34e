// ! makes that node the root of the exported tree.
echo("before");
cube(10);
translate([5, 0, 0]) !rotate([0, 0, 45]) cube(2);
sphere(3);
echo("after");
