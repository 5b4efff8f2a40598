//! The SVG reader's budgets: each bounds one way a small file could ask for far more time or
//! memory than its size, and is checked before the work it bounds is done.
//!
//! | budget | what it measures | checked | default |
//! |---|---|---|---|
//! | [`MAX_TEXT_COPY`] | bytes the XML parser copies while expanding entity references and joining text pieces | on the text, before parsing | 64 MiB |
//! | [`MAX_ATTRIBUTES`] | attributes of one element (the XML parser compares each with all before it) | on the text, before parsing | 1,024 |
//! | [`super::SvgOptions::max_svgz_size`] | bytes a `.svgz` decompresses to | while decompressing | 64 MiB |
//! | [`super::SvgOptions::max_segments`] | path segments with every `<use>` copy and marker expanded, then line segments after flattening | on the parsed XML, before usvg; then while flattening | 2,000,000 |
//! | [`super::SvgOptions::max_segments`] × 4 | pieces the polygon unions cut edges into ([`Work::before_union`]) | before each union | 8,000,000 |
//! | [`super::SvgOptions::max_crossings`] | crossings of polygon edges handed to the polygon unions | before each union | 250,000 |
//! | [`super::tree::MAX_DASHES`] | dashes of all dashed strokes together (past it, strokes are drawn solid) | after usvg | 10,000 |

use std::collections::HashMap;

use usvg::roxmltree::{Document, Node, NodeId};

use super::crossings::count_crossings;
use super::geometry::Xy;
use super::tree::numbers;

/// The most bytes the XML parser may copy while expanding entity references and joining the
/// pieces of a text node.
///
/// # Budget
///
/// roxmltree joins a text node's pieces (plain text, CDATA sections, the text of entity
/// references) by copying what it has so far for every new piece, so a text of many pieces
/// costs the square of its length: a 22 KB file with a 10,000-character entity referenced
/// 4,000 times took 132 s. The reader counts, before parsing, an upper bound on what the
/// parser would copy (every piece after the first of a text node copies the node so far;
/// every entity reference copies its expansion, and twice the node so far for each reference
/// it makes) plus the expansion of references in attribute values, and refuses the file past
/// this. A drawing's own text is one piece and copies nothing; a style sheet in a CDATA
/// section copies about twice its size.
pub(super) const MAX_TEXT_COPY: u64 = 64 << 20;

/// The most attributes one element may have.
///
/// # Budget
///
/// roxmltree checks every attribute against all earlier attributes of its element for
/// duplicates, so one element's k attributes cost k² / 2 comparisons; real elements have a
/// few dozen.
pub(super) const MAX_ATTRIBUTES: usize = 1024;

