// The classic CSG example ("dice"): a cube intersected with a sphere, minus three
// cylinders along the axes. Used by the trace benchmark (benches/trace.rs).
// csgkit tree models/csg-dice.scad
difference() {
    intersection() {
        cube(2, center = true);
        sphere(r = 1.35);
    }
    cylinder(r = 0.7, h = 3, center = true);
    rotate([90, 0, 0]) cylinder(r = 0.7, h = 3, center = true);
    rotate([0, 90, 0]) cylinder(r = 0.7, h = 3, center = true);
}
