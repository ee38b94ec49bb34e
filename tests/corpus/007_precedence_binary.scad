// Precedence and left associativity of the binary operators.
echo(1 + 2 * 3, (1 + 2) * 3, 10 - 4 - 3, 10 - (4 - 3));
echo(8 / 4 / 2, 8 / (4 / 2), 2 * 3 % 4, 2 * (3 % 4), 7 % 4 * 2);
echo(1 + 2 < 4, 1 < 2 == true, 2 > 1 == 1 < 2);
echo(true || false && false, (true || false) && false);
echo(!true || true, !(true || true));
echo(1 == 1 && 2 == 2, 1 != 2 || false);
echo(3 <= 3, 3 >= 4, 2 < 3 && 3 < 4);
echo(-1 - -1, 1 - 2 + 3, 2 * 3 / 4 * 5);
echo(1 < 2 < 3);
cube([1 + 2 * 3, 10 - 4 - 3, 8 / 4 / 2]);
