// Reassignment: the last expression wins, at the first position.
myval = 2;
i = 2;
myval = i * 2;
echo(myval, i);
p = 2;
q = p;
p = 3;
echo(p, q);
z = 1;
z = 2;
z = 3;
echo(z);
module m() {
    k = 1;
    j = k + 10;
    k = 5;
    echo(j = j, k = k);
}
m();
cube(q);
