//! `csgkit bench trace`: the timed frames must trace the right scenes. Viewed down the z
//! axis, the fraction of rays that hit is the area of the model's shadow on the xy plane
//! over the view's area, which has a closed form for each of the four models; the pixel
//! grid can miss it only by the discretization bound below.

use serde_json::Value;
use std::f64::consts::PI;
use std::process::{Command, Output};

fn csgkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_csgkit"))
        .args(args)
        .output()
        .unwrap()
}

/// The closed-form shadow of a model: its area and, per connected piece of its boundary
/// that bounds a convex region (outer outline or hole), that boundary's length.
struct Shadow {
    area: f64,
    convex_boundaries: Vec<f64>,
}

/// Sampling at pixel centres (pitch `px`) a convex region of perimeter L: a pixel whose
/// centre is inside lies in the region grown by px/√2, and every point of the region shrunk
/// by px/√2 lies in a pixel whose centre is inside, so the counted area is within
/// L·px/√2 + π px²/2 of the true one (Steiner's formula). A shadow with convex holes is
/// the outline's count minus the holes' counts, so the bounds add.
fn discretization_bound(s: &Shadow, px: f64) -> f64 {
    s.convex_boundaries
        .iter()
        .map(|l| l * px / 2f64.sqrt() + PI * px * px / 2.0)
        .sum()
}

/// The dice from above: the square [−1, 1]² clipped by the sphere's equator disc
/// (R = 1.35), minus the z cylinder's disc (r = 0.7), which runs through the whole height.
/// The x and y cylinders never empty a whole column: outside the z disc that would need
/// max(x², y²) > R² − 0.49, i.e. |x| or |y| > 1.15, outside the cube.
fn dice_shadow() -> Shadow {
    let (big, hole) = (1.35f64, 0.7f64);
    let a = (big * big - 1.0).sqrt(); // where the disc crosses the square's sides
    let primitive = |x: f64| 0.5 * (x * (big * big - x * x).sqrt() + big * big * (x / big).asin());
    let quarter = a + primitive(1.0) - primitive(a);
    let arc = big * (1f64.atan2(a) - a.atan2(1.0));
    Shadow {
        area: 4.0 * quarter - PI * hole * hole,
        convex_boundaries: vec![8.0 * a + 4.0 * arc, 2.0 * PI * hole],
    }
}

/// The Menger sponge of level 3 from above is the Sierpinski carpet of level 3 on the unit
/// square: area (8/9)³, one outline and 1 + 8 + 64 square holes of sides 1/3, 1/9, 1/27.
fn menger_shadow() -> Shadow {
    let mut boundaries = vec![4.0];
    for (count, side) in [(1, 1.0 / 3.0), (8, 1.0 / 9.0), (64, 1.0 / 27.0)] {
        boundaries.extend(std::iter::repeat_n(4.0 * side, count));
    }
    Shadow {
        area: (8.0f64 / 9.0).powi(3),
        convex_boundaries: boundaries,
    }
}

#[test]
fn bench_trace_hits_the_analytic_shadow_of_each_model() {
    let size = 512;
    let out = csgkit(&[
        "bench",
        "trace",
        "--size",
        &size.to_string(),
        "--view",
        "z",
        "--min-seconds",
        "0",
        "--json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(j["machine"]["rayon_threads"].as_u64().unwrap() >= 1);
    let sqrt3 = 3f64.sqrt();
    // (name, the view's side = the model box's diagonal, the shadow)
    let expected = [
        (
            "sphere",
            2.0 * sqrt3,
            Shadow {
                area: PI,
                convex_boundaries: vec![2.0 * PI],
            },
        ),
        ("dice", 2.0 * sqrt3, dice_shadow()),
        (
            // spheres r = 0.8 at pitch 2 from 0 to 18: box [−0.8, 18.8]³; 100 disjoint discs
            "spheres_1000",
            19.6 * sqrt3,
            Shadow {
                area: 100.0 * PI * 0.64,
                convex_boundaries: vec![2.0 * PI * 0.8; 100],
            },
        ),
        ("menger3", sqrt3, menger_shadow()),
    ];
    let models = j["models"].as_array().unwrap();
    assert_eq!(models.len(), expected.len());
    for (m, (name, side, shadow)) in models.iter().zip(expected) {
        assert_eq!(m["name"], name);
        let got_side = m["view_side"].as_f64().unwrap();
        assert!(
            (got_side - side).abs() < 1e-12 * side,
            "{name}: side {got_side}"
        );
        let px = side / size as f64;
        let area = m["hit_fraction"].as_f64().unwrap() * side * side;
        let bound = discretization_bound(&shadow, px);
        eprintln!(
            "{name}: shadow {area:.6} vs {:.6}, error {:.2e}, bound {bound:.2e}",
            shadow.area,
            (area - shadow.area).abs()
        );
        assert!(
            (area - shadow.area).abs() <= bound,
            "{name}: shadow area {area} vs analytic {} ± {bound}",
            shadow.area
        );
        assert!(m["rays"].as_u64().unwrap() >= (size * size) as u64);
        assert!(m["mrays_per_second"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn bench_trace_prints_a_table_with_the_machine_and_goals() {
    let out = csgkit(&["bench", "trace", "--size", "8", "--min-seconds", "0"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("nproc = ") && text.contains("rayon threads"),
        "{text}"
    );
    assert_eq!(
        text.lines().filter(|l| l.starts_with("| ")).count(),
        5,
        "{text}"
    );
    assert!(
        text.contains("| ≥ 20 M/s |") && text.contains("| ≥ 2 M/s |"),
        "{text}"
    );
    let bad = csgkit(&["bench", "trace", "--size", "0"]);
    assert_eq!(bad.status.code(), Some(2));
}

/// The three kernels trace the same hits: packets of four rays (the default), one ray at a
/// time through interval lists, and Kensler's single-hit tables, on the oblique view, where
/// the dice's packets are decided in lanes (down the z axis every direction has two zero
/// components, and the lanes leave those rays to `closest_hit`).
#[test]
fn bench_trace_kernels_agree_on_every_hit_count() {
    let hits = |kernel: &str| -> Vec<u64> {
        let out = csgkit(&[
            "bench",
            "trace",
            "--size",
            "256",
            "--min-seconds",
            "0",
            "--json",
            "--kernel",
            kernel,
        ]);
        assert_eq!(out.status.code(), Some(0), "{kernel}");
        let j: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(j["kernel"], kernel);
        j["models"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["hits_per_frame"].as_u64().unwrap())
            .collect()
    };
    let packets = hits("packets");
    assert_eq!(packets.len(), 4);
    assert!(packets.iter().all(|&h| h > 256 * 256 / 20), "{packets:?}");
    assert_eq!(packets, hits("intervals"));
    assert_eq!(packets, hits("single-hit"));
}
