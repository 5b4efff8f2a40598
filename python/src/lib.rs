//! `contourmaps._contourmaps`: the native half of the Python package, a thin layer over the
//! library's curated API. The pure-Python `contourmaps` package checks array shapes and
//! dtypes, gives every function its signature, defaults and docstring, and calls this module
//! with C-contiguous float64 / int32 / int64 arrays.
//!
//! Every call that computes releases the GIL and runs the work on a thread of its own, while
//! the calling thread wakes every few milliseconds to run Python's signal handlers: a Ctrl-C
//! raises `KeyboardInterrupt` there and asks the library to stop through
//! `Progress::cancelled`, which it polls between pairs and rounds.

use contourmaps::consistency::lp::{LpOptions, LpSolver};
use contourmaps::front_end::{
    choose_front_end as choose_of, mean_warp_residual, self_ambiguous_share, Candidate, FrontEnd,
};
use contourmaps::io::{outline_from_points, TpsSpecimen};
use contourmaps::output::{
    iterations_table, pairs_table, summary_json, write_run_folder, OutputOptions, SkippedShape,
    Table,
};
use contourmaps::render::RenderOptions;
use contourmaps::{
    AlignOptions, Contour, ContourMap, Features, ImproveOptions, InputShape, LoadOptions,
    MapCollection, Method, MorphometricsOptions, PairTable, Prepared, PreparedShape, Progress,
    Refine, RunOptions, RunResult, Shape, Staging, Truth,
};
use nalgebra::Point2;
use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArray2};
use numpy::{PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

pyo3::create_exception!(
    contourmaps,
    Error,
    PyValueError,
    "Bad input or options: the library's message, naming the file and line, the shape or the \
     keyword. A subclass of ValueError."
);

/// How often a waiting call runs Python's signal handlers.
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// The keywords that set library options (`Struct::field`), for errors in a Python user's
/// words: the Python face's counterpart of the CLI's flag table.
const KEYWORDS: [(&str, &str); 19] = [
    ("AlignOptions::points", "points"),
    ("AlignOptions::smoothing", "smoothing"),
    ("AlignOptions::step_penalty", "step_penalty"),
    ("AlignOptions::anchors", "anchors"),
    ("AlignOptions::refine", "refine"),
    ("MorphometricsOptions::reference", "reference"),
    ("MorphometricsOptions::tps_points", "tps_points"),
    ("RunOptions::neighbors", "neighbors"),
    ("ImproveOptions::max_iterations", "max_iter"),
    ("ImproveOptions::consistency_threshold", "threshold"),
    ("ImproveOptions::noise_tolerance", "noise_tolerance"),
    ("ImproveOptions::noise_resolution", "noise_resolution"),
    ("ImproveOptions::stall_tolerance", "stall_tolerance"),
    ("ImproveOptions::noise_floor", "noise_floor"),
    ("ImproveOptions::method", "method"),
    ("RenderOptions::pairs", "pairs"),
    ("RenderOptions::transfer", "transfer"),
    ("LoadOptions::recursive", "recursive=True"),
    ("LoadOptions::invert", "invert=True"),
];

/// `text` with every library option it names replaced by its keyword.
fn in_keywords(text: &str) -> String {
    KEYWORDS
        .iter()
        .fold(text.to_string(), |text, (option, keyword)| {
            text.replace(option, keyword)
        })
}

/// A library error as a Python exception: `contourmaps.Error` (a `ValueError`) with the
/// library's message, options named by their keywords; `OSError` for a file that cannot be
/// read or written; `KeyboardInterrupt` for a cancelled call.
fn py_error(error: contourmaps::Error) -> PyErr {
    let text = in_keywords(&error.full_message());
    match error {
        contourmaps::Error::Io { .. } => PyOSError::new_err(text),
        contourmaps::Error::Cancelled => PyKeyboardInterrupt::new_err(text),
        _ => Error::new_err(text),
    }
}

fn invalid(message: impl Into<String>) -> PyErr {
    Error::new_err(message.into())
}

/// An array shape as Python writes it: `(3, 3, 8)`, `(4,)`.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => {
            let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", dims.join(", "))
        }
    }
}

/// Tells the library to stop once the calling thread saw a signal handler raise.
struct Watch<'a> {
    stop: &'a AtomicBool,
}

