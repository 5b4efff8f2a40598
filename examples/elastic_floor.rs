//! Where the right maps' error lies on collections whose truth is a correspondence of every
//! point (the warped MPEG-7 outlines and glyphs of `make_warped`, the font morphs of
//! `make_font_morphs`): how far the DTW and the elastically refined maps are from the
//! *floor*, the exact correspondence rounded to the point grid, and whether the error is the
//! kind that the collection or a smooth warp of the plane could remove (docs/elastic.md,
//! "How far from the truth").
//!
//! ```text
//! cargo run --release --example elastic_floor -- [--points 256] [--slide] [--final] [--profile] COLLECTION...
//! ```
//!
//! A collection qualifies when every shape's `NAME.labels.csv` lists its outline's vertices
//! in the generator's base order, the same count for every shape (vertex k of one shape is
//! vertex k of every other); others are skipped. Each resampled point is placed on that
//! polyline (nearest point, a fractional vertex parameter), its counterpart is the point of
//! the same parameter on the other shape, and its exact image the fractional point index
//! there. The maps, each pair's both ways (front end and refinement the pipeline's defaults):
//!
//! - `dtw`: the DTW maps;
//! - `elastic`: the same refined by `refine_pairs` (`--refine elastic`);
//! - `elastic, consensus`: each refined map m_ij replaced, point by point, by the median of
//!   itself and every composition m_kj ∘ m_ik (offsets from m_ij, in points): what agreement
//!   within the collection could still move;
//! - `truth, rounded`: the exact images rounded to the nearest point (the floor);
//! - with `--slide`, `elastic, slid` and `truth, slid`: the images moved by a smooth periodic
//!   field (constant and 8 harmonics) chosen by Levenberg–Marquardt to minimise the residual
//!   of the best polynomial warp of degree 5 from the source's points to their images:
//!   whether a smooth warp of the plane, the warped families' own model, tells the truth;
//! - with `--final`, `elastic, final` and `elastic, final, consensus`: Algorithm 1 (defaults)
//!   on the refined maps, and its final maps through the same consensus.
//!
//! Prints, over the right maps (landmark error < 0.05) of every collection, their share, the
//! landmark error's mean and median, and the *dense* error (the mean over every point of the
//! distance from its image to its exact one, a fraction of the perimeter). `--profile`
//! prints the signed offsets (points) of the first pair's DTW and refined maps along the
//! source.

use contourmaps::{
    evaluate, improve, load_collection, match_pairs, neighbor_pairs, prepare, refine_pairs,
    AlignOptions, ContourMap, ElasticOptions, ImproveOptions, LoadOptions, MapCollection, Metric,
    NoProgress, PairTable, Truth,
};
use nalgebra::{DMatrix, DVector, Point2, Vector2};
use std::path::{Path, PathBuf};

/// Degree of the polynomial warp of `--slide`.
const SLIDE_DEGREE: usize = 5;
/// Harmonics of the sliding field of `--slide`.
const SLIDE_HARMONICS: usize = 8;

#[path = "common/stats.rs"]
mod stats;
use stats::{mean, median};

/// The point of the closed polygon `poly` nearest to `q`, as a fractional vertex index.
fn project(poly: &[Point2<f64>], q: Point2<f64>) -> f64 {
    let n = poly.len();
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..n {
        let (p0, p1) = (poly[k], poly[(k + 1) % n]);
        let d = p1 - p0;
        let t = ((q - p0).dot(&d) / d.norm_squared().max(1e-300)).clamp(0.0, 1.0);
        let dist = (p0 + d * t - q).norm_squared();
        if dist < best.0 {
            best = (dist, k as f64 + t);
        }
    }
    best.1
}

/// The point at fractional vertex index `t` of the closed polygon `poly`.
fn at(poly: &[Point2<f64>], t: f64) -> Point2<f64> {
    let n = poly.len();
    let t = t.rem_euclid(n as f64);
    let k = t.floor() as usize % n;
    poly[k] + (poly[(k + 1) % n] - poly[k]) * (t - t.floor())
}