/// Refuses text whose parsing would copy more than [`MAX_TEXT_COPY`] bytes or that has an
/// element with more than [`MAX_ATTRIBUTES`] attributes (see their docs).
pub(super) fn check_text(text: &str) -> Result<(), String> {
    let bytes = text.as_bytes();
    let entities = Entities::declared(text);
    let mut copied: u64 = 0;
    // The length of the text node being built, while the last thing parsed was text.
    let mut run: Option<u64> = None;
    let mut k = 0;
    let over = |copied: u64| copied > MAX_TEXT_COPY;
    let refuse = || {
        format!(
            "the SVG's entity references and text pieces would make the XML parser copy more \
             than {} MiB (the reader's text budget); expand the entities or join the text",
            MAX_TEXT_COPY >> 20
        )
    };
    while k < bytes.len() {
        if bytes[k] != b'<' {
            let end = find(bytes, k, b"<").unwrap_or(bytes.len());
            let (length, cost) = entities.text_cost(&text[k..end], run.unwrap_or(0));
            copied = copied.saturating_add(cost);
            let before = run.unwrap_or(0);
            if run.is_some() && cost == 0 {
                // A plain piece appended to the node so far.
                copied = copied.saturating_add(before + length);
            }
            run = Some(before.saturating_add(length));
            k = end;
        } else if bytes[k..].starts_with(b"<![CDATA[") {
            let end = find(bytes, k + 9, b"]]>").unwrap_or(bytes.len());
            let length = (end - (k + 9)) as u64;
            if let Some(before) = run {
                copied = copied.saturating_add(before + length);
            }
            run = Some(run.unwrap_or(0).saturating_add(length));
            k = (end + 3).min(bytes.len());
        } else if bytes[k..].starts_with(b"<!--") {
            k = find(bytes, k + 4, b"-->").map_or(bytes.len(), |e| e + 3);
            run = None;
        } else if bytes[k..].starts_with(b"<?") {
            k = find(bytes, k + 2, b"?>").map_or(bytes.len(), |e| e + 2);
            run = None;
        } else if bytes[k..].starts_with(b"<!") {
            k = declaration_end(bytes, k + 2);
            run = None;
        } else {
            // A start or end tag: count its attributes and what their references expand to.
            let mut j = k + 1;
            let mut attributes = 0usize;
            while j < bytes.len() && bytes[j] != b'>' {
                if let quote @ (b'"' | b'\'') = bytes[j] {
                    let end = bytes[j + 1..]
                        .iter()
                        .position(|&b| b == quote)
                        .map_or(bytes.len(), |p| j + 1 + p);
                    attributes += 1;
                    copied = copied.saturating_add(entities.attribute_cost(&text[j + 1..end]));
                    j = end + 1;
                } else {
                    j += 1;
                }
            }
            if attributes > MAX_ATTRIBUTES {
                return Err(format!(
                    "an element of the SVG has {attributes} attributes, more than the \
                     {MAX_ATTRIBUTES} the reader accepts"
                ));
            }
            k = j + 1;
            run = None;
        }
        if over(copied) {
            return Err(refuse());
        }
    }
    Ok(())
}

/// The first index at or after `from` where `pattern` starts.
fn find(bytes: &[u8], from: usize, pattern: &[u8]) -> Option<usize> {
    bytes
        .get(from..)?
        .windows(pattern.len())
        .position(|w| w == pattern)
        .map(|p| from + p)
}

/// Just past the `>` that ends the declaration whose body starts at `from` (quoted strings,
/// comments and a bracketed internal subset skipped).
fn declaration_end(bytes: &[u8], from: usize) -> usize {
    let mut j = from;
    let mut brackets = 0usize;
    while j < bytes.len() {
        match bytes[j] {
            quote @ (b'"' | b'\'') => {
                j = bytes[j + 1..]
                    .iter()
                    .position(|&b| b == quote)
                    .map_or(bytes.len(), |p| j + 2 + p);
                continue;
            }
            b'<' if bytes[j..].starts_with(b"<!--") => {
                j = find(bytes, j + 4, b"-->").map_or(bytes.len(), |e| e + 3);
                continue;
            }
            b'[' => brackets += 1,
            b']' => brackets = brackets.saturating_sub(1),
            b'>' if brackets == 0 => return j + 1,
            _ => {}
        }
        j += 1;
    }
    bytes.len()
}

/// The general entities declared in a document's internal subset, with what their
/// references expand to.
struct Entities<'a> {
    /// Name → (expanded length in bytes, references made while expanding it).
    expansions: HashMap<&'a str, (u64, u64)>,
}

/// roxmltree's limit on nested entity references; deeper ones are its error to report.
const MAX_ENTITY_DEPTH: usize = 10;

