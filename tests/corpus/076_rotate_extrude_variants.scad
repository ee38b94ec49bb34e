// rotate_extrude() argument variants.
rotate_extrude() translate([2, 0]) circle(1);
rotate_extrude(angle = 90) translate([2, 0]) square(1);
rotate_extrude(angle = -180) translate([3, 0]) circle(0.5);
rotate_extrude(convexity = 4, $fn = 12) translate([2, 0]) square([1, 2]);
rotate_extrude(angle = 400) translate([1, 0]) square(1);
rotate_extrude(angle = 45, convexity = 1) translate([1, 0]) square(1);
rotate_extrude($fa = 5) polygon([[1, 0], [2, 0], [1.5, 1]]);
