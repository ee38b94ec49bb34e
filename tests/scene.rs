//! The scene description: materials, lights and cameras written in the model language,
//! resolved by `csgkit::scene::resolve` — every form with its exact values, the errors with
//! their `line:column`, inheritance and OpenSCAD's `$vp*` viewport. The bundled models are
//! checked in `tests/scene_models.rs`.

mod common;

use csgkit::csg::lower;
use csgkit::lang::eval::Message;
use csgkit::lang::{LoadOptions, Model, load_source};
use csgkit::scene::{
    Camera, Emission, Light, LightShape, Material, Scene, camera_from_viewport, resolve,
};
use glam::{DMat4, DVec3, DVec4};
use std::path::Path;

fn load(src: &str) -> Model {
    let model = load_source(
        Path::new("scene.scad"),
        src.to_string(),
        &LoadOptions::default(),
    );
    assert!(!model.failed, "evaluation failed: {:?}", model.messages);
    model
}

fn scene(src: &str) -> Scene {
    let model = load(src);
    let lowered = lower(&model.tree).expect("lowers");
    resolve(&model.tree, &lowered).unwrap_or_else(|e| panic!("resolve failed: {e:?}"))
}

/// The error's message, `line:column` and help.
fn scene_error(src: &str) -> (String, String, Option<String>) {
    let model = load(src);
    let lowered = lower(&model.tree).expect("lowers");
    let e = resolve(&model.tree, &lowered).expect_err("should not resolve");
    let (_, line, col) = model.sources.locate(e.span);
    (e.message, format!("{line}:{col}"), e.help)
}

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

fn assert_close(a: DVec3, b: DVec3, tol: f64) {
    assert!(
        (a - b).abs().max_element() <= tol,
        "{a} vs {b} (tolerance {tol})"
    );
}

// ---------------------------------------------------------------------------------------
// Materials

#[test]
fn every_material_form_resolves_to_its_values() {
    let s = scene(
        r#"
cube(1);
color([0.2, 0.4, 0.6]) cube(1);
cube(1, $material = "glossy");
color([0.5, 0.5, 0.1]) cube(1, $material = "glossy", $roughness = 0.55);
cube(1, $material = "mirror");
color([1, 0.5, 0.25]) cube(1, $material = "mirror");
color([1, 0.5, 0.25]) cube(1, $material = "metal", $tint = [0.95, 0.64, 0.54], $roughness = 0.1);
cube(1, $material = "metal");
sphere(1, $material = "glass");
sphere(1, $material = "glass", $ior = 1.33, $absorption = [0.5, 0.8, 0.9], $absorption_distance = 2);
sphere(1, $material = "emissive", $radiance = 4);
color([0.1, 0.2, 0.3]) sphere(1, $material = "emissive", $radiance = [1, 2, 3]);
"#,
    );
    let grey = v(0.8, 0.8, 0.8);
    let expected = vec![
        Material::Diffuse { albedo: grey },
        Material::Diffuse {
            albedo: v(0.2, 0.4, 0.6),
        },
        Material::Glossy {
            albedo: grey,
            roughness: 0.3,
        },
        Material::Glossy {
            albedo: v(0.5, 0.5, 0.1),
            roughness: 0.55,
        },
        Material::Mirror {
            tint: v(0.9, 0.9, 0.9),
        },
        Material::Mirror {
            tint: v(1.0, 0.5, 0.25),
        },
        Material::Metal {
            tint: v(0.95, 0.64, 0.54),
            roughness: 0.1,
        },
        Material::Metal {
            tint: v(0.9, 0.9, 0.9),
            roughness: 0.0,
        },
        Material::Glass {
            ior: 1.5,
            absorption: DVec3::ONE,
            absorption_distance: 1.0,
        },
        Material::Glass {
            ior: 1.33,
            absorption: v(0.5, 0.8, 0.9),
            absorption_distance: 2.0,
        },
        Material::Emissive {
            radiance: v(4.0, 4.0, 4.0),
            albedo: grey,
        },
        Material::Emissive {
            radiance: v(1.0, 2.0, 3.0),
            albedo: v(0.1, 0.2, 0.3),
        },
    ];
    assert_eq!(s.materials, expected);
    assert!(s.lights.is_empty());
    assert_eq!(s.camera, None);
    // The emissive solids light the scene: no studio rig.
    assert!(!s.default_lights);
}

