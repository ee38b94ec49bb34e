// Scene statements: OpenSCAD ignores light() and camera() as unknown modules (with a warning),
// also with children, inside user modules and under a transform; a user module named light
// shadows the statement; the viewport variables warn when they cannot be converted, and set
// at the top level disable OpenSCAD's view-all.
$vpt = [1, 2];
$vpr = "top";
$vpd = 120;
light(type = "point", position = [0, 0, 10], power = 100);
camera(eye = [10, 10, 10], center = [0, 0, 0]) cube(3);
translate([1, 0, 0], $material = "glass", $ior = 1.5) sphere(1, $roughness = 0.2);
translate([5, 0, 0]) light(type = "spot", position = [0, 0, 0], direction = [0, 0, -1], power = 1);
module lamp(z) { light(type = "point", position = [0, 0, z], power = z); cube(z); }
for (z = [1, 2]) lamp(z);
module local() {
    module light(s) { cube(s); }
    light(2);
}
local();
echo(after = "statements");