impl Progress for Watch<'_> {
    fn cancelled(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// Runs `work` without the GIL, on a thread of its own (inside a pool of `threads` workers when
/// given, else rayon's global pool), while this thread runs Python's signal handlers every
/// [`SIGNAL_POLL`]. A handler's exception (`KeyboardInterrupt` for Ctrl-C) cancels the work
/// and is raised once it has stopped; a panic becomes a `RuntimeError`, never a crash.
fn compute<T, F>(py: Python<'_>, threads: Option<usize>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&dyn Progress) -> contourmaps::Result<T> + Send,
{
    let (done, finished) = mpsc::channel::<()>();
    let (outcome, interrupt) = py.detach(move || {
        let stop = AtomicBool::new(false);
        let mut interrupt: Option<PyErr> = None;
        let outcome = std::thread::scope(|scope| {
            let stop = &stop;
            let worker = scope.spawn(move || {
                let watch = Watch { stop };
                let result = match threads {
                    Some(count) => rayon::ThreadPoolBuilder::new()
                        .num_threads(count.max(1))
                        .build()
                        .map_err(|e| contourmaps::Error::InvalidOption {
                            option: "threads",
                            reason: e.to_string(),
                        })
                        .and_then(|pool| pool.install(|| work(&watch))),
                    None => work(&watch),
                };
                let _ = done.send(());
                result
            });
            loop {
                match finished.recv_timeout(SIGNAL_POLL) {
                    Err(mpsc::RecvTimeoutError::Timeout) if interrupt.is_none() => {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            interrupt = Some(e);
                            stop.store(true, Ordering::Relaxed);
                        }
                    }
                    Err(mpsc::RecvTimeoutError::Timeout) => {}
                    _ => break,
                }
            }
            worker.join()
        });
        (outcome, interrupt)
    });
    if let Some(error) = interrupt {
        return Err(error);
    }
    match outcome {
        Ok(result) => result.map_err(py_error),
        Err(panic) => {
            let text = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(PyRuntimeError::new_err(format!(
                "contourmaps internal error (please report it): {text}"
            )))
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Arrays in and out.

fn points_of(array: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<Point2<f64>>> {
    let shape = array.shape();
    if shape[1] != 2 {
        return Err(invalid(format!(
            "expected an (m, 2) array of points, got shape {}",
            shape_text(shape)
        )));
    }
    let values = array
        .as_slice()
        .map_err(|_| invalid("expected a C-contiguous, aligned array"))?;
    Ok(values
        .chunks_exact(2)
        .map(|p| Point2::new(p[0], p[1]))
        .collect())
}

fn points_array<'py>(py: Python<'py>, points: &[Point2<f64>]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
    Ok(flat.into_pyarray(py).reshape([points.len(), 2])?.into_any())
}

/// The (n, R, 2) array of n configurations of R points each.
fn configurations_array<'py>(
    py: Python<'py>,
    configurations: &[Vec<Point2<f64>>],
) -> PyResult<Bound<'py, PyAny>> {
    let len = configurations.first().map_or(0, Vec::len);
    let flat: Vec<f64> = configurations
        .iter()
        .flat_map(|points| points.iter().flat_map(|p| [p.x, p.y]))
        .collect();
    Ok(flat
        .into_pyarray(py)
        .reshape([configurations.len(), len, 2])?
        .into_any())
}

/// The (rows, columns) array of equally long rows.
fn matrix_array<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    columns: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Ok(flat
        .into_pyarray(py)
        .reshape([rows.len(), columns])?
        .into_any())
}

/// An outline from an array, checked as the polyline reader checks a file (`source` names it).
fn outline_of(array: &PyReadonlyArray2<'_, f64>, source: &str) -> PyResult<Contour> {
    outline_from_points(points_of(array)?, Path::new(source)).map_err(py_error)
}

/// The (n, N, 2) points of n shapes of N points each.
fn shape_points(array: &PyReadonlyArray3<'_, f64>) -> PyResult<Vec<Vec<Point2<f64>>>> {
    let shape = array.shape();
    if shape[2] != 2 || shape[1] < 3 || shape[0] < 3 {
        return Err(invalid(format!(
            "expected an (n, N, 2) array of n ≥ 3 shapes of N ≥ 3 points, got shape {}",
            shape_text(shape)
        )));
    }
    let values = array
        .as_slice()
        .map_err(|_| invalid("expected a C-contiguous, aligned array"))?;
    let shapes: Vec<Vec<Point2<f64>>> = values
        .chunks_exact(2 * shape[1])
        .map(|s| s.chunks_exact(2).map(|p| Point2::new(p[0], p[1])).collect())
        .collect();
    for (i, points) in shapes.iter().enumerate() {
        if let Some(p) = points
            .iter()
            .position(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(invalid(format!(
                "points[{i}, {p}] = ({}, {}) is not finite",
                points[p].x, points[p].y
            )));
        }
    }
    Ok(shapes)
}

/// Shapes given by resampled points: the shape, its perimeter (of the points' polygon) and no
/// signal (see [`with_signal`]) nor truth.
fn prepared_shapes(names: &[String], points: Vec<Vec<Point2<f64>>>) -> Vec<PreparedShape> {
    names
        .iter()
        .zip(points)
        .map(|(name, points)| PreparedShape {
            name: name.clone(),
            class: None,
            source: PathBuf::new(),
            shape: Shape {
                perimeter: Contour::new(points.clone()).perimeter(),
                points,
            },
            signal: contourmaps::features::Signal::Curvature(Vec::new()),
            truth: Truth::default(),
        })
        .collect()
}

/// The signals under `features` of the shapes that `pairs` names, as `prepare` computes them
/// from the same points; the others keep none. A batch of a large collection's pairs names
/// few of its shapes: on the 1,300 MPEG-7 shapes at 256 points, every shape's signal added
/// about 50 ms to each call (a batch of 256 pairs takes about 0.4 s), the used ones' 7 ms.
fn with_signal(
    shapes: &mut [PreparedShape],
    pairs: &[(usize, usize)],
    features: Features,
    smoothing: f64,
) {
    let mut used = vec![false; shapes.len()];
    for &(i, j) in pairs {
        for k in [i, j] {
            if let Some(u) = used.get_mut(k) {
                *u = true;
            }
        }
    }
    use contourmaps::features::Signal;
    for (shape, used) in shapes.iter_mut().zip(used) {
        shape.signal = match (used, features) {
            (true, _) => Signal::of(&shape.shape, features, smoothing),
            // Matching needs every signal of one kind; an unused shape's is never read.
            (false, Features::MultiScale) => Signal::MultiScale(Vec::new()),
            (false, Features::Turning) => Signal::Turning(Vec::new()),
            (false, _) => Signal::Curvature(Vec::new()),
        };
    }
}

/// An (n, n, N) int32 array of maps: `[i, j, p]` the image of point p of shape i in shape j,
/// the identity on the diagonal, -1 for a pair without a map.
fn maps_array<'py>(py: Python<'py>, maps: &MapCollection) -> PyResult<Bound<'py, PyAny>> {
    let n = maps.shape_count();
    let len = maps.sizes().first().copied().unwrap_or(0);
    if maps.sizes().iter().any(|&s| s != len) {
        return Err(invalid("shapes differ in point count: no (n, n, N) array"));
    }
    let mut flat = vec![-1i32; n * n * len];
    for i in 0..n {
        for p in 0..len {
            flat[(i * n + i) * len + p] = p as i32;
        }
    }
    for (i, j) in maps.pairs() {
        let map = maps.get(i, j).expect("a listed pair has a map");
        let start = (i * n + j) * len;
        for (cell, &q) in flat[start..start + len].iter_mut().zip(map.image()) {
            *cell = q as i32;
        }
    }
    Ok(flat.into_pyarray(py).reshape([n, n, len])?.into_any())
}

