//! The morphometric files of a run: `corresponded/` (the shapes in the reference's point order,
//! their Procrustes fit, mean and PCA), `semilandmarks.tps`, and `transferred/` (labels and
//! landmarks carried to the shapes without them).

use super::{csv_bytes, opt, Staging};
use crate::io::{write_tps, TpsSpecimen};
use crate::morphometrics::{semilandmarks, Reference};
use crate::pipeline::RunResult;
use crate::{Error, Result};
use nalgebra::Point2;

/// NumPy `.npy` (format 1.0) of a little-endian float64 array of the given shape, C order.
fn npy_f64(shape: &[usize], values: impl Iterator<Item = f64>) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let tuple = if dims.len() == 1 {
        format!("{},", dims[0])
    } else {
        dims.join(", ")
    };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({tuple}), }}");
    // Magic (6) + version (2) + header length (2) + header + '\n' is a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for v in values {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    bytes
}

/// `STEM.csv` (`shape,point,x,y`) and `STEM.npy` (n × N × 2 float64) of per-shape point lists
/// in shape order.
fn write_configurations(
    result: &RunResult,
    configurations: &[Vec<Point2<f64>>],
    stem: &str,
    staging: &Staging,
) -> Result<()> {
    let rows = result
        .shapes
        .iter()
        .zip(configurations)
        .flat_map(|(shape, points)| {
            points.iter().enumerate().map(move |(p, q)| {
                vec![
                    shape.name.clone(),
                    p.to_string(),
                    q.x.to_string(),
                    q.y.to_string(),
                ]
            })
        });
    staging.write(
        &format!("{stem}.csv"),
        &csv_bytes(&["shape", "point", "x", "y"], rows)?,
    )?;
    let len = configurations.first().map_or(0, Vec::len);
    let values = configurations
        .iter()
        .flat_map(|c| c.iter().flat_map(|p| [p.x, p.y]));
    staging.write(
        &format!("{stem}.npy"),
        &npy_f64(&[configurations.len(), len, 2], values),
    )
}

/// `corresponded/corresponded.csv` and `.npy`: every shape's points in the reference's point
/// order, in the shapes' own coordinates.
pub(super) fn write_corresponded(result: &RunResult, staging: &Staging) -> Result<()> {
    let corresponded = result.corresponded()?;
    write_configurations(
        result,
        &corresponded.points,
        "corresponded/corresponded",
        staging,
    )
}

/// `corresponded/aligned.csv` and `.npy`: the Procrustes coordinates (centred, unit centroid
/// size, rotated onto the mean).
pub(super) fn write_aligned(result: &RunResult, staging: &Staging) -> Result<()> {
    let procrustes = result.procrustes()?;
    write_configurations(result, &procrustes.aligned, "corresponded/aligned", staging)
}

/// `corresponded/mean.csv`: the mean shape, `point,x,y`.
pub(super) fn write_mean(result: &RunResult, staging: &Staging) -> Result<()> {
    let mean = &result.procrustes()?.mean;
    let rows = mean
        .iter()
        .enumerate()
        .map(|(p, q)| vec![p.to_string(), q.x.to_string(), q.y.to_string()]);
    staging.write(
        "corresponded/mean.csv",
        &csv_bytes(&["point", "x", "y"], rows)?,
    )
}

