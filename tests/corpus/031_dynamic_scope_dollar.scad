// $ variables are dynamically scoped.
$v = "top";
module show(tag) echo(tag, $v);
module setter() {
    $v = "setter";
    show("from setter");
    children();
}
show("top level");
setter() show("child of setter");
show("top again", $v = "arg");
module passthrough() show("passthrough");
passthrough($v = "caller arg");
function fv() = $v;
module callsf() {
    $v = "callsf";
    echo("fv", fv());
}
callsf();
echo(let($v = "let") fv());
module withfn() sphere(2);
withfn($fn = 8);
module dollarparam($b) inner2();
module inner2() echo("$b seen", $b);
dollarparam(5);
