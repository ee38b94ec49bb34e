//! Prints what evaluating a model echoes and how many nodes it has (a debugging aid).
fn main() {
    let path = std::env::args().nth(1).expect("usage: echo MODEL");
    let model = csgkit::lang::load_file(
        std::path::Path::new(&path),
        &csgkit::lang::LoadOptions::from_env(),
    )
    .expect("readable model");
    for m in &model.messages {
        match m {
            csgkit::lang::eval::Message::Echo(t) => println!("ECHO: {t}"),
            csgkit::lang::eval::Message::Diagnostic(d)
            | csgkit::lang::eval::Message::OpenScadOnly(d) => {
                println!("{}", d.openscad_line(&model.sources))
            }
            csgkit::lang::eval::Message::Raw(t) => println!("{t}"),
        }
    }
    println!("nodes: {} failed: {}", model.tree.count(), model.failed);
}
