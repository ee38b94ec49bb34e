// A vase: rotate_extrude of a profile computed by a function.
function profile(h, steps) = [for (i = [0:steps]) let(z = h * i / steps) [10 + 3 * sin(i * 360 / steps), z]];
outer = profile(40, 8);
inner = [for (i = [len(outer) - 1:-1:0]) [outer[i].x - 1.5, outer[i].y]];
echo(outer);
color("teal")
    rotate_extrude($fn = 48)
        polygon(concat([[0, 0]], outer, [[0, 40]]));
translate([30, 0, 0]) rotate_extrude(angle = 270, $fn = 32) polygon(concat(outer, inner));
