// offset() is outside the csgkit subset.
linear_extrude(height = 2) offset(r = 1) square(4);
