// Loops of 1,000,000 or more elements are refused with a warning.
big = [for (i = [0:1000000]) i];
echo(len(big));
for (i = [1:2000000]) cube(i);
ok = [for (i = [1:10000]) i];
echo(len(ok), ok[9999]);
s = [for (i = [1:10000]) i * 2];
echo(max(s), min(s));
cube(len(ok) / 10000);