#[test]
fn materials_are_inherited_and_the_innermost_wins() {
    let s = scene(
        r#"
module part() { children(); }
translate([0, 0, 0], $material = "glass", $ior = 1.4) {
    sphere(1);                                  // glass 1.4
    translate([3, 0, 0], $ior = 1.6) sphere(1); // glass 1.6
    cube(1, $material = "diffuse");             // diffuse, the $ior ignored
    part($material = "metal") cube(1);          // metal through a user module
}
color([0.3, 0.3, 0.3]) union($material = "mirror") { cube(1); sphere(1, $material = "glass"); }
"#,
    );
    assert_eq!(
        s.materials,
        vec![
            Material::Glass {
                ior: 1.4,
                absorption: DVec3::ONE,
                absorption_distance: 1.0
            },
            Material::Glass {
                ior: 1.6,
                absorption: DVec3::ONE,
                absorption_distance: 1.0
            },
            Material::Diffuse {
                albedo: v(0.8, 0.8, 0.8)
            },
            Material::Metal {
                tint: v(0.9, 0.9, 0.9),
                roughness: 0.0
            },
            Material::Mirror {
                tint: v(0.3, 0.3, 0.3)
            },
            Material::Glass {
                ior: 1.4 + 0.1,
                absorption: DVec3::ONE,
                absorption_distance: 1.0
            },
        ]
    );
    assert!(
        s.default_lights,
        "no light and nothing emissive: the studio rig"
    );
}

// ---------------------------------------------------------------------------------------
// Lights and cameras

