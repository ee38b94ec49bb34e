// Control modules (echo, assert, let, if, for) and the nodes they produce.
echo("e1") cube(1);
echo("e2") echo("e3") sphere(1);
echo("e4");
assert(true) cylinder(h = 1, r = 1);
assert(true);
let(a = 2) echo("let child", a);
let(a = 2) translate([a, 0, 0]) cube(a);
if (true) echo("if child");
for (i = [0:1]) echo("for child", i);
echo("e5") for (i = [0:1]) cube(i + 1);
union() { echo("inside union"); cube(1); }
translate([0, 0, 5]) echo("inside translate");
color("red") { echo("inside color"); }
