// Identifier forms, $ names, undefined inf/nan.
_a = 1;
a_B9 = 2;
$my_var = 3;
__ = 4;
echo(_a, a_B9, $my_var, __);
echo(inf);
echo(nan);
echo(PI);
inf = 1e300 * 1e300;
echo(inf, -inf);
module for_each_like() cube(1);
for_each_like();
