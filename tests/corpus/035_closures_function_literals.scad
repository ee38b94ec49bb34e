// Function literals capture their defining scope.
function make_adder(n) = function(x) x + n;
add5 = make_adder(5);
add10 = make_adder(10);
echo(add5(1), add10(1));
k = 3;
scale_k = function(x) x * k;
module shadow() {
    k = 100;
    echo("closure keeps k", scale_k(2));
}
shadow();
compose = function(f, g) function(x) f(g(x));
inc = function(x) x + 1;
dbl = function(x) x * 2;
echo(compose(inc, dbl)(5), compose(dbl, inc)(5));
echo(inc);
echo(make_adder(1));
echo(function(a, b = [1, 2], c = "s") [a, b, c]);
echo(function() undef);
echo(function(x) let(y = x * 2) y + 1);
echo(function(x) x > 0 ? "pos" : x == 0 ? "zero" : "neg");
echo(function(v) [for (i = v) if (i % 2 == 0) i]);
echo(function(x) -x ^ 2 + !x);
echo(function(x) assert(x > 0) echo("x", x) x);
echo(function(x) [x, x.y, x[0], x(1), "a\"b"]);
echo((function(x) function(y) x * y)(3)(4));
apply_all = function(fs, x) [for (f = fs) f(x)];
echo(apply_all([inc, dbl, add5], 10));
counter = function(n) n <= 0 ? [] : concat(counter(n - 1), [n]);
echo(counter(5));
cube(add5(-4));
