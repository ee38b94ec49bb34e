// minkowski() is outside the csgkit subset.
minkowski() {
    cube([4, 4, 1]);
    sphere(0.5);
}