/// Maps from an (n, n, N) int64 array: a pair whose row is all -1 has no map, the diagonal
/// must be the identity.
fn maps_of(array: &PyReadonlyArray3<'_, i64>, n: usize, len: usize) -> PyResult<MapCollection> {
    let shape = array.shape();
    if shape != [n, n, len] {
        return Err(invalid(format!(
            "maps has shape {}; the points give {n} shapes of {len} points, so ({n}, {n}, {len})",
            shape_text(shape)
        )));
    }
    let values = array
        .as_slice()
        .map_err(|_| invalid("expected a C-contiguous, aligned array"))?;
    let mut maps = MapCollection::new(vec![len; n]);
    for i in 0..n {
        for j in 0..n {
            let row = &values[(i * n + j) * len..(i * n + j + 1) * len];
            if i == j {
                if let Some(p) = (0..len).find(|&p| row[p] != p as i64) {
                    return Err(invalid(format!(
                        "maps[{i}, {i}] is not the identity: point {p} goes to {}",
                        row[p]
                    )));
                }
                continue;
            }
            if row.iter().all(|&q| q == -1) {
                continue;
            }
            if let Some(p) = row.iter().position(|&q| q < 0 || q > u32::MAX as i64) {
                return Err(invalid(format!(
                    "maps[{i}, {j}, {p}] = {} is not a point index (-1 marks a pair without a map, for the whole row)",
                    row[p]
                )));
            }
            let map = ContourMap::new(row.iter().map(|&q| q as u32).collect());
            maps.insert(i, j, map).map_err(py_error)?;
        }
    }
    Ok(maps)
}

type Labels<'py> = Option<(PyReadonlyArray2<'py, f64>, Vec<String>)>;
type Landmarks = Option<Vec<(String, f64, f64)>>;
/// Labelled points as the library holds them.
type LabelPoints = Vec<(Point2<f64>, String)>;
/// Named landmarks as the library holds them.
type LandmarkPoints = Vec<(String, Point2<f64>)>;

fn labels_of(labels: &Labels<'_>, what: &str) -> PyResult<Option<LabelPoints>> {
    let Some((points, names)) = labels else {
        return Ok(None);
    };
    let points = points_of(points)?;
    if points.len() != names.len() {
        return Err(invalid(format!(
            "{what}: {} labelled points but {} label names",
            points.len(),
            names.len()
        )));
    }
    if points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(invalid(format!("{what}: a labelled point is not finite")));
    }
    Ok(Some(
        points.into_iter().zip(names.iter().cloned()).collect(),
    ))
}

fn landmarks_of(landmarks: &Landmarks, what: &str) -> PyResult<Option<LandmarkPoints>> {
    let Some(landmarks) = landmarks else {
        return Ok(None);
    };
    landmarks
        .iter()
        .map(|(name, x, y)| {
            if x.is_finite() && y.is_finite() {
                Ok((name.clone(), Point2::new(*x, *y)))
            } else {
                Err(invalid(format!("{what}: landmark {name:?} is not finite")))
            }
        })
        .collect::<PyResult<_>>()
        .map(Some)
}

/// Checks `names` can name shapes and files (`points/NAME.csv`): unique, non-empty, no path
/// separators.
fn check_names(names: &[String]) -> PyResult<()> {
    let mut sorted: Vec<&String> = names.iter().collect();
    sorted.sort();
    if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
        return Err(invalid(format!("two shapes named {:?}", w[0])));
    }
    if let Some(bad) = names
        .iter()
        .find(|n| n.is_empty() || *n == "." || *n == ".." || n.contains(['/', '\\', '\0']))
    {
        return Err(invalid(format!(
            "shape name {bad:?} cannot name a file: names must be non-empty, without / or \\"
        )));
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Options.

fn features_of(name: &str) -> PyResult<Features> {
    Features::CANDIDATES
        .iter()
        .chain([&Features::Auto])
        .find(|f| f.name() == name)
        .copied()
        .ok_or_else(|| {
            invalid(format!(
                "invalid features: {name:?} is not one of curvature, multiscale, turning, auto"
            ))
        })
}

fn method_of(name: &str) -> PyResult<Method> {
    let wanted = name.replace('_', "-");
    Method::ALL
        .iter()
        .find(|m| m.name() == wanted)
        .copied()
        .ok_or_else(|| {
            let all: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
            invalid(format!(
                "invalid method: {name:?} is not one of {}",
                all.join(", ")
            ))
        })
}

fn refine_of(name: &str) -> PyResult<Refine> {
    Refine::ALL
        .iter()
        .find(|r| r.name() == name)
        .copied()
        .ok_or_else(|| {
            let all: Vec<&str> = Refine::ALL.iter().map(|r| r.name()).collect();
            invalid(format!(
                "invalid refine: {name:?} is not one of {}",
                all.join(", ")
            ))
        })
}

fn solver_of(name: &str) -> PyResult<LpSolver> {
    match name {
        "native" => Ok(LpSolver::Native),
        "clarabel" => Ok(LpSolver::Clarabel),
        "microlp" => Ok(LpSolver::Microlp),
        "highs" => Err(invalid(
            "invalid lp_solver: this build lacks highs (the library's optional `highs` feature)",
        )),
        other => Err(invalid(format!(
            "invalid lp_solver: {other:?} is not one of native, clarabel, microlp"
        ))),
    }
}

/// The keywords of the matching stage, from a dict.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct AlignArgs {
    points: usize,
    smoothing: f64,
    features: String,
    step_penalty: f64,
    reflections: bool,
    refine: String,
    anchors: Vec<String>,
}

impl AlignArgs {
    fn options(&self) -> PyResult<AlignOptions> {
        let options = AlignOptions::default()
            .with_points(self.points)
            .with_smoothing(self.smoothing)
            .with_features(features_of(&self.features)?)
            .with_step_penalty(self.step_penalty)
            .with_reflections(self.reflections)
            .with_refine(refine_of(&self.refine)?)
            .with_anchors(self.anchors.clone());
        options.validate().map_err(py_error)?;
        Ok(options)
    }
}

/// The keywords of the optimization, from a dict.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct ImproveArgs {
    method: String,
    max_iter: usize,
    threshold: f64,
    noise_tolerance: f64,
    noise_resolution: f64,
    stall_tolerance: f64,
    lp_solver: String,
    lp_generate: bool,
    noise_floor: Option<f64>,
}

impl ImproveArgs {
    fn options(&self) -> PyResult<ImproveOptions> {
        let options = ImproveOptions::default()
            .with_method(method_of(&self.method)?)
            .with_max_iterations(self.max_iter)
            .with_consistency_threshold(self.threshold)
            .with_noise_tolerance(self.noise_tolerance)
            .with_noise_resolution(self.noise_resolution)
            .with_stall_tolerance(self.stall_tolerance)
            .with_noise_floor(self.noise_floor)
            .with_lp(
                LpOptions::default()
                    .with_solver(solver_of(&self.lp_solver)?)
                    .with_generation(self.lp_generate),
            );
        options.validate().map_err(py_error)?;
        Ok(options)
    }
}

