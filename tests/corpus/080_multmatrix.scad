// multmatrix() with full, partial and odd matrices.
multmatrix([[1, 0, 0, 10], [0, 1, 0, 20], [0, 0, 1, 30], [0, 0, 0, 1]]) cube(1);
multmatrix([[2, 0, 0], [0, 2, 0], [0, 0, 2]]) cube(1);
multmatrix([[1, 0.5, 0, 0], [0, 1, 0, 0]]) cube(1);
multmatrix([[1, 0, 0, 5]]) cube(1);
multmatrix([[1, 2], [3, 4]]) cube(1);
multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 2]]) cube(1);
multmatrix([[1, "a", 0, 1], [0, 1, 0, 0]]) cube(1);
multmatrix() cube(1);
multmatrix(5) cube(1);
multmatrix(m = [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) cube(1);
multmatrix([[1, 0, 0, 0, 9], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [1, 1, 1, 1]]) cube(1);
multmatrix([[1, 0, 0, 1e-7], [0, 1, 0, -0], [0, 0, 1, 1e6], [0, 0, 0, 1]]) cube(1);
