// $ variables seen from functions and function literals.
$scale = 2;
function scaled(x) = x * $scale;
f = function(x) x + $scale;
echo(scaled(5), f(5));
module m() {
    $scale = 10;
    echo("in m", scaled(5), f(5));
}
m();
echo(let($scale = 3) scaled(5));
function outer_f() = let($scale = 7) inner_f();
function inner_f() = $scale;
echo(outer_f());
function t($k, n) = n == 0 ? $k : t($k + 1, n - 1);
echo(t(0, 10));
function reads_d() = $d_only_in_let;
echo(let($d_only_in_let = "visible") reads_d());
echo(reads_d());
cube(scaled(1));