/// `(reference, tps_points)` as the library's options.
fn morphometrics_of((reference, tps_points): (Option<String>, usize)) -> MorphometricsOptions {
    MorphometricsOptions::default()
        .with_reference(reference)
        .with_tps_points(tps_points)
}

/// The library's defaults for every keyword, so the Python signatures can be checked against
/// them.
#[pyfunction]
fn _defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let align = AlignOptions::default();
    let improve = ImproveOptions::default();
    let render = RenderOptions::default();
    let d = PyDict::new(py);
    d.set_item("points", align.points)?;
    d.set_item("smoothing", align.smoothing)?;
    d.set_item("features", align.features.name())?;
    d.set_item("step_penalty", align.step_penalty)?;
    d.set_item("reflections", align.reflections)?;
    d.set_item("refine", align.refine.name())?;
    d.set_item("neighbors", RunOptions::default().neighbors)?;
    d.set_item("method", improve.method.name())?;
    d.set_item("max_iter", improve.max_iterations)?;
    d.set_item("threshold", improve.consistency_threshold)?;
    d.set_item("noise_tolerance", improve.noise_tolerance)?;
    d.set_item("noise_resolution", improve.noise_resolution)?;
    d.set_item("stall_tolerance", improve.stall_tolerance)?;
    d.set_item("lp_solver", improve.lp.solver.name())?;
    d.set_item("lp_generate", improve.lp.generation)?;
    d.set_item("noise_floor", improve.noise_floor)?;
    d.set_item("transfer", render.transfer)?;
    let morphometrics = MorphometricsOptions::default();
    d.set_item("reference", morphometrics.reference)?;
    d.set_item("tps_points", morphometrics.tps_points)?;
    d.set_item("invert", LoadOptions::default().invert)?;
    d.set_item(
        "front_ends",
        Features::CANDIDATES.map(Features::name).to_vec(),
    )?;
    Ok(d)
}

// ---------------------------------------------------------------------------------------------
// One outline.

#[pyfunction]
fn read<'py>(py: Python<'py>, path: PathBuf, invert: bool) -> PyResult<Bound<'py, PyAny>> {
    let options = LoadOptions::default().with_invert(invert);
    let contour = py
        .detach(|| contourmaps::read_outline(&path, &options))
        .map_err(py_error)?;
    points_array(py, contour.points())
}

/// `("labels", points, names)` or `("landmarks", names, points)`, by the file's suffix.
#[pyfunction]
fn read_annotations<'py>(
    py: Python<'py>,
    path: PathBuf,
    outline: Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<Bound<'py, PyAny>> {
    let contour = match &outline {
        Some(array) => outline_of(array, "outline")?,
        None => Contour::new(Vec::new()),
    };
    let file = path
        .file_name()
        .map(|f| f.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    if file.ends_with(".labels.csv") {
        let labels = contourmaps::io::read_labels(&path, &contour).map_err(py_error)?;
        let points: Vec<Point2<f64>> = labels.iter().map(|(p, _)| *p).collect();
        let names: Vec<String> = labels.into_iter().map(|(_, n)| n).collect();
        Ok(("labels", points_array(py, &points)?, names)
            .into_pyobject(py)?
            .into_any())
    } else if file.ends_with(".landmarks.csv") {
        let landmarks = contourmaps::io::read_landmarks(&path, &contour).map_err(py_error)?;
        let points: Vec<Point2<f64>> = landmarks.iter().map(|(_, p)| *p).collect();
        let names: Vec<String> = landmarks.into_iter().map(|(n, _)| n).collect();
        Ok(("landmarks", names, points_array(py, &points)?)
            .into_pyobject(py)?
            .into_any())
    } else {
        Err(invalid(format!(
            "{}: not an annotation file (expected NAME.labels.csv or NAME.landmarks.csv)",
            path.display()
        )))
    }
}

/// Every specimen of a TPS file as a dict: `id`, `image`, `scale`, `comment` (None when
/// absent), `landmarks` (k, 2) and `curves` (a list of (m, 2)), the numbers as written.
#[pyfunction]
fn read_tps(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyList>> {
    let specimens = py
        .detach(|| contourmaps::io::read_tps(&path))
        .map_err(py_error)?;
    let list = PyList::empty(py);
    for specimen in &specimens {
        let d = PyDict::new(py);
        d.set_item("id", &specimen.id)?;
        d.set_item("image", &specimen.image)?;
        d.set_item("scale", specimen.scale)?;
        d.set_item("comment", &specimen.comment)?;
        d.set_item("landmarks", points_array(py, &specimen.landmarks)?)?;
        let curves = specimen
            .curves
            .iter()
            .map(|curve| points_array(py, curve))
            .collect::<PyResult<Vec<_>>>()?;
        d.set_item("curves", curves)?;
        list.append(d)?;
    }
    Ok(list)
}

/// One specimen for [`write_tps`]: (id, image, scale, comment, landmarks (k, 2), curves).
type SpecimenArgs<'py> = (
    Option<String>,
    Option<String>,
    Option<f64>,
    Option<String>,
    PyReadonlyArray2<'py, f64>,
    Vec<PyReadonlyArray2<'py, f64>>,
);

