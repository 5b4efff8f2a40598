//! What contourmaps writes, it reads back (issue 21): shape names with commas, quotes and
//! line breaks survive `maps/*.csv` and `points/`, `improve` takes a run's own output, and
//! transfer pictures of different pairs never share a file.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn contourmaps(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_contourmaps"))
        .args(args)
        .output()
        .unwrap()
}

fn succeeds(args: &[&str]) -> Output {
    let output = contourmaps(args);
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A star-like polyline, different for each `k`.
fn outline(k: usize) -> String {
    (0..24)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / 24.0;
            let r = 3.0 + (k as f64 + 1.0) * 0.2 * (3.0 * t).cos();
            format!("{},{}\n", r * t.cos(), r * t.sin())
        })
        .collect()
}

fn collection(dir: &Path, names: &[&str]) {
    for (k, name) in names.iter().enumerate() {
        fs::write(dir.join(format!("{name}.csv")), outline(k)).unwrap();
    }
}

fn text(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn awkward_names_round_trip_through_improve() {
    let tmp = tempfile::tempdir().unwrap();
    let input = tmp.path().join("in");
    fs::create_dir(&input).unwrap();
    let names = ["a,b", "c\nd", "e\"f", "plain"];
    collection(&input, &names);
    let run = tmp.path().join("run");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    succeeds(&[
        "run",
        &s(&input),
        "--out",
        &s(&run),
        "--points",
        "16",
        "--no-render",
    ]);
    // The maps CSV quotes the names that need it, and reads back as four fields a row.
    let csv = text(&run.join("maps/initial.csv"));
    assert!(csv.contains("\"a,b\",\"c\nd\","), "{}", &csv[..200]);
    let mut reader = csv::Reader::from_path(run.join("maps/initial.csv")).unwrap();
    let mut sources = std::collections::BTreeSet::new();
    for record in reader.records() {
        let record = record.unwrap();
        assert_eq!(record.len(), 4);
        sources.insert(record[0].to_string());
    }
    let mut sorted: Vec<&str> = names.to_vec();
    sorted.sort();
    assert_eq!(
        sources.iter().map(String::as_str).collect::<Vec<_>>(),
        sorted
    );
    // `improve` on the run's own points and initial maps gives the run's final maps, from
    // the CSV and from the .npy.
    for maps in ["maps/initial.csv", "maps/initial.npy"] {
        let improved = tmp.path().join(format!("improved-{}", &maps[5..]));
        succeeds(&[
            "improve",
            "--points",
            &s(&run.join("points")),
            "--maps",
            &s(&run.join(maps)),
            "--out",
            &s(&improved),
            "--no-render",
        ]);
        assert_eq!(
            text(&improved.join("maps/final.csv")),
            text(&run.join("maps/final.csv")),
            "{maps}"
        );
        assert_eq!(
            text(&improved.join("usage.csv")),
            text(&run.join("usage.csv"))
        );
    }
    // And `eval` reads them too, against truth beside the points.
    fs::write(
        run.join("points/plain.landmarks.csv"),
        "name,x,y\ntip,3.8,0\n",
    )
    .unwrap();
    fs::write(
        run.join("points/a,b.landmarks.csv"),
        "name,x,y\ntip,3.2,0\n",
    )
    .unwrap();
    let evaluated = tmp.path().join("eval");
    succeeds(&[
        "eval",
        "--points",
        &s(&run.join("points")),
        "--maps",
        &s(&run.join("maps/final.csv")),
        "--truth",
        &s(&run.join("points")),
        "--out",
        &s(&evaluated),
    ]);
    let pairs = text(&evaluated.join("pairs.csv"));
    assert!(pairs.starts_with("source,target,label_error,landmark_error\n\"a,b\",\"c\nd\","));
}

#[test]
fn transfer_pictures_of_different_pairs_get_different_files() {
    let tmp = tempfile::tempdir().unwrap();
    let input = tmp.path().join("in");
    fs::create_dir(&input).unwrap();
    // a__b → c and a → b__c would both be transfer/a__b__c.png.
    collection(&input, &["a__b", "c", "a", "b__c"]);
    let out = tmp.path().join("out");
    succeeds(&[
        "run",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--points",
        "16",
        "--transfer",
        "0",
        "--pair",
        "a__b,c",
        "--pair",
        "a,b__c",
        "--pair",
        "a,c",
    ]);
    let mut files: Vec<String> = fs::read_dir(out.join("transfer"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    // Name order: a (1), a__b (2), b__c (3), c (4).
    assert_eq!(files, ["a__b__c.1-3.png", "a__b__c.2-4.png", "a__c.png"]);
    let first = fs::read(out.join("transfer/a__b__c.1-3.png")).unwrap();
    let second = fs::read(out.join("transfer/a__b__c.2-4.png")).unwrap();
    assert_ne!(first, second);
    let report = text(&out.join("report.html"));
    for file in &files {
        assert!(report.contains(&format!("transfer/{file}")), "{file}");
    }
    for caption in ["a__b → c", "a → b__c", "a → c"] {
        assert!(report.contains(caption), "{caption}");
    }
}

#[test]
fn improve_names_the_maps_file_and_the_shapes() {
    let tmp = tempfile::tempdir().unwrap();
    let points = tmp.path().join("points");
    fs::create_dir(&points).unwrap();
    for name in ["wing", "tail", "nose"] {
        fs::write(
            points.join(format!("{name}.csv")),
            "x,y\n0,0\n1,0\n1,1\n0,1\n",
        )
        .unwrap();
    }
    let maps = tmp.path().join("maps.csv");
    let improve = |maps_text: &str| {
        fs::write(&maps, maps_text).unwrap();
        let output = contourmaps(&[
            "improve",
            "--points",
            points.to_str().unwrap(),
            "--maps",
            maps.to_str().unwrap(),
            "--out",
            tmp.path().join("out").to_str().unwrap(),
            "--no-render",
        ]);
        assert!(!output.status.success());
        stderr(&output)
    };
    let map =
        |s: &str, t: &str| -> String { (0..4).map(|p| format!("{s},{t},{p},{p}\n")).collect() };
    // A map without its reverse.
    let one_way = format!("source,target,point,image\n{}", map("nose", "tail"));
    let err = improve(&one_way);
    assert!(
        err.contains("maps.csv: there is a map nose → tail but none tail → nose"),
        "{err}"
    );
    // Maps that leave a shape unreachable.
    let apart = format!(
        "source,target,point,image\n{}{}",
        map("nose", "tail"),
        map("tail", "nose")
    );
    let err = improve(&apart);
    assert!(
        err.contains("maps.csv: no path of maps leads from shape nose to shape wing"),
        "{err}"
    );
}
