// Loops of 1,000,000 or more elements: OpenSCAD 2021.01 warns and runs no iterations.
big = [for (i = [0:1000000]) i];
echo(len(big));
for (i = [1:2000000]) cube(i);
echo([for (i = [0:0:3]) i]);
for (i = [0:0:3]) echo("never", i);
echo(len([for (i = [0:1 / 0]) i]));
ok = [for (i = [1:10000]) i];
echo(len(ok), ok[9999]);
s = [for (i = [1:10000]) i * 2];
echo(max(s), min(s));
cube(len(ok) / 10000);
