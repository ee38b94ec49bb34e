// Numbers that the .csg dump prints in special forms: -0, exponents, tiny residues.
translate([-0, 0, 0]) cube([1, -0, 1]);
sphere(-0);
cube(1e-5);
cube(2.71051e-14);
cube(1e6);
cube(123456789);
cube([0.1 + 0.2, 1 / 3, 2 / 3]);
multmatrix([[1, 0, 0, 1e-5], [0, 1, 0, 123456789], [0, 0, 1, -0]]) cube(1);
cylinder(h = 1e-7, r1 = 1e7, r2 = 0.000123456);
rotate([0, 0, 1e-9]) cube(1);
rotate([0, 0, 33]) cube(1);
echo(-0, 1e-5, 1e6, 123456789, 0.1 + 0.2);
