// Postfix chains: calls, indexing, member access.
function adder(a) = function(b) a + b;
echo(adder(1)(2));
fs = [function(x) x * 2, function(x) x * 3];
echo(fs[0](3), fs[1](3));
echo((function(x) x + 1)(1));
m = [[1, 2, 3], [4, 5, 6]];
echo(m[1][2], m[0][0], [[1, [2, 3]]][0][1][0]);
v = [[1, 2, 3], [4, 5, 6]];
echo(v[1].y, v[0].z);
function mk() = [10, 20, 30];
echo(mk()[1], mk().x);
echo("hello"[1]);
g = function(x) function(y) function(z) x * 100 + y * 10 + z;
echo(g(1)(2)(3));
translate(mk()) cube(adder(1)(1));
