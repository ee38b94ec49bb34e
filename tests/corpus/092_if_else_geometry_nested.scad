// Nested if/else producing geometry.
module pick(n) {
    if (n == 0) cube(1);
    else if (n == 1) sphere(1);
    else if (n == 2) cylinder(h = 1, r = 1);
    else {
        echo("other", n);
        translate([n, 0, 0]) cube(0.5);
    }
}
for (n = [0:3]) pick(n);
if (true) { if (true) { cube(2); } }
if (len("abc") == 3) union() { cube(1); sphere(1); } else cube(9);
