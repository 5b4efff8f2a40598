//! Exchanging points and maps with other tools: the contract's `points/NAME.csv`, maps as
//! `source,target,point,image` CSV, and NumPy `.npy` arrays.

use crate::{ContourMap, Error, MapCollection, Result};
use nalgebra::Point2;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// Reads a `points/` folder: one `NAME.csv` with header `x,y` per shape, sorted by name.
///
/// The folder is read like a collection folder ([`crate::io::load_collection`]): hidden
/// files and annotations (`NAME.labels.csv`, `NAME.landmarks.csv`, by their double suffix)
/// are not shapes, so points can carry their annotations beside them (as a collection
/// folder does); other files are ignored.
///
/// # Errors
/// [`Error::Io`] when the folder or a file cannot be read, [`Error::Input`] for a malformed
/// row or a `.csv` whose name is not UTF-8, [`Error::DuplicateName`] for `a.csv` beside
/// `a.CSV`, and [`Error::TooFewShapes`] below three shapes.
pub fn read_points_folder(folder: &Path) -> Result<Vec<(String, Vec<Point2<f64>>)>> {
    let mut files: BTreeMap<String, std::path::PathBuf> = BTreeMap::new();
    for entry in std::fs::read_dir(folder).map_err(|e| Error::io(folder, e))? {
        let path = entry.map_err(|e| Error::io(folder, e))?.path();
        if !path.is_file() {
            continue;
        }
        let Some(name) = crate::io::points_file_name(&path)? else {
            continue;
        };
        if let Some(first) = files.get(&name) {
            let (first, second) = if *first < path {
                (first.clone(), path)
            } else {
                (path, first.clone())
            };
            return Err(Error::DuplicateName {
                name,
                first,
                second,
            });
        }
        files.insert(name, path);
    }
    let shapes = files
        .into_iter()
        .map(|(name, path)| Ok((name, read_points(&path)?)))
        .collect::<Result<Vec<_>>>()?;
    if shapes.len() < 3 {
        return Err(Error::TooFewShapes {
            folder: folder.to_path_buf(),
            found: shapes.len(),
            unread_subfolders: 0,
        });
    }
    Ok(shapes)
}

fn read_points(path: &Path) -> Result<Vec<Point2<f64>>> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| csv_error(path, e))?;
    let mut points = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(|e| csv_error(path, e))?;
        let line = k + 2;
        let coordinate = |i: usize| -> Result<f64> {
            record
                .get(i)
                .and_then(|f| f.trim().parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| Error::input_at(path, line, "expected two finite numbers x,y"))
        };
        points.push(Point2::new(coordinate(0)?, coordinate(1)?));
    }
    if points.len() < 3 {
        return Err(Error::input(path, "fewer than 3 points"));
    }
    Ok(points)
}

fn csv_error(path: &Path, e: csv::Error) -> Error {
    let line = e.position().map(|p| p.line() as usize);
    match line {
        Some(line) => Error::input_at(path, line, e.to_string()),
        None => Error::input(path, e.to_string()),
    }
}

/// [`write_maps_csv`] into memory.
#[cfg(test)]
pub fn maps_csv(maps: &MapCollection, names: &[String]) -> Vec<u8> {
    let mut bytes = Vec::new();
    write_maps_csv(maps, names, &mut bytes).expect("writing to memory does not fail");
    bytes
}

