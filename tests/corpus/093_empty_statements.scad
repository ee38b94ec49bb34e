// Empty statements, empty blocks, empty modules.
;
;;
{}
{ ; }
module empty() {}
module empty2();
empty();
empty2();
module only_child() children();
only_child();
only_child() {}
translate([1, 0, 0]);
translate([1, 0, 0]) {}
union() {}
echo("end");
cube(1);
