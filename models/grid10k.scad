// 10,000 small spheres on a 100 × 100 grid, unioned: a stress model for evaluation speed.
// csgkit tree models/grid10k.scad --format json -o /tmp/grid.json
n = 100;
pitch = 2;
union()
    for (i = [0:n - 1], j = [0:n - 1])
        translate([i * pitch, j * pitch, 0]) sphere(r = 0.8 + 0.1 * sin(37 * i + 11 * j));