/// Writes `specimens` to the TPS file `path` (replacing it), as the library writes them.
#[pyfunction]
fn write_tps(py: Python<'_>, specimens: Vec<SpecimenArgs<'_>>, path: PathBuf) -> PyResult<()> {
    let specimens = specimens
        .iter()
        .map(|(id, image, scale, comment, landmarks, curves)| {
            Ok(TpsSpecimen {
                landmarks: points_of(landmarks)?,
                curves: curves.iter().map(points_of).collect::<PyResult<_>>()?,
                image: image.clone(),
                id: id.clone(),
                scale: *scale,
                comment: comment.clone(),
                line: 0,
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let text = contourmaps::io::write_tps(&specimens);
    py.detach(|| std::fs::write(&path, text))
        .map_err(|e| py_error(contourmaps::Error::io(&path, e)))
}

#[pyfunction]
fn resample<'py>(
    py: Python<'py>,
    outline: PyReadonlyArray2<'py, f64>,
    points: usize,
) -> PyResult<Bound<'py, PyAny>> {
    AlignOptions::default()
        .with_points(points)
        .validate()
        .map_err(py_error)?;
    let contour = outline_of(&outline, "outline")?;
    let shape = py.detach(|| contourmaps::resample(&contour, points));
    points_array(py, &shape.points)
}

#[pyfunction]
fn curvature<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    smoothing: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    AlignOptions::default()
        .with_smoothing(smoothing)
        .validate()
        .map_err(py_error)?;
    let points = points_of(&points)?;
    if points.len() < 3 {
        return Err(invalid(format!(
            "curvature needs at least 3 points, got {}",
            points.len()
        )));
    }
    if let Some(k) = points
        .iter()
        .position(|p| !(p.x.is_finite() && p.y.is_finite()))
    {
        return Err(invalid(format!("point {k} is not finite")));
    }
    let shape = Shape {
        perimeter: Contour::new(points.clone()).perimeter(),
        points,
    };
    let values = py.detach(|| contourmaps::curvature(&shape, smoothing));
    Ok(values.into_pyarray(py))
}

#[pyfunction]
fn align<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    options: AlignArgs,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let options = options.options()?;
    let (a, b) = (outline_of(&a, "a")?, outline_of(&b, "b")?);
    let pair = compute(py, threads, |_| contourmaps::align(&a, &b, &options))?;
    let d = PyDict::new(py);
    let image = |m: &ContourMap| m.image().iter().map(|&q| q as i32).collect::<Vec<i32>>();
    d.set_item("map_ab", image(&pair.map_ab).into_pyarray(py))?;
    d.set_item("map_ba", image(&pair.map_ba).into_pyarray(py))?;
    d.set_item("cost", pair.cost)?;
    d.set_item("points_a", points_array(py, &pair.points_a)?)?;
    d.set_item("points_b", points_array(py, &pair.points_b)?)?;
    d.set_item("reflected", pair.reflected)?;
    d.set_item("features", pair.features.name())?;
    d.set_item("elastic_cost", pair.elastic_cost)?;
    Ok(d)
}

// ---------------------------------------------------------------------------------------------
// Collections.

/// The shapes of a collection, as read or given: outlines, names, annotations.
#[pyclass(frozen, module = "contourmaps._contourmaps")]
struct Collection {
    inner: contourmaps::Collection,
}

impl Collection {
    fn prepared(&self, points: usize) -> PyResult<Prepared> {
        let options = AlignOptions::default().with_points(points);
        options.validate().map_err(py_error)?;
        Ok(contourmaps::prepare(&self.inner, &options))
    }
}

#[pymethods]
impl Collection {
    #[new]
    fn new(
        outlines: Vec<PyReadonlyArray2<'_, f64>>,
        names: Vec<String>,
        labels: Vec<Labels<'_>>,
        landmarks: Vec<Landmarks>,
    ) -> PyResult<Self> {
        check_names(&names)?;
        let shapes = outlines
            .iter()
            .zip(&names)
            .zip(labels.iter().zip(&landmarks))
            .map(|((outline, name), (labels, landmarks))| {
                let mut shape = InputShape::new(name.clone(), outline_of(outline, name)?);
                shape.labels = labels_of(labels, name)?;
                shape.landmarks = landmarks_of(landmarks, name)?;
                Ok(shape)
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok(Collection {
            inner: contourmaps::Collection::from_shapes(shapes),
        })
    }

    #[staticmethod]
    fn from_folder(
        py: Python<'_>,
        path: PathBuf,
        recursive: bool,
        skip_bad: bool,
        invert: bool,
    ) -> PyResult<Self> {
        let options = LoadOptions::default()
            .with_recursive(recursive)
            .with_skip_bad(skip_bad)
            .with_invert(invert);
        let inner = compute(py, None, |_| contourmaps::load_collection(&path, &options))?;
        Ok(Collection { inner })
    }

    #[getter]
    fn names(&self) -> Vec<String> {
        self.inner.shapes.iter().map(|s| s.name.clone()).collect()
    }

    #[getter]
    fn outlines<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        self.inner
            .shapes
            .iter()
            .map(|s| points_array(py, s.contour.points()))
            .collect()
    }

    #[getter]
    fn classes(&self) -> Vec<Option<String>> {
        self.inner.shapes.iter().map(|s| s.class.clone()).collect()
    }

    #[getter]
    fn labels<'py>(&self, py: Python<'py>) -> PyResult<Vec<Option<Bound<'py, PyAny>>>> {
        self.inner
            .shapes
            .iter()
            .map(|s| {
                s.labels
                    .as_ref()
                    .map(|l| {
                        let points: Vec<Point2<f64>> = l.iter().map(|(p, _)| *p).collect();
                        let names: Vec<String> = l.iter().map(|(_, n)| n.clone()).collect();
                        Ok((points_array(py, &points)?, names)
                            .into_pyobject(py)?
                            .into_any())
                    })
                    .transpose()
            })
            .collect()
    }

    #[getter]
    fn landmarks(&self) -> Vec<Landmarks> {
        self.inner
            .shapes
            .iter()
            .map(|s| {
                s.landmarks
                    .as_ref()
                    .map(|l| l.iter().map(|(name, p)| (name.clone(), p.x, p.y)).collect())
            })
            .collect()
    }

    #[getter]
    fn folder(&self) -> Option<PathBuf> {
        (!self.inner.folder.as_os_str().is_empty()).then(|| self.inner.folder.clone())
    }

    #[getter]
    fn skipped(&self) -> Vec<(String, String)> {
        self.inner
            .skipped
            .iter()
            .map(|(path, error)| (path.display().to_string(), error.clone()))
            .collect()
    }

    fn __len__(&self) -> usize {
        self.inner.shapes.len()
    }

    /// (n, N, 2): every outline resampled as a run resamples it.
    fn resampled<'py>(&self, py: Python<'py>, points: usize) -> PyResult<Bound<'py, PyAny>> {
        let prepared = self.prepared(points)?;
        let flat: Vec<f64> = prepared
            .shapes
            .iter()
            .flat_map(|s| s.shape.points.iter().flat_map(|p| [p.x, p.y]))
            .collect();
        Ok(flat
            .into_pyarray(py)
            .reshape([prepared.shapes.len(), points, 2])?
            .into_any())
    }

    /// (m, 2) int64: the pairs i < j a run with `neighbors=k` aligns.
    fn neighbor_pairs<'py>(
        &self,
        py: Python<'py>,
        k: Option<usize>,
        points: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        RunOptions::default()
            .with_neighbors(k)
            .validate()
            .map_err(py_error)?;
        let prepared = self.prepared(points)?;
        let pairs = py.detach(|| contourmaps::neighbor_pairs(&prepared.shapes, k));
        let flat: Vec<i64> = pairs
            .iter()
            .flat_map(|&(i, j)| [i as i64, j as i64])
            .collect();
        Ok(flat.into_pyarray(py).reshape([pairs.len(), 2])?.into_any())
    }

    fn run(
        &self,
        py: Python<'_>,
        align: AlignArgs,
        neighbors: Option<usize>,
        improve: ImproveArgs,
        morphometrics: (Option<String>, usize),
        threads: Option<usize>,
    ) -> PyResult<RunOutput> {
        let options = RunOptions::default()
            .with_align(align.options()?)
            .with_neighbors(neighbors)
            .with_improve(improve.options()?)
            .with_morphometrics(morphometrics_of(morphometrics));
        options.validate().map_err(py_error)?;
        let result = compute(py, threads, |progress| {
            contourmaps::run(&self.inner, &options, progress)
        })?;
        Ok(RunOutput {
            result,
            skipped: self
                .inner
                .skipped
                .iter()
                .map(|(path, error)| SkippedShape {
                    file: path.display().to_string(),
                    error: error.clone(),
                })
                .collect(),
            input: self.folder(),
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Results.

/// A run's result: everything `contourmaps run` writes, in memory.
#[pyclass(frozen, module = "contourmaps._contourmaps")]
struct RunOutput {
    result: RunResult,
    skipped: Vec<SkippedShape>,
    /// The folder the collection was read from, which an output may not be or hold.
    input: Option<PathBuf>,
}

fn table_columns<'py>(py: Python<'py>, table: &Table) -> PyResult<Bound<'py, PyList>> {
    let columns = PyList::empty(py);
    for (c, name) in table.header.iter().enumerate() {
        let cells = table.rows.iter().map(|row| row[c].as_str());
        let column: Bound<'py, PyAny> = match name.as_str() {
            "source" | "target" | "path" => {
                PyList::new(py, cells.map(str::to_string).collect::<Vec<_>>())?.into_any()
            }
            // true / false, empty outside a sparse graph: a list of bool or None.
            "refined" => PyList::new(
                py,
                cells
                    .map(|cell| match cell {
                        "" => None,
                        text => Some(text == "true"),
                    })
                    .collect::<Vec<_>>(),
            )?
            .into_any(),
            _ => {
                let values = cells
                    .map(|cell| match cell {
                        "" => Ok(f64::NAN),
                        text => text.parse::<f64>().map_err(|_| {
                            PyRuntimeError::new_err(format!(
                                "pairs.csv column {name}: {text:?} is not a number"
                            ))
                        }),
                    })
                    .collect::<PyResult<Vec<f64>>>()?;
                values.into_pyarray(py).into_any()
            }
        };
        columns.append((name.as_str(), column))?;
    }
    Ok(columns)
}

