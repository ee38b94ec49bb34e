// All assignments of a scope run before its instantiations.
echo(a);
a = 5;
echo(b, c);
b = a * 2;
c = d;
d = 1;
module m() {
    echo("in m", x);
    x = 3;
    cube(x);
}
m();
