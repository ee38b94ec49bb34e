// import() is outside the csgkit subset.
translate([0, 0, 1]) import("data/tetra.stl");