/// Writes `source,target,point,image` rows for every map to `out`, ordered by source, target
/// and point, streamed (a maps file of a large collection is gigabytes).
///
/// A shape name with a comma, a quote or a line break is quoted as the csv crate quotes it
/// (and [`read_maps`] reads it back); other names are written as they are. Each name is
/// encoded once and the rows are formatted by hand, 64 maps at a time in parallel and
/// written in order, so the bytes are the same on any number of threads and the same as
/// the csv crate's record by record (which took about 2.5 times as long).
///
/// # Errors
/// Those of `out`.
pub fn write_maps_csv(
    maps: &MapCollection,
    names: &[String],
    out: &mut dyn Write,
) -> std::io::Result<()> {
    use rayon::prelude::*;
    out.write_all(b"source,target,point,image\n")?;
    let fields: Vec<Vec<u8>> = names.iter().map(|name| csv_field(name)).collect();
    let entries: Vec<_> = maps.table().iter().collect();
    // Enough chunks in flight to keep every thread busy, few enough to hold little text.
    let batch = MAPS_PER_CHUNK * 4 * rayon::current_num_threads().max(1);
    for entries in entries.chunks(batch) {
        let texts: Vec<Vec<u8>> = entries
            .par_chunks(MAPS_PER_CHUNK)
            .map(|chunk| {
                let mut text = Vec::new();
                for &((i, j), map) in chunk {
                    let mut prefix = fields[i].clone();
                    prefix.push(b',');
                    prefix.extend_from_slice(&fields[j]);
                    prefix.push(b',');
                    for (p, &q) in map.image().iter().enumerate() {
                        text.extend_from_slice(&prefix);
                        push_decimal(&mut text, p as u32);
                        text.push(b',');
                        push_decimal(&mut text, q);
                        text.push(b'\n');
                    }
                }
                text
            })
            .collect();
        for text in texts {
            out.write_all(&text)?;
        }
    }
    out.flush()
}

/// How many maps [`write_maps_csv`] formats as one piece of work.
const MAPS_PER_CHUNK: usize = 64;

/// A name as one CSV field, quoted by the csv crate's rule where it must be.
fn csv_field(name: &str) -> Vec<u8> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    // A one-field record of an empty name would be written as `""`; as a field among
    // others it is empty.
    if !name.is_empty() {
        writer
            .write_record([name])
            .expect("writing to memory does not fail");
    }
    let mut bytes = writer
        .into_inner()
        .expect("writing to memory does not fail");
    if bytes.last() == Some(&b'\n') {
        bytes.pop();
    }
    bytes
}

