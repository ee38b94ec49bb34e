// include <...> is textual inclusion.
include <lib/defaults.scad>
echo(inc_a, inc_b, inc_f());
inc_mod();
inc_a = 20;
echo("after override", inc_a, inc_b);
include <lib/chain.scad>
echo(chain_f(), inner_value);
translate([inc_b, 0, 0]) cube(1);
