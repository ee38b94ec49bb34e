// Exponent binds tighter than unary minus; ^ is right-associative.
echo(-2^2, (-2)^2, 4^3^2, (4^3)^2, 16^-2^-2, 2^-1);
echo(2*-3-5, -2*-3, - -2, -(-2));
echo(-5^2, (-5)^2, 2^3*2, 2*3^2, 2^2^3);
a = true; b = 0;
echo(!a^b, !(a^b), !b, !!b);
x = 2;
echo(-x^2, x^-x, -x^-x^-1);
echo(+3, +-3, -+3, - - - 3);
cube([2^2, 3^0, 4^0.5]);
