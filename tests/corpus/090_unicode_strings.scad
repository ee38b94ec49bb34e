// Strings are sequences of code points.
s = "añ☃😀z";
echo(len(s), [for (c = s) c], [for (c = s) ord(c)]);
echo(s[0], s[1], s[2], s[3], s[4], s[5]);
echo(search("☃", s), search("😀z", s));
echo(str(s, s) == "añ☃😀zañ☃😀z");
echo(chr([for (c = s) ord(c)]) == s);
echo("tab\there", ["tab\there"]);
echo("€", "\u20AC", "\u20ac" == "€");
echo([each "😀☃"]);
linear_extrude(height = len(s)) square([len(s), 1]);