#[pymethods]
impl RunOutput {
    #[getter]
    fn names(&self) -> Vec<String> {
        self.result.names()
    }

    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let shapes = &self.result.shapes;
        let len = shapes.first().map_or(0, |s| s.shape.len());
        let flat: Vec<f64> = shapes
            .iter()
            .flat_map(|s| s.shape.points.iter().flat_map(|p| [p.x, p.y]))
            .collect();
        Ok(flat
            .into_pyarray(py)
            .reshape([shapes.len(), len, 2])?
            .into_any())
    }

    #[getter]
    fn initial<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        maps_array(py, &self.result.initial)
    }

    #[getter]
    fn final_maps<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        maps_array(py, self.result.final_maps())
    }

    /// [(column, values)] of pairs.csv: text columns as lists of str, the others as float64
    /// arrays with NaN for empty cells.
    fn pairs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        table_columns(py, &pairs_table(&self.result))
    }

    /// (header, rows) of iterations.csv, cells as written.
    fn iterations(&self) -> (Vec<String>, Vec<Vec<String>>) {
        let table = iterations_table(&self.result);
        (table.header, table.rows)
    }

    /// summary.json's text, with a write time of 0.
    fn summary(&self) -> PyResult<String> {
        summary_json(&self.result, &self.skipped, 0.0).map_err(py_error)
    }

    /// The morphometric results as a dict: `reference` (the reference shape's name),
    /// `corresponded` (n, R, 2), `indices` (n, R) int64, `reflected` (n,) bool, and the
    /// Procrustes analysis: `aligned` (n, R, 2), `mean` (R, 2), `centroid_sizes` (n,),
    /// `distances` (n,), `mirrored` (n,) bool, `iterations`, `converged`, and `pca`: a dict of
    /// `variance` (k,), `total_variance`, `scores` (n, k), `loadings` (k, 2R).
    fn morphometrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let result = &self.result;
        let done = compute(py, None, |_| result.morphometrics())?;
        let (corresponded, procrustes) = (&done.corresponded, &done.procrustes);
        let d = PyDict::new(py);
        d.set_item("reference", &result.shapes[corresponded.reference].name)?;
        d.set_item(
            "corresponded",
            configurations_array(py, &corresponded.points)?,
        )?;
        let len = corresponded.indices.first().map_or(0, Vec::len);
        let indices: Vec<i64> = corresponded
            .indices
            .iter()
            .flat_map(|row| row.iter().map(|&p| i64::from(p)))
            .collect();
        d.set_item(
            "indices",
            indices
                .into_pyarray(py)
                .reshape([corresponded.indices.len(), len])?,
        )?;
        d.set_item("reflected", corresponded.reflected.clone())?;
        d.set_item("aligned", configurations_array(py, &procrustes.aligned)?)?;
        d.set_item("mean", points_array(py, &procrustes.mean)?)?;
        d.set_item(
            "centroid_sizes",
            procrustes.centroid_sizes.clone().into_pyarray(py),
        )?;
        d.set_item("distances", procrustes.distances.clone().into_pyarray(py))?;
        d.set_item("mirrored", procrustes.mirrored.clone())?;
        d.set_item("iterations", procrustes.iterations)?;
        d.set_item("converged", procrustes.converged)?;
        let pca = &procrustes.pca;
        let components = pca.variance.len();
        let p = PyDict::new(py);
        p.set_item("variance", pca.variance.clone().into_pyarray(py))?;
        p.set_item("total_variance", pca.total_variance)?;
        p.set_item("scores", matrix_array(py, &pca.scores, components)?)?;
        p.set_item("loadings", matrix_array(py, &pca.loadings, 2 * len)?)?;
        d.set_item("pca", p)?;
        Ok(d)
    }

    #[getter]
    fn front_end(&self) -> Option<&'static str> {
        self.result.front_end.as_ref().map(|f| f.features.name())
    }

    fn write(
        &self,
        py: Python<'_>,
        out: PathBuf,
        render: bool,
        transfer: usize,
        pairs: Vec<(String, String)>,
        export_lp: bool,
    ) -> PyResult<()> {
        let render = render.then(|| {
            RenderOptions::default()
                .with_transfer(transfer)
                .with_pairs(pairs)
        });
        let options = OutputOptions::default()
            .with_render(render)
            .with_export_lp(export_lp);
        let inputs: Vec<&Path> = self.input.iter().map(PathBuf::as_path).collect();
        compute(py, None, |progress| {
            let staging = Staging::new(&out, &inputs)?;
            write_run_folder(&self.result, staging, &self.skipped, &options, progress)
        })
    }
}

