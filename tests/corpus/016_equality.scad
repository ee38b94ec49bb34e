// Equality: different types are never equal, vectors compare recursively.
echo(undef == undef, undef != undef, undef == 0, undef == false, undef == []);
echo(1 == 1, 1 == 1.0, 1 == true, 0 == false, 1 != true);
echo("a" == "a", "a" == "A", "" == [], "1" == 1);
echo([1, [2, 3]] == [1, [2, 3]], [1, 2] == [1, 2, 3], [] == [], [1] == 1);
echo(0 / 0 == 0 / 0, [0 / 0] == [0 / 0], 1 / 0 == 1 / 0, -0 == 0);
echo([0:2] == [0:2], [0:2] == [0:1:2], [0:2] == [0:3], [0:2] == [0, 1, 2]);
f = function(x) x;
g = f;
echo(f == g, f == (function(x) x), f != 1);
echo([1, "a", true, undef] == [1, "a", true, undef]);
echo([[1, 2], [3, 4]] != [[1, 2], [3, 5]]);
cube(1);
