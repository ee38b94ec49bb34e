// let() as a module: sequential bindings, always a group.
let(a = 1, b = a + 1) echo(a = a, b = b);
let(s = 2) cube(s);
let(a = 1);
let(x = 3, x = 4) echo(x = x);
let(r = 1) let(r2 = r * 2) translate([r2, 0, 0]) sphere(r);
v = 10;
let(v = v + 1) echo(v = v);
let(c = 2) { cube(c); translate([c, 0, 0]) cube(c); }
let() cube(1);
