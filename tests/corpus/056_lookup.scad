// lookup() linear interpolation.
table = [[0, 0], [10, 100], [20, 50], [30, 50]];
echo([for (k = [-5, 0, 5, 10, 15, 20, 25, 30, 35]) lookup(k, table)]);
echo(lookup(2.5, [[0, 1], [5, 2]]));
echo(lookup(1, [[3, 10], [1, 20], [2, 30]]));
echo(lookup(1.5, [[1, 10], [2, 30], [1.5, 99]]));
echo(lookup(0, [[0, 7]]));
echo(lookup(5, []));
echo(lookup("a", table));
echo(lookup(1, [[0, [1, 2]], [2, [3, 4]]]));
cube(lookup(15, table) / 25);
