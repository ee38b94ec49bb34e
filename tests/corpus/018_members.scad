// Member access .x .y .z and on other types.
p = [1, 2, 3, 4];
echo(p.x, p.y, p.z);
q = [5, 6];
echo(q.x, q.y, q.z);
echo([].x);
r = [0:2:10];
echo(r.x, r.begin, r.step, r.end);
echo([1:5].begin, [1:5].step, [1:5].end, p.begin, "s".step);
echo("abc".x);
echo((7).x);
translate([p.x, p.y, p.z]) cube(q.x);
