// inf and nan flowing through values and builtins.
inf = 1 / 0;
nan = 0 / 0;
echo([inf, -inf, nan], str(inf), str(-inf), str(nan));
echo(max(1, inf), min(-inf, 0), abs(-inf), sqrt(inf), floor(inf), round(-inf));
echo(is_num(inf), is_num(nan), nan == nan, [nan] == [nan], inf > 1e308);
echo(inf * 0, inf - inf, -inf + inf, 1 / inf, -1 / inf, 0 * -1);
echo(sin(inf), exp(inf), exp(-inf), ln(inf), pow(inf, 0), pow(1, inf));
echo([1, 2, 3] * inf);
cube([1, 1, 1] * 2);
translate([inf, -inf, 0]) cube(1);
sphere(nan);