// ---------------------------------------------------------------------------------------------
// The pieces of a run, for maps from elsewhere and for spreading the pairwise stage.

/// (forward (m, N) int32, backward (m, N) int32, cost (m,) float64) for the pairs (m, 2).
#[pyfunction]
fn align_pairs<'py>(
    py: Python<'py>,
    points: PyReadonlyArray3<'py, f64>,
    pairs: PyReadonlyArray2<'py, i64>,
    options: AlignArgs,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let len = points.shape()[1];
    let options = AlignArgs {
        points: len,
        ..options
    }
    .options()?;
    if options.features == Features::Auto {
        return Err(invalid(
            "invalid features: align_pairs aligns under one front end; for features='auto', \
             align the pairs under each of contourmaps.FRONT_ENDS and pick with \
             contourmaps.choose_front_end",
        ));
    }
    let points = shape_points(&points)?;
    let n = points.len();
    let pair_shape = pairs.shape();
    if pair_shape[1] != 2 {
        return Err(invalid(format!(
            "expected an (m, 2) array of pairs, got shape {}",
            shape_text(pair_shape)
        )));
    }
    let flat = pairs
        .as_slice()
        .map_err(|_| invalid("expected a C-contiguous, aligned array"))?;
    let pairs: Vec<(usize, usize)> = flat
        .chunks_exact(2)
        .map(|p| {
            let index = |v: i64| usize::try_from(v).unwrap_or(usize::MAX);
            (index(p[0]), index(p[1]))
        })
        .collect();
    let names: Vec<String> = (0..n).map(|i| i.to_string()).collect();
    let mut shapes = prepared_shapes(&names, points);
    let matching = compute(py, threads, |progress| {
        with_signal(&mut shapes, &pairs, options.features, options.smoothing);
        contourmaps::match_pairs(&mut shapes, &pairs, &options, progress)
    })?;
    let mut forward = Vec::with_capacity(pairs.len() * len);
    let mut backward = Vec::with_capacity(pairs.len() * len);
    let mut costs = Vec::with_capacity(pairs.len());
    for &(i, j) in &pairs {
        let image = |a, b| {
            matching
                .maps
                .get(a, b)
                .expect("the pair was aligned")
                .image()
        };
        forward.extend(image(i, j).iter().map(|&q| q as i32));
        backward.extend(image(j, i).iter().map(|&q| q as i32));
        costs.push(matching.costs[(i, j)]);
    }
    let m = pairs.len();
    Ok((
        forward.into_pyarray(py).reshape([m, len])?,
        backward.into_pyarray(py).reshape([m, len])?,
        costs.into_pyarray(py),
    )
        .into_pyobject(py)?
        .into_any())
}

/// (chosen, [(front end, mean warp residual)]) from each candidate's maps, as `features='auto'`
/// chooses.
#[pyfunction]
fn choose_front_end(
    py: Python<'_>,
    points: PyReadonlyArray3<'_, f64>,
    candidates: Vec<(String, PyReadonlyArray3<'_, i64>)>,
    pairs: PyReadonlyArray2<'_, i64>,
    smoothing: f64,
    step_penalty: f64,
) -> PyResult<Choice> {
    let pairs = pairs_of(&pairs)?;
    let points = shape_points(&points)?;
    let (n, len) = (points.len(), points[0].len());
    let names: Vec<&str> = candidates.iter().map(|(name, _)| name.as_str()).collect();
    let expected: Vec<&str> = Features::CANDIDATES.map(Features::name).to_vec();
    if names != expected {
        return Err(invalid(format!(
            "candidates must be the maps of {} in that order, got {}",
            expected.join(", "),
            names.join(", ")
        )));
    }
    let maps: Vec<MapCollection> = candidates
        .iter()
        .map(|(_, maps)| maps_of(maps, n, len))
        .collect::<PyResult<_>>()?;
    let names: Vec<String> = (0..n).map(|i| i.to_string()).collect();
    let mut shapes = prepared_shapes(&names, points.clone());
    let (scores, self_ambiguous): (Vec<Candidate>, f64) = py.detach(|| {
        let borrowed: Vec<&[Point2<f64>]> = points.iter().map(Vec::as_slice).collect();
        let scores = Features::CANDIDATES
            .iter()
            .zip(&maps)
            .map(|(&features, maps)| Candidate {
                features,
                residual: mean_warp_residual(&borrowed, maps),
            })
            .collect();
        with_signal(&mut shapes, &pairs, Features::Curvature, smoothing);
        let curvature: Vec<&contourmaps::features::Signal> =
            shapes.iter().map(|s| &s.signal).collect();
        (
            scores,
            self_ambiguous_share(&curvature, &pairs, step_penalty),
        )
    });
    let front_end = FrontEnd {
        features: choose_of(&scores, self_ambiguous),
        candidates: scores,
        self_ambiguous,
        scored_pairs: pairs.len(),
    };
    Ok((
        front_end.features.name(),
        front_end
            .candidates
            .iter()
            .map(|c| (c.features.name(), c.residual))
            .collect(),
        front_end.self_ambiguous,
    ))
}

/// (chosen front end, each candidate's score, the self-ambiguous share).
type Choice = (&'static str, Vec<(&'static str, f64)>, f64);

