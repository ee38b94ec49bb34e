// str() and echo of nested and mixed values.
echo(str(1, 2, 3), str(), str(""), str("a", 1, true, undef));
echo(str([1, 2, [3, [4]]]));
echo(str([1, "a", true, undef, [0:2]]));
echo(str([]), str([[]]), str([[], []]));
echo(str(1.5e6), str(-0), str(0 / 0), str(1 / 0));
echo(str([0:2:8]), str([0.5:1.5]));
echo(str(function(x) x * x));
echo(str(function(a, b = 2) a + b));
echo([str("x"), "y"]);
echo(str("quote\"in", ["quote\"in"]));
echo(len(str(123456.7)), str(123456.7));
echo(str(1, [2, 3]), str("a", ["b", ["c"]]));
echo([undef, [undef]], [true, false]);
cube(len(str(123)));
