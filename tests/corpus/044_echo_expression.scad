// echo() as an expression, in functions and comprehensions.
function traced(x) = echo("traced", x) x * 2;
echo(traced(3));
a = echo("assigning a") 10;
echo(a);
v = [for (i = [0:2]) echo(i = i) i * i];
echo(v);
b = echo("no tail");
echo(b = b);
function chain(n) = n == 0 ? echo("bottom") 0 : echo(level = n) chain(n - 1);
echo(chain(3));
echo(echo("inner echo") "outer value");
cube(traced(1));
