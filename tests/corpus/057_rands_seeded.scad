// rands() with a seed is deterministic.
echo(rands(0, 1, 3, 42));
echo(rands(0, 10, 5, 1));
echo(rands(5, 5, 2, 7));
echo(rands(0, 1, 0, 1));
echo(len(rands(0, 100, 10, 3)));
a = rands(0, 1, 4, 99);
b = rands(0, 1, 4, 99);
echo(a == b);
echo(rands(10, 0, 2, 5));
echo(rands(0, 1, 2.7, 5));
echo(rands(-1, 1, 3, 0));
r = rands(1, 3, 1, 123)[0];
cube(r);
