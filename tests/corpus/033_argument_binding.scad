// Argument binding: named, positional, extra and unknown arguments.
function f(a, b, c) = [a, b, c];
echo(f(1, 2, 3));
echo(f(1));
echo(f(b = 2, 1));
echo(f(c = 3, 1, 2));
echo(f(1, 2, 3, 4));
echo(f(1, c = 5));
echo(f(a = 1, a = 2));
echo(f(d = 4));
module m(a, b = 10) {
    echo(a = a, b = b, d = d);
}
m(1);
m(b = 2, 3);
m(1, 2, 3);
m(d = 7);
module ov(b) {
    b = 5;
    echo("ov", b);
}
ov(1);
module clamp(a) {
    a = a > 3 ? 3 : a;
    echo("clamp", a);
}
clamp(10);
cube(f(1, 2, 3));
