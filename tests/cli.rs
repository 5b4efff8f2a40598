//! The `contourmaps` binary on small collections: the contract's files, headers, determinism.

mod common;

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_contourmaps"))
}

/// A temporary folder with the six stars of [`common::write_stars`] in `in/`.
fn stars() -> (tempfile::TempDir, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let input = tmp.path().join("in");
    fs::create_dir(&input).unwrap();
    common::write_stars(&input);
    (tmp, input)
}

/// `contourmaps run INPUT --out OUT --points 48 EXTRA…`, finished.
fn run_output(input: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    binary()
        .args([
            "run",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--points", "48"])
        .args(extra)
        .output()
        .unwrap()
}

fn run(input: &Path, out: &Path, extra: &[&str]) {
    let result = run_output(input, out, extra);
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
}

/// A run that must fail and leave no output; its stderr.
fn refused_run(input: &Path, out: &Path, extra: &[&str]) -> String {
    let result = run_output(input, out, extra);
    assert!(!result.status.success());
    assert!(!out.exists(), "{} was written", out.display());
    String::from_utf8_lossy(&result.stderr).into_owned()
}

/// Every file under `root`, relative path → bytes; summary.json without its timings.
fn snapshot(root: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let mut bytes = fs::read(&path).unwrap();
            if path.ends_with("summary.json") {
                let mut json: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                json.as_object_mut().unwrap().remove("timings");
                bytes = json.to_string().into_bytes();
            }
            files.insert(path.strip_prefix(root).unwrap().to_path_buf(), bytes);
        }
    }
    files
}

fn header(path: &Path) -> String {
    fs::read_to_string(path)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string()
}

#[test]
fn run_writes_every_file_of_the_contract() {
    let (tmp, input) = stars();
    let out = tmp.path().join("out");
    run(&input, &out, &[]);
    for s in 0..6 {
        let points = out.join(format!("points/star{s}.csv"));
        assert_eq!(header(&points), "x,y");
        assert_eq!(fs::read_to_string(&points).unwrap().lines().count(), 49);
    }
    for maps in ["maps/initial.csv", "maps/final.csv"] {
        assert_eq!(header(&out.join(maps)), "source,target,point,image");
        // 30 ordered pairs × 48 points, plus the header.
        assert_eq!(
            fs::read_to_string(out.join(maps)).unwrap().lines().count(),
            30 * 48 + 1
        );
    }
    assert_eq!(
        header(&out.join("pairs.csv")),
        "source,target,dtw_cost,lp_cost,path,label_error_initial,label_error_final,landmark_error_initial,landmark_error_final"
    );
    assert_eq!(
        header(&out.join("iterations.csv")),
        "iteration,lp_objective,lp_constraints,consistency,maps_changed,label_error_mean,landmark_error_mean"
    );
    assert_eq!(header(&out.join("usage.csv")), "source,target,uses");
    assert_eq!(
        header(&out.join("shapes.csv")),
        "name,class,source,perimeter,points,ambiguity,group,disagreement,overturned,cost_ratio,flagged,reason"
    );
    let confidence = fs::read_to_string(out.join("confidence.csv")).unwrap();
    assert_eq!(
        confidence.lines().next().unwrap(),
        "source,target,disagreement_initial,disagreement_final"
    );
    assert_eq!(confidence.lines().count(), 30 + 1);
    for row in confidence.lines().skip(1) {
        for value in row.split(',').skip(2) {
            let d: f64 = value.parse().unwrap();
            // A median distance on a closed curve, as a fraction of its perimeter.
            assert!((0.0..=0.5).contains(&d), "{row}");
        }
    }
    let npy = fs::read(out.join("maps/final.npy")).unwrap();
    assert_eq!(&npy[..6], b"\x93NUMPY");
    let header_len = u16::from_le_bytes([npy[8], npy[9]]) as usize;
    let text = std::str::from_utf8(&npy[10..10 + header_len]).unwrap();
    assert!(
        text.contains("'descr': '<i4'") && text.contains("'shape': (6, 6, 48)"),
        "{text}"
    );
    assert_eq!((10 + header_len) % 64, 0);
    assert_eq!(npy.len(), 10 + header_len + 4 * 6 * 6 * 48);
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["shapes"], 6);
    assert_eq!(summary["points"], 48);
    assert!(summary["label_error"]["initial"]["mean"].is_number());
    assert!(summary["timings"]["dtw"].is_number());
    // The default front end is chosen among three, each scored.
    assert_eq!(summary["options"]["features"], "auto");
    let candidates = summary["front_end"]["candidates"].as_array().unwrap();
    let names: Vec<&str> = candidates
        .iter()
        .map(|c| c["features"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["curvature", "multiscale", "turning"]);
    assert!(candidates
        .iter()
        .all(|c| (0.0..=1.0).contains(&c["warp_residual"].as_f64().unwrap())));
    assert!(names.contains(&summary["front_end"]["features"].as_str().unwrap()));
    let reasons = [
        "converged",
        "consistency below threshold",
        "consistency stalled",
        "iteration cap",
    ];
    assert!(reasons.contains(&summary["stop_reason"].as_str().unwrap()));
    // No staging debris beside the output.
    let names: Vec<_> = fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn runs_are_byte_identical_whatever_the_thread_count() {
    let (tmp, input) = stars();
    let (a, b, c) = (
        tmp.path().join("a"),
        tmp.path().join("b"),
        tmp.path().join("c"),
    );
    run(&input, &a, &["--threads", "1"]);
    run(&input, &b, &["--threads", "2"]);
    run(&input, &c, &["--threads", "2"]);
    let first = snapshot(&a);
    assert!(first.len() > 10);
    for other in [snapshot(&b), snapshot(&c)] {
        assert_eq!(
            first.keys().collect::<Vec<_>>(),
            other.keys().collect::<Vec<_>>()
        );
        for (file, bytes) in &first {
            assert!(bytes == &other[file], "{} differs", file.display());
        }
    }
}

#[test]
fn bad_input_fails_with_a_message_and_no_output() {
    let (tmp, input) = stars();
    fs::write(input.join("star9.csv"), "x,y\n0,0\n1,oops\n").unwrap();
    let out = tmp.path().join("out");
    let stderr = refused_run(&input, &out, &[]);
    assert!(
        stderr.contains("star9.csv:3") && stderr.contains("not a number"),
        "{stderr}"
    );
    assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 1);

    // --skip-bad goes on without it and lists it.
    run(&input, &out, &["--skip-bad"]);
    let summary = fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("star9.csv"), "{summary}");

    let few = tmp.path().join("few");
    fs::create_dir(&few).unwrap();
    fs::copy(input.join("star0.csv"), few.join("a.csv")).unwrap();
    let stderr = refused_run(&few, &tmp.path().join("o2"), &[]);
    assert!(stderr.contains("need at least 3"), "{stderr}");

    let result = binary()
        .args(["run", input.to_str().unwrap(), "--points", "4"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&result.stderr).contains("--points"));
}