/// Appends the decimal digits of `v`.
fn push_decimal(text: &mut Vec<u8>, mut v: u32) {
    let mut digits = [0u8; 10];
    let mut k = digits.len();
    loop {
        k -= 1;
        digits[k] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    text.extend_from_slice(&digits[k..]);
}

/// The `.npy` (format 1.0) header of a little-endian int32 array of `shape`, padded so the
/// data starts at a multiple of 64 bytes.
fn npy_header(shape: &[usize]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let dims = if dims.len() == 1 {
        format!("{},", dims[0])
    } else {
        dims.join(", ")
    };
    let mut header = format!("{{'descr': '<i4', 'fortran_order': False, 'shape': ({dims}), }}");
    // Magic (6) + version (2) + header length (2) + header + '\n' is a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = Vec::with_capacity(10 + header.len());
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    bytes
}

/// [`write_maps_npy`] into memory; `None` when there is no such array.
#[cfg(test)]
pub fn maps_npy(maps: &MapCollection) -> Option<Vec<u8>> {
    let mut bytes = Vec::new();
    write_maps_npy(maps, &mut bytes)
        .expect("writing to memory does not fail")
        .then_some(bytes)
}

/// Writes the NumPy `.npy` (format 1.0) of an `n × n × N` int32 array to `out`, `[source,
/// target, point] = image`, the identity on the diagonal, streamed; false (and nothing
/// written) when shapes differ in point count or a map is missing.
///
/// # Errors
/// Those of `out`.
pub fn write_maps_npy(maps: &MapCollection, out: &mut dyn Write) -> std::io::Result<bool> {
    let n = maps.shape_count();
    let Some(&len) = maps.sizes().first() else {
        return Ok(false);
    };
    if maps.sizes().iter().any(|&s| s != len) || !maps.is_complete() {
        return Ok(false);
    }
    out.write_all(&npy_header(&[n, n, len]))?;
    let identity: Vec<u32> = (0..len as u32).collect();
    let mut block = Vec::with_capacity(4 * len);
    for i in 0..n {
        for j in 0..n {
            let image = if i == j {
                &identity[..]
            } else {
                maps.get(i, j).expect("a complete collection").image()
            };
            block.clear();
            image
                .iter()
                .for_each(|&q| block.extend_from_slice(&(q as i32).to_le_bytes()));
            out.write_all(&block)?;
        }
    }
    Ok(true)
}

/// Streams the maps of `maps` to `out` as a NumPy `.npy` (format 1.0) int32 array of shape
/// `(maps, N)`: row r is the image of the r-th map in row-major order of its pair (the order
/// of `graph_costs.csv`). False (and nothing written) when the shapes differ in point count.
///
/// # Errors
/// Those of `out`.
pub fn write_graph_npy(maps: &MapCollection, out: &mut dyn Write) -> std::io::Result<bool> {
    let Some(&len) = maps.sizes().first() else {
        return Ok(false);
    };
    if maps.sizes().iter().any(|&s| s != len) {
        return Ok(false);
    }
    out.write_all(&npy_header(&[maps.len(), len]))?;
    let mut block = Vec::with_capacity(4 * len);
    for (_, map) in maps.table().iter() {
        block.clear();
        map.image()
            .iter()
            .for_each(|&q| block.extend_from_slice(&(q as i32).to_le_bytes()));
        out.write_all(&block)?;
    }
    Ok(true)
}

/// Reads a [`write_graph_npy`] array: the maps of `pairs` (in that order, one row each) between
/// shapes of `sizes[i]` points.
///
/// # Errors
/// [`Error::Input`] naming the file for a malformed array, one whose shape does not fit
/// `pairs` and `sizes`, or an image outside its target.
pub fn read_graph_npy(
    path: &Path,
    pairs: &[(usize, usize)],
    sizes: &[usize],
) -> Result<MapCollection> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let (shape, value) = npy_array(&bytes, path)?;
    let len = sizes.first().copied().unwrap_or(0);
    let bad = |problem: String| Error::input(path, format!("not a usable map array: {problem}"));
    if shape != [pairs.len(), len] || sizes.iter().any(|&s| s != len) {
        return Err(bad(format!(
            "shape {shape:?}, expected [{}, {len}] for these pairs",
            pairs.len()
        )));
    }
    let mut maps = MapCollection::new(sizes.to_vec());
    for (r, &(i, j)) in pairs.iter().enumerate() {
        let image: Vec<u32> = (0..len)
            .map(|p| {
                let q = value(r * len + p);
                u32::try_from(q)
                    .ok()
                    .filter(|&q| (q as usize) < len)
                    .ok_or_else(|| bad(format!("[{r}, {p}] = {q} is not a point")))
            })
            .collect::<Result<_>>()?;
        maps.insert(i, j, ContourMap::new(image))?;
    }
    Ok(maps)
}

/// Checks that maps read from `path` can be improved: every map has its reverse, and the
/// maps connect every shape to every other (directly or through others), which the
/// consistency optimization needs to reroute maps along paths.
///
/// # Errors
/// [`Error::Input`] naming `path` and the shapes (by `names`) of the first map without a
/// reverse, or of a shape no map path reaches.
pub fn check_improvable(maps: &MapCollection, names: &[String], path: &Path) -> Result<()> {
    let n = maps.shape_count();
    if let Some((i, j)) = maps.pairs().find(|&(i, j)| maps.get(j, i).is_none()) {
        return Err(Error::input(
            path,
            format!(
                "there is a map {} → {} but none {} → {}: the consistency optimization needs \
                 both directions of every map",
                names[i], names[j], names[j], names[i]
            ),
        ));
    }
    let mut reached = vec![false; n];
    let mut stack = vec![0];
    if n > 0 {
        reached[0] = true;
    }
    while let Some(i) = stack.pop() {
        for (j, seen) in reached.iter_mut().enumerate() {
            if !*seen && maps.get(i, j).is_some() {
                *seen = true;
                stack.push(j);
            }
        }
    }
    if let Some(j) = reached.iter().position(|&r| !r) {
        return Err(Error::input(
            path,
            format!(
                "no path of maps leads from shape {} to shape {}: the maps must connect \
                 every shape to every other, directly or through others",
                names[0], names[j]
            ),
        ));
    }
    Ok(())
}

