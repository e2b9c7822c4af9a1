//! Reading triangle meshes from OBJ (`v` and `f` lines) and STL (ASCII or binary) files, and
//! writing OBJ. Small readers written for this crate: only geometry is read.

use nalgebra::Vector3;

use crate::error::TerrainError;
use crate::mesh::TriangleSoup;
use crate::source::FileError;

fn file_error(file: &str, line: usize, field: &str, message: impl Into<String>) -> TerrainError {
    FileError {
        file: file.to_string(),
        line,
        column: 0,
        field: field.to_string(),
        message: message.into(),
    }
    .into()
}

/// Parses Wavefront OBJ text: `v x y z [w]` vertices and `f a b c …` faces (indices 1-based or
/// negative = relative; `a/b/c` forms allowed; polygons are fanned into triangles). Other
/// statements are ignored. `file` names the source in errors.
///
/// ```
/// let soup = wrenchwalk_terrain::read_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", "quad.obj")?;
/// assert_eq!(soup.triangles, vec![[0, 1, 2], [0, 2, 3]]);
/// # Ok::<(), wrenchwalk_terrain::TerrainError>(())
/// ```
pub fn read_obj(text: &str, file: &str) -> Result<TriangleSoup, TerrainError> {
    let mut soup = TriangleSoup::default();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let content = raw.split('#').next().unwrap_or("");
        let mut words = content.split_whitespace();
        match words.next() {
            Some("v") => {
                let mut c = [0.0; 3];
                for (i, slot) in c.iter_mut().enumerate() {
                    let w = words.next().ok_or_else(|| {
                        file_error(file, line, "v", "a vertex needs three coordinates")
                    })?;
                    *slot = w
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| {
                            file_error(
                                file,
                                line,
                                "v",
                                format!("coordinate {} is not a finite number: {w:?}", i + 1),
                            )
                        })?;
                }
                soup.vertices.push(Vector3::new(c[0], c[1], c[2]));
            }
            Some("f") => {
                let n = soup.vertices.len();
                let mut idx = Vec::new();
                for w in words {
                    let first = w.split('/').next().unwrap_or("");
                    let i: i64 = first.parse().map_err(|_| {
                        file_error(file, line, "f", format!("bad vertex index {w:?}"))
                    })?;
                    let resolved = if i > 0 {
                        i - 1
                    } else if i < 0 {
                        n as i64 + i
                    } else {
                        -1
                    };
                    if resolved < 0 || resolved >= n as i64 {
                        return Err(file_error(
                            file,
                            line,
                            "f",
                            format!("vertex index {i} out of range (1..={n} so far)"),
                        ));
                    }
                    idx.push(resolved as u32);
                }
                if idx.len() < 3 {
                    return Err(file_error(file, line, "f", "a face needs three vertices"));
                }
                for j in 1..idx.len() - 1 {
                    soup.triangles.push([idx[0], idx[j], idx[j + 1]]);
                }
            }
            _ => {}
        }
    }
    if soup.triangles.is_empty() {
        return Err(file_error(file, 0, "f", "the file has no faces"));
    }
    Ok(soup)
}

/// Writes a soup as OBJ text (`v` lines with 17 significant digits, 1-based `f` lines).
pub fn write_obj(soup: &TriangleSoup, comment: &str) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    for l in comment.lines() {
        let _ = writeln!(out, "# {l}");
    }
    for v in &soup.vertices {
        let _ = writeln!(out, "v {} {} {}", fmt_num(v.x), fmt_num(v.y), fmt_num(v.z));
    }
    for t in &soup.triangles {
        let _ = writeln!(out, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    out
}

/// Shortest text that reads back as the same f64 (Rust's `Display`), with `-0` written `0`.
fn fmt_num(v: f64) -> String {
    if v == 0.0 { "0".into() } else { format!("{v}") }
}

/// Parses an STL file, binary or ASCII. Binary is recognised by its size
/// (`84 + 50 · triangles` bytes); otherwise the bytes must be ASCII STL (`vertex x y z` lines in
/// threes). Facet normals are ignored (recomputed from the vertices).
pub fn read_stl(bytes: &[u8], file: &str) -> Result<TriangleSoup, TerrainError> {
    if bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if count.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            return read_binary_stl(&bytes[84..], count, file);
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| {
        file_error(
            file,
            0,
            "stl",
            "neither binary STL (size does not match the triangle count) nor ASCII text",
        )
    })?;
    read_ascii_stl(text, file)
}

