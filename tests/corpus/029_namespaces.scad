// Variables, functions and modules live in separate namespaces.
function f() = 1;
f = 2;
module f() cube(f);
echo(f(), f);
f();
g = function(x) x + 100;
echo(g(1));
function h(x) = "function h";
h = function(x) "variable h";
echo(h(0));
cube = 3;
echo(cube);
cube(cube);
