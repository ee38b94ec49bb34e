// intersection_for produces an intersection of the iterations.
intersection_for (n = [1:3]) rotate([0, 0, n * 60]) cube([10, 4, 4], center = true);
intersection_for (i = [0:1], j = [0:1]) translate([i, j, 0]) cube(3);
intersection_for (a = [0, 45]) {
    echo(a = a);
    rotate(a) cube(2, center = true);
}
intersection_for (i = []) cube(1);
