// linear_extrude() argument variants.
linear_extrude(10) square(1);
linear_extrude(height = 5, center = true) circle(1);
linear_extrude(height = 10, twist = 90) square(2);
linear_extrude(height = 10, twist = -45, slices = 7) square(2);
linear_extrude(height = 10, scale = 2) square(2);
linear_extrude(height = 10, scale = [1, 0.5]) square(2);
linear_extrude(height = 10, twist = 360, scale = 0, $fn = 16) circle(3);
linear_extrude(height = 4, convexity = 5) square(1);
linear_extrude(h = 7) square(1);
linear_extrude() square(1);
linear_extrude(height = 3, slices = 5) square(1);
linear_extrude(height = 2, scale = -1) square(1);
linear_extrude(height = 2, center = true, twist = 30, slices = 3, scale = 1.5, convexity = 2, $fn = 8) square(1, center = true);
linear_extrude(height = 1) { square(1); translate([2, 0]) circle(0.5); }
