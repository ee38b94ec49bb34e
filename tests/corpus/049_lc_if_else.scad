// List comprehension: if and if/else.
echo([for (i = [0:5]) if (i % 2 == 0) i]);
echo([for (i = [0:5]) if (i % 2 == 0) i else -i]);
echo([for (i = [0:5]) if (i < 2) "small" else if (i < 4) "medium" else "large"]);
echo([if (true) 1]);
echo([if (false) 1]);
echo([if (false) 1 else 2]);
echo([for (i = [0:3]) if (i > 0) if (i < 3) i]);
echo([for (i = [0:3]) if (i > 0) if (i < 3) i else 100]);
echo([for (i = [0:3]) if (i > 1) each [i, i] else i]);
echo([for (i = [0:3]) if (i % 2) for (j = [0:i]) j]);
echo([for (x = [1, undef, 2, "s", 3]) if (is_num(x)) x]);
for (i = [0:3]) if (i % 2 == 1) translate([i * 2, 0, 0]) cube(1);
