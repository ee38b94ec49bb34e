// $children counts the caller's child instantiations and is lexical.
module count() {
    echo("count", $children);
    children();
}
count();
count() cube(1);
count() { cube(1); sphere(1); echo("x"); }
module wrap() {
    echo("wrap", $children);
    count() {
        echo("inside count block", $children);
        cube(2);
    }
}
wrap() { sphere(1); sphere(2); sphere(3); }
count() for (i = [0:4]) cube(i + 1);
count() if (false) cube(1);
echo("top", $children);
