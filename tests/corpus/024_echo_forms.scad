// echo statement forms: empty, named, mixed, as expression.
echo();
echo("a");
echo(1, "b", [2]);
echo(x = 1);
echo(x = 1, y = "two", [3]);
echo("pos", n = 5, "after");
echo(undef);
echo(a = undef, b = true);
echo(1) echo(2) cube(1);
echo("with child") translate([2, 0, 0]) cube(1);
v = echo("in expr") 5;
echo(v);
w = echo(9);
echo(w);