impl<'a> Entities<'a> {
    fn declared(text: &'a str) -> Entities<'a> {
        let mut values: HashMap<&'a str, &'a str> = HashMap::new();
        if let Some(start) = text.find("<!DOCTYPE") {
            let bytes = text.as_bytes();
            let end = declaration_end(bytes, start + 2);
            let mut j = start;
            while let Some(at) = find(&bytes[..end], j, b"<!ENTITY") {
                j = at + 8;
                let rest = text[j..end].trim_start();
                if rest.starts_with('%') {
                    continue;
                }
                let name_len = rest
                    .find(|c: char| c.is_whitespace() || c == '"' || c == '\'')
                    .unwrap_or(rest.len());
                let name = &rest[..name_len];
                let after = rest[name_len..].trim_start();
                let Some(quote) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
                    continue;
                };
                let Some(len) = after[1..].find(quote) else {
                    continue;
                };
                // The first declaration of a name is the one that counts.
                values.entry(name).or_insert(&after[1..1 + len]);
            }
        }
        let mut expansions = HashMap::new();
        let names: Vec<&str> = values.keys().copied().collect();
        for name in names {
            expand(name, &values, &mut expansions, 0);
        }
        Entities { expansions }
    }

    /// What references in an attribute value expand to, in bytes.
    fn attribute_cost(&self, value: &str) -> u64 {
        references(value)
            .filter_map(|r| self.expansions.get(r))
            .fold(0u64, |sum, (length, _)| sum.saturating_add(*length))
    }

    /// A text piece's length after expansion, and an upper bound on the bytes the parser
    /// copies for its references when the node so far has `before` bytes (0 without any).
    fn text_cost(&self, piece: &str, before: u64) -> (u64, u64) {
        let mut length = piece.len() as u64;
        let mut cost = 0u64;
        let mut referenced = false;
        for name in references(piece) {
            let Some(&(expanded, nested)) = self.expansions.get(name) else {
                continue;
            };
            referenced = true;
            length = length.saturating_add(expanded);
            let node = before.saturating_add(length);
            cost = cost.saturating_add(
                nested
                    .saturating_add(1)
                    .saturating_mul(2)
                    .saturating_mul(node),
            );
        }
        if referenced {
            cost = cost.saturating_add(before.saturating_add(length));
        }
        (length, cost)
    }
}

/// Expanded length and reference count of entity `name`, memoised in `out`.
fn expand<'a>(
    name: &'a str,
    values: &HashMap<&'a str, &'a str>,
    out: &mut HashMap<&'a str, (u64, u64)>,
    depth: usize,
) -> (u64, u64) {
    if let Some(&known) = out.get(name) {
        return known;
    }
    let Some(value) = values.get(name) else {
        return (0, 0);
    };
    if depth > MAX_ENTITY_DEPTH {
        return (0, 0);
    }
    let mut length = value.len() as u64;
    let mut count = 0u64;
    for inner in references(value) {
        let (l, c) = expand(inner, values, out, depth + 1);
        length = length.saturating_add(l);
        count = count.saturating_add(c).saturating_add(1);
    }
    out.insert(name, (length, count));
    (length, count)
}

/// The names of the general entity references (`&name;`) in `text`, leaving out character
/// references and the five predefined entities, which the parser handles as characters.
fn references(text: &str) -> impl Iterator<Item = &str> + '_ {
    text.split('&').skip(1).filter_map(|rest| {
        let name = &rest[..rest.find(';')?];
        let predefined = matches!(name, "lt" | "gt" | "amp" | "apos" | "quot");
        let valid = !name.is_empty()
            && !name.starts_with('#')
            && !name.contains(|c: char| c.is_whitespace() || c == '<');
        (valid && !predefined).then_some(name)
    })
}

