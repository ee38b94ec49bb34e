//! `csgkit render` end to end: the files it writes, its JSON report, determinism by seed,
//! the time limit, and errors for bad arguments.

use std::path::{Path, PathBuf};
use std::process::Command;

use csgkit::io::image::read_exr_rgb;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_csgkit"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("csgkit-render-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// A unit-radius sphere seen from 10 units along −y, with one point light at the eye.
/// Written once per test process: tests run in parallel, and rewriting the file while
/// another test's render reads it would hand that render a truncated model.
fn model() -> PathBuf {
    static MODEL: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    MODEL
        .get_or_init(|| {
            let p = tmp("sphere.scad");
            std::fs::write(
                &p,
                "sphere(1, $fn = 8);\n\
                 light(type = \"point\", position = [0, -10, 0], power = 1000);\n\
                 camera(eye = [0, -10, 0], center = [0, 0, 0], up = [0, 0, 1], fov = 20);\n",
            )
            .unwrap();
            p
        })
        .clone()
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = bin().arg("render").args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s.trim()).unwrap_or_else(|e| panic!("{e}: {s}"))
}

#[test]
fn writes_exr_and_png_and_reports_json() {
    let m = model();
    let exr = tmp("a.exr");
    let (code, out, err) = run(&[
        m.to_str().unwrap(),
        "-o",
        exr.to_str().unwrap(),
        "--width",
        "33",
        "--height",
        "21",
        "--mode",
        "path",
        "--spp",
        "3",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j = json(&out);
    assert_eq!(j["spp"], 3);
    assert_eq!(j["width"], 33);
    assert!(j["rays"].as_u64().unwrap() >= 33 * 21 * 3);
    assert!(j["rays_per_second"].as_f64().unwrap() > 0.0);
    let (w, h, px) = read_exr_rgb(&exr).unwrap();
    assert_eq!((w, h, px.len()), (33, 21, 33 * 21 * 3));
    // Centre pixel: a Lambertian sphere (albedo 0.8) lit head-on by a point light of
    // intensity 1000/4π at distance 9: L = (ρ/π)·I/9² = 0.8/π · 79.58/81 = 0.2502; the
    // pixel averages a small patch around the pole (cos falls by < 0.2 %): 1 %.
    let c = ((10 * 33 + 16) * 3) as usize;
    let want = 0.8 / std::f64::consts::PI * (1000.0 / (4.0 * std::f64::consts::PI)) / 81.0;
    assert!(
        (px[c] as f64 - want).abs() < 0.01 * want,
        "{} vs {want}",
        px[c]
    );
    // Background is black.
    assert_eq!(px[0], 0.0);

    let png = tmp("a.png");
    let (code, out, err) = run(&[
        m.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--width",
        "16",
        "--height",
        "16",
        "--mode",
        "whitted",
        "--spp",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("2 spp (whitted)") && out.contains("M rays/s"),
        "{out}"
    );
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
}

#[test]
fn same_seed_same_bytes_and_time_limit_stops_early() {
    let m = model();
    let render = |name: &str, seed: &str| {
        let p = tmp(name);
        let (code, _, err) = run(&[
            m.to_str().unwrap(),
            "-o",
            p.to_str().unwrap(),
            "--width",
            "20",
            "--height",
            "20",
            "--mode",
            "path",
            "--spp",
            "4",
            "--seed",
            seed,
            "--quiet",
        ]);
        assert_eq!(code, 0, "{err}");
        std::fs::read(&p).unwrap()
    };
    assert_eq!(render("s1.exr", "7"), render("s2.exr", "7"));
    assert_ne!(render("s1.exr", "7"), render("s3.exr", "8"));

    let p = tmp("t.exr");
    let (code, out, err) = run(&[
        m.to_str().unwrap(),
        "-o",
        p.to_str().unwrap(),
        "--width",
        "64",
        "--height",
        "64",
        "--mode",
        "path",
        "--spp",
        "1000000",
        "--time-limit",
        "0.2",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let spp = json(&out)["spp"].as_u64().unwrap();
    assert!((1..1_000_000).contains(&spp), "{spp}");
}

#[test]
fn debug_normals_face_the_camera() {
    let m = model();
    let p = tmp("n.exr");
    let (code, _, err) = run(&[
        m.to_str().unwrap(),
        "-o",
        p.to_str().unwrap(),
        "--width",
        "21",
        "--height",
        "21",
        "--mode",
        "debug",
        "--debug",
        "normals",
    ]);
    assert_eq!(code, 0, "{err}");
    let (_, _, px) = read_exr_rgb(&p).unwrap();
    // The centre pixel's ray hits the pole facing the camera: normal (0, −1, 0) →
    // colour (0.5, 0, 0.5) up to the pixel's angular size (< 1e-3 here).
    let c = ((10 * 21 + 10) * 3) as usize;
    assert!((px[c] - 0.5).abs() < 1e-3 && px[c + 1].abs() < 1e-3 && (px[c + 2] - 0.5).abs() < 1e-3);
}

#[test]
fn bad_arguments_are_errors() {
    let m = model();
    let (code, _, err) = run(&[m.to_str().unwrap(), "-o", "x.jpg"]);
    assert_eq!(code, 2);
    assert!(err.contains(".png or .exr"), "{err}");
    let (code, _, err) = run(&[m.to_str().unwrap(), "-o", "x.png", "--spp", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("--spp"), "{err}");
    let bad = tmp("bad.scad");
    std::fs::write(&bad, "sphere(1, $material = \"plasma\");\n").unwrap();
    let (code, _, err) = run(&[bad.to_str().unwrap(), "-o", tmp("b.png").to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("plasma") || err.contains("material"), "{err}");
    assert!(!Path::new(&tmp("b.png")).exists());
}
