// Deep tail recursion (100000 steps) is eliminated.
function count(n, acc = 0) = n == 0 ? acc : count(n - 1, acc + 1);
echo(count(100000));
function sumto(n, acc = 0) = n <= 0 ? acc : let(next = acc + n) sumto(n - 1, next);
echo(sumto(100000));
function loop_echo(n) = n == 0 ? "done" : loop_echo(n - 1);
echo(loop_echo(100000));
function collatz(n, steps = 0) = n == 1 ? steps : collatz(n % 2 == 0 ? n / 2 : 3 * n + 1, steps + 1);
echo(collatz(27));
cube(collatz(6));
