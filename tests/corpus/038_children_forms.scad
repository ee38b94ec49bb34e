// children() in all its forms.
module all() children();
module one(i) children(i);
module some(v) children(v);
module three() { cube(1); sphere(1); cylinder(h = 1, r = 1); }
all() { cube(1); sphere(2); }
one(1) { cube(1); sphere(2); cylinder(h = 3, r = 1); }
one(1.7) { cube(1); sphere(3); }
one(5) { cube(1); sphere(2); }
one(-1) { cube(1); }
some([2, 0, 2]) { cube(1); sphere(2); cylinder(h = 3, r = 1); }
some([0:1]) { cube(1); sphere(2); cylinder(h = 3, r = 1); }
some([0:2:4]) { cube(1); sphere(2); cylinder(h = 3, r = 1); cube(4); cube(5); }
one("a") { cube(1); }
one(undef) { cube(1); }
all();
children();
module count_echo() echo(n = $children);
count_echo() { cube(1); sphere(1); }
module pass_through() all() children();
pass_through() cube(7);
module each_child() for (i = [0:$children - 1]) translate([i * 3, 0, 0]) children(i);
each_child() { cube(1); sphere(1); cylinder(h = 1, r = 1); }
module reassign() {
    children();
}
reassign() { size = 2; cube(size); }
