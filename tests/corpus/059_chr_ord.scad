// chr() and ord().
echo(chr(65), chr(97), chr([72, 105]), chr([0:0]), chr([65:67]));
echo(chr(9731), chr(128512), chr(0), chr(-1), chr(1114112), chr(55296));
echo(chr("a"), chr(undef), chr(65.7), chr([65, "x", 66]));
echo(chr(65, 66), chr([65, [66, 67]]));
echo(ord("A"), ord("a"), ord("☃"), ord("😀"), ord(""), ord("ab"), ord(65));
echo([for (c = "Hi!") ord(c)]);
echo(chr([for (c = "abc") ord(c) + 1]));
echo(ord(chr(1234)) == 1234);
cube(ord("a") / 97);
