// include is textual, so it can appear inside a module body.
module holder(size) {
    include <lib/statements.scad>
    translate([size + 1, 0, 0]) sphere(1);
}
holder(2);
holder(size = 4);
