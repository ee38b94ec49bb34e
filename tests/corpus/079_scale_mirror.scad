// scale() and mirror().
scale([1, 2, 3]) cube(1);
scale(2) cube(1);
scale([2, 3]) cube(1);
scale() cube(1);
scale([-1, 1, 1]) cube(1);
scale(v = [0.5, 0.5, 0.5]) sphere(1);
mirror([1, 0, 0]) cube(1);
mirror([0, 1, 0]) cube(1);
mirror([0, 0, 1]) cube(1);
mirror([1, 1, 0]) cube(1);
mirror([1, 2, 3]) cube(1);
mirror([0, 1]) cube(1);
mirror() cube(1);
mirror([0, 0, 0]) cube(1);
mirror(v = [3, 4, 0]) cube(1);
mirror([1, 0, 0]) mirror([0, 1, 0]) cube(1);
