// translate() and rotate() by vector.
translate([1, 2, 3]) cube(1);
translate([1, 2]) cube(1);
translate(5) cube(1);
translate() cube(1);
translate(v = [0, 0, -1]) cube(1);
rotate([90, 0, 0]) cube(1);
rotate([0, 90, 0]) cube(1);
rotate([0, 0, 90]) cube(1);
rotate([30, 45, 60]) cube(1);
rotate([10]) cube(1);
rotate([10, 20]) cube(1);
rotate(a = [45, 45, 45]) cube(1);
rotate([180, 0, 0]) cube(1);
rotate([0, 0, 30], [1, 0, 0]) cube(1);
rotate([1, 2, 3, 4]) cube(1);
translate([1, 0, 0]) rotate([0, 0, 90]) translate([1, 0, 0]) cube(1);
