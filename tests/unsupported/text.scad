// text() is outside the csgkit subset.
linear_extrude(height = 1) text("csg", size = 5);
