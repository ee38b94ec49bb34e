// Odd $fn/$fa/$fs values are stored as given (or clamped) in the dump.
sphere(1, $fn = -3);
sphere(1, $fn = 3.5);
sphere(1, $fs = 0.001);
sphere(1, $fa = 0);
circle(1, $fn = 2);
cylinder(h = 1, r = 1, $fn = 1e6);
sphere(1, $fn = "x");
sphere(1, $fn = undef);
circle(1, $fs = -1, $fa = -1);
