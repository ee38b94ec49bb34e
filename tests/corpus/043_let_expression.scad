// let() as an expression.
echo(let(a = 1, b = a + 1, c = b * 3) [a, b, c]);
echo(let(a = 5) let(a = a * 2) a);
x = 7;
echo(let(x = x + 1) x, x);
echo(let(f = function(n) n * n) f(9));
echo(let(a = 1, a = 2) a);
echo([let(a = 3) a, let(b = 4) b]);
echo(let() 42);
echo(let(u = undef) u);
function poly_area(p) = let(n = len(p)) 0.5 * abs(sum([for (i = [0:n - 1]) p[i].x * p[(i + 1) % n].y - p[(i + 1) % n].x * p[i].y]));
function sum(v) = len(v) == 0 ? 0 : v[0] + sum([for (i = [1:1:len(v) - 1]) v[i]]);
echo(poly_area([[0, 0], [4, 0], [4, 3], [0, 3]]));
cube(let(s = 2) s * 2);
