// cylinder() argument variants.
cylinder();
cylinder(5);
cylinder(10, 5);
cylinder(10, 5, 2);
cylinder(10, 5, 2, true);
cylinder(h = 2, r = 3);
cylinder(h = 2, d = 3);
cylinder(h = 2, r1 = 1, r2 = 2);
cylinder(h = 2, d1 = 4, d2 = 0);
cylinder(h = 2, r = 1, r1 = 3);
cylinder(h = 2, r = 1, d = 6);
cylinder(h = 2, r1 = 1, d1 = 8, r2 = 1, d2 = 10);
cylinder(h = 3, r = 1, center = true);
cylinder(h = 3, r = 1, center = "yes");
cylinder(r = 2, $fn = 6);
cylinder(h = 0, r = 1);
