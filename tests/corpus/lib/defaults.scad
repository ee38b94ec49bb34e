// Included textually: its assignments merge into the including scope.
inc_a = 10;
inc_b = inc_a + 1;
module inc_mod() sphere(inc_a / 10);
function inc_f() = "from include";
echo("echo from defaults.scad", inc_a, inc_b);
