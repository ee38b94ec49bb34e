// hull() is outside the csgkit subset.
cube(1);
translate([5, 0, 0]) hull() {
    sphere(1);
    translate([3, 0, 0]) sphere(1);
}
