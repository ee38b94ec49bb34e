// Modules and functions defined inside module bodies are local.
module outer(n) {
    function local_f(x) = x * n;
    module local_m(s) cube(s);
    local_m(local_f(2));
    echo("local_f", local_f(3));
    if (true) {
        local_m(1);
    }
}
outer(2);
local_m(1);
echo(local_f(1));
module shadowing() {
    module cube_like(s) sphere(s);
    cube_like(1);
}
shadowing();
module cube_like(s) cube(s);
cube_like(2);
module deep() {
    module l1() {
        module l2() echo("l2 reached", $parent_modules);
        l2();
    }
    l1();
}
deep();
