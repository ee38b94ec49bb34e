// List comprehension: let and nesting.
echo([for (i = [0:3]) let(sq = i * i, cu = sq * i) [i, sq, cu]]);
echo([let(a = 2) for (i = [0:a]) i]);
echo([for (i = [1:3]) let(j = i * 2) if (j > 2) j]);
echo([for (i = [0:1]) [for (j = [0:2]) i * 3 + j]]);
echo([for (row = [[1, 2], [3, 4]]) [for (x = row) x * 10]]);
echo([let(x = 1) (let(y = 2) x + y)]);
echo([for (i = [0:2]) let(a = i) for (j = [0:a]) let(b = j * 2) [a, b]]);
m = [for (i = [0:2]) [for (j = [0:2]) i == j ? 1 : 0]];
echo(m);
echo([for (i = [0:1]) let(v = [i, i]) each v]);
multmatrix([each m, [0, 0, 0, 1]]) cube(1);
