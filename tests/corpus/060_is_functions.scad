// Type predicates.
vals = [undef, true, 0, 0 / 0, 1 / 0, "s", "", [], [1], [0:2], function(x) x];
echo([for (v = vals) is_undef(v)]);
echo([for (v = vals) is_bool(v)]);
echo([for (v = vals) is_num(v)]);
echo([for (v = vals) is_string(v)]);
echo([for (v = vals) is_list(v)]);
echo([for (v = vals) is_function(v)]);
echo(is_undef(not_defined_anywhere));
echo(is_num(not_defined_either));
echo(is_function(len), is_function(undef));
echo(is_undef(), is_num(1, 2));
cube(is_num(1) ? 2 : 1);
