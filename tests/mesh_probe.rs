mod mesh_support;
use mesh_support::*;

#[test]
#[ignore]
fn probe() {
    let menger = |l: u32| {
        format!(
            "module bars(k) {{ n = pow(3, k-1); s = 1/pow(3, k); for (i=[0:n-1], j=[0:n-1]) {{ translate([-0.5, 3*s*i + s, 3*s*j + s]) cube([2, s, s]); translate([3*s*i + s, -0.5, 3*s*j + s]) cube([s, 2, s]); translate([3*s*i + s, 3*s*j + s, -0.5]) cube([s, s, 2]); }} }} module menger(level) {{ if (level == 0) cube(1); else difference() {{ menger(level - 1); bars(level); }} }} menger({l});"
        )
    };
    let cases: Vec<(&str, String, f64)> = vec![
        ("cyl", "cylinder(r=1,h=2);".into(), 0.02),
        (
            "torus",
            "rotate_extrude() translate([2,0]) circle(r=0.5);".into(),
            0.02,
        ),
        ("menger1", menger(1), 0.01),
        ("menger2", menger(2), 0.01),
        (
            "coinc",
            "difference() { cube([2,2,2]); cube([1,2,2]); }".into(),
            0.02,
        ),
        (
            "shared",
            "union() { cube(1); translate([1,0,0]) cube(1); }".into(),
            0.02,
        ),
        (
            "edge",
            "union() { cube(1); translate([1,1,0]) cube(1); }".into(),
            0.02,
        ),
        (
            "tangent",
            "union() { sphere(1); translate([2,0,0]) sphere(1); }".into(),
            0.02,
        ),
        ("thin", "cube([1,1,0.01]);".into(), 0.008),
        ("thin-coarse", "cube([10,10,0.01]);".into(), 0.05),
        (
            "rot",
            "rotate([30,45,60]) cube(2, center=true);".into(),
            0.02,
        ),
        (
            "hollow",
            "difference() { sphere(r=2); sphere(r=1); }".into(),
            0.04,
        ),
        (
            "small",
            "scale(1e-4) difference(){cube(1); translate([0.5,0.5,0.5]) sphere(0.4);}".into(),
            0.02e-4,
        ),
        (
            "big",
            "scale(1e5) difference(){cube(1); translate([0.5,0.5,0.5]) sphere(0.4);}".into(),
            0.02e5,
        ),
    ];
    for (name, text, tol) in cases {
        let t0 = std::time::Instant::now();
        let tree = lowered(&text);
        let r = csgkit::mesh::mesh_solid(
            &tree,
            &csgkit::mesh::MeshOptions {
                tolerance: Some(tol),
                ..Default::default()
            },
        );
        let out = match r {
            Ok(o) => o,
            Err(e) => {
                println!("{name}: error {e}");
                continue;
            }
        };
        let v = out.mesh.signed_volume();
        let t1 = std::time::Instant::now();
        let rep = csgkit::mesh::validate::validate(&out.mesh);
        println!(
            "{name}: printable {} problems {} shells {} genus {:?} ({:.2}s)\n{}",
            rep.is_printable(),
            rep.problem_count(),
            rep.shells,
            rep.genus,
            t1.elapsed().as_secs_f64(),
            if rep.is_printable() {
                String::new()
            } else {
                format!("{rep}")
            }
        );
        println!(
            "{name}: tris {} vol {v} sampled {} split {} bis {} thin {} {:?} dev {:.3e} probs {:?} shells {} {:.3}s {:?}",
            out.mesh.triangle_count(),
            out.cells_sampled,
            out.split_cells,
            out.bisected,
            out.thin_features.count,
            out.thin_features.examples.first(),
            out.deviation.map_or(0.0, |d| d.max),
            edge_problems(&out.mesh),
            shells(&out.mesh),
            t0.elapsed().as_secs_f64(),
            out.stage_seconds
        );
    }
}