/// The shape of a little-endian int32 or int64 `.npy` array in C order, and a reader of its
/// k-th value.
fn npy_array<'a>(bytes: &'a [u8], path: &Path) -> Result<(Vec<usize>, impl Fn(usize) -> i64 + 'a)> {
    let bad = |problem: &str| Error::input(path, format!("not a usable .npy map array: {problem}"));
    let (header_len, start) = match bytes.get(6) {
        Some(1) if bytes.len() >= 10 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        Some(2 | 3) if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        _ => return Err(bad("unknown format version")),
    };
    let header = bytes
        .get(start..start + header_len)
        .and_then(|h| std::str::from_utf8(h).ok())
        .ok_or_else(|| bad("truncated header"))?;
    let width = if header.contains("'<i4'") {
        4
    } else if header.contains("'<i8'") {
        8
    } else {
        return Err(bad("dtype must be little-endian int32 or int64"));
    };
    if header.contains("'fortran_order': True") {
        return Err(bad("Fortran order is not supported; save with C order"));
    }
    let dims = header
        .split("'shape':")
        .nth(1)
        .and_then(|s| s.split(['(', ')']).nth(1))
        .ok_or_else(|| bad("no shape"))?;
    // A tuple's dimensions, with the trailing comma Python writes for one: "3, 3, 256" or
    // "3,". Anything else in it is an error, not a dimension to drop.
    let mut parts: Vec<&str> = dims.split(',').map(str::trim).collect();
    if parts.len() > 1 && parts.last() == Some(&"") {
        parts.pop();
    }
    let shape: Vec<usize> = parts
        .iter()
        .map(|d| {
            d.parse::<usize>().map_err(|_| {
                bad(&format!(
                    "the shape ({dims}) has a dimension {d:?} that is not a whole number"
                ))
            })
        })
        .collect::<Result<_>>()?;
    let data = &bytes[start + header_len..];
    let values = shape
        .iter()
        .try_fold(width, |size: usize, &d| size.checked_mul(d));
    if values != Some(data.len()) {
        return Err(bad("data length does not match the shape"));
    }
    let value = move |k: usize| -> i64 {
        let b = &data[k * width..(k + 1) * width];
        if width == 4 {
            i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as i64
        } else {
            i64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]])
        }
    };
    Ok((shape, value))
}

/// Reads maps for the shapes `names` (with `sizes[i]` points each) from a `.npy` array
/// (`n × n × N`, little-endian int32 or int64, C order) or a `source,target,point,image` CSV.
///
/// # Errors
/// [`Error::Input`] naming the file (and line) for a malformed file, an unknown shape name, an
/// image outside its target, or a pair left incomplete.
pub fn read_maps(path: &Path, names: &[String], sizes: &[usize]) -> Result<MapCollection> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if bytes.starts_with(b"\x93NUMPY") {
        parse_npy(&bytes, path, sizes)
    } else {
        parse_maps_csv(&bytes, path, names, sizes)
    }
}

fn parse_npy(bytes: &[u8], path: &Path, sizes: &[usize]) -> Result<MapCollection> {
    let bad = |problem: &str| Error::input(path, format!("not a usable .npy map array: {problem}"));
    let (shape, value) = npy_array(bytes, path)?;
    let n = sizes.len();
    let len = sizes.first().copied().unwrap_or(0);
    if shape != [n, n, len] || sizes.iter().any(|&s| s != len) {
        return Err(bad(&format!(
            "shape {shape:?}, expected [{n}, {n}, {len}] for these points"
        )));
    }
    let mut maps = MapCollection::new(sizes.to_vec());
    for i in 0..n {
        for j in (0..n).filter(|&j| j != i) {
            let image: Vec<u32> = (0..len)
                .map(|p| {
                    let q = value((i * n + j) * len + p);
                    u32::try_from(q)
                        .ok()
                        .filter(|&q| (q as usize) < len)
                        .ok_or_else(|| bad(&format!("[{i}, {j}, {p}] = {q} is not a point")))
                })
                .collect::<Result<_>>()?;
            maps.insert(i, j, ContourMap::new(image))?;
        }
    }
    Ok(maps)
}

