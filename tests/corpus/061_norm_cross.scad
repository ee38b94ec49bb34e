// norm() and cross().
echo(norm([3, 4]), norm([1, 2, 2]), norm([]), norm([5]), norm([1, 1, 1, 1]));
echo(norm("x"), norm([1, "a"]), norm(5));
echo(cross([1, 0, 0], [0, 1, 0]), cross([0, 1, 0], [1, 0, 0]), cross([1, 2, 3], [4, 5, 6]));
echo(cross([1, 0], [0, 1]), cross([2, 3], [4, 5]));
echo(cross([1, 2, 3], [1, 2]));
echo(cross([1, 2, "a"], [1, 2, 3]));
echo(cross(1, 2));
v = cross([1, 0, 0], [0, 0, 1]);
translate(v * 3) cube(norm([1, 1, 1]));
