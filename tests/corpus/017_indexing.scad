// Indexing vectors, strings and ranges.
v = [10, 20, 30];
echo(v[0], v[2], v[3], v[-1], v[1.7], v[0.2]);
echo(v[true], v["a"], v[undef], v[[0]]);
s = "héllo";
echo(s[0], s[1], s[4], s[5], len(s));
r = [1:2:9];
echo(r[0], r[1], r[2], r[3]);
echo([0:5][1], [3:7][2]);
echo(5[0], true[0], undef[0]);
nested = [[1, 2], [3, [4, 5]]];
echo(nested[1][1][0], nested[1][1][2], nested[5][0]);
echo([][0], ""[0]);
cube(v[0] / 10);
