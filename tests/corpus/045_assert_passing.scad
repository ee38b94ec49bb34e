// assert() that passes: statement and expression forms.
assert(true);
assert(1 == 1, "math works");
assert(len([1, 2]) == 2) echo("after assert");
function safe_sqrt(x) = assert(x >= 0, "negative") sqrt(x);
echo(safe_sqrt(16));
x = assert(true) 5;
echo(x);
y = assert(true);
echo(y);
assert([1]) cube(1);
assert("nonempty", "message");
module checked(s) {
    assert(s > 0, str("bad size ", s));
    cube(s);
}
checked(2);
