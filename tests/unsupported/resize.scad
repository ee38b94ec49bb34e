// resize() is outside the csgkit subset.
resize([10, 5, 2]) sphere(1);