/// Refuses a parsed document whose path segments, with every `<use>` (or other `href`)
/// copy, clip path and mask reference and marker expanded, would be more than `limit`,
/// before usvg makes those copies.
///
/// # Budget
///
/// The count is an upper bound usvg cannot exceed: a path counts one segment per number in
/// its data (and one per close), a polyline or polygon one per point, a basic shape eight; an
/// element counts what its children count, and each reference counts what it refers to
/// again. When the document has markers and anything could refer to one (an attribute or a
/// style sheet naming `marker`), every path is taken to carry the largest marker at every
/// vertex. A 9 KB file of five nested groups of ten `<use>` of a 1,000-segment path
/// (10⁸ segments) otherwise took minutes and 7 GB.
pub(super) fn check_segments(document: &Document, limit: u64) -> Result<(), String> {
    let weights = Weights::new(document);
    let markers: Vec<Node> = document
        .descendants()
        .filter(|n| n.has_tag_name("marker"))
        .collect();
    let referred = document.descendants().any(|n| {
        n.attributes()
            .any(|a| a.name().starts_with("marker") || a.value().contains("marker"))
            || (n.has_tag_name("style") && n.text().is_some_and(|t| t.contains("marker")))
    });
    let marker = if markers.is_empty() || !referred {
        0
    } else {
        let plain = weights.compute(document, 0);
        markers
            .iter()
            .map(|m| plain[m.id().get_usize()])
            .max()
            .unwrap_or(0)
    };
    let total = weights.compute(document, marker)[document.root_element().id().get_usize()];
    if total > limit {
        return Err(format!(
            "the SVG's paths, with every <use> copy and marker expanded, would have more than \
             {limit} segments (the reader's segment budget, `max_segments`); simplify it"
        ));
    }
    Ok(())
}

/// The elements by `id`, to follow references.
struct Weights<'a> {
    ids: HashMap<&'a str, NodeId>,
    nodes: usize,
}

impl<'a> Weights<'a> {
    fn new(document: &'a Document<'_>) -> Self {
        let mut ids = HashMap::new();
        let mut nodes = 0;
        for node in document.descendants() {
            nodes = nodes.max(node.id().get_usize() + 1);
            if let Some(id) = node.attribute("id") {
                ids.entry(id).or_insert(node.id());
            }
        }
        Weights { ids, nodes }
    }

    /// The elements `node` draws again: its element children and what it refers to.
    fn dependencies<'input>(
        &self,
        document: &'a Document<'input>,
        node: Node<'a, 'input>,
    ) -> Vec<NodeId> {
        let mut out: Vec<NodeId> = node
            .children()
            .filter(Node::is_element)
            .map(|c| c.id())
            .collect();
        for attribute in node.attributes() {
            let target = match attribute.name() {
                "href" => attribute.value().trim().strip_prefix('#'),
                "clip-path" | "mask" => attribute
                    .value()
                    .trim()
                    .strip_prefix("url(")
                    .and_then(|v| v.trim().strip_prefix('#'))
                    .and_then(|v| v.split(')').next())
                    .map(str::trim),
                _ => None,
            };
            if let Some(&id) = target.and_then(|t| self.ids.get(t)) {
                if document.get_node(id).is_some() {
                    out.push(id);
                }
            }
        }
        out
    }

    /// Every element's count (see [`check_segments`]), by node index, with `marker` segments
    /// per vertex of every path.
    fn compute(&self, document: &'a Document<'_>, marker: u64) -> Vec<u64> {
        const NEW: u8 = 0;
        const OPEN: u8 = 1;
        const DONE: u8 = 2;
        let mut weight = vec![0u64; self.nodes];
        let mut state = vec![NEW; self.nodes];
        let mut stack = vec![(document.root_element().id(), false)];
        while let Some((id, expanded)) = stack.pop() {
            let Some(node) = document.get_node(id) else {
                continue;
            };
            let k = id.get_usize();
            let dependencies = self.dependencies(document, node);
            if expanded {
                let own = own_segments(node);
                let mut total = own;
                if own > 0 && marker > 0 {
                    total = total.saturating_add((own + 2).saturating_mul(marker));
                }
                for d in dependencies {
                    // An element still open is an ancestor: a cycle, which usvg refuses.
                    if state[d.get_usize()] == DONE {
                        total = total.saturating_add(weight[d.get_usize()]);
                    }
                }
                weight[k] = total;
                state[k] = DONE;
                continue;
            }
            if state[k] != NEW {
                continue;
            }
            state[k] = OPEN;
            stack.push((id, true));
            for d in dependencies {
                if state[d.get_usize()] == NEW {
                    stack.push((d, false));
                }
            }
        }
        weight
    }
}

