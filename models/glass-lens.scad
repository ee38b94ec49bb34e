// A biconvex glass lens (the intersection of two spheres) standing on a white floor, with
// coloured blocks behind it that the lens magnifies, under an area light.
//
//   csgkit render models/glass-lens.scad -o glass-lens.png --mode path
//
// The lens faces the camera (its axis is y): radius of curvature R on both sides, centre
// thickness t, so the spheres' centres are R − t/2 either side of the lens centre and the
// rim has diameter 2·sqrt(R² − (R − t/2)²).
R = 40;
t = 12;
lens_z = 26; // height of the lens centre above the floor

rim = 2 * sqrt(R * R - (R - t / 2) * (R - t / 2));

// The lens.
translate([0, 0, lens_z])
    intersection($material = "glass", $ior = 1.5) {
        translate([0, R - t / 2, 0]) sphere(r = R, $fn = 128);
        translate([0, -(R - t / 2), 0]) sphere(r = R, $fn = 128);
    }

// A slim post holding it, just reaching the rim.
color([0.2, 0.2, 0.22]) translate([0, 0, -1])
    cylinder(r = 1.5, h = lens_z - rim / 2 + 2, $fn = 32);

// The white floor.
color([0.9, 0.9, 0.9]) translate([-150, -150, -2]) cube([300, 300, 2]);

// What the lens looks at.
color([0.8, 0.15, 0.1]) translate([-22, 45, 0]) cube([12, 12, 30]);
color([0.1, 0.35, 0.8]) translate([10, 60, 0]) cube([14, 14, 44]);
color([0.95, 0.75, 0.1]) translate([-2, 90, 10]) sphere(r = 10, $fn = 64);

light(type = "rectangle", corner = [-30, -20, 120], u = [0, 40, 0], v = [60, 0, 0], radiance = 12);

camera(eye = [0, -120, 40], center = [0, 0, 24], fov = 35);
