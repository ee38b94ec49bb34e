// String builtins: str, len, indexing, concatenation via str.
s = "Hello, World";
echo(len(s), s[0], s[len(s) - 1], str(s, "!"));
echo(str("a", "b", "c"), str(1, "+", 1, "=", 2));
echo(len("日本語"), "日本語"[1], str("日本語", 1));
echo([for (c = s) if (c != "l") c]);
function join(v, sep = "") = len(v) == 0 ? "" : len(v) == 1 ? str(v[0]) : str(v[0], sep, join([for (i = [1:len(v) - 1]) v[i]], sep));
echo(join(["a", "b", "c"], "-"));
function upper(c) = let(o = ord(c)) o >= 97 && o <= 122 ? chr(o - 32) : c;
echo(join([for (c = "shout") upper(c)]));
echo(len(123), len(true), len(undef));
echo(str(s) == s, "abc" < "abd", str() == "");
echo(is_string(s), is_string(s[0]), is_string(1));
linear_extrude(height = len(s)) square(1);