#[test]
fn every_light_form_resolves_to_its_values() {
    let s = scene(
        r#"
cube(1);
light(type = "point", position = [1, 2, 3], power = 100);
light(type = "point", position = [0, 0, 9], power = 5, color = [1, 0.5, 0.25]);
light(type = "spot", position = [0, 0, 10], direction = [0, 0, -2], power = 40);
light(type = "spot", position = [1, 1, 1], direction = [3, 0, 4], angle = 20, inner_angle = 5, power = 1);
light(type = "rectangle", corner = [0, 0, 5], u = [2, 0, 0], v = [0, 1, 0], power = 60);
light(type = "rectangle", corner = [0, 0, 5], u = [1, 0, 0], v = [0, 1, 0], radiance = 7, two_sided = true);
light(type = "rectangle", corner = [0, 0, 5], u = [1, 0, 0], v = [0, 1, 0], radiance = [2, 3, 4], color = [0.5, 1, 1]);
light(type = "disk", center = [0, 0, 4], normal = [0, 0, -5], radius = 0.5, power = 10);
light(type = "sphere", center = [5, 5, 5], radius = 0.25, radiance = 12, color = [1, 1, 0.5]);
"#,
    );
    let white = DVec3::ONE;
    let expected = vec![
        Light {
            shape: LightShape::Point {
                position: v(1.0, 2.0, 3.0),
            },
            color: white,
            emission: Emission::Power(100.0),
        },
        Light {
            shape: LightShape::Point {
                position: v(0.0, 0.0, 9.0),
            },
            color: v(1.0, 0.5, 0.25),
            emission: Emission::Power(5.0),
        },
        Light {
            shape: LightShape::Spot {
                position: v(0.0, 0.0, 10.0),
                direction: v(0.0, 0.0, -1.0),
                inner_angle: 30.0 * 0.8,
                outer_angle: 30.0,
            },
            color: white,
            emission: Emission::Power(40.0),
        },
        Light {
            shape: LightShape::Spot {
                position: v(1.0, 1.0, 1.0),
                direction: v(0.6, 0.0, 0.8),
                inner_angle: 5.0,
                outer_angle: 20.0,
            },
            color: white,
            emission: Emission::Power(1.0),
        },
        Light {
            shape: LightShape::Rectangle {
                corner: v(0.0, 0.0, 5.0),
                edge_u: v(2.0, 0.0, 0.0),
                edge_v: v(0.0, 1.0, 0.0),
                two_sided: false,
            },
            color: white,
            emission: Emission::Power(60.0),
        },
        Light {
            shape: LightShape::Rectangle {
                corner: v(0.0, 0.0, 5.0),
                edge_u: v(1.0, 0.0, 0.0),
                edge_v: v(0.0, 1.0, 0.0),
                two_sided: true,
            },
            color: white,
            emission: Emission::Radiance(7.0),
        },
        Light {
            shape: LightShape::Rectangle {
                corner: v(0.0, 0.0, 5.0),
                edge_u: v(1.0, 0.0, 0.0),
                edge_v: v(0.0, 1.0, 0.0),
                two_sided: false,
            },
            // An RGB radiance multiplies the colour.
            color: v(1.0, 3.0, 4.0),
            emission: Emission::Radiance(1.0),
        },
        Light {
            shape: LightShape::Disk {
                center: v(0.0, 0.0, 4.0),
                normal: v(0.0, 0.0, -1.0),
                radius: 0.5,
                two_sided: false,
            },
            color: white,
            emission: Emission::Power(10.0),
        },
        Light {
            shape: LightShape::Sphere {
                center: v(5.0, 5.0, 5.0),
                radius: 0.25,
            },
            color: v(1.0, 1.0, 0.5),
            emission: Emission::Radiance(12.0),
        },
    ];
    assert_eq!(s.lights, expected);
    assert!(!s.default_lights);
    assert_eq!(s.materials.len(), 1);
}

#[test]
fn camera_forms_resolve_to_their_values() {
    let s = scene("cube(1);\ncamera(eye = [10, -20, 5], center = [0, 0, 1]);\n");
    assert_eq!(
        s.camera,
        Some(Camera {
            eye: v(10.0, -20.0, 5.0),
            center: v(0.0, 0.0, 1.0),
            up: v(0.0, 0.0, 1.0),
            fov: 40.0,
            aperture: 0.0,
            focus_distance: None,
        })
    );
    let s = scene(
        "cube(1);\ncamera(eye = [0, 0, -8], center = [0, 0, 0], up = [0, 1, 0], fov = 25, \
         aperture = 0.2, focus_distance = 7.5);\n",
    );
    assert_eq!(
        s.camera,
        Some(Camera {
            eye: v(0.0, 0.0, -8.0),
            center: DVec3::ZERO,
            up: v(0.0, 1.0, 0.0),
            fov: 25.0,
            aperture: 0.2,
            focus_distance: Some(7.5),
        })
    );
}

#[test]
fn statements_inside_user_modules_and_loops_count() {
    let s = scene(
        r#"
module lamp(z) { light(type = "point", position = [0, 0, z], power = z); }
for (z = [1, 2]) lamp(z);
if (true) camera(eye = [5, 5, 5], center = [0, 0, 0]);
cube(1);
"#,
    );
    let powers: Vec<Emission> = s.lights.iter().map(|l| l.emission).collect();
    assert_eq!(powers, vec![Emission::Power(1.0), Emission::Power(2.0)]);
    assert_eq!(s.camera.map(|c| c.eye), Some(v(5.0, 5.0, 5.0)));
}

