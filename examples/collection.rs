//! Runs the whole method on a folder of outlines and reports, for each shape, where its first
//! point lands on every other shape, through the final (consistent) maps.
//!
//! ```text
//! cargo run --release --example collection -- [FOLDER]
//! ```

use contourmaps::{load_collection, run, LoadOptions, NoProgress, RunOptions};
use std::path::PathBuf;

fn main() -> Result<(), contourmaps::Error> {
    let folder = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("data/airplanes"), PathBuf::from);
    let collection = load_collection(&folder, &LoadOptions::default())?;
    let result = run(&collection, &RunOptions::default(), &NoProgress)?;
    let rounds = &result.improvement.iterations;
    println!(
        "{} shapes, {} rounds ({}): consistency {:.4} → {:.4}",
        result.shapes.len(),
        rounds.len() - 1,
        result.improvement.stop.as_str(),
        rounds[0].consistency,
        rounds.last().expect("one row").consistency,
    );
    let names = result.names();
    let last = result.accuracy.last().expect("every iterate is evaluated");
    for ((i, j), map) in result
        .final_maps()
        .table()
        .iter()
        .filter(|((i, _), _)| *i == 0)
    {
        let landmark = last[(i, j)]
            .landmark
            .map_or(String::new(), |e| format!(", landmark error {e:.3}"));
        println!(
            "{} point 0 → {} point {}{landmark}",
            names[i],
            names[j],
            map.apply(0)
        );
    }
    Ok(())
}
