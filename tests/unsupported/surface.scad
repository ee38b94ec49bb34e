// surface() is outside the csgkit subset.
surface(file = "data/height.dat", center = true);
