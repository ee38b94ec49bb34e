// The Cornell box, exactly as shared/reference/cornell/README.md gives it (the published
// Cornell data, as Mitsuba 3 rendered the reference image): millimetres, y up, every
// surface a one-sided Lambertian quad, reflectances in linear RGB (the README's RGB values,
// not spectral data), the light a downward-facing quad of the given radiance.
//
//   csgkit render models/cornell.scad -o cornell.png --width 512 --height 512 --mode path
//
// Each wall is a thin polyhedron behind its exact quad (the walls are not quite rectangular,
// and the red wall's quad is not even planar: as a triangle mesh, each quad is the fan
// (p0, p1, p2), (p0, p2, p3)). The blocks are closed prisms standing on the floor. OpenSCAD
// shows the same geometry and ignores the light and camera statements.

white = [0.885809, 0.698859, 0.666422];
red = [0.570068, 0.0430135, 0.0443706];
green = [0.105421, 0.37798, 0.076425];

wall = 1; // thickness behind each quad, mm (not visible from the camera)

function unit(v) = v / norm(v);

// A slab whose front is the quad p (counter-clockwise seen from the front), extending
// `wall` behind it. Faces are listed clockwise seen from outside, as OpenSCAD wants them.
module slab(p) {
    back = -wall * unit(cross(p[1] - p[0], p[2] - p[0]));
    polyhedron(
        points = concat(p, [for (q = p) q + back]),
        faces = [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7],
                 [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]);
}

// A block standing on the floor: its top quad (counter-clockwise seen from above) at height
// top[0].y, straight sides down to y = 0.
module block(top) {
    bottom = [for (q = top) [q[0], 0, q[2]]];
    polyhedron(
        points = concat(bottom, top),
        faces = [[0, 1, 2, 3], [7, 6, 5, 4],
                 [4, 5, 1, 0], [5, 6, 2, 1], [6, 7, 3, 2], [7, 4, 0, 3]]);
}

color(white) {
    slab([[552.8, 0, 0], [0, 0, 0], [0, 0, 559.2], [549.6, 0, 559.2]]);             // floor
    slab([[556, 548.8, 0], [556, 548.8, 559.2], [0, 548.8, 559.2], [0, 548.8, 0]]); // ceiling
    slab([[549.6, 0, 559.2], [0, 0, 559.2], [0, 548.8, 559.2], [556, 548.8, 559.2]]); // back wall
    block([[130, 165, 65], [82, 165, 225], [240, 165, 272], [290, 165, 114]]);      // short block
    block([[423, 330, 247], [265, 330, 296], [314, 330, 456], [472, 330, 406]]);    // tall block
}
color(green) slab([[0, 0, 559.2], [0, 0, 0], [0, 548.8, 0], [0, 548.8, 559.2]]);
color(red) slab([[552.8, 0, 0], [549.6, 0, 559.2], [556, 548.8, 559.2], [556, 548.8, 0]]);

// The light: the quad (343, 548.7, 227) (343, 548.7, 332) (213, 548.7, 332) (213, 548.7, 227),
// emitting towards u × v = −y.
light(type = "rectangle", corner = [343, 548.7, 227], u = [0, 0, 105], v = [-130, 0, 0],
      radiance = [18.387, 13.9873, 6.75357]);

// A pinhole; the README's 39.3077° is the horizontal field of view, equal to the vertical
// one on the reference's square 512×512 image.
camera(eye = [278, 273, -800], center = [278, 273, 0], up = [0, 1, 0], fov = 39.3077);
