// Included from lib/chain.scad with a path relative to that file.
inner_value = 42;
function inner_f(x) = x + inner_value;
