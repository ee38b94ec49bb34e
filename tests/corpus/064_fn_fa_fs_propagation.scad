// $fn/$fa/$fs propagate dynamically to primitives and children.
sphere(1);
sphere(1, $fn = 12);
cylinder(h = 1, r = 1, $fa = 5, $fs = 0.5);
circle(1, $fn = 6);
module ring() { circle(2); sphere(2); }
ring($fn = 20);
module holder() children();
holder($fn = 9) { sphere(3); cylinder(h = 1, r = 2); }
translate([5, 0, 0], $fn = 4) sphere(1);
union($fa = 6) { sphere(1); circle(1); }
module set_inside() { $fn = 11; children(); sphere(1); }
set_inside() circle(1);
let($fs = 0.1) sphere(1);
for (n = [3, 5], $fn = 3) circle(n);
$fa = 1;
sphere(4);
