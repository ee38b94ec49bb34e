// String escapes and raw strings.
echo("plain");
echo("tab[\t] nl[\n] cr[\r]");
echo("backslash \\ quote \"");
echo("hex \x41\x42\x7a");
echo("nul[\x00]");
echo("u \u263A U \U01F600");
echo(len("\u263A\U01F600ab"));
echo("unknown \q escape");
echo("raw
newline");
echo(str("a", "\x41"));
echo(["q\"x", "t\tx"]);
echo(str(["q\"x"]));
echo(len("a↑b😀"), "a↑b😀"[1], "a↑b😀"[3]);
echo("");
echo(len(""));
square(len("\u263A\U01F600ab"));
