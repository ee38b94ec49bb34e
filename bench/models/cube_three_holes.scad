// A cube with three crossing round holes: 2³ minus the union of three r = 0.5 cylinders.
// Volume 8 − 6πr² + 16r³ − 8(2 − √2)r³ (two-cylinder Steinmetz 16r³/3, three-cylinder
// 8(2 − √2)r³) = 10 − 1.5π − (2 − √2) at r = 0.5.
$fn = 96;
difference() {
    cube(2, center = true);
    cylinder(r = 0.5, h = 3, center = true);
    rotate([90, 0, 0]) cylinder(r = 0.5, h = 3, center = true);
    rotate([0, 90, 0]) cylinder(r = 0.5, h = 3, center = true);
}
