// Basic math builtins.
echo(abs(-3), abs(3), abs(-0), abs(-1/0));
echo(sign(-2), sign(0), sign(3.5), sign(0/0));
echo(round(2.5), round(-2.5), round(2.4), round(-0.5), round(0.49999999999999994));
echo(ceil(1.1), ceil(-1.1), floor(1.9), floor(-1.1));
echo(sqrt(16), sqrt(2), sqrt(-1), sqrt(0));
echo(exp(0), exp(1), exp(-1), ln(1), ln(exp(2)), ln(0), ln(-1));
echo(log(100), log(2, 8), log(10, 1000), log(0), log(1));
echo(pow(2, 10), pow(2, 0.5), pow(-8, 1 / 3), pow(0, 0));
echo(min(3, 1, 2), max(3, 1, 2), min([4, 2, 8]), max([4, 2, 8]));
echo(min(5), max(-5), min([]), max([1, "a"]), min(1, "a"));
echo(min(1, 0 / 0), max(0 / 0, 1));
echo(abs("x"), sqrt(undef), round([1.5]), floor(true));
echo(abs(), sqrt(1, 2));
cube([abs(-2), sqrt(9), pow(2, 2)]);
