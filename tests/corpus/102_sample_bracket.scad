// A small parametric bracket, as a user would write it.
thickness = 3;
width = 20;
length = 40;
hole_d = 5;
holes = [[8, 10], [32, 10]];
module plate() cube([length, width, thickness]);
module hole(p) translate([p.x, p.y, -1]) cylinder(h = thickness + 2, d = hole_d, $fn = 24);
module upright() translate([0, 0, 0]) cube([thickness, width, 25]);
module gusset() {
    translate([thickness, width / 2 + thickness / 2, thickness])
        rotate([90, 0, 0])
            linear_extrude(height = thickness)
                polygon([[0, 0], [15, 0], [0, 15]]);
}
difference() {
    union() {
        plate();
        upright();
        gusset();
    }
    for (p = holes) hole(p);
    translate([-1, width / 2, 18]) rotate([0, 90, 0]) cylinder(h = thickness + 2, r = 2.5, $fn = 20);
}
echo(volume_estimate = length * width * thickness + thickness * width * 25);