/// The segments an element's own geometry has at most (see [`check_segments`]).
fn own_segments(node: Node) -> u64 {
    let count = |name: &str| {
        node.attribute(name)
            .map_or(0, |v| numbers(v).count() as u64)
    };
    match node.tag_name().name() {
        "path" => {
            let closes = node.attribute("d").map_or(0, |d| {
                d.bytes().filter(|b| matches!(b, b'z' | b'Z')).count()
            });
            count("d") + closes as u64
        }
        "polyline" | "polygon" => count("points") / 2 + 1,
        "rect" | "circle" | "ellipse" | "line" => 8,
        _ => 0,
    }
}

/// What the reader has spent of [`super::SvgOptions::max_segments`] and
/// [`super::SvgOptions::max_crossings`] on one file.
pub(super) struct Work {
    segments: u64,
    max_segments: u64,
    pieces: u64,
    crossings: u64,
    max_crossings: u64,
}

/// Unions of more edges than this cut each edge at the columns of a grid (i_overlay 9's
/// fragment solver, `MIN_FRAGMENT_COUNT`).
const GRID_UNION: usize = 32_000;

/// The unions of one file may handle this many times [`super::SvgOptions::max_segments`]
/// pieces of edges in all (every segment enters two or three unions: its path's, a clip's,
/// the drawing's).
const UNION_SHARE: u64 = 4;

impl Work {
    pub(super) fn new(max_segments: u64, max_crossings: u64) -> Work {
        Work {
            segments: 0,
            max_segments,
            pieces: 0,
            crossings: 0,
            max_crossings,
        }
    }

    /// Counts a flattened ring of `len` segments.
    pub(super) fn flattened(&mut self, len: usize) -> Result<(), String> {
        self.segments = self.segments.saturating_add(len as u64);
        if self.segments > self.max_segments {
            return Err(format!(
                "the SVG flattens into more than {} line segments (the reader's segment \
                 budget, `max_segments`); simplify it",
                self.max_segments
            ));
        }
        Ok(())
    }

    /// Counts the work of a union of the polygons `rings`: the pieces it cuts their edges
    /// into, and their crossings.
    ///
    /// # Budget
    ///
    /// Past [`GRID_UNION`] edges the union cuts every edge where it crosses one of about √n
    /// columns spread over the drawing's width, so n long edges (40,000 stripes the width of
    /// the drawing: 160,000 edges) make n·√n pieces (1.6 GB and 4 s). The pieces of all
    /// unions of a file together are limited to [`UNION_SHARE`] × `max_segments`; the
    /// crossings, to `max_crossings`.
    pub(super) fn before_union(&mut self, rings: &[&[Xy]]) -> Result<(), String> {
        self.pieces = self.pieces.saturating_add(pieces(rings));
        let limit = self.max_segments.saturating_mul(UNION_SHARE);
        if self.pieces > limit {
            return Err(format!(
                "the SVG's long edges would be cut into more than {limit} pieces by the \
                 polygon union ({UNION_SHARE} times the reader's segment budget, \
                 `max_segments`); simplify it"
            ));
        }
        let left = self.max_crossings.saturating_sub(self.crossings);
        let found = count_crossings(rings.iter().copied(), left);
        self.crossings = self.crossings.saturating_add(found);
        if self.crossings > self.max_crossings {
            return Err(format!(
                "the SVG's outlines cross each other or themselves more than {} times (the \
                 reader's crossing budget, `max_crossings`); simplify it",
                self.max_crossings
            ));
        }
        Ok(())
    }
}

