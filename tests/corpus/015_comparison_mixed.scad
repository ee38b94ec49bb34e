// Ordering comparisons on same and mixed types.
echo(1 < 2, 2 < 1, 1 <= 1, 2 >= 3, -1 > -2);
echo("abc" < "abd", "b" > "abc", "a" <= "a", "" < "a", "B" < "a");
echo(false < true, true <= true, true > false);
echo([1, 2] < [1, 3], [1, 2] < [1, 2, 0], [2] > [1, 9], [1, 2] <= [1, 2]);
echo(1 < "a");
echo("a" > 1);
echo(true < 2);
echo(1 >= false);
echo(undef < 1);
echo(undef <= undef);
echo([1] < 1);
echo([1, "a"] < [1, 2]);
echo(0 / 0 < 1, 0 / 0 > 1, 1 / 0 > 1e308);
echo([0:2] < [0:3]);
cube(1 < 2 ? 2 : 1);
