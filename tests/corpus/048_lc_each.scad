// each splices vectors, ranges and strings.
echo([each [1, 2, 3]]);
echo([0, each [1, 2], 3]);
echo([each [0:3]]);
echo([each "abc"]);
echo([each 5]);
echo([each undef]);
echo([each [[1, 2], [3]]]);
echo([for (v = [[1, 2], [3, 4]]) each v]);
echo([each [for (i = [0:2]) i * 2], each [9]]);
echo([each let(a = [7, 8]) a]);
echo([for (i = [0:2]) each [i, -i]]);
echo([each []]);
echo([each true]);
polygon([each [[0, 0], [1, 0]], [1, 1]]);