#[test]
fn a_user_module_named_light_or_camera_takes_precedence() {
    // As in OpenSCAD, where a user module shadows any module of that name.
    let src = "module light(type) { cube(1); }\nmodule camera() {}\nlight(type = \"point\");\ncamera();\n";
    let model = load(src);
    assert!(model.tree.scene.is_empty());
    assert_eq!(model.tree.count(), 3, "group{{cube}} and an empty group");
    assert!(
        model
            .messages
            .iter()
            .all(|m| !matches!(m, Message::OpenScadOnly(_))),
        "{:?}",
        model.messages
    );
    let s = scene(src);
    assert!(s.lights.is_empty() && s.default_lights);
}

#[test]
fn scene_statements_make_no_geometry_and_keep_openscads_warning_for_the_echo_file() {
    let model =
        load("light(type = \"point\", position = [0, 0, 1], power = 1) cube(5);\ncube(1);\n");
    assert_eq!(
        model.tree.count(),
        1,
        "only the cube; light's children are ignored"
    );
    assert_eq!(model.tree.scene.len(), 1);
    let lines: Vec<String> = model
        .messages
        .iter()
        .map(|m| match m {
            Message::OpenScadOnly(d) => format!("only: {}", d.openscad_line(&model.sources)),
            other => format!("{other:?}"),
        })
        .collect();
    assert_eq!(
        lines,
        vec!["only: WARNING: Ignoring unknown module 'light' in file scene.scad, line 1"]
    );
}

// ---------------------------------------------------------------------------------------
// Errors, with their place

#[test]
fn an_unknown_material_names_the_valid_ones() {
    let (msg, at, help) =
        scene_error("cube(1);\ntranslate([1, 0, 0], $material = \"glas\") cube(1);\n");
    assert_eq!(msg, "unknown material \"glas\"");
    assert_eq!(at, "2:22");
    assert_eq!(
        help.as_deref(),
        Some(
            "the materials are \"diffuse\", \"glossy\", \"mirror\", \"metal\", \"glass\" or \"emissive\""
        )
    );
}

#[test]
fn a_bad_light_type_names_the_valid_ones() {
    let (msg, at, help) =
        scene_error("cube(1);\n  light(type = \"area\", corner = [0, 0, 0], power = 1);\n");
    assert_eq!(msg, "unknown light type \"area\"");
    assert_eq!(at, "2:9");
    assert_eq!(
        help.as_deref(),
        Some(
            "the light types are \"point\", \"spot\", \"rectangle\", \"disk\", \"sphere\" or \
             \"environment\""
        )
    );
}

#[test]
fn a_negative_power_is_an_error_at_the_argument() {
    let (msg, at, _) =
        scene_error("cube(1);\nlight(type = \"point\", position = [0, 0, 3], power = -5);\n");
    assert_eq!(
        msg,
        "`power` of light(type = \"point\") must be a power in watts ≥ 0, got -5"
    );
    assert_eq!(at, "2:45");
}

#[test]
fn an_ior_below_one_is_an_error_at_the_argument() {
    let (msg, at, help) = scene_error("sphere(1, $material = \"glass\",\n       $ior = 0.9);\n");
    assert_eq!(
        msg,
        "`$ior` of a material must be an index of refraction ≥ 1, got 0.9"
    );
    assert_eq!(at, "2:8");
    assert!(help.unwrap().contains("1.5"));
}

#[test]
fn a_missing_required_argument_is_named() {
    let (msg, at, help) =
        scene_error("cube(1);\n\nlight(type = \"spot\", position = [0, 0, 3], power = 5);\n");
    assert_eq!(msg, "light(type = \"spot\") needs `direction`");
    assert_eq!(at, "3:1");
    assert_eq!(help.as_deref(), Some("add `direction = [x, y, z]`"));
    let (msg, at, _) = scene_error("cube(1);\ncamera(center = [0, 0, 0]);\n");
    assert_eq!((msg.as_str(), at.as_str()), ("camera() needs `eye`", "2:1"));
    let (msg, _, _) = scene_error("cube(1);\nlight(position = [0, 0, 0], power = 1);\n");
    assert_eq!(msg, "light() needs `type`");
    let (msg, _, help) = scene_error(
        "cube(1);\nlight(type = \"disk\", center = [0, 0, 0], normal = [0, 0, 1], radius = 1);\n",
    );
    assert_eq!(msg, "light(type = \"disk\") needs `power`");
    assert_eq!(
        help.as_deref(),
        Some("add `power = watts` or `radiance = value`")
    );
}

