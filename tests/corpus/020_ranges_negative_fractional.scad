// Negative and fractional steps.
echo([for (i = [5:-1:0]) i]);
echo([for (i = [0:-2:-7]) i]);
echo([for (i = [0:0.1:1]) i]);
echo(len([for (i = [0:0.1:1]) i]));
echo([for (i = [0:0.3:1]) i]);
echo([for (i = [1:-0.25:0]) i]);
echo([for (i = [0:1/3:2]) i]);
echo([for (i = [0.5:2.5]) i]);
echo([for (i = [-1.5:0.5:0]) i]);
echo([5:-1:0], [0:0.1:1]);
for (a = [0:-45:-90]) rotate(a) cube([3, 1, 1]);
