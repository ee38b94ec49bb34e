//! Prints the volume at successive grid resolutions (a study aid for the quadrature).
fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: volume_sequence MODEL");
    let model = csgkit::lang::load_file(
        std::path::Path::new(&path),
        &csgkit::lang::LoadOptions::default(),
    )
    .unwrap();
    let tree = csgkit::csg::lower(&model.tree).unwrap();
    let tracer = csgkit::trace::Tracer::new(&tree).unwrap();
    let bbox = tree.bbox().unwrap();
    for n in [32u32, 64, 128, 256, 512] {
        let acc = csgkit::props::Accuracy {
            tolerance: 1e-300,
            max_rays: 1,
            max_depth: 7,
        };
        let _ = n;
        let m = csgkit::props::mass_properties_at(&tracer, &bbox, n, acc.max_depth);
        println!("{n} {:.12} rays {}", m.0, m.1);
    }
}
