// Lexical scope: modules and functions see their defining scope.
x = 1;
module show() echo("show x", x);
module outer() {
    x = 2;
    show();
    module inner() echo("inner x", x);
    inner();
    if (true) {
        x = 3;
        echo("if x", x);
        inner();
    }
    echo("outer x", x);
}
outer();
function fx() = x;
module callsfx() {
    x = 99;
    echo("fx", fx());
}
callsfx();
for (i = [0:1]) {
    y = i * 10;
    echo(i = i, y = y);
}
echo("y outside", y);
translate([x, 0, 0]) cube(1);
