// Functions and modules are hoisted; a later definition replaces an earlier one.
echo(f(2));
function f(x) = x * 10;
early();
module early() echo("early module");
function g() = "first";
echo(g());
function g() = "second";
module shape() cube(1);
shape();
module shape() sphere(2);
