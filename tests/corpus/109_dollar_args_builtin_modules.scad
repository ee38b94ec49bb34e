// Which builtin modules pass a $ argument on to their children (OpenSCAD 2021.01).
union($fn = 5) sphere(1);
difference($fn = 5) sphere(1);
intersection($fn = 5) sphere(1);
group($fn = 5) sphere(1);
render($fn = 5) sphere(1);
color("red", $fn = 5) sphere(1);
translate([0,0,0], $fn = 5) sphere(1);
rotate(0, $fn = 5) sphere(1);
scale(1, $fn = 5) sphere(1);
mirror([1,0,0], $fn = 5) sphere(1);
multmatrix($fn = 5) sphere(1);
linear_extrude(height = 1, $fn = 5) circle(1);
rotate_extrude($fn = 5) translate([2,0]) circle(1);
for (i = [0], $fn = 5) sphere(1);
let($fn = 5) sphere(1);
echo($fn = 5) sphere(1);
children($fn = 5);
