// Parameter defaults are evaluated in the defining scope.
a = 1;
module m(b = a) echo("m b", b);
module caller() {
    a = 2;
    m();
}
caller();
function f(x, y = a * 10) = [x, y];
function g() = let(a = 5) f(1);
echo(f(0), g());
module n(p = 1, q = p + 1) echo(p = p, q = q);
n();
n(5);
$d = "top";
module dm(v = $d) echo("dm", v);
module dcaller() {
    $d = "dcaller";
    dm();
}
dcaller();
module nest() {
    k = 7;
    module inner(z = k) echo("inner z", z);
    inner();
}
nest();
cube(a);