/// The signed offset b − a on a circle of `m` points, in (−m/2, m/2].
fn offset(a: f64, b: f64, m: f64) -> f64 {
    let d = (b - a).rem_euclid(m);
    if d > m / 2.0 {
        d - m
    } else {
        d
    }
}

fn round_map(images: &[f64], m: usize) -> ContourMap {
    ContourMap::new(
        images
            .iter()
            .map(|&u| (u.round().rem_euclid(m as f64) as usize % m) as u32)
            .collect(),
    )
}

/// The vertices of `NAME.labels.csv`, in the file's order.
fn read_base(path: &Path) -> Option<Vec<Point2<f64>>> {
    let text = std::fs::read_to_string(path).ok()?;
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut v = l.split(',').map(|x| x.trim().parse::<f64>().ok());
            Some(Point2::new(v.next()??, v.next()??))
        })
        .collect()
}

fn outline_vertices(path: &Path) -> Option<usize> {
    let text = std::fs::read_to_string(path).ok()?;
    Some(
        text.lines()
            .skip(1)
            .filter(|l| !l.trim().is_empty())
            .count(),
    )
}

/// The points centred and scaled to a root-mean-square radius of 1.
fn normalise(p: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let n = p.len() as f64;
    let c = p.iter().fold(Vector2::zeros(), |s, q| s + q.coords) / n;
    let r = (p.iter().map(|q| (q.coords - c).norm_squared()).sum::<f64>() / n).sqrt();
    p.iter().map(|q| Point2::from((q.coords - c) / r)).collect()
}

/// An orthonormal basis of the values of the polynomials of total degree ≤ `degree` at `p`.
fn warp_basis(p: &[Point2<f64>], degree: usize) -> DMatrix<f64> {
    let exponents: Vec<(i32, i32)> = (0..=degree as i32)
        .flat_map(|d| (0..=d).map(move |j| (d - j, j)))
        .collect();
    let design = DMatrix::from_fn(p.len(), exponents.len(), |r, c| {
        p[r].x.powi(exponents[c].0) * p[r].y.powi(exponents[c].1)
    });
    let svd = design.svd(true, false);
    let largest = svd.singular_values.max();
    let kept: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&k| svd.singular_values[k] > 1e-10 * largest)
        .collect();
    svd.u.expect("asked for").select_columns(&kept)
}

