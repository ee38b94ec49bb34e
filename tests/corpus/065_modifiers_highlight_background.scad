// # (highlight) and % (background) modifiers appear in the dump.
#cube(1);
%sphere(2);
%#cylinder(h = 1, r = 1);
#%cylinder(h = 2, r = 1);
# translate([1, 0, 0]) cube(1);
translate([0, 3, 0]) { #sphere(1); %cube(1); }
module m() cube(3);
#m();
%for (i = [0:1]) translate([i, 0, 0]) cube(1);
#if (true) sphere(1);
difference() { cube(4); #cylinder(h = 5, r = 1); }