fn parse_maps_csv(
    bytes: &[u8],
    path: &Path,
    names: &[String],
    sizes: &[usize],
) -> Result<MapCollection> {
    let index: BTreeMap<&str, usize> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect();
    // Each point's image, with the line that gave it, by (source, target).
    type Images = BTreeMap<(usize, usize), Vec<Option<(u32, usize)>>>;
    let mut images = Images::new();
    let mut reader = csv::Reader::from_reader(bytes);
    let headers = reader.headers().map_err(|e| csv_error(path, e))?.clone();
    if headers.iter().collect::<Vec<_>>() != ["source", "target", "point", "image"] {
        return Err(Error::input_at(
            path,
            1,
            "expected the header source,target,point,image",
        ));
    }
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(|e| csv_error(path, e))?;
        let line = k + 2;
        let shape = |f: usize| -> Result<usize> {
            let name = record.get(f).unwrap_or("");
            index
                .get(name)
                .copied()
                .ok_or_else(|| Error::input_at(path, line, format!("unknown shape {name:?}")))
        };
        let (i, j) = (shape(0)?, shape(1)?);
        let number = |f: usize, limit: usize, what: &str| -> Result<usize> {
            record
                .get(f)
                .and_then(|v| v.trim().parse::<usize>().ok())
                .filter(|&v| v < limit)
                .ok_or_else(|| {
                    Error::input_at(
                        path,
                        line,
                        format!("{what} is not a point index below {limit}"),
                    )
                })
        };
        let p = number(2, sizes[i], "point")?;
        let q = number(3, sizes[j], "image")?;
        if i == j {
            continue;
        }
        let slot = &mut images.entry((i, j)).or_insert_with(|| vec![None; sizes[i]])[p];
        if let Some((first, earlier)) = *slot {
            return Err(Error::input_at(
                path,
                line,
                format!(
                    "point {p} of map {} → {} already has the image {first} (line {earlier}); \
                     a map gives each point one image",
                    names[i], names[j]
                ),
            ));
        }
        *slot = Some((q as u32, line));
    }
    let mut maps = MapCollection::new(sizes.to_vec());
    for ((i, j), image) in images {
        let image: Option<Vec<u32>> = image.into_iter().map(|q| q.map(|(q, _)| q)).collect();
        let image = image.ok_or_else(|| {
            Error::input(
                path,
                format!(
                    "map {} → {} does not give every point an image",
                    names[i], names[j]
                ),
            )
        })?;
        maps.insert(i, j, ContourMap::new(image))?;
    }
    Ok(maps)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> MapCollection {
        let mut maps = MapCollection::new(vec![3; 3]);
        for (i, j) in [(0, 1), (1, 0), (0, 2), (2, 0), (1, 2), (2, 1)] {
            let image = (0..3).map(|p| (p + i as u32 + 2 * j as u32) % 3).collect();
            maps.insert(i, j, ContourMap::new(image)).unwrap();
        }
        maps
    }

    #[test]
    fn npy_and_csv_round_trip() {
        let maps = sample();
        let names: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
        let npy = maps_npy(&maps).unwrap();
        assert_eq!(&npy[..8], b"\x93NUMPY\x01\x00");
        let header_len = u16::from_le_bytes([npy[8], npy[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0);
        assert_eq!(npy[10 + header_len - 1], b'\n');
        assert_eq!(npy.len(), 10 + header_len + 4 * 27);
        // [0, 1, 2] is the 6th int32 (row-major (0,1) block, point 2).
        let k = 10 + header_len + 4 * (3 + 2);
        assert_eq!(
            i32::from_le_bytes(npy[k..k + 4].try_into().unwrap()) as u32,
            maps.get(0, 1).unwrap().apply(2)
        );
        let dir = tempfile::tempdir().unwrap();
        for (file, bytes) in [("m.npy", npy), ("m.csv", maps_csv(&maps, &names))] {
            let path = dir.path().join(file);
            std::fs::write(&path, bytes).unwrap();
            assert_eq!(read_maps(&path, &names, &[3, 3, 3]).unwrap(), maps);
        }
    }

    #[test]
    fn bad_maps_name_the_problem() {
        let names: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.csv");
        std::fs::write(&path, "source,target,point,image\na,b,0,1\na,zz,0,1\n").unwrap();
        let e = read_maps(&path, &names, &[3, 3, 3])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("m.csv:3") && e.contains("unknown shape \"zz\""),
            "{e}"
        );
        std::fs::write(&path, "source,target,point,image\na,b,0,7\n").unwrap();
        let e = read_maps(&path, &names, &[3, 3, 3])
            .unwrap_err()
            .to_string();
        assert!(e.contains(":2") && e.contains("image"), "{e}");
        std::fs::write(&path, "source,target,point,image\na,b,0,1\n").unwrap();
        let e = read_maps(&path, &names, &[3, 3, 3])
            .unwrap_err()
            .to_string();
        assert!(e.contains("does not give every point an image"), "{e}");
    }

    /// The rows as the csv crate writes them, the format [`write_maps_csv`] keeps.
    fn maps_csv_by_the_csv_crate(maps: &MapCollection, names: &[String]) -> Vec<u8> {
        let mut writer = csv::Writer::from_writer(Vec::new());
        writer
            .write_record(["source", "target", "point", "image"])
            .unwrap();
        for ((i, j), map) in maps.table().iter() {
            for (p, q) in map.image().iter().enumerate() {
                let (p, q) = (p.to_string(), q.to_string());
                writer
                    .write_record([names[i].as_str(), names[j].as_str(), &p, &q])
                    .unwrap();
            }
        }
        writer.into_inner().unwrap()
    }

    #[test]
    fn maps_csv_has_the_csv_crates_bytes_for_any_name() {
        // 200 shapes of 1,100 points: several chunks, and images past four digits.
        let (n, len) = (200, 1_100u32);
        let mut maps = MapCollection::new(vec![len as usize; n]);
        for (i, j) in [(0, 1), (1, 0), (3, 2), (5, 199), (199, 5)]
            .into_iter()
            .chain((0..n).map(|i| (i, (i * 7 + 1) % n)).filter(|(i, j)| i != j))
        {
            let image = (0..len)
                .map(|p| (p * 37 + i as u32 * 1_001) % len)
                .collect();
            maps.insert(i, j, ContourMap::new(image)).unwrap();
        }
        let awkward = ["a,b", "say \"hi\"", "two\nlines", " padded ", "wing-7", "ü"];
        let names: Vec<String> = (0..n)
            .map(|k| format!("{}{k}", awkward[k % awkward.len()]))
            .collect();
        let ours = maps_csv(&maps, &names);
        assert_eq!(
            String::from_utf8(ours.clone()).unwrap(),
            String::from_utf8(maps_csv_by_the_csv_crate(&maps, &names)).unwrap()
        );
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.csv");
        std::fs::write(&path, ours).unwrap();
        let sizes = vec![len as usize; n];
        assert_eq!(read_maps(&path, &names, &sizes).unwrap(), maps);
    }

    #[test]
    fn decimals_are_written_exactly() {
        for v in [0, 7, 10, 99, 100, 65_535, 1_000_000, u32::MAX] {
            let mut text = b"x".to_vec();
            push_decimal(&mut text, v);
            assert_eq!(text, format!("x{v}").into_bytes());
        }
    }
}
