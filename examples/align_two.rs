//! Aligns two outlines and draws their correspondence: matching parts share a colour.
//!
//! ```text
//! cargo run --release --example align_two -- [A B [OUT.png]]
//! ```
//!
//! A and B are any outline files (SVG, CSV/TXT polylines, silhouette images); by default two
//! of the embedded airplanes, drawn to `pair.png`.

use contourmaps::render::draw_pair;
use contourmaps::{align, read_outline, AlignOptions, Error, LoadOptions};
use std::path::Path;

fn main() -> Result<(), Error> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |k: usize, default: &'static str| args.get(k).map_or(default, String::as_str);
    let (a, b) = (
        arg(0, "data/airplanes/airliner_01.svg"),
        arg(1, "data/airplanes/prop_02.svg"),
    );
    let out = arg(2, "pair.png");
    let load = LoadOptions::default();
    let (first, second) = (
        read_outline(Path::new(a), &load)?,
        read_outline(Path::new(b), &load)?,
    );
    let pair = align(&first, &second, &AlignOptions::default())?;
    println!(
        "{a} → {b}: cost {:.3}, front end {}",
        pair.cost,
        pair.features.name()
    );
    for p in (0..pair.map_ab.len() as u32).step_by(32) {
        println!("  point {p:3} of A ↔ point {:3} of B", pair.map_ab.apply(p));
    }
    let png = draw_pair(&pair, (a, b), 720, 360).to_png();
    std::fs::write(out, png).map_err(|e| Error::io(out, e))?;
    println!("wrote {out}");
    Ok(())
}