/// `images` (fractional indices of `b`) moved by the smooth periodic field that minimises the
/// residual of the best polynomial warp from `a` to the moved images (Levenberg–Marquardt).
fn slide(a: &[Point2<f64>], b: &[Point2<f64>], images: &[f64]) -> Vec<f64> {
    let (n, m) = (a.len(), b.len());
    let nb = normalise(b);
    let u = warp_basis(&normalise(a), SLIDE_DEGREE);
    let project_out = |y: &DMatrix<f64>| y - &u * (u.transpose() * y);
    let k = 2 * SLIDE_HARMONICS + 1;
    let phi = DMatrix::from_fn(n, k, |i, c| {
        let t = i as f64 / n as f64 * std::f64::consts::TAU;
        let h = c.div_ceil(2) as f64;
        match c {
            0 => 1.0,
            c if c % 2 == 1 => (h * t).cos(),
            _ => (h * t).sin(),
        }
    });
    let moved = |c: &DVector<f64>| -> Vec<f64> {
        let s = &phi * c;
        images.iter().zip(s.iter()).map(|(&x, &d)| x + d).collect()
    };
    let residual =
        |img: &[f64]| project_out(&DMatrix::from_fn(n, 2, |r, col| at(&nb, img[r])[col]));
    let mut c = DVector::zeros(k);
    let mut img = moved(&c);
    let mut r = residual(&img);
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    for _ in 0..30 {
        let tangents: Vec<Vector2<f64>> = img
            .iter()
            .map(|&v| {
                let f = v.rem_euclid(m as f64).floor() as usize % m;
                nb[(f + 1) % m] - nb[f]
            })
            .collect();
        let mut jacobian = DMatrix::zeros(2 * n, k);
        for col in 0..k {
            let p = project_out(&DMatrix::from_fn(n, 2, |i, d| {
                tangents[i][d] * phi[(i, col)]
            }));
            for i in 0..n {
                jacobian[(2 * i, col)] = p[(i, 0)];
                jacobian[(2 * i + 1, col)] = p[(i, 1)];
            }
        }
        let rv = DVector::from_fn(2 * n, |e, _| r[(e / 2, e % 2)]);
        let jtj = jacobian.transpose() * &jacobian;
        let jtr = jacobian.transpose() * rv;
        let scale = jtj.trace() / k as f64;
        let mut improved = false;
        for _ in 0..8 {
            let mut h = jtj.clone();
            for d in 0..k {
                h[(d, d)] += lambda * scale;
            }
            let Some(step) = h.cholesky().map(|ch| ch.solve(&(-&jtr))) else {
                lambda *= 10.0;
                continue;
            };
            let c2 = &c + step;
            let img2 = moved(&c2);
            let r2 = residual(&img2);
            let cost2 = r2.norm_squared();
            if cost2 < cost {
                (c, img, r, cost) = (c2, img2, r2, cost2);
                lambda = (lambda * 0.3).max(1e-9);
                improved = true;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    img
}

/// Each map replaced point by point by the median offset of itself and every composition
/// through a third shape.
fn consensus(maps: &MapCollection, lens: &[usize]) -> MapCollection {
    let mut out = maps.clone();
    for (i, j) in maps.pairs() {
        let direct = maps.get(i, j).expect("listed");
        let m = lens[j] as f64;
        let images: Vec<f64> = (0..direct.len())
            .map(|p| {
                let d0 = direct.image()[p] as f64;
                let mut offsets = vec![0.0];
                for k in (0..lens.len()).filter(|&k| k != i && k != j) {
                    if let (Some(ik), Some(kj)) = (maps.get(i, k), maps.get(k, j)) {
                        let q = kj.image()[ik.image()[p] as usize] as f64;
                        offsets.push(offset(d0, q, m));
                    }
                }
                d0 + median(&offsets)
            })
            .collect();
        out.insert(i, j, round_map(&images, lens[j]))
            .expect("same sizes");
    }
    out
}

fn main() {
    let mut points = 256;
    let mut with_slide = false;
    let mut with_final = false;
    let mut profile = false;
    let mut folders = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--points" => {
                points = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--points N")
            }
            "--slide" => with_slide = true,
            "--final" => with_final = true,
            "--profile" => profile = true,
            _ => folders.push(PathBuf::from(a)),
        }
    }
    assert!(
        !folders.is_empty(),
        "usage: elastic_floor [--points N] [--slide] [--final] [--profile] COLLECTION..."
    );
    let mut names = vec!["dtw", "elastic", "elastic, consensus", "truth, rounded"];
    if with_slide {
        names.extend(["elastic, slid", "truth, slid"]);
    }
    if with_final {
        names.extend(["elastic, final", "elastic, final, consensus"]);
    }
    let mut right: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut dense: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut total = vec![0usize; names.len()];
    let options = AlignOptions::default().with_points(points);
    let mut used = 0;
    for folder in &folders {
        let collection = load_collection(folder, &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{}: {e}", folder.display()));
        let mut prepared = prepare(&collection, &options);
        let shapes = &prepared.shapes;
        let bases: Option<Vec<Vec<Point2<f64>>>> = shapes
            .iter()
            .map(|s| {
                let base = read_base(&folder.join(format!("{}.labels.csv", s.name)))?;
                let count = outline_vertices(&folder.join(format!("{}.csv", s.name)))?;
                (base.len() == count && count >= 3).then_some(base)
            })
            .collect();
        let Some(bases) = bases.filter(|b| b.iter().all(|p| p.len() == b[0].len())) else {
            eprintln!("{}: no per-vertex truth, skipped", folder.display());
            continue;
        };
        used += 1;
        let pairs = neighbor_pairs(shapes, None);
        let matching = match_pairs(&mut prepared.shapes, &pairs, &options, &NoProgress)
            .expect("the pairs align");
        let shapes = &prepared.shapes;
        let truth: Vec<Truth> = shapes.iter().map(|s| s.truth.clone()).collect();
        let lens: Vec<usize> = shapes.iter().map(|s| s.shape.len()).collect();
        let metrics: Vec<Metric> = lens.iter().map(|&len| Metric::Uniform { len }).collect();
        let pts: Vec<&[Point2<f64>]> = shapes.iter().map(|s| s.shape.points.as_slice()).collect();
        let dtw = matching.maps.clone();
        let elastic = refine_pairs(&pts, &dtw, &ElasticOptions::default(), &NoProgress).maps;
        // Exact images: each point's base parameter carried to the other shape.
        let params: Vec<Vec<f64>> = (0..shapes.len())
            .map(|i| pts[i].iter().map(|&q| project(&bases[i], q)).collect())
            .collect();
        let mut exact: PairTable<Vec<f64>> = PairTable::new(shapes.len());
        for (i, j) in dtw.pairs() {
            let images = params[i]
                .iter()
                .map(|&t| project(pts[j], at(&bases[j], t)))
                .collect();
            exact.insert(i, j, images);
        }
        let from_images = |f: &dyn Fn(usize, usize) -> Vec<f64>| {
            let mut out = dtw.clone();
            for (i, j) in dtw.pairs() {
                out.insert(i, j, round_map(&f(i, j), lens[j]))
                    .expect("same sizes");
            }
            out
        };
        let exact_of = |i: usize, j: usize| exact.get(i, j).expect("every pair").clone();
        let mut sets = vec![
            dtw.clone(),
            elastic.clone(),
            consensus(&elastic, &lens),
            from_images(&exact_of),
        ];
        if with_slide {
            let image_of = |maps: &MapCollection, i: usize, j: usize| -> Vec<f64> {
                let map = maps.get(i, j).expect("every pair");
                map.image().iter().map(|&q| q as f64).collect()
            };
            sets.push(from_images(&|i, j| {
                slide(pts[i], pts[j], &image_of(&elastic, i, j))
            }));
            sets.push(from_images(&|i, j| slide(pts[i], pts[j], &exact_of(i, j))));
        }
        if with_final {
            let last = improve(
                &elastic,
                &metrics,
                None,
                &ImproveOptions::default(),
                &NoProgress,
            )
            .expect("Algorithm 1 runs")
            .maps;
            let polished = consensus(&last, &lens);
            sets.extend([last, polished]);
        }
        if profile {
            if let Some(images) = exact.get(0, 1) {
                println!("point,exact,dtw_offset,elastic_offset");
                for (p, &u) in images.iter().enumerate() {
                    let at = |maps: &MapCollection| {
                        offset(u, maps.get(0, 1).unwrap().image()[p] as f64, lens[1] as f64)
                    };
                    println!("{p},{u:.2},{:.2},{:.2}", at(&dtw), at(&elastic));
                }
            }
        }
        for (k, maps) in sets.iter().enumerate() {
            let accuracy = evaluate(maps, &truth, &metrics);
            for ((i, j), a) in accuracy.iter() {
                let Some(error) = a.landmark else { continue };
                total[k] += 1;
                if error >= 0.05 {
                    continue;
                }
                right[k].push(error);
                let images = exact.get(i, j).expect("every pair");
                let map = maps.get(i, j).expect("every pair");
                let m = lens[j] as f64;
                let d = images
                    .iter()
                    .zip(map.image())
                    .map(|(&u, &q)| offset(u, q as f64, m).abs())
                    .sum::<f64>()
                    / (images.len() as f64 * m);
                dense[k].push(d);
            }
        }
        eprintln!("{} done", folder.display());
    }
    println!(
        "{used} collections, {} maps, {points} points",
        total.first().copied().unwrap_or(0)
    );
    println!();
    println!("| maps | right maps, share | landmark error, mean | median | dense error, mean | mean / floor's |");
    println!("|---|---|---|---|---|---|");
    let floor = mean(&right[3]);
    for (k, name) in names.iter().enumerate() {
        println!(
            "| {name} | {:.1}% | {:.4} | {:.4} | {:.4} | {:.1} |",
            100.0 * right[k].len() as f64 / total[k].max(1) as f64,
            mean(&right[k]),
            median(&right[k]),
            mean(&dense[k]),
            mean(&right[k]) / floor,
        );
    }
}
