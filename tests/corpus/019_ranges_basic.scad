// Ranges: printing, iterating, counts.
echo([0:3], [0:2:6], [1:1:1], [-2:2]);
r = [0:4];
echo(r, len(r));
echo([for (i = [0:3]) i]);
echo([for (i = [0:2:7]) i]);
echo([for (i = [3:3]) i]);
echo([for (i = [0:1.5:6]) i]);
echo([for (i = [1e6:1e6:3e6]) i]);
for (i = [0:2]) translate([i * 2, 0, 0]) cube(1);
echo(is_list([0:3]), [0:3] == [0:3]);
echo([[0:3]], [[0:3]][0]);
