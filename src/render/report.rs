//! `report.html`: one self-contained page (images inlined as base64 PNG data, a few lines of
//! inline script, no external reference of any kind) with the run's numbers and pictures.

use super::outline::thumbnail;
use super::palette;
use super::svg::escape;
use crate::eval::{Accuracy, Stats};
use crate::pipeline::RunResult;
use crate::PairTable;
use base64::Engine;
use std::fmt::Write;

/// A picture the report inlines: where it was written, a caption, and its PNG bytes.
#[derive(Debug, Clone)]
pub struct Picture {
    /// The path written, relative to the output folder (`plots/usage.png`).
    pub path: String,
    /// The caption under it.
    pub caption: String,
    /// The PNG file.
    pub png: Vec<u8>,
}

fn data_uri(png: &[u8]) -> String {
    format!(
        "data:image/png;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(png)
    )
}

fn number(value: f64) -> String {
    if !value.is_finite() {
        return value.to_string();
    }
    if value.abs() >= 1000.0 {
        format!("{value:.1}")
    } else {
        format!("{value:.4}")
    }
}

fn optional(value: Option<f64>) -> String {
    value.map(number).unwrap_or_default()
}

const STYLE: &str = "body{font-family:'DejaVu Sans',Verdana,Arial,sans-serif;margin:2em auto;max-width:1100px;color:#222;padding:0 1em}\
h1{font-size:1.6em}h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ddd}\
table{border-collapse:collapse;font-size:.9em}td,th{border:1px solid #ddd;padding:3px 8px;text-align:right}\
th{background:#f4f4f4;position:sticky;top:0}td:first-child,th:first-child,td.t{text-align:left}\
table.sortable th{cursor:pointer;user-select:none}table.sortable th:hover{background:#e8e8e8}\
.grid{display:flex;flex-wrap:wrap;gap:8px}.grid figure{margin:0;text-align:center;font-size:.8em}\
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #eee}figcaption{color:#555;font-size:.9em}\
.scroll{max-height:600px;overflow:auto}\
.swatch{display:inline-block;width:.9em;height:.9em;margin:0 .3em 0 .8em;vertical-align:-.1em}";

/// Sorts a table by the clicked column: numbers numerically, text alphabetically, empty cells
/// last; a second click reverses.
const SORT_SCRIPT: &str = r#"document.querySelectorAll('table.sortable').forEach(function (table) {
  table.querySelectorAll('th').forEach(function (th, col) {
    th.addEventListener('click', function () {
      var body = table.tBodies[0], rows = Array.prototype.slice.call(body.rows);
      var up = th.getAttribute('data-dir') !== 'up';
      table.querySelectorAll('th').forEach(function (h) { h.removeAttribute('data-dir'); });
      th.setAttribute('data-dir', up ? 'up' : 'down');
      var key = function (row) { return row.cells[col].textContent.trim(); };
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (x === '' || y === '') { return (x === '') - (y === ''); }
        var nx = Number(x), ny = Number(y);
        var c = (!isNaN(nx) && !isNaN(ny)) ? nx - ny : x.localeCompare(y);
        return up ? c : -c;
      });
      rows.forEach(function (row) { body.appendChild(row); });
    });
  });
});"#;

fn stats(accuracy: &PairTable<Accuracy>, pick: fn(&Accuracy) -> Option<f64>) -> Option<Stats> {
    Stats::of(&accuracy.values().filter_map(pick).collect::<Vec<_>>())
}