#[test]
fn other_mistakes_are_errors_with_their_place() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "light(type = \"point\", position = [0, 0, 1], power = 1, colour = [1, 1, 1]);",
            "light(type = \"point\") has no argument `colour`",
            "1:56",
        ),
        (
            "light(\"point\", [0, 0, 1]);",
            "light() takes named arguments only",
            "1:7",
        ),
        (
            "light(type = \"point\", position = [0, 0, 1], radiance = 3);",
            "a point light has no surface, so no `radiance`",
            "1:45",
        ),
        (
            "light(type = \"sphere\", center = [0, 0, 1], radius = 1, power = 1, radiance = 2);",
            "light(type = \"sphere\") has both `power` and `radiance`",
            "1:67",
        ),
        (
            "light(type = \"point\", position = [0, 1], power = 1);",
            "`position` of light(type = \"point\") must be a point [x, y, z] of finite numbers, got [0, 1]",
            "1:23",
        ),
        (
            "light(type = \"spot\", position = [0, 0, 1], direction = [0, 0, -1], angle = 20, inner_angle = 25, power = 1);",
            "`inner_angle` of light(type = \"spot\") must be a half-angle in degrees in [0, angle = 20], got 25",
            "1:80",
        ),
        (
            "light(type = \"rectangle\", corner = [0, 0, 1], u = [1, 0, 0], v = [2, 0, 0], power = 1);",
            "`u` and `v` of light(type = \"rectangle\") are parallel",
            "1:62",
        ),
        (
            "translate([0, 0, 5]) light(type = \"point\", position = [0, 0, 0], power = 1);",
            "light() is inside translate(): lights and cameras take world coordinates, so the translate() would not apply to it",
            "1:22",
        ),
        (
            "camera([0, 0, 5], [0, 0, 0]);",
            "camera() takes named arguments only",
            "1:8",
        ),
        (
            "camera(eye = [0, 0, 5], center = [0, 0, 0]);",
            "camera() looks straight along z, parallel to the default `up = [0, 0, 1]`",
            "1:1",
        ),
        (
            "camera(eye = [0, 5, 5], center = [0, 0, 0], fov = 180);",
            "`fov` of camera() must be a vertical field of view in degrees in (0, 180), got 180",
            "1:45",
        ),
        (
            "camera(eye = [1, 5, 5], center = [0, 0, 0]);\ncamera(eye = [9, 5, 5], center = [0, 0, 0]);",
            "a second camera(): a model has at most one camera",
            "2:1",
        ),
        (
            "cube(1, $material = \"glossy\", $roughness = 1.5);",
            "`$roughness` of a material must be a number in [0, 1], got 1.5",
            "1:31",
        ),
        (
            "cube(1, $material = \"glossy\", $roughness = 0);",
            "a glossy material needs `$roughness` > 0",
            "1:1",
        ),
        (
            "cube(1, $material = \"emissive\");",
            "an emissive material needs `$radiance`",
            "1:1",
        ),
        (
            "cube(1, $material = \"metal\", $tint = [1, 2, 0]);",
            "`$tint` of a material must be a colour [r, g, b] with components in [0, 1], got [1, 2, 0]",
            "1:30",
        ),
        (
            "cube(1, $material = 3);",
            "`$material` must be a name, got 3",
            "1:9",
        ),
        (
            "$vpd = -1;",
            "`$vpd` of the viewport must be a distance > 0, got -1",
            "1:8",
        ),
    ];
    for (src, msg, at) in cases {
        let src = format!("{src}\ncube(1);\n");
        let (m, a, _) = scene_error(&src);
        assert_eq!((m.as_str(), a.as_str()), (*msg, *at), "{src}");
    }
}

