// Degree trigonometry is exact at special angles.
echo([for (a = [0:30:360]) sin(a)]);
echo([for (a = [0:30:360]) cos(a)]);
echo([for (a = [0:45:360]) sin(a)]);
echo([for (a = [0:45:360]) cos(a)]);
echo([for (a = [0:45:180]) tan(a)]);
echo(tan(90), tan(270), tan(-90), tan(30), tan(60));
echo(sin(-30), cos(-60), sin(720 + 30), cos(-720 + 60), sin(1e6), cos(1e6));
echo(sin(1), cos(1), tan(1), sin(0.5), cos(89.9));
echo(sin(1/0), cos(0/0), tan(1/0));
echo(sin(30) == 0.5, cos(60) == 0.5, sin(45) == sqrt(2) / 2, cos(90) == 0, sin(180) == 0);
echo(sin(-0), sin(360) == 0, cos(180));
rotate([sin(30) * 60, 0, 0]) cube(1);
