// rotate() by angle (and axis).
rotate(45) cube(1);
rotate(90, [1, 0, 0]) cube(1);
rotate(a = 90, v = [0, 1, 0]) cube(1);
rotate(60, [1, 1, 0]) cube(1);
rotate(30, [0, 0, 0]) cube(1);
rotate(120, [1, 1, 1]) cube(1);
rotate(45, [0, 1]) cube(1);
rotate(-90) cube(1);
rotate(180) cube(1);
rotate(360) cube(1);
rotate() cube(1);
rotate(37.5, [2, 3, 6]) cube(1);
rotate("x") cube(1);