#[test]
fn errors_render_as_diagnostics_with_the_source_line() {
    let model = load("cube(1, $material = \"chrome\");\n");
    let lowered = lower(&model.tree).unwrap();
    let e = resolve(&model.tree, &lowered).unwrap_err();
    let d = csgkit::lang::diag::Diagnostic::error(e.message.clone(), Some(e.span))
        .with_help(e.help.clone().unwrap());
    let report = d.report(&model.sources);
    assert!(report.contains("scene.scad:1:9"), "{report}");
    assert!(
        report.contains("1 | cube(1, $material = \"chrome\");"),
        "{report}"
    );
    assert!(
        report.contains("|         ^^^^^^^^^^^^^^^^^^^^"),
        "{report}"
    );
}

// ---------------------------------------------------------------------------------------
// OpenSCAD's viewport

/// OpenGL's `glRotated(angle, axis)` as a 4×4 matrix (the OpenGL 2.1 reference page).
fn gl_rotated(degrees: f64, axis: DVec3) -> DMat4 {
    DMat4::from_axis_angle(axis, degrees.to_radians())
}

/// `gluLookAt(eye, center, up)` (the GLU reference page): rows s, u, −f, then a translation.
fn glu_look_at(eye: DVec3, center: DVec3, up: DVec3) -> DMat4 {
    let f = (center - eye).normalize();
    let s = f.cross(up).normalize();
    let u = s.cross(f);
    let m = DMat4::from_cols(
        DVec4::new(s.x, u.x, -f.x, 0.0),
        DVec4::new(s.y, u.y, -f.y, 0.0),
        DVec4::new(s.z, u.z, -f.z, 0.0),
        DVec4::W,
    );
    m * DMat4::from_translation(-eye)
}

/// OpenSCAD 2021.01's modelview for `$vpt $vpr $vpd` (`GLView::setupCamera`, with
/// `Camera::setVpr`'s `object_rot = [90 − rx, −ry, −rz]` and `object_trans = −$vpt`).
fn openscad_modelview(vpt: DVec3, vpr: DVec3, vpd: f64) -> DMat4 {
    glu_look_at(v(0.0, -vpd, 0.0), DVec3::ZERO, DVec3::Z)
        * gl_rotated(90.0 - vpr.x, DVec3::X)
        * gl_rotated(-vpr.y, DVec3::Y)
        * gl_rotated(-vpr.z, DVec3::Z)
        * DMat4::from_translation(-vpt)
}

#[test]
fn viewport_camera_matches_openscads_modelview() {
    for (vpt, vpr, vpd) in [
        (v(0.0, 0.0, 0.0), v(55.0, 0.0, 25.0), 140.0),
        (v(10.0, -4.0, 2.5), v(70.0, 10.0, 300.0), 250.0),
        (v(1.0, 2.0, 3.0), v(0.0, 0.0, 0.0), 500.0),
        (v(-3.0, 0.0, 7.0), v(123.0, -45.0, 17.0), 42.0),
    ] {
        let cam = camera_from_viewport(vpt, vpr, vpd, 22.5);
        let mv = openscad_modelview(vpt, vpr, vpd);
        let world_from_view = mv.inverse();
        // In OpenGL eye space the eye is the origin, looking down −z with +y up.
        let eye = world_from_view.transform_point3(DVec3::ZERO);
        let ahead = world_from_view.transform_vector3(-DVec3::Z);
        let up = world_from_view.transform_vector3(DVec3::Y);
        assert_close(cam.eye, eye, 1e-9 * vpd);
        assert_close((cam.center - cam.eye).normalize(), ahead, 1e-12);
        assert_close(cam.up.normalize(), up, 1e-12);
        assert_close(cam.center, vpt, 0.0);
        assert!(((cam.center - cam.eye).length() - vpd).abs() < 1e-9 * vpd);
    }
}

