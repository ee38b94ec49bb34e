// Every comparison operator on every pair of value types.
vals = [undef, true, 2, "s", [1, 2], [0:2], function(x) x];
echo("==", [for (a = vals) [for (b = vals) a == b]]);
echo("!=", [for (a = vals) [for (b = vals) a != b]]);
echo("<", [for (a = vals) [for (b = vals) a < b]]);
echo("<=", [for (a = vals) [for (b = vals) a <= b]]);
echo(">", [for (a = vals) [for (b = vals) a > b]]);
echo(">=", [for (a = vals) [for (b = vals) a >= b]]);
echo("&&", [for (a = vals) [for (b = vals) a && b]]);
echo("||", [for (a = vals) [for (b = vals) a || b]]);
cube(1);
