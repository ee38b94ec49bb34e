// Library used by the corpus (not a corpus entry itself).
lib_size = 3;
lib_name = "shapes";
function lib_double(x) = x * 2;
function lib_size_plus(x) = lib_size + x;
module lib_box(s = lib_size) cube(s);
module lib_pair() { lib_box(1); translate([2, 0, 0]) lib_box(1); }
module lib_show_dollar() echo("lib sees $shared", $shared);
module lib_show_main_var() echo("lib sees main_var", main_var);
echo("top-level echo in shapes.scad");
cube(lib_size);
