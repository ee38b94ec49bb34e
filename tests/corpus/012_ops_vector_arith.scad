// Element-wise vector arithmetic, truncation, dot products.
a = [1, 2, 3];
b = [10, 20, 30];
echo(a + b, b - a, -a, +a);
echo(a + [1], [1, 2, 3, 4] - a, a + []);
echo(a * 2, 2 * a, a / 2, 12 / a);
echo(a * b, [1, 2] * [3, 4], [] * []);
echo([1, 2] * [1, 2, 3]);
echo([[1, 2], [3, 4]] + [[10, 20], [30, 40]]);
echo(-[[1, 2], [3, -4]]);
echo(2 * [[1, 2], [3, 4]], [[1, 2], [3, 4]] / 2);
echo([1, "a"] + [1, 2]);
echo(["a", 1] * 2);
echo([1, [2, 3]] + [1, [4, 5]]);
echo([1, 2] * ["a", 2]);
echo([1, 2, 3] * 0);
echo(a + b == [11, 22, 33]);
translate(a + b) cube(a * 2);
