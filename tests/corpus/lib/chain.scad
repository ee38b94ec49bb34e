// Includes another file relative to itself.
include <nested/inner.scad>
function chain_f() = inner_f(0);