fn read_binary_stl(body: &[u8], count: usize, file: &str) -> Result<TriangleSoup, TerrainError> {
    let mut soup = TriangleSoup::default();
    for t in 0..count {
        let rec = &body[50 * t..50 * t + 50];
        let f = |k: usize| {
            let o = 12 + 4 * k;
            f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]]) as f64
        };
        let base = soup.vertices.len() as u32;
        for v in 0..3 {
            let p = Vector3::new(f(3 * v), f(3 * v + 1), f(3 * v + 2));
            if !p.iter().all(|c| c.is_finite()) {
                return Err(file_error(
                    file,
                    0,
                    "facet",
                    format!("triangle {t} has a non-finite vertex"),
                ));
            }
            soup.vertices.push(p);
        }
        soup.triangles.push([base, base + 1, base + 2]);
    }
    if soup.triangles.is_empty() {
        return Err(file_error(file, 0, "facet", "the file has no triangles"));
    }
    Ok(soup)
}

fn read_ascii_stl(text: &str, file: &str) -> Result<TriangleSoup, TerrainError> {
    let mut soup = TriangleSoup::default();
    let mut pending = 0u32;
    let mut last_line = 0;
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let mut words = raw.split_whitespace();
        match words.next() {
            Some("vertex") => {
                let mut c = [0.0; 3];
                for (i, slot) in c.iter_mut().enumerate() {
                    let w = words.next().unwrap_or("");
                    *slot = w
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| {
                            file_error(
                                file,
                                line,
                                "vertex",
                                format!("coordinate {} is not a finite number: {w:?}", i + 1),
                            )
                        })?;
                }
                soup.vertices.push(Vector3::new(c[0], c[1], c[2]));
                pending += 1;
                last_line = line;
                if pending == 3 {
                    let b = soup.vertices.len() as u32 - 3;
                    soup.triangles.push([b, b + 1, b + 2]);
                    pending = 0;
                }
            }
            Some("endloop") if pending != 0 => {
                return Err(file_error(
                    file,
                    line,
                    "vertex",
                    "a facet's loop must have exactly three vertices",
                ));
            }
            _ => {}
        }
    }
    if pending != 0 {
        return Err(file_error(
            file,
            last_line,
            "vertex",
            "the last facet has fewer than three vertices",
        ));
    }
    if soup.triangles.is_empty() {
        return Err(file_error(file, 0, "facet", "the file has no triangles"));
    }
    Ok(soup)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> TriangleSoup {
        TriangleSoup {
            vertices: vec![
                Vector3::new(0.0, 0.0, 0.1),
                Vector3::new(1.0, 0.0, 0.2),
                Vector3::new(1.0, 1.0, 0.2),
                Vector3::new(0.0, 1.0, 0.1),
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
        }
    }

    #[test]
    fn obj_round_trips_exactly() {
        let s = quad();
        let back = read_obj(&write_obj(&s, "test"), "q.obj").unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn obj_errors_name_the_line() {
        let e = read_obj("v 0 0 0\nv 1 0\n", "bad.obj").unwrap_err();
        assert!(
            matches!(e, TerrainError::File(FileError { line: 2, .. })),
            "{e}"
        );
        let e = read_obj("v 0 0 0\nv 1 0 0\nf 1 2 5\n", "bad.obj").unwrap_err();
        assert!(
            matches!(e, TerrainError::File(FileError { line: 3, .. })),
            "{e}"
        );
        assert!(read_obj("", "empty.obj").is_err());
        let s = read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3/1/1 -2//2 -1\n", "rel.obj").unwrap();
        assert_eq!(s.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn stl_ascii_and_binary_agree() {
        let s = quad();
        let mut ascii = String::from("solid q\n");
        let mut bin = vec![0u8; 80];
        bin.extend_from_slice(&(s.triangles.len() as u32).to_le_bytes());
        for t in &s.triangles {
            ascii.push_str(" facet normal 0 0 1\n  outer loop\n");
            bin.extend_from_slice(&[0u8; 12]);
            for &i in t {
                let v = s.vertices[i as usize];
                ascii.push_str(&format!("   vertex {} {} {}\n", v.x, v.y, v.z));
                for c in [v.x, v.y, v.z] {
                    bin.extend_from_slice(&(c as f32).to_le_bytes());
                }
            }
            ascii.push_str("  endloop\n endfacet\n");
            bin.extend_from_slice(&[0u8; 2]);
        }
        ascii.push_str("endsolid q\n");
        let a = read_stl(ascii.as_bytes(), "a.stl").unwrap();
        let b = read_stl(&bin, "b.stl").unwrap();
        assert_eq!(a.triangles, b.triangles);
        for (p, q) in a.vertices.iter().zip(&b.vertices) {
            assert!((p - q).norm() < 1e-7);
        }
        assert!(
            read_stl(
                b"solid x\n vertex 0 0 0\n vertex 1 0 0\nendsolid\n",
                "c.stl"
            )
            .is_err()
        );
        assert!(read_stl(&[0xff; 10], "d.stl").is_err());
    }
}
