// List comprehension: C-style for.
echo([for (i = 0; i < 5; i = i + 1) i]);
echo([for (i = 10; i > 0; i = i - 3) i]);
echo([for (a = 0, b = 1; a < 50; a = b, b = a + b) a]);
echo([for (i = 0, j = i + 10; i < 3; i = i + 1, j = j * 2) [i, j]]);
echo([for (i = 0; false; i = i + 1) i]);
echo([for (s = "", n = 0; n < 4; s = str(s, n), n = n + 1) s]);
echo([for (i = 1; i <= 1000; i = i * 10) i]);
echo([for (i = 0; i < 3; i = i + 1) for (j = 0; j < i; j = j + 1) [i, j]]);
for (p = [for (i = 0; i < 3; i = i + 1) [i * 2, 0, 0]]) translate(p) cube(1);
