// Top-level anonymous blocks do not create a scope.
h = 5;
{
    h = h * 2;
}
echo(h);
{
    g = 7;
    cube(1);
}
echo(g);
{ { echo("nested block"); } }
{
    module inblock() sphere(1);
    function inblockf() = 42;
}
inblock();
echo(inblockf());
