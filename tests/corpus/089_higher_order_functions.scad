// Higher-order functions: map, filter, reduce.
map = function(f, v) [for (x = v) f(x)];
filter = function(p, v) [for (x = v) if (p(x)) x];
function reduce(f, v, acc, i = 0) = i >= len(v) ? acc : reduce(f, v, f(acc, v[i]), i + 1);
sq = function(x) x * x;
nums = [1, 2, 3, 4, 5, 6];
echo(map(sq, nums));
echo(filter(function(x) x % 2 == 0, nums));
echo(reduce(function(a, b) a + b, nums, 0));
echo(reduce(function(a, b) a * b, nums, 1));
echo(reduce(function(a, b) str(a, b), ["x", "y", "z"], ""));
function curry(f) = function(a) function(b) f(a, b);
add = function(a, b) a + b;
echo(curry(add)(3)(4));
function mk_scaler(k) = function(x) x * k;
echo([for (f = [for (k = [1:3]) mk_scaler(k)]) f(10)]);
function apply_n(f, n, x) = n == 0 ? x : apply_n(f, n - 1, f(x));
echo(apply_n(function(x) x * 2, 10, 1));
for (p = map(function(i) [i * 2, 0, 0], [0:2])) translate(p) cube(1);
