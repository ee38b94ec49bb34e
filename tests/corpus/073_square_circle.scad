// square() and circle() variants.
square();
square(2);
square([3, 1]);
square([4, 2], center = true);
square(size = 5, center = true);
square(0);
square([1, 2, 3]);
circle();
circle(2);
circle(r = 3);
circle(d = 5);
circle(r = 1, d = 8);
circle(3, $fn = 5);
circle(r = 0.001);