fn contourmaps(args: &[&str]) {
    let output = binary().args(args).output().unwrap();
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn stages_as_commands_reproduce_run() {
    let (tmp, input) = stars();
    let path = |name: &str| tmp.path().join(name).to_str().unwrap().to_string();
    run(&input, &tmp.path().join("run"), &["--no-render"]);
    contourmaps(&[
        "maps",
        input.to_str().unwrap(),
        "--out",
        &path("maps"),
        "--points",
        "48",
    ]);
    assert_eq!(
        header(&tmp.path().join("maps/pairs.csv")),
        "source,target,dtw_cost"
    );
    assert_eq!(
        fs::read(tmp.path().join("maps/maps/initial.csv")).unwrap(),
        fs::read(tmp.path().join("run/maps/initial.csv")).unwrap()
    );
    for maps in ["maps/maps/initial.npy", "maps/maps/initial.csv"] {
        let out = path(&format!("improve-{}", maps.len()));
        contourmaps(&[
            "improve",
            "--points",
            &path("maps/points"),
            "--maps",
            &path(maps),
            "--out",
            &out,
            "--truth",
            input.to_str().unwrap(),
            "--no-render",
        ]);
        for file in [
            "maps/final.csv",
            "maps/final.npy",
            "iterations.csv",
            "usage.csv",
            "order.csv",
            "confidence.csv",
        ] {
            assert_eq!(
                fs::read(Path::new(&out).join(file)).unwrap(),
                fs::read(tmp.path().join("run").join(file)).unwrap(),
                "{maps}: {file}"
            );
        }
        // Maps from elsewhere: no front end to report.
        let summary: serde_json::Value =
            serde_json::from_slice(&fs::read(Path::new(&out).join("summary.json")).unwrap())
                .unwrap();
        assert!(summary["front_end"].is_null(), "{}", summary["front_end"]);
    }
    contourmaps(&[
        "eval",
        "--points",
        &path("run/points"),
        "--maps",
        &path("run/maps/final.npy"),
        "--truth",
        input.to_str().unwrap(),
        "--out",
        &path("eval"),
    ]);
    let eval = fs::read_to_string(tmp.path().join("eval/pairs.csv")).unwrap();
    let pairs = fs::read_to_string(tmp.path().join("run/pairs.csv")).unwrap();
    assert_eq!(
        eval.lines().next().unwrap(),
        "source,target,label_error,landmark_error"
    );
    for (e, p) in eval.lines().zip(pairs.lines()).skip(1) {
        let e: Vec<&str> = e.split(',').collect();
        let p: Vec<&str> = p.split(',').collect();
        // source, target, label_error_final, landmark_error_final of the run.
        assert_eq!((e[0], e[1], e[2], e[3]), (p[0], p[1], p[6], p[8]));
    }
}

#[test]
fn compare_lists_every_method() {
    let (tmp, input) = stars();
    let out = tmp.path().join("cmp");
    let compare = || {
        contourmaps(&[
            "compare",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--points",
            "48",
        ])
    };
    compare();
    let table = fs::read_to_string(out.join("compare.csv")).unwrap();
    let rows: Vec<Vec<&str>> = table.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0],
        [
            "method",
            "label_error_mean",
            "label_error_median",
            "label_error_p60",
            "landmark_error_mean",
            "landmark_error_median",
            "consistency",
        ]
    );
    let methods: Vec<&str> = rows[1..].iter().map(|r| r[0]).collect();
    assert_eq!(
        methods,
        ["direct", "charpiat", "cycle-sum", "lp", "lp-consensus"]
    );
    // `direct` reports the DTW maps themselves: the run's initial numbers.
    run(&input, &tmp.path().join("run"), &["--no-render"]);
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(tmp.path().join("run/summary.json")).unwrap()).unwrap();
    let direct_mean: f64 = rows[1][1].parse().unwrap();
    assert_eq!(
        direct_mean,
        summary["label_error"]["initial"]["mean"].as_f64().unwrap()
    );
    // `lp` is the default method: the run's final numbers.
    let default_mean: f64 = rows[4][1].parse().unwrap();
    assert_eq!(
        default_mean,
        summary["label_error"]["final"]["mean"].as_f64().unwrap()
    );
    assert!(out.join("compare.png").is_file() && out.join("compare.svg").is_file());
    // The seconds are in summary.json's timings, one per method, so that compare.csv is
    // the same bytes on every run.
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("summary.json")).unwrap()).unwrap();
    for method in &methods {
        assert!(
            summary["timings"][method].as_f64().unwrap() >= 0.0,
            "{method}"
        );
    }
    assert_eq!(summary["methods"].as_array().unwrap().len(), 5);
    // A second comparison replaces the first in the same folder, with the same table.
    compare();
    assert_eq!(fs::read_to_string(out.join("compare.csv")).unwrap(), table);
}

