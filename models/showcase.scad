// A CSG showcase: the classic boolean figure (a cube and a sphere intersected, three
// cylinders drilled out), a torus, a twisted extrusion, a glass ball, a mirror ball and a
// glossy cone, under a rectangle area light for soft shadows.
//
//   csgkit render models/showcase.scad -o showcase.png --mode whitted
//
// The camera is OpenSCAD's viewport (`$vpt $vpr $vpd $vpf`), so OpenSCAD's window opens on
// the same view that csgkit renders.
$vpt = [0, 5, 12];
$vpr = [62, 0, 28];
$vpd = 300;
$vpf = 22.5;

// The boolean figure, in brushed metal.
translate([0, 0, 15])
    difference($material = "metal", $tint = [0.91, 0.92, 0.92], $roughness = 0.25) {
        intersection() {
            cube(30, center = true);
            sphere(r = 20, $fn = 96);
        }
        cylinder(r = 8, h = 40, center = true, $fn = 64);
        rotate([90, 0, 0]) cylinder(r = 8, h = 40, center = true, $fn = 64);
        rotate([0, 90, 0]) cylinder(r = 8, h = 40, center = true, $fn = 64);
    }

// A glossy red torus.
color([0.7, 0.08, 0.06]) translate([-42, 10, 6])
    rotate_extrude($fn = 96, $material = "glossy", $roughness = 0.2)
        translate([12, 0]) circle(r = 6, $fn = 48);

// A twisted square column, diffuse.
color([0.2, 0.5, 0.25]) translate([40, 18, 0])
    linear_extrude(height = 36, twist = 90, slices = 60)
        square(14, center = true);

// A glass ball and a mirror ball in front.
translate([-18, -30, 9]) sphere(r = 9, $fn = 96, $material = "glass", $ior = 1.5);
translate([20, -28, 8]) sphere(r = 8, $fn = 96, $material = "mirror");

// A glossy cone at the back.
color([0.15, 0.2, 0.6]) translate([0, 45, 0])
    cylinder(r1 = 12, r2 = 0, h = 28, $fn = 96, $material = "glossy", $roughness = 0.4);

// The floor.
color([0.8, 0.8, 0.78]) translate([-150, -150, -2]) cube([300, 300, 2]);

// A 40 × 40 area light above, to the left: soft shadows.
light(type = "rectangle", corner = [-60, -50, 110], u = [0, 40, 0], v = [40, 0, 0], radiance = 15);
