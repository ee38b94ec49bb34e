// Line comment
/* Block comment */
/* Multi-line
   block comment // with a line comment inside
   * and stars **/
a = 1 /* inline */ + /* another */ 2; // trailing
echo(a);
echo("/* not a comment */", "// nor this");
b = [1, // element comment
     2 /* ,3 */ ];
echo(b);
/**/ echo(/**/"x"/**/);
cube(/* size */ a);
