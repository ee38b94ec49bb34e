// Builtin special variables and PI.
echo($fn, $fa, $fs, $t);
echo($preview);
echo($vpt, $vpr, $vpd, $vpf);
echo(PI, PI * 2, PI == 3.14159265358979, 2 * PI * 10);
echo($children);
echo($parent_modules);
echo($undefined_dollar);
module level() echo(parent = $parent_modules);
level();
module outer_level() level();
outer_level();
$fn = 7;
echo($fn);
circle(PI);
