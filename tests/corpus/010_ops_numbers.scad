// Arithmetic on numbers, including IEEE special cases.
echo(7 + 2, 7 - 2, 7 * 2, 7 / 2, 7 % 2, 7 ^ 2);
echo(-7 % 3, 7 % -3, 7.5 % 2, -7.5 % 2, 5 % 0, 0 % 5);
echo(1 / 0, -1 / 0, 0 / 0, 0 / -1);
inf = 1 / 0;
nan = 0 / 0;
echo(inf + 1, inf - inf, inf * 0, inf / inf, -inf, 1 / inf, 1 / -inf);
echo(nan + 1, nan * 0, nan == nan, nan != nan, inf == inf);
echo(2 ^ 0.5, (-8) ^ (1 / 3), 0 ^ 0, 0 ^ -1, 10 ^ 20, 10 ^ -20);
echo(0.1 + 0.2, 0.1 + 0.2 == 0.3, 1 / 3, 2 / 3, 100 / 7);
echo(1e308 * 10, -1e308 * 10, 5e-324 / 2);
cube([7 % 4, 2 ^ 2, 9 / 3]);
