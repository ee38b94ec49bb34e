//! The path-traced Cornell box (models/cornell.scad, through `scene::resolve`) against
//! Mitsuba 3's converged reference (fixtures/cornell/): at 128×128 and 64 samples per pixel our error must not exceed the
//! largest of Mitsuba's own over its five seeds at the same resolution and sample count
//! (fixtures/cornell/mitsuba_rmse.json), and the mean must be within 1 % (no bias). The
//! metrics are the fixture's (fixtures/cornell/README.md): `rmse_masked` leaves out the
//! emitter's rectangle, `bias` compares means where the reference is below 1.

mod render_common;

use csgkit::io::image::read_exr_rgb;
use csgkit::render::integrator::path::PathTracer;
use csgkit::render::{Budget, CameraRays, ObjectTrees, World, render};

const RES: u32 = 128;
const SPP: u32 = 64;

fn fixture() -> serde_json::Value {
    let root = env!("CARGO_MANIFEST_DIR");
    let t = std::fs::read_to_string(format!("{root}/fixtures/cornell/mitsuba_rmse.json")).unwrap();
    serde_json::from_str(&t).unwrap()
}

#[test]
fn cornell_box_is_as_close_to_the_reference_as_mitsuba() {
    let root = env!("CARGO_MANIFEST_DIR");
    let path = std::path::PathBuf::from(format!("{root}/models/cornell.scad"));
    let model = csgkit::lang::load_file(&path, &csgkit::lang::LoadOptions::default()).unwrap();
    assert!(!model.failed);
    let tree = csgkit::csg::lower(&model.tree).unwrap();
    let sc = csgkit::scene::resolve(&model.tree, &tree).unwrap();
    let objects = ObjectTrees::split(&tree);
    let world = World::new(&tree, &objects, &sc).unwrap();
    let rays = CameraRays::new(sc.camera.as_ref().unwrap(), RES, RES).unwrap();
    let out = render(
        &world,
        &rays,
        &PathTracer { max_depth: 1000 },
        &Budget {
            spp: SPP,
            time_limit: None,
            seed: 1,
        },
        &|_, _| {},
    );
    let img = out.film.to_rgb_f32();
    let (w, h, reference) = read_exr_rgb(std::path::Path::new(&format!(
        "{root}/fixtures/cornell/reference_128.exr"
    )))
    .unwrap();
    assert_eq!((w, h), (RES, RES));
    let fx = fixture();
    let rect: Vec<usize> = fx["reference"]["128"]["emitter_mask_rect"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as usize)
        .collect();
    let (mut se_masked, mut n_masked, mut se, mut sum_img, mut sum_ref) =
        (0.0, 0usize, 0.0, 0.0, 0.0);
    for y in 0..RES as usize {
        for x in 0..RES as usize {
            let i = (y * RES as usize + x) * 3;
            let masked = (rect[0]..=rect[1]).contains(&y) && (rect[2]..=rect[3]).contains(&x);
            let below_one = (0..3).all(|c| reference[i + c] < 1.0);
            for c in 0..3 {
                let (a, b) = (img[i + c] as f64, reference[i + c] as f64);
                let d = a.clamp(0.0, 1.0) - b.clamp(0.0, 1.0);
                se += d * d;
                if !masked {
                    se_masked += d * d;
                    n_masked += 1;
                }
                if below_one {
                    sum_img += a;
                    sum_ref += b;
                }
            }
        }
    }
    let rmse = (se / (RES * RES * 3) as f64).sqrt();
    let rmse_masked = (se_masked / n_masked as f64).sqrt();
    let bias = sum_img / sum_ref;
    let peer = &fx["mitsuba_runs"]["128x128@64spp"];
    let peer_masked = peer["rmse_masked"]["max"].as_f64().unwrap();
    let peer_clamped = peer["rmse_clamped"]["max"].as_f64().unwrap();
    eprintln!(
        "csgkit {RES}² {SPP} spp: rmse_masked {rmse_masked:.5} (Mitsuba max {peer_masked:.5}), \
         rmse_clamped {rmse:.5} (Mitsuba max {peer_clamped:.5}), bias {bias:.4}, {} rays in {:.2} s",
        out.stats.rays, out.seconds
    );
    assert!((bias - 1.0).abs() <= 0.01, "bias {bias}");
    assert!(
        rmse_masked <= peer_masked,
        "rmse_masked {rmse_masked} > Mitsuba's {peer_masked}"
    );
    assert!(
        rmse <= peer_clamped,
        "rmse_clamped {rmse} > Mitsuba's {peer_clamped}"
    );
}
