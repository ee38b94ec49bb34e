// polygon() with and without paths.
polygon([[0, 0], [10, 0], [0, 10]]);
polygon(points = [[0, 0], [10, 0], [10, 10], [0, 10], [2, 2], [8, 2], [8, 8], [2, 8]],
        paths = [[0, 1, 2, 3], [4, 5, 6, 7]]);
polygon(points = [[0, 0], [1, 0], [1, 1]], convexity = 4);
polygon();
polygon([[0, 0], [1.5, 0.25], [1e-7, 2]]);
polygon(points = [[0, 0], [2, 0], [2, 2]], paths = [[0, 1, 2]], convexity = 2);
linear_extrude(1) polygon([[0, 0], [3, 0], [0, 3]]);
