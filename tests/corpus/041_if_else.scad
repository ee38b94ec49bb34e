// if / else, dangling else, truthiness.
if (true) cube(1);
if (false) cube(2);
if (false) cube(3); else sphere(3);
if (true) if (false) cube(4); else sphere(4);
if (false) if (true) cube(5); else sphere(5);
if (true);
if (0) cube(6); else if (1) cube(7); else cube(8);
if ([]) echo("empty vector true"); else echo("empty vector false");
if ("") echo("empty string true"); else echo("empty string false");
if ([0]) echo("[0] true");
if (0 / 0) echo("nan true");
if (undef) echo("undef true"); else echo("undef false");
if (true) { x = 2; cube(x); echo(x = x); }
x = 1;
if (x == 1) { x = 5; echo("inner", x); } else { echo("else"); }
echo("outer", x);
if (true) { }
if (false) { } else { }