#[test]
fn front_end_options_are_checked_and_recorded() {
    let (tmp, input) = stars();
    for bad in ["--step-penalty=-1", "--step-penalty=inf", "--neighbors=1"] {
        let stderr = refused_run(&input, &tmp.path().join("bad"), &[bad]);
        let flag = bad.split('=').next().unwrap();
        assert!(stderr.contains(flag), "{stderr}");
    }
    let out = tmp.path().join("multi");
    run(
        &input,
        &out,
        &[
            "--features",
            "multiscale",
            "--step-penalty",
            "0.5",
            "--no-render",
        ],
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["options"]["features"], "multiscale");
    assert_eq!(summary["front_end"]["features"], "multiscale");
    assert_eq!(
        summary["front_end"]["candidates"].as_array().unwrap().len(),
        0
    );
    assert_eq!(summary["options"]["step_penalty"], 0.5);
    let turning = tmp.path().join("turning");
    run(
        &input,
        &turning,
        &["--features", "turning", "--reflections", "--no-render"],
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(turning.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["options"]["features"], "turning");
    assert_eq!(summary["options"]["reflections"], true);
    // A sparse map graph: fewer pairs matched, every ordered pair's final map written.
    let sparse = tmp.path().join("sparse");
    run(&input, &sparse, &["--neighbors", "2", "--no-render"]);
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(sparse.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["options"]["neighbors"], 2);
    assert!(summary["matched_pairs"].as_u64().unwrap() < 15, "{summary}");
    assert_eq!(summary["final_maps"], 30);
    assert_eq!(summary["accuracy_pairs"], "all");
    // `compose` gives, from the graph's maps and costs alone, the map the run completed and
    // wrote for every pair.
    assert!(sparse.join("graph_costs.csv").exists() && sparse.join("maps/graph.npy").exists());
    let composed = |args: &[&str]| {
        let result = binary()
            .args(["compose", sparse.to_str().unwrap()])
            .args(args)
            .output()
            .unwrap();
        assert!(
            result.status.success(),
            "{}",
            String::from_utf8_lossy(&result.stderr)
        );
        String::from_utf8(result.stdout).unwrap()
    };
    let written = fs::read_to_string(sparse.join("maps/final.csv")).unwrap();
    let rows_of = |text: &str, source: &str, target: Option<&str>| -> Vec<String> {
        text.lines()
            .filter(|l| {
                let f: Vec<&str> = l.split(',').collect();
                f[0] == source && target.is_none_or(|t| f[1] == t)
            })
            .map(str::to_string)
            .collect()
    };
    let graph_costs = fs::read_to_string(sparse.join("graph_costs.csv")).unwrap();
    let in_graph = |a: &str, b: &str| {
        graph_costs
            .lines()
            .any(|l| l.starts_with(&format!("{a},{b},")))
    };
    let outside: Vec<(String, String)> = (0..6)
        .flat_map(|a| (0..6).map(move |b| (format!("star{a}"), format!("star{b}"))))
        .filter(|(a, b)| a != b && !in_graph(a, b))
        .collect();
    assert!(!outside.is_empty(), "pairs outside the graph");
    for (a, b) in outside.iter().take(3) {
        let text = composed(&["--pair", &format!("{a},{b}")]);
        assert!(text.starts_with("source,target,point,image\n"));
        assert_eq!(rows_of(&text, a, Some(b)), rows_of(&written, a, Some(b)));
        assert_eq!(rows_of(&text, a, Some(b)).len(), 48);
    }
    let from = composed(&["--from", "star2"]);
    assert_eq!(
        rows_of(&from, "star2", None),
        rows_of(&written, "star2", None)
    );
    let file = tmp.path().join("composed.csv");
    composed(&["--from", "star2", "--out", file.to_str().unwrap()]);
    assert_eq!(fs::read_to_string(&file).unwrap(), from);
    let unknown = binary()
        .args(["compose", sparse.to_str().unwrap(), "--pair", "star1,nope"])
        .output()
        .unwrap();
    assert!(!unknown.status.success());
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("nope"));
    // The front end changes the maps: plain DTW on curvature gives other ones here.
    let plain = tmp.path().join("plain");
    run(&input, &plain, &["--step-penalty", "0", "--no-render"]);
    assert_ne!(
        fs::read(out.join("maps/initial.csv")).unwrap(),
        fs::read(plain.join("maps/initial.csv")).unwrap()
    );
}

