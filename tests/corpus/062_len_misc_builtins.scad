// len() and other list helpers.
echo(len([]), len([1, [2, 3]]), len("abc"), len([[]]));
echo(len([0:9]), len(5), len());
v = [for (i = [0:9]) i];
echo(len(v), v[len(v) - 1]);
echo(max([for (x = v) x * x]), min([for (x = v) 10 - x]));
echo(version_num() > 20000000);
echo(len(version()) == 3);
echo(is_list(version()));
cube(len([1, 2, 3]));
