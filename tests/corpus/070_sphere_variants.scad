// sphere() argument variants.
sphere();
sphere(2);
sphere(r = 3);
sphere(d = 4);
sphere(r = 1, d = 10);
sphere(5, $fn = 10);
sphere(r = 0);
sphere(r = -1);
sphere(1 / 0);
sphere("x");
sphere(d = 1, $fa = 3, $fs = 0.25);
