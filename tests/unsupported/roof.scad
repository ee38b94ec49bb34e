// roof() is outside the csgkit subset (experimental in OpenSCAD).
roof(method = "straight") square(5);