/// `corresponded/pca.csv`: `kind,shape,PC1,…,PCk` with a `variance` row, a `share` row (of the
/// total variance) and one `score` row per shape.
pub(super) fn write_pca(result: &RunResult, staging: &Staging) -> Result<()> {
    let pca = &result.procrustes()?.pca;
    let components: Vec<String> = (1..=pca.variance.len()).map(|k| format!("PC{k}")).collect();
    let mut header = vec!["kind", "shape"];
    header.extend(components.iter().map(String::as_str));
    let share = |v: &f64| {
        if pca.total_variance > 0.0 {
            v / pca.total_variance
        } else {
            0.0
        }
    };
    let mut rows = vec![
        ["variance".to_string(), String::new()]
            .into_iter()
            .chain(pca.variance.iter().map(f64::to_string))
            .collect::<Vec<_>>(),
        ["share".to_string(), String::new()]
            .into_iter()
            .chain(pca.variance.iter().map(|v| share(v).to_string()))
            .collect(),
    ];
    for (shape, scores) in result.shapes.iter().zip(&pca.scores) {
        rows.push(
            ["score".to_string(), shape.name.clone()]
                .into_iter()
                .chain(scores.iter().map(f64::to_string))
                .collect(),
        );
    }
    staging.write("corresponded/pca.csv", &csv_bytes(&header, rows)?)
}

/// `corresponded/procrustes.csv` (per shape: `shape,centroid_size,procrustes_distance,
/// reflected,medoid_score`) and `corresponded/summary.json` (the reference, how it was chosen,
/// the fit's iterations and tolerance, the PCA's total variance).
pub(super) fn write_procrustes(result: &RunResult, staging: &Staging) -> Result<()> {
    let morphometrics = result.morphometrics()?;
    let (corresponded, fit) = (&morphometrics.corresponded, &morphometrics.procrustes);
    let scores = match &corresponded.chosen_by {
        Reference::Medoid { scores, .. } => Some(scores),
        Reference::Given => None,
    };
    let rows = result.shapes.iter().enumerate().map(|(j, shape)| {
        vec![
            shape.name.clone(),
            fit.centroid_sizes[j].to_string(),
            fit.distances[j].to_string(),
            corresponded.reflected[j].to_string(),
            opt(scores.and_then(|s| s[j])),
        ]
    });
    let header = [
        "shape",
        "centroid_size",
        "procrustes_distance",
        "reflected",
        "medoid_score",
    ];
    staging.write("corresponded/procrustes.csv", &csv_bytes(&header, rows)?)?;
    let (judges, candidates) = match &corresponded.chosen_by {
        Reference::Medoid { judges, scores } => (judges.len(), scores.iter().flatten().count()),
        Reference::Given => (0, 0),
    };
    let summary = serde_json::json!({
        "reference": result.shapes[corresponded.reference].name,
        "reference_chosen_by": match corresponded.chosen_by {
            Reference::Given => "reference option",
            Reference::Medoid { .. } => "medoid",
        },
        "medoid_judges": judges,
        "medoid_candidates": candidates,
        "points": fit.mean.len(),
        "gpa_iterations": fit.iterations,
        "gpa_converged": fit.converged,
        "gpa_tolerance": crate::morphometrics::GPA_TOLERANCE,
        "pca_components": fit.pca.variance.len(),
        "pca_total_variance": fit.pca.total_variance,
    });
    let json = serde_json::to_vec_pretty(&summary)
        .map_err(|e| Error::InvalidMaps(format!("cannot format summary: {e}")))?;
    staging.write("corresponded/summary.json", &json)
}