/// An LP read back from free MPS: objective coefficient per column, and per `G` row its
/// columns and right-hand side.
struct Mps {
    objective: BTreeMap<String, f64>,
    rows: BTreeMap<String, (Vec<String>, f64)>,
}

fn read_mps(path: &Path) -> Mps {
    let text = fs::read_to_string(path).unwrap();
    let mut mps = Mps {
        objective: BTreeMap::new(),
        rows: BTreeMap::new(),
    };
    let mut section = "";
    for line in text.lines() {
        if !line.starts_with(' ') {
            section = line.split_whitespace().next().unwrap();
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        match (section, f.as_slice()) {
            ("ROWS", ["N", "obj"]) => {}
            ("ROWS", ["G", row]) => {
                mps.rows.insert(row.to_string(), (Vec::new(), 0.0));
            }
            ("COLUMNS", [col, "obj", w]) => {
                mps.objective.insert(col.to_string(), w.parse().unwrap());
            }
            ("COLUMNS", [col, row, "1"]) => mps.rows.get_mut(*row).unwrap().0.push(col.to_string()),
            ("RHS", ["rhs", row, value]) => {
                mps.rows.get_mut(*row).unwrap().1 = value.parse().unwrap()
            }
            _ => panic!("{}: unexpected line {line:?}", path.display()),
        }
    }
    mps
}

#[test]
fn exported_lps_are_the_lps_solved() {
    let (tmp, input) = stars();
    for extra in [&[][..], &["--noise-floor", "0.5"][..]] {
        let out = tmp.path().join("out");
        run(
            &input,
            &out,
            &[&["--export-lp", "--no-render"], extra].concat(),
        );
        let iterations = fs::read_to_string(out.join("iterations.csv")).unwrap();
        let rows: Vec<Vec<&str>> = iterations
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        let files = fs::read_dir(out.join("lp")).unwrap().count();
        assert_eq!(files, rows.len(), "one LP per row of iterations.csv");
        for (k, row) in rows.iter().enumerate() {
            let mps = read_mps(&out.join(format!("lp/round-{k}.mps")));
            assert_eq!(
                mps.rows.len(),
                row[2].parse::<usize>().unwrap(),
                "{extra:?}"
            );
            assert!(mps
                .rows
                .values()
                .all(|(cols, rhs)| cols.len() == 3 && *rhs > 0.0));
        }
        // The first LP's optimum is in pairs.csv: it satisfies every exported row and its
        // exported objective is the one iterations.csv reports.
        let mps = read_mps(&out.join("lp/round-0.mps"));
        let names: Vec<String> = (0..6).map(|s| format!("star{s}")).collect();
        let pairs = fs::read_to_string(out.join("pairs.csv")).unwrap();
        let mut cost = BTreeMap::new();
        for line in pairs.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            let i = names.iter().position(|n| n == f[0]).unwrap();
            let j = names.iter().position(|n| n == f[1]).unwrap();
            cost.insert(
                format!("c_{}_{}", i.min(j), i.max(j)),
                f[3].parse::<f64>().unwrap(),
            );
        }
        let objective: f64 = mps.objective.iter().map(|(c, w)| w * cost[c]).sum();
        let reported: f64 = rows[0][1].parse().unwrap();
        assert!(
            (objective - reported).abs() <= 1e-9 * reported.abs(),
            "{objective} vs {reported}"
        );
        let largest = mps.rows.values().map(|r| r.1).fold(0.0, f64::max);
        for (name, (cols, rhs)) in &mps.rows {
            let lhs: f64 = cols.iter().map(|c| cost[c]).sum();
            assert!(lhs >= rhs - 1e-7 * largest, "{name}: {lhs} < {rhs}");
        }
    }
    // Without the flag there is no lp/ folder.
    let plain = tmp.path().join("plain");
    run(&input, &plain, &["--no-render"]);
    assert!(!plain.join("lp").exists());
    // A baseline solves no LP: refused before anything runs.
    let refused = tmp.path().join("refused");
    let stderr = refused_run(&input, &refused, &["--method", "charpiat", "--export-lp"]);
    assert!(
        stderr.contains("--export-lp") && stderr.contains("charpiat"),
        "{stderr}"
    );
}