/// The pieces a union of `rings` cuts their edges into (see [`Work::before_union`]): each
/// edge once, and past [`GRID_UNION`] edges once more for each of the 2^⌊⌊log₂ n⌋ / 2⌋
/// columns across the rings' width that it spans.
fn pieces(rings: &[&[Xy]]) -> u64 {
    let edges: usize = rings.iter().map(|r| r.len()).sum();
    if edges <= GRID_UNION {
        return edges as u64;
    }
    let (lo, hi) = rings
        .iter()
        .flat_map(|r| r.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p[0]), hi.max(p[0]))
        });
    let width = hi - lo;
    if !(width > 0.0 && width.is_finite()) {
        return edges as u64;
    }
    let columns = f64::from(1u32 << (edges.ilog2() / 2));
    let spans: f64 = rings
        .iter()
        .flat_map(|r| (0..r.len()).map(move |k| (r[k][0] - r[(k + 1) % r.len()][0]).abs()))
        .map(|dx| (dx / width * columns).floor())
        .sum();
    (edges as u64).saturating_add(spans as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_edges_count_the_columns_they_span() {
        let square: Vec<Xy> = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(pieces(&[&square]), 4);
        // 10,000 stripes: 40,000 edges, 2^7 columns; each stripe's two long edges span them.
        let stripes: Vec<Vec<Xy>> = (0..10_000)
            .map(|k| {
                let y = k as f64;
                vec![[0.0, y], [100.0, y], [100.0, y + 0.5], [0.0, y + 0.5]]
            })
            .collect();
        let rings: Vec<&[Xy]> = stripes.iter().map(Vec::as_slice).collect();
        assert_eq!(pieces(&rings), 40_000 + 20_000 * 128);
        let mut work = Work::new(100_000, 1000);
        assert!(work
            .before_union(&rings)
            .unwrap_err()
            .contains("400000 pieces"));
    }

    #[test]
    fn plain_text_and_a_style_sheet_copy_little() {
        let plain = format!("<svg><desc>{}</desc></svg>", "x".repeat(100_000));
        assert!(check_text(&plain).is_ok());
        let entities = Entities::declared(&plain);
        assert_eq!(entities.text_cost("abc", 0), (3, 0));
        let sheet = format!(
            "<svg><style>\n<![CDATA[{}]]>\n</style></svg>",
            "a{}".repeat(1 << 20)
        );
        assert!(check_text(&sheet).is_ok());
    }

    #[test]
    fn entity_expansion_is_measured() {
        let doc = "<!DOCTYPE svg [<!ENTITY a 'xyz'><!ENTITY b '&a;&a;-'><!ENTITY % p 'no'>\
                   <!ENTITY a 'ignored, declared twice'>]><svg/>";
        let e = Entities::declared(doc);
        assert_eq!(e.expansions["a"], (3, 0));
        // "&a;&a;-" is 7 bytes, plus 3 for each reference.
        assert_eq!(e.expansions["b"], (13, 2));
        assert!(!e.expansions.contains_key("p"));
        assert_eq!(e.attribute_cost("&b;&lt;&#65;&unknown;"), 13);
        // Text "1&a;2": 5 bytes + 3, copying twice the node for the reference, then once.
        assert_eq!(e.text_cost("1&a;2", 0), (8, 2 * 8 + 8));
    }

    #[test]
    fn hostile_text_is_refused() {
        let many = format!(
            "<!DOCTYPE svg [<!ENTITY e \"{}\">]><svg><desc>{}</desc></svg>",
            "x".repeat(10_000),
            "&e;".repeat(4_000)
        );
        assert!(check_text(&many).unwrap_err().contains("64 MiB"));
        let pieces = format!(
            "<svg><desc>{}</desc></svg>",
            "ab<![CDATA[]]>".repeat(20_000)
        );
        assert!(check_text(&pieces).is_err());
        let wide = format!(
            "<svg {}/>",
            (0..2000)
                .map(|k| format!("a{k}=''"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        assert!(check_text(&wide).unwrap_err().contains("2000 attributes"));
    }
}
