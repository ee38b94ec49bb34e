// A six-sided die: a cube intersected with a sphere, with spherical pips.
// csgkit tree models/dice.scad
size = 16;
pip_r = 1.6;
pip_depth = 0.9;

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

color("ivory")
difference() {
    intersection() {
        cube(size, center = true);
        sphere(r = size * 0.8, $fn = 96);
    }
    for (n = [1:6]) face(n);
}