fn summary(result: &RunResult, html: &mut String) {
    let improvement = &result.improvement;
    let first = &result.accuracy[0];
    let last = result.final_accuracy();
    let points = result.shapes.first().map_or(0, |s| s.shape.len());
    html.push_str(
        "<table><thead><tr><th></th><th>initial</th><th>final</th></tr></thead><tbody>\n",
    );
    let mut row = |name: &str, initial: String, last: String| {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{initial}</td><td>{last}</td></tr>",
            escape(name)
        );
    };
    row(
        "consistency (mean C_γ over triangles)",
        number(improvement.iterations[0].consistency),
        number(
            improvement
                .iterations
                .last()
                .map_or(0.0, |it| it.consistency),
        ),
    );
    for (name, pick) in [
        (
            "label error",
            (|a: &Accuracy| a.label) as fn(&Accuracy) -> Option<f64>,
        ),
        ("landmark error", |a: &Accuracy| a.landmark),
    ] {
        if let (Some(a), Some(b)) = (stats(first, pick), stats(last, pick)) {
            row(&format!("{name}, mean"), number(a.mean), number(b.mean));
            row(
                &format!("{name}, median"),
                number(a.median),
                number(b.median),
            );
            row(
                &format!("{name}, share of maps below 0.05"),
                number(a.below_0_05),
                number(b.below_0_05),
            );
        }
    }
    html.push_str("</tbody></table>\n<p></p><table><tbody>\n");
    // Timings stay in summary.json: the page is byte-for-byte repeatable.
    for (name, value) in [
        ("shapes", result.shapes.len().to_string()),
        ("points per shape", points.to_string()),
        (
            "iterations",
            improvement.iterations.len().saturating_sub(1).to_string(),
        ),
        ("LP solves", improvement.iterations.len().to_string()),
        ("stop reason", improvement.stop.as_str().to_string()),
        (
            "LP solver",
            result.options.improve.lp.solver.name().to_string(),
        ),
        ("method", result.options.improve.method.name().to_string()),
    ] {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{}</td></tr>",
            escape(name),
            escape(&value)
        );
    }
    html.push_str("</tbody></table>\n");
}

fn thumbnails(result: &RunResult, html: &mut String) {
    let mut used: Vec<u32> = result
        .shapes
        .iter()
        .filter_map(|s| s.truth.labels.as_ref())
        .flatten()
        .copied()
        .collect();
    used.sort_unstable();
    used.dedup();
    if !used.is_empty() {
        html.push_str("<p>Part labels:");
        for l in used {
            let name = result
                .label_names
                .get(l as usize)
                .map_or_else(|| format!("label {l}"), |n| escape(n));
            let _ = write!(
                html,
                " <span class=\"swatch\" style=\"background:{}\"></span>{name}",
                palette::category(l as usize).to_css()
            );
        }
        html.push_str("</p>\n");
    }
    html.push_str("<div class=\"grid\">\n");
    for shape in &result.shapes {
        let colors: Option<Vec<_>> = shape.truth.labels.as_ref().map(|labels| {
            labels
                .iter()
                .map(|&l| palette::category(l as usize))
                .collect()
        });
        let png = thumbnail(&shape.shape.points, colors.as_deref(), 120).to_png();
        let _ = writeln!(
            html,
            "<figure><img src=\"{}\" width=\"120\" height=\"120\" alt=\"{name}\"><figcaption>{name}</figcaption></figure>",
            data_uri(&png),
            name = escape(&shape.name)
        );
    }
    html.push_str("</div>\n");
}

fn pictures(pictures: &[Picture], html: &mut String) {
    for picture in pictures {
        let _ = writeln!(
            html,
            "<figure id=\"{path}\"><img src=\"{}\" alt=\"{path}\"><figcaption>{} <code>{path}</code></figcaption></figure>",
            data_uri(&picture.png),
            escape(&picture.caption),
            path = escape(&picture.path)
        );
    }
}

fn iteration_table(result: &RunResult, html: &mut String) {
    html.push_str(
        "<table><thead><tr><th>iteration</th><th>LP objective</th><th>LP constraints</th>\
         <th>consistency</th><th>maps changed</th><th>mean label error</th>\
         <th>mean landmark error</th></tr></thead><tbody>\n",
    );
    for (k, it) in result.improvement.iterations.iter().enumerate() {
        let mean = |pick: fn(&Accuracy) -> Option<f64>| {
            result
                .accuracy
                .get(k)
                .and_then(|accuracy| stats(accuracy, pick))
                .map(|s| s.mean)
        };
        let _ = writeln!(
            html,
            "<tr><td>{k}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            number(it.lp.objective),
            it.lp.constraints,
            number(it.consistency),
            it.maps_changed,
            optional(mean(|a| a.label)),
            optional(mean(|a| a.landmark)),
        );
    }
    html.push_str("</tbody></table>\n");
}

