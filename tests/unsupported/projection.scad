// projection() is outside the csgkit subset.
projection(cut = true) sphere(3);