#[test]
fn viewport_variables_become_the_camera_worked_example() {
    // OpenSCAD's default view, $vpr = [55, 0, 25] at distance 140 around [1, 2, 3]: the eye is
    // above the front right, at elevation 90° − 55° = 35° and azimuth −90° + 25° = −65°:
    // eye − center = 140 · (cos 35° sin 25°, −cos 35° cos 25°, sin 35°)
    //              = (48.4664..., −103.9365..., 80.3007...).
    let s = scene("$vpt = [1, 2, 3];\n$vpr = [55, 0, 25];\n$vpd = 140;\n$vpf = 30;\ncube(1);\n");
    let cam = s.camera.expect("the $vp* camera");
    let (e, a) = (35f64.to_radians(), 25f64.to_radians());
    let offset = 140.0 * v(e.cos() * a.sin(), -e.cos() * a.cos(), e.sin());
    assert_close(offset, v(48.46641, -103.93654, 80.30070), 1e-4);
    assert_close(cam.eye, v(1.0, 2.0, 3.0) + offset, 1e-12);
    assert_close(cam.center, v(1.0, 2.0, 3.0), 0.0);
    // Up is the screen's vertical: perpendicular to the view, in the plane of view and +z.
    let up = cam.up.normalize();
    let ahead = (cam.center - cam.eye).normalize();
    assert!(up.dot(ahead).abs() < 1e-12);
    assert_close(up, v(-e.sin() * a.sin(), e.sin() * a.cos(), e.cos()), 1e-12);
    assert_eq!(cam.fov, 30.0);
    // $vpr = [0, 0, 0] is OpenSCAD's top view (+y up the screen); [90, 0, 0] its front view.
    let top = camera_from_viewport(DVec3::ZERO, DVec3::ZERO, 10.0, 22.5);
    assert_eq!((top.eye, top.up), (v(0.0, 0.0, 10.0), v(0.0, 1.0, 0.0)));
    let front = camera_from_viewport(DVec3::ZERO, v(90.0, 0.0, 0.0), 10.0, 22.5);
    assert_eq!(
        (front.eye, front.up),
        (v(0.0, -10.0, 0.0), v(0.0, 0.0, 1.0))
    );
}

#[test]
fn unset_viewport_variables_keep_their_builtin_values_and_camera_wins() {
    let s = scene("$vpr = [90, 0, 0];\ncube(1);\n");
    let cam = s.camera.unwrap();
    assert_eq!(
        (cam.eye, cam.center, cam.fov),
        (v(0.0, -500.0, 0.0), DVec3::ZERO, 22.5)
    );
    // Only top-level assignments count, as in OpenSCAD.
    let s = scene("module m() { $vpd = 3; cube(1); }\nm();\n");
    assert_eq!(s.camera, None);
    let s = scene("$vpd = 30;\ncamera(eye = [4, 4, 4], center = [0, 0, 0]);\ncube(1);\n");
    assert_eq!(s.camera.unwrap().eye, v(4.0, 4.0, 4.0));
}

#[test]
fn viewport_warnings_follow_openscad() {
    let model = load("$vpt = \"q\";\n$vpr = [1, 2];\ncube(1);\n");
    let lines: Vec<String> = model
        .messages
        .iter()
        .filter_map(|m| match m {
            Message::Diagnostic(d) => Some(d.openscad_line(&model.sources)),
            Message::OpenScadOnly(d) => Some(format!("only: {}", d.openscad_line(&model.sources))),
            _ => None,
        })
        .collect();
    // What OpenSCAD 2021.01 prints for this file (checked by hand with `openscad -o x.echo`).
    assert_eq!(
        lines,
        vec![
            "WARNING: Unable to convert $vpt=\"q\" to a vec3 or vec2 of numbers",
            "only: WARNING: Viewall and autocenter disabled in favor of $vp*",
        ]
    );
}