#[test]
fn recursive_reads_class_subfolders_and_writes_shapes_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let input = tmp.path().join("classes");
    for class in ["Bone", "apple", "fish"] {
        fs::create_dir_all(input.join(class)).unwrap();
        for k in 1..=3 {
            fs::copy(
                common::mpeg7_path(class, k),
                input.join(class).join(format!("{class}-{k:02}.csv")),
            )
            .unwrap();
        }
    }
    // Without --recursive the subfolders are named, not silently skipped.
    let stderr = refused_run(&input, &tmp.path().join("flat"), &[]);
    assert!(
        stderr.contains("found 0 shapes")
            && stderr.contains("3 subfolders")
            && stderr.contains("--recursive"),
        "{stderr}"
    );
    let out = tmp.path().join("out");
    run(&input, &out, &["--recursive", "--no-render"]);
    let table = fs::read_to_string(out.join("shapes.csv")).unwrap();
    let rows: Vec<Vec<&str>> = table.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0],
        [
            "name",
            "class",
            "source",
            "perimeter",
            "points",
            "ambiguity",
            "group",
            "disagreement",
            "overturned",
            "cost_ratio",
            "flagged",
            "reason"
        ]
    );
    assert_eq!(rows.len(), 10);
    assert_eq!(&rows[1][..3], ["Bone-01", "Bone", "Bone/Bone-01.csv"]);
    assert_eq!(&rows[9][..3], ["fish-03", "fish", "fish/fish-03.csv"]);
    assert!(rows[1..].iter().all(|r| r[4] == "48"));
    // An output folder inside the input is not read as a class on the next run.
    let inside = input.join("results");
    run(&input, &inside, &["--recursive", "--no-render"]);
    run(
        &input,
        &tmp.path().join("again"),
        &["--recursive", "--no-render"],
    );
    let again = fs::read_to_string(tmp.path().join("again/shapes.csv")).unwrap();
    assert_eq!(again.lines().count(), 10);
}
