// cube() argument variants.
cube();
cube(2);
cube(2, center = true);
cube([1, 2, 3]);
cube(size = [3, 2, 1], center = true);
cube(center = true, size = 4);
cube(0);
cube(-1);
cube([1, 2]);
cube("x");
cube(1, center = 1);
cube([1, 2, 3, 4]);
cube(size = [0.5, 1e-7, 1e6]);
