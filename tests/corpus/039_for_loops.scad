// for: several variables, ranges, vectors, strings, scalars, undef.
for (i = [0:1], j = [0:1]) echo(i = i, j = j);
for (i = [0:2], j = [0:i]) echo(ij = [i, j]);
for (v = [[1, 2], "s", 3, undef]) echo(v = v);
for (c = "héllo") echo(c);
for (x = 5) echo(scalar = x);
for (x = undef) echo("never");
for (x = true) echo(b = x);
for (x = []) echo("never");
for (p = [[0, 0], [2, 0], [0, 2]]) translate([p[0], p[1], 0]) cube(1);
for () cube(1);
for (i = [0:0]) ;
for (i = []) cube(1);
for (i = [0:2]) for (j = [0:1]) echo(nested = i * 10 + j);
for (i = [0:1]) { a = i * 2; echo(a = a); }
