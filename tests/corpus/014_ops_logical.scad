// && and || short-circuit and always return booleans.
function noisy(x) = echo("evaluated", x) x;
echo(1 && 2, 0 && 2, 1 || 0, 0 || 0, "" || "a", [] && 1);
echo(false && noisy(1));
echo(true || noisy(2));
echo(true && noisy(3));
echo(false || noisy(0));
echo(undef && true, undef || true, !undef);
echo((0 / 0) && true, [0:0] && true);
echo(function() 0 && true);
x = true ? 1 : noisy(4);
echo(x);
if (1 && "x") cube(1);
