//! Prints the syntax tree and diagnostics of a `.ctask` file (a debugging aid).

fn main() {
    let path = std::env::args().nth(1).expect("usage: ctask_dump FILE");
    let text = std::fs::read_to_string(&path).expect("readable UTF-8 file");
    let (m, d) = ctask_syntax::ctask::parse(ctask_syntax::FileId(0), &text);
    if std::env::args().any(|a| a == "--tree") {
        println!("{m:#?}");
    }
    println!("{} items, {} broken", m.items.len(), m.broken.len());
    for d in d {
        let pos = ctask_syntax::SourceFile::new("f", text.clone()).position(d.span.start as usize);
        println!(
            "{}:{}: {} {}",
            pos.line + 1,
            pos.character + 1,
            d.code,
            d.message
        );
    }
}