fn pairs_table(result: &RunResult, html: &mut String) {
    let names: Vec<&str> = result.shapes.iter().map(|s| s.name.as_str()).collect();
    let improvement = &result.improvement;
    let first = &result.accuracy[0];
    let last = result.accuracy.last().unwrap_or(first);
    let paths = improvement.graph_paths();
    let lp = &improvement.iterations[0].lp;
    html.push_str(
        "<p>Click a column header to sort.</p><div class=\"scroll\"><table class=\"sortable\"><thead><tr>\
         <th>source</th><th>target</th><th>dtw cost</th><th>lp cost</th><th>path</th>\
         <th>label error initial</th><th>label error final</th>\
         <th>landmark error initial</th><th>landmark error final</th></tr></thead><tbody>\n",
    );
    for (i, j) in improvement.maps.pairs() {
        let path: Vec<String> = paths[(i, j)].iter().map(|&v| escape(names[v])).collect();
        let (a, b) = (
            first.get(i, j).copied().unwrap_or_default(),
            last.get(i, j).copied().unwrap_or_default(),
        );
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td class=\"t\">{}</td><td>{}</td><td>{}</td><td class=\"t\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(names[i]),
            escape(names[j]),
            result
                .alignment_costs
                .as_ref()
                .map_or(String::new(), |c| number(c[(i, j)])),
            number(lp.cost(i, j)),
            path.join("&gt;<wbr>"),
            optional(a.label),
            optional(b.label),
            optional(a.landmark),
            optional(b.landmark),
        );
    }
    html.push_str("</tbody></table></div>\n");
}

/// "N shapes to check", and a table of them with their reasons (`shapes.csv`'s flagged rows).
fn shapes_to_check(result: &RunResult, html: &mut String) {
    let flagged: Vec<(usize, &crate::ShapeTrust)> = result
        .trust
        .shapes
        .iter()
        .enumerate()
        .filter(|(_, t)| t.flagged())
        .collect();
    let noun = if flagged.len() == 1 {
        "shape"
    } else {
        "shapes"
    };
    let _ = writeln!(html, "<h2>{} {noun} to check</h2>", flagged.len());
    if flagged.is_empty() {
        html.push_str(
            "<p>No ambiguous shape had its maps overturned by the optimization, no shape is \
             unlike the rest, and the final maps agree with their two-step routes \
             (<code>shapes.csv</code>'s <code>ambiguity</code> says which shapes have second \
             solutions).</p>\n",
        );
        return;
    }
    html.push_str(
        "<p>Cycle consistency cannot see these: their maps may be consistent and still wrong \
         (<code>shapes.csv</code> has every shape's row).</p>\n<table><thead><tr><th>shape</th>\
         <th>ambiguity</th><th>group</th><th>disagreement</th><th>reason</th></tr></thead>\
         <tbody>\n",
    );
    for (i, t) in flagged {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&result.shapes[i].name),
            number(t.ambiguity),
            t.group,
            number(t.disagreement),
            escape(&t.reason)
        );
    }
    html.push_str("</tbody></table>\n");
}

/// The report page: summary, the shapes to check, collection, plots, transfers, iteration and
/// pair tables.
pub fn report_html(result: &RunResult, plots: &[Picture], transfers: &[Picture]) -> String {
    let mut html = String::with_capacity(1 << 20);
    html.push_str(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>contourmaps report</title>\n<style>",
    );
    html.push_str(STYLE);
    html.push_str("</style></head><body>\n<h1>contourmaps report</h1>\n");
    let _ = writeln!(
        html,
        "<p>Dense maps between {} outlines, improved by the consistency optimization of Nguyen \
         et al. (SGP 2011).</p>",
        result.shapes.len()
    );
    html.push_str("<h2>Summary</h2>\n");
    summary(result, &mut html);
    shapes_to_check(result, &mut html);
    html.push_str("<h2>Collection</h2>\n");
    let small = result.shapes.len() <= super::figures::MAX_PICTURE_SHAPES;
    if small {
        thumbnails(result, &mut html);
    } else {
        let _ = writeln!(
            html,
            "<p>{} shapes: past {} the thumbnails, the matrices and the pair table are left \
             out (see shapes.csv, pairs.csv, usage.csv).</p>",
            result.shapes.len(),
            super::figures::MAX_PICTURE_SHAPES
        );
    }
    html.push_str("<h2>Plots</h2>\n");
    pictures(plots, &mut html);
    if !transfers.is_empty() {
        html.push_str(
            "<h2>Label transfer</h2>\n<p>Each target point q takes the colour of the source \
             point that the map from the target to the source sends it to, so the share of \
             wrongly coloured target points is that map's label error. Rings mark where the map \
             from the source sends each source landmark; dashed lines join them to the true \
             landmarks.</p>\n",
        );
        pictures(transfers, &mut html);
    }
    html.push_str("<h2>Iterations</h2>\n");
    iteration_table(result, &mut html);
    if small {
        html.push_str("<h2>Pairs</h2>\n");
        pairs_table(result, &mut html);
    }
    html.push_str("<script>\n");
    html.push_str(SORT_SCRIPT);
    html.push_str("\n</script>\n</body></html>\n");
    html
}
