//! The cost of meshing grows with surface area: halving the tolerance evaluates about 4×
//! as many samples (8× would be a dense volume grid). A count, not a time.

mod mesh_support;
use mesh_support::*;

fn ratio(text: &str, t: f64) -> f64 {
    let a = mesh(text, t).cells_sampled as f64;
    let b = mesh(text, t / 2.0).cells_sampled as f64;
    b / a
}

#[test]
fn halving_the_tolerance_costs_about_four_times() {
    for text in [
        "sphere(1);",
        "difference() { intersection() { cube(2, center=true); sphere(1.35); } cylinder(r=0.7, h=3, center=true); }",
    ] {
        let r = ratio(text, 0.02);
        assert!((3.0..5.5).contains(&r), "{text}: ratio {r}");
    }
}