/// Pairs `(i, j)` from an (m, 2) array; values that are no index become `usize::MAX`, for
/// the library to refuse naming them.
fn pairs_of(pairs: &PyReadonlyArray2<'_, i64>) -> PyResult<Vec<(usize, usize)>> {
    let shape = pairs.shape();
    if shape[1] != 2 {
        return Err(invalid(format!(
            "expected an (m, 2) array of pairs, got shape {}",
            shape_text(shape)
        )));
    }
    let flat = pairs
        .as_slice()
        .map_err(|_| invalid("expected a C-contiguous, aligned array"))?;
    let index = |v: i64| usize::try_from(v).unwrap_or(usize::MAX);
    Ok(flat
        .chunks_exact(2)
        .map(|p| (index(p[0]), index(p[1])))
        .collect())
}

/// Shapes given by points, with their truth from labels and landmarks in the points'
/// coordinates.
fn prepared_from_arrays(
    points: &PyReadonlyArray3<'_, f64>,
    names: &[String],
    labels: &[Labels<'_>],
    landmarks: &[Landmarks],
) -> PyResult<Prepared> {
    check_names(names)?;
    let points = shape_points(points)?;
    if names.len() != points.len() {
        return Err(invalid(format!(
            "{} names for {} shapes",
            names.len(),
            points.len()
        )));
    }
    let mut shapes = prepared_shapes(names, points);
    let mut label_names = Vec::new();
    for (k, shape) in shapes.iter_mut().enumerate() {
        let labelled = labels_of(&labels[k], &shape.name)?;
        let landmarks = landmarks_of(&landmarks[k], &shape.name)?;
        shape.truth = Truth::from_annotations(
            &shape.shape.points,
            labelled.as_deref(),
            landmarks.as_deref(),
            &mut label_names,
        );
    }
    Ok(Prepared {
        shapes,
        label_names,
    })
}

#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn improve(
    py: Python<'_>,
    points: PyReadonlyArray3<'_, f64>,
    maps: PyReadonlyArray3<'_, i64>,
    costs: Option<PyReadonlyArray2<'_, f64>>,
    names: Vec<String>,
    labels: Vec<Labels<'_>>,
    landmarks: Vec<Landmarks>,
    options: ImproveArgs,
    morphometrics: (Option<String>, usize),
    threads: Option<usize>,
) -> PyResult<RunOutput> {
    let options = RunOptions::default()
        .with_improve(options.options()?)
        .with_morphometrics(morphometrics_of(morphometrics));
    options.validate().map_err(py_error)?;
    let prepared = prepared_from_arrays(&points, &names, &labels, &landmarks)?;
    let (n, len) = (prepared.shapes.len(), prepared.shapes[0].shape.len());
    let maps = maps_of(&maps, n, len)?;
    let costs = costs
        .map(|costs| {
            if costs.shape() != [n, n] {
                return Err(invalid(format!(
                    "costs has shape {}, expected ({n}, {n})",
                    shape_text(costs.shape())
                )));
            }
            let values = costs
                .as_slice()
                .map_err(|_| invalid("expected a C-contiguous, aligned array"))?;
            let mut table = PairTable::new(n);
            for (i, j) in maps.pairs() {
                let cost = values[i * n + j];
                if !cost.is_finite() {
                    return Err(invalid(format!(
                        "costs[{i}, {j}] = {cost}, but maps[{i}, {j}] is a map"
                    )));
                }
                table.insert(i, j, cost);
            }
            Ok(table)
        })
        .transpose()?;
    let result = compute(py, threads, |progress| {
        contourmaps::run_on_maps(prepared, maps, costs, &options, progress)
    })?;
    Ok(RunOutput {
        result,
        skipped: Vec::new(),
        input: None,
    })
}

/// (label_error (n, n), landmark_error (n, n)), NaN where not measured.
#[pyfunction]
fn evaluate<'py>(
    py: Python<'py>,
    points: PyReadonlyArray3<'py, f64>,
    maps: PyReadonlyArray3<'py, i64>,
    names: Vec<String>,
    labels: Vec<Labels<'py>>,
    landmarks: Vec<Landmarks>,
) -> PyResult<Bound<'py, PyAny>> {
    let prepared = prepared_from_arrays(&points, &names, &labels, &landmarks)?;
    let (n, len) = (prepared.shapes.len(), prepared.shapes[0].shape.len());
    let maps = maps_of(&maps, n, len)?;
    let truth: Vec<Truth> = prepared.shapes.iter().map(|s| s.truth.clone()).collect();
    let metrics: Vec<contourmaps::Metric> = (0..n)
        .map(|_| contourmaps::Metric::Uniform { len })
        .collect();
    let accuracy = py.detach(|| contourmaps::evaluate(&maps, &truth, &metrics));
    let mut label = vec![f64::NAN; n * n];
    let mut landmark = vec![f64::NAN; n * n];
    for ((i, j), a) in accuracy.iter() {
        label[i * n + j] = a.label.unwrap_or(f64::NAN);
        landmark[i * n + j] = a.landmark.unwrap_or(f64::NAN);
    }
    Ok((
        label.into_pyarray(py).reshape([n, n])?,
        landmark.into_pyarray(py).reshape([n, n])?,
    )
        .into_pyobject(py)?
        .into_any())
}

#[pymodule]
fn _contourmaps(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add_function(wrap_pyfunction!(_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(read, m)?)?;
    m.add_function(wrap_pyfunction!(read_annotations, m)?)?;
    m.add_function(wrap_pyfunction!(read_tps, m)?)?;
    m.add_function(wrap_pyfunction!(write_tps, m)?)?;
    m.add_function(wrap_pyfunction!(resample, m)?)?;
    m.add_function(wrap_pyfunction!(curvature, m)?)?;
    m.add_function(wrap_pyfunction!(align, m)?)?;
    m.add_function(wrap_pyfunction!(align_pairs, m)?)?;
    m.add_function(wrap_pyfunction!(choose_front_end, m)?)?;
    m.add_function(wrap_pyfunction!(improve, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_class::<Collection>()?;
    m.add_class::<RunOutput>()?;
    Ok(())
}
