// An L-shaped mounting bracket with a gusset, countersunk-free through holes and a slot.
// csgkit tree models/bracket.scad
width = 40;
thickness = 5;
leg = 50;
hole_d = 6.5;
$fn = 64;

module plate(l) cube([width, l, thickness]);

module holes(l) {
    for (x = [width / 4, 3 * width / 4], y = [l / 3, 2 * l / 3])
        translate([x, y, -1]) cylinder(d = hole_d, h = thickness + 2);
}

module gusset() {
    translate([width / 2 - thickness / 2, 0, 0])
        rotate([90, 0, 90])
            linear_extrude(height = thickness)
                polygon([[thickness, thickness], [leg * 0.6, thickness], [thickness, leg * 0.6]]);
}

color("silver")
difference() {
    union() {
        plate(leg);
        translate([0, thickness, 0]) rotate([90, 0, 0]) plate(leg);
        gusset();
    }
    translate([0, 0, 0]) holes(leg);
    translate([0, thickness + 1, 0]) rotate([90, 0, 0]) holes(leg);
    // a slot for adjustment
    hull_free_slot();
}

module hull_free_slot() {
    translate([width / 2, leg - 8, -1]) {
        translate([-6, -hole_d / 2, 0]) cube([12, hole_d, thickness + 2]);
        for (dx = [-6, 6]) translate([dx, 0, 0]) cylinder(d = hole_d, h = thickness + 2);
    }
}
