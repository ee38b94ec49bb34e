// ! deep inside a module call; geometry outside it is dropped.
module frame() {
    cube([10, 1, 1]);
    children();
}
frame() {
    translate([0, 2, 0]) !color("red") sphere(1);
    cube(1);
}
echo("echo still runs");
cylinder(h = 3, r = 2);
