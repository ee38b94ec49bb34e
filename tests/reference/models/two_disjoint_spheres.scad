// Two unit spheres 3 apart: two shells (genus -1 in manifold3d's 1 - χ/2 convention).
// Volume 8π/3.
sphere(r = 1);
translate([3, 0, 0]) sphere(r = 1);
