// Every arithmetic operator on every pair of value types (rows: left operand, columns: right operand).
vals = [undef, true, 2, "s", [1, 2], [0:2], function(x) x];
echo("+", [for (a = vals) [for (b = vals) a + b]]);
echo("-", [for (a = vals) [for (b = vals) a - b]]);
echo("*", [for (a = vals) [for (b = vals) a * b]]);
echo("/", [for (a = vals) [for (b = vals) a / b]]);
echo("%", [for (a = vals) [for (b = vals) a % b]]);
echo("^", [for (a = vals) [for (b = vals) a ^ b]]);
echo("unary -", [for (a = vals) -a]);
echo("unary +", [for (a = vals) +a]);
echo("!", [for (a = vals) !a]);
cube(1);
