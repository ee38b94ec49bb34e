// union, difference, intersection, group and render.
union() { cube(2); sphere(1); }
difference() { cube(3, center = true); sphere(2); cylinder(h = 4, r = 0.5, center = true); }
intersection() { cube(2, center = true); sphere(1.3); }
group() { cube(1); translate([2, 0, 0]) cube(1); }
render() difference() { cube(2); sphere(1); }
render(convexity = 4) sphere(1);
render(3) cube(1);
union();
difference();
intersection() cube(1);
group();
union() { union() { cube(1); } union() { sphere(1); } }
difference() { union() { cube(2); sphere(1.5); } intersection() { cube(1); sphere(1); } }
union() { circle(1); square(1); }
difference() { square(4, center = true); circle(1); }
