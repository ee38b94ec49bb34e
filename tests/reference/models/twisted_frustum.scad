// An off-axis rectangle twisted by 90° and scaled to half: twist does not change the
// volume, 0.5 · 2 · (1 − 1/2 + 1/12) = 7/12.
linear_extrude(height = 2, twist = 90, scale = 0.5) translate([0.5, 0]) square([1, 0.5], center = true);
