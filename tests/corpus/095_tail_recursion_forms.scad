// Tail calls through ?:, let, assert and echo.
function t_let(n, acc = 0) = n == 0 ? acc : let(m = n - 1) t_let(m, acc + 2);
function t_assert(n) = assert(n >= 0) n == 0 ? "ok" : t_assert(n - 1);
function t_echo(n) = n == 0 ? "echoed" : n == 3 ? echo("at three") t_echo(n - 1) : t_echo(n - 1);
function t_nested(n) = n <= 0 ? "nested done" : (n % 2 == 0 ? t_nested(n - 1) : t_nested(n - 3));
function t_list(n, acc = []) = n == 0 ? acc : t_list(n - 1, concat(acc, [n]));
echo(t_let(50000));
echo(t_assert(50000));
echo(t_echo(50000));
echo(t_nested(100000));
echo(len(t_list(2000)));
cube(1);
