// Recursive functions and modules.
function fact(n) = n <= 1 ? 1 : n * fact(n - 1);
function fib(n) = n < 2 ? n : fib(n - 1) + fib(n - 2);
function is_even(n) = n == 0 ? true : is_odd(n - 1);
function is_odd(n) = n == 0 ? false : is_even(n - 1);
function sum(v, i = 0) = i >= len(v) ? 0 : v[i] + sum(v, i + 1);
function flatten(l) = [for (a = l) each (is_list(a) ? flatten(a) : [a])];
function reverse(v) = len(v) == 0 ? [] : concat(reverse([for (i = [1:1:len(v) - 1]) v[i]]), [v[0]]);
echo(fact(6), fib(15), is_even(10), is_odd(7));
echo(sum([1, 2, 3, 4, 5]));
echo(flatten([1, [2, [3, [4]]], 5]));
echo(reverse([1, 2, 3, 4]));
echo(fact(170), fact(171));
module tower(n) {
    cube([n, n, 1]);
    if (n > 1) translate([0.5, 0.5, 1]) tower(n - 1);
}
tower(4);
