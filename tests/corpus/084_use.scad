// use <...> imports modules and functions only.
use <lib/shapes.scad>
main_var = "main";
$shared = "from main";
echo(lib_double(21));
echo(lib_size_plus(1));
echo(lib_size);
echo(lib_name);
lib_box();
lib_box(2);
translate([5, 0, 0]) lib_pair();
lib_show_dollar();
lib_show_main_var();
