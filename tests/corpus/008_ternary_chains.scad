// Ternary operator: right associative, lazy.
function sgn(x) = x > 0 ? 1 : x < 0 ? -1 : 0;
echo(sgn(5), sgn(-3), sgn(0));
a = 2;
echo(a == 1 ? "one" : a == 2 ? "two" : a == 3 ? "three" : "many");
echo(true ? false ? 1 : 2 : 3);
echo((true ? 0 : 1) ? "t" : "f");
echo(1 ? 2 : 3, 0 ? 2 : 3, "" ? 2 : 3, [] ? 2 : 3, [0] ? 2 : 3, undef ? 2 : 3);
f = function(x) x ? 1 : 2;
echo(f(true), f(false));
echo(true ? let(b = 5) b : 0);
function fact(n) = n <= 1 ? 1 : n * fact(n - 1);
echo(fact(0), fact(5), fact(10));
echo(1 + (a > 1 ? 10 : 20));
cube(sgn(2) == 1 ? 3 : 1);
