// Ranges with the wrong direction, NaN and infinite parts.
echo([for (i = [5:1]) i]);
echo([for (i = [0:-1:5]) i]);
echo([for (i = [5:1:0]) i]);
echo([for (i = [0:0/0:5]) i]);
echo([for (i = [0/0:1:3]) i]);
echo([for (i = [0:1:0/0]) i]);
echo([for (i = [0:1/0:5]) i]);
echo([for (i = [0:-1/0:-5]) i]);
echo([for (i = [2:2]) i]);
echo([0:0:3], [0:1/0:5]);
echo([5:1], [0:0/0:5]);
for (i = [3:1]) translate([i, 0, 0]) cube(0.5);
