// concat() splices vectors and appends other values.
echo(concat([1, 2], [3, 4]));
echo(concat([1], 2, "ab", [[3]], true, undef));
echo(concat());
echo(concat([]));
echo(concat([], []));
echo(concat("a", "b"));
echo(concat([[1, 2]], [[3, 4]]));
echo(concat([0:2], [5]));
echo(concat([1], [[]], []));
pts = concat([[0, 0]], [[5, 0], [5, 5]], [[0, 5]]);
polygon(pts);
