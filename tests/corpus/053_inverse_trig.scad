// Inverse trigonometry in degrees.
echo(asin(0), asin(0.5), asin(1), asin(-1), asin(sqrt(2) / 2), asin(2));
echo(acos(1), acos(0.5), acos(0), acos(-1), acos(-0.5), acos(1.5));
echo(atan(0), atan(1), atan(-1), atan(1 / 0), atan(-1 / 0), atan(sqrt(3)));
echo(atan2(1, 1), atan2(1, 0), atan2(0, -1), atan2(-1, -1), atan2(0, 0), atan2(-0, -1));
echo(atan2(1, 2), atan2(3, 4), atan2(1, sqrt(3)), atan2(sqrt(3), 1));
echo(asin(0.3), acos(0.3), atan(0.3));
echo(asin(sin(37)), acos(cos(123)), atan(tan(45)));
echo(asin("x"), atan2(1));
cube(atan(1) / 15);
