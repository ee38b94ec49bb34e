// Geometry built in nested loops.
for (x = [0:2], y = [0:1]) translate([x * 3, y * 3, 0]) cube([1, 1, x + y + 1]);
for (i = [0:3]) rotate([0, 0, i * 90]) translate([5, 0, 0]) cylinder(h = 1, r = 0.5, $fn = 8);
for (i = [0:2]) {
    translate([0, 0, i * 2]) {
        for (j = [0:i]) translate([j, 0, 0]) sphere(0.4, $fn = 6);
    }
}
