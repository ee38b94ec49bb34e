// Assignments inside child blocks create a new scope.
a = 1;
translate([1, 0, 0]) {
    a = 2;
    b = a * 10;
    echo(a = a, b = b);
    cube(a);
}
echo(a = a);
module wrapper() children();
wrapper() {
    c = 3;
    echo(c = c);
    sphere(c);
}
union() {
    d = a + 100;
    echo(d = d);
    translate([d, 0, 0]) cube(1);
}
for (i = [0:1]) {
    e = i + a;
    translate([0, e, 0]) cube(e);
}
