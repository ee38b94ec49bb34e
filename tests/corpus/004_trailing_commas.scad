// Trailing commas in parameter lists, vectors and list comprehensions.
// (OpenSCAD 2021.01 does not accept a trailing comma in call arguments.)
echo([1,]);
echo([1, 2, 3,]);
echo([[1,], [2, 3,],]);
echo([for (i = [0:2]) i,]);
function f(a, b,) = a + b;
echo(f(1, 2));
module m(s = 1, c = false,) cube(s, center = c);
m(2, true);
translate([1, 2,]) sphere(r = 1);
