// Unknown variables, functions and modules warn.
echo(no_such_var);
echo(no_such_function(1, 2));
no_such_module(1);
no_such_module() cube(1);
echo(undef(1));
x = 5;
echo(x(1));
s = "str";
echo(s(2));
v = [1, 2];
echo(v(0));
echo(len(no_such_var2) == undef);
translate([1, 0, 0]) no_such_child();
cube(1);
