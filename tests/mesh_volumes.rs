mod mesh_support;
use mesh_support::*;

#[test]
fn probe() {
    for (name, text, tol) in [
        ("sphere", "sphere(1);", 0.02),
        ("cube", "cube(1);", 0.02),
        (
            "dice",
            "difference(){intersection(){cube(2,center=true);sphere(r=1.35);} cylinder(r=0.7,h=3,center=true); rotate([90,0,0]) cylinder(r=0.7,h=3,center=true); rotate([0,90,0]) cylinder(r=0.7,h=3,center=true);}",
            0.02,
        ),
    ] {
        let t0 = std::time::Instant::now();
        let out = mesh(text, tol);
        let v = out.mesh.signed_volume();
        println!(
            "{name}: tris {} verts {} vol {v} sampled {} chunks {} split {} bis {} thin {} dev {:?} probs {:?} shells {} {:.3}s",
            out.mesh.triangle_count(),
            out.mesh.positions.len(),
            out.cells_sampled,
            out.surface_chunks,
            out.split_cells,
            out.bisected,
            out.thin_features.count,
            out.deviation,
            edge_problems(&out.mesh),
            shells(&out.mesh),
            t0.elapsed().as_secs_f64()
        );
    }
}
