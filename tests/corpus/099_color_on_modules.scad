// Colors on modules, nested colors, colors on 2D shapes under extrusion.
module part() { cube(1); translate([2, 0, 0]) sphere(1); }
color("blue") part();
color([1, 0, 0, 0.5]) translate([0, 5, 0]) part();
linear_extrude(height = 2) color("green") square(3);
color("orange") linear_extrude(height = 1) circle(2);
color("purple") difference() { cube(3); color("white") sphere(2); }
color("#00ff00", alpha = 0.3) cylinder(h = 2, r = 1);
color(c = "silver") cube(1);
