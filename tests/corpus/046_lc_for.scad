// List comprehension: for with ranges, vectors, strings, several variables.
echo([for (i = [0:4]) i * i]);
echo([for (i = [1, 2, 3]) [i, i * 10]]);
echo([for (c = "abc") str(c, c)]);
echo([for (i = [0:1], j = [0:2]) [i, j]]);
echo([for (i = [0:2], j = [0:i]) i * 10 + j]);
echo([for (i = []) i]);
echo([for (i = undef) i]);
echo([for (i = 7) i]);
echo([for (i = [0:2]) for (j = [0:1]) [i, j]]);
echo([for (i = [0:3]) if (i % 2) i]);
echo(["abc", for (a = [0, 1]) let(b = a) if (true) b, true, for (c = [1:3]) c, 3]);
echo([for (i = [0:2]) (i)]);
points = [for (a = [0:90:270]) [cos(a), sin(a)]];
echo(points);
polygon(points);
