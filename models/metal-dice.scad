// The die of dice.scad machined from brushed steel, its pips gilded, on a matte floor
// under a soft overhead light.
//
//   csgkit render models/metal-dice.scad -o metal-dice.png --mode whitted
//
// Materials are `$` arguments (OpenSCAD ignores them, and the light and camera statements,
// so it still shows the die as dice.scad does).
size = 16;
pip_r = 1.6;
pip_depth = 0.9;

steel = [0.77, 0.78, 0.78];
gold = [1.0, 0.78, 0.34];

// Pip positions on a face in [-1, 1]^2 units of `s`.
function pips(n) =
    n == 1 ? [[0, 0]] :
    n == 2 ? [[-1, -1], [1, 1]] :
    n == 3 ? [[-1, -1], [0, 0], [1, 1]] :
    n == 4 ? [[-1, -1], [-1, 1], [1, -1], [1, 1]] :
    n == 5 ? [[-1, -1], [-1, 1], [0, 0], [1, -1], [1, 1]] :
             [[-1, -1], [-1, 0], [-1, 1], [1, -1], [1, 0], [1, 1]];

// Orientation of the face showing n (opposite faces add up to 7).
face_rot = [[0, 0, 0], [90, 0, 0], [0, 90, 0], [0, -90, 0], [-90, 0, 0], [180, 0, 0]];

module face(n) {
    rotate(face_rot[n - 1])
        for (p = pips(n))
            translate([p[0] * size / 4, p[1] * size / 4, size / 2 + pip_r - pip_depth])
                sphere(r = pip_r, $fn = 24);
}

// Resting on the floor (z = 0), turned a little towards the camera.
translate([0, 0, size / 2]) rotate([0, 0, 25])
    difference($material = "metal", $tint = steel, $roughness = 0.2) {
        intersection() {
            cube(size, center = true);
            sphere(r = size * 0.8, $fn = 96);
        }
        for (n = [1:6]) face(n, $tint = gold, $roughness = 0.05);
    }

// The floor: matte grey.
color([0.5, 0.5, 0.5]) translate([-100, -100, -2]) cube([200, 200, 2]);

// A 30 × 30 softbox 60 above the floor (radiance in W·sr⁻¹ per unit area) and a cool fill.
light(type = "rectangle", corner = [-15, -25, 60], u = [0, 30, 0], v = [30, 0, 0], radiance = 5);
light(type = "point", position = [-60, -40, 30], power = 20000, color = [0.9, 0.95, 1]);

camera(eye = [45, -60, 40], center = [0, 0, 6], fov = 30);
