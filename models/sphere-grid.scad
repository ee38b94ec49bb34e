// A 10 × 10 × 10 grid of spheres, unioned: 1,000 primitives, for the trace benchmark
// (benches/trace.rs).
// csgkit tree models/sphere-grid.scad
for (i = [0:9], j = [0:9], k = [0:9])
    translate([i, j, k] * 2) sphere(r = 0.8);