/// `semilandmarks.tps`: per shape (in name order, `ID=` its name, `IMAGE=` its file), the
/// anchors of [`crate::AlignOptions::anchors`] in the order given, then the
/// [`crate::MorphometricsOptions::tps_points`] semilandmarks of [`semilandmarks`], evenly
/// spaced along the reference from half a step past its first anchor, each carried to the
/// shape by its final map from the reference. An anchor a shape lacks is carried the same way
/// from the reference (or, when the reference lacks it too, from the first shape that carries
/// it). Coordinates as [`crate::io::tps_shapes`] reads them back: y negated.
pub(super) fn write_semilandmarks(result: &RunResult, staging: &Staging) -> Result<()> {
    let corresponded = result.corresponded()?;
    let r = corresponded.reference;
    let anchors = &result.options.align.anchors;
    let reference = &result.shapes[r];
    let start = anchors
        .iter()
        .find_map(|a| reference.truth.landmarks.get(a))
        .map_or(0, |&p| p as usize);
    let semis = semilandmarks(
        reference.shape.len(),
        result.options.morphometrics.tps_points,
        start,
    );
    let tps_point = |p: &Point2<f64>| Point2::new(p.x, -p.y);
    let specimens = result
        .shapes
        .iter()
        .enumerate()
        .map(|(j, shape)| {
            let mut landmarks = Vec::with_capacity(anchors.len() + semis.len());
            for name in anchors {
                let point = match shape.truth.landmarks.get(name) {
                    Some(&own) => own,
                    None => {
                        let carrier = std::iter::once(r)
                            .chain(0..result.shapes.len())
                            .find(|&s| result.shapes[s].truth.landmarks.contains_key(name))
                            .expect("an anchor some shape carries");
                        let at = result.shapes[carrier].truth.landmarks[name];
                        result.final_map(carrier, j)?.apply(at)
                    }
                };
                landmarks.push(tps_point(&shape.shape.points[point as usize]));
            }
            for &p in &semis {
                landmarks.push(tps_point(&corresponded.points[j][p]));
            }
            let source = shape.source.display().to_string();
            Ok(TpsSpecimen {
                landmarks,
                image: (!source.is_empty()).then_some(source),
                id: Some(shape.name.clone()),
                ..TpsSpecimen::default()
            })
        })
        .collect::<Result<Vec<_>>>()?;
    staging.write("semilandmarks.tps", write_tps(&specimens).as_bytes())
}

/// `transferred/labels.csv` (`shape,point,x,y,label,votes`) for the shapes without labels,
/// when some shapes have them; `votes` counts the labelled shapes that agree.
pub(super) fn write_transferred_labels(result: &RunResult, staging: &Staging) -> Result<()> {
    let transferred = result.transferred_labels()?;
    if transferred.is_empty() {
        return Ok(());
    }
    let rows = transferred.iter().flat_map(|t| {
        let shape = &result.shapes[t.shape];
        t.labels
            .iter()
            .zip(&t.votes)
            .enumerate()
            .map(move |(q, (&label, &votes))| {
                let p = shape.shape.points[q];
                vec![
                    shape.name.clone(),
                    q.to_string(),
                    p.x.to_string(),
                    p.y.to_string(),
                    result
                        .label_names
                        .get(label as usize)
                        .cloned()
                        .unwrap_or_else(|| label.to_string()),
                    votes.to_string(),
                ]
            })
    });
    let header = ["shape", "point", "x", "y", "label", "votes"];
    staging.write("transferred/labels.csv", &csv_bytes(&header, rows)?)
}

/// `transferred/landmarks.csv` (`shape,name,x,y,spread`) for every landmark a shape lacks and
/// others carry; `spread` is the sources' mean distance from the median (a fraction of the
/// perimeter).
pub(super) fn write_transferred_landmarks(result: &RunResult, staging: &Staging) -> Result<()> {
    let transferred = result.transferred_landmarks()?;
    if transferred.is_empty() {
        return Ok(());
    }
    let rows = transferred.iter().map(|t| {
        let shape = &result.shapes[t.shape];
        let p = shape.shape.points[t.point as usize];
        vec![
            shape.name.clone(),
            t.name.clone(),
            p.x.to_string(),
            p.y.to_string(),
            t.spread.to_string(),
        ]
    });
    let header = ["shape", "name", "x", "y", "spread"];
    staging.write("transferred/landmarks.csv", &csv_bytes(&header, rows)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_header_is_padded_and_values_follow() {
        let bytes = npy_f64(&[1, 2, 2], [1.0, 2.0, 3.0, 4.5].into_iter());
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
        assert!(
            header.starts_with("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 2, 2), }")
        );
        assert_eq!((10 + header_len) % 64, 0);
        let last = f64::from_le_bytes(bytes[bytes.len() - 8..].try_into().unwrap());
        assert_eq!(last, 4.5);
        assert_eq!(bytes.len(), 10 + header_len + 32);
    }
}
