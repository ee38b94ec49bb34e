// A polyhedron generated with list comprehensions (a hexagonal prism).
n = 6;
r = 5;
h = 3;
bottom = [for (i = [0:n - 1]) [r * cos(i * 360 / n), r * sin(i * 360 / n), 0]];
top = [for (p = bottom) [p.x, p.y, h]];
points = concat(bottom, top);
sides = [for (i = [0:n - 1]) [i, (i + 1) % n, n + (i + 1) % n, n + i]];
faces = concat([[for (i = [n - 1:-1:0]) i]], [[for (i = [n:2 * n - 1]) i]], sides);
echo(len(points), len(faces));
echo(points);
polyhedron(points = points, faces = faces);
