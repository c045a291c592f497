//! The STL and OBJ parsers.

use crate::TriangleMesh;

/// One corner: its position and the normal the file gives it.
type Corner = ([f64; 3], Option<[f64; 3]>);

/// Parses an STL file: binary when its size matches the triangle count, ASCII otherwise.
pub fn parse_stl(bytes: &[u8]) -> Result<TriangleMesh, String> {
    if let Some(&[a, b, c, d]) = bytes.get(80..84) {
        let count = u32::from_le_bytes([a, b, c, d]) as usize;
        if count.checked_mul(50).and_then(|n| n.checked_add(84)) == Some(bytes.len()) {
            return Ok(parse_stl_binary(&bytes[84..], count));
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| "neither binary nor ASCII STL")?;
    parse_stl_ascii(text)
}

/// Binary STL body: `count` records of normal, three vertices and an attribute word.
fn parse_stl_binary(body: &[u8], count: usize) -> TriangleMesh {
    let f = |at: usize| {
        let word = [body[at], body[at + 1], body[at + 2], body[at + 3]];
        f64::from(f32::from_le_bytes(word))
    };
    let mut mesh = TriangleMesh::default();
    for t in 0..count {
        let rec = t * 50 + 12;
        let corners = [0, 1, 2].map(|v| ([0, 1, 2].map(|k| f(rec + v * 12 + k * 4)), None));
        mesh.push(corners);
    }
    mesh
}

/// ASCII STL: every three `vertex x y z` lines make a triangle.
fn parse_stl_ascii(text: &str) -> Result<TriangleMesh, String> {
    if !text.trim_start().starts_with("solid") {
        return Err("neither binary nor ASCII STL".into());
    }
    let mut mesh = TriangleMesh::default();
    let mut corners = Vec::with_capacity(3);
    for (n, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() != Some("vertex") {
            continue;
        }
        corners.push((parse_xyz(words, n + 1)?, None));
        if let [a, b, c] = corners[..] {
            mesh.push([a, b, c]);
            corners.clear();
        }
    }
    Ok(mesh)
}

/// Three numbers from `words`, with the line number in the error.
fn parse_xyz<'a>(
    mut words: impl Iterator<Item = &'a str>,
    line: usize,
) -> Result<[f64; 3], String> {
    let mut p = [0.0; 3];
    for c in &mut p {
        let w = words
            .next()
            .ok_or(format!("line {line}: expected 3 numbers"))?;
        *c = w
            .parse()
            .map_err(|_| format!("line {line}: bad number '{w}'"))?;
    }
    Ok(p)
}

/// OBJ: `v`, `vn` and polygonal `f` records (fan-triangulated).
pub fn parse_obj(text: &str) -> Result<TriangleMesh, String> {
    let (mut positions, mut normals) = (Vec::new(), Vec::new());
    let mut mesh = TriangleMesh::default();
    for (n, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => positions.push(parse_xyz(words, n + 1)?),
            Some("vn") => normals.push(parse_xyz(words, n + 1)?),
            Some("f") => {
                let corners = words
                    .map(|w| obj_corner(w, &positions, &normals, n + 1))
                    .collect::<Result<Vec<_>, _>>()?;
                push_obj_face(&mut mesh, &corners, n + 1)?;
            }
            _ => {}
        }
    }
    Ok(mesh)
}

/// One `f` corner `v`, `v/vt`, `v//vn` or `v/vt/vn` (1-based or negative indices).
fn obj_corner(
    word: &str,
    positions: &[[f64; 3]],
    normals: &[[f64; 3]],
    line: usize,
) -> Result<Corner, String> {
    let mut parts = word.split('/');
    let p = obj_index(parts.next(), positions, line)?
        .ok_or(format!("line {line}: empty face index"))?;
    let _texcoord = parts.next();
    let n = obj_index(parts.next(), normals, line)?;
    Ok((p, n))
}

/// Resolves an optional OBJ index into `items`.
fn obj_index(
    word: Option<&str>,
    items: &[[f64; 3]],
    line: usize,
) -> Result<Option<[f64; 3]>, String> {
    let Some(word) = word.filter(|w| !w.is_empty()) else {
        return Ok(None);
    };
    let i: i64 = word
        .parse()
        .map_err(|_| format!("line {line}: bad index '{word}'"))?;
    let resolved = if i < 0 { items.len() as i64 + i } else { i - 1 };
    usize::try_from(resolved)
        .ok()
        .and_then(|k| items.get(k).copied())
        .map(Some)
        .ok_or(format!("line {line}: index {i} out of range"))
}

/// Fan-triangulates one OBJ polygon into `mesh`.
fn push_obj_face(mesh: &mut TriangleMesh, corners: &[Corner], line: usize) -> Result<(), String> {
    if corners.len() < 3 {
        return Err(format!("line {line}: a face needs 3 corners"));
    }
    for k in 1..corners.len() - 1 {
        mesh.push([corners[0], corners[k], corners[k + 1]]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_quads_are_fanned_and_normals_kept() {
        let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n";
        let mesh = parse_obj(quad).expect("parses");
        assert_eq!(mesh.triangle_count(), 2);
        assert_eq!(
            mesh.triangle(1),
            Some([[0.0; 3], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
        );
        assert!(mesh.normals.iter().all(|n| *n == Some([0.0, 0.0, 1.0])));
        assert!(parse_obj("v 0 0 0\nf 1 2 3\n").is_err());
        assert!(parse_obj("v 0 0 nope\n").is_err());
    }

    #[test]
    fn stl_binary_and_ascii() {
        let mut bytes = vec![0u8; 80];
        bytes.extend(1u32.to_le_bytes());
        let floats = [
            0.0f32, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0, 0.0,
        ];
        for f in floats {
            bytes.extend(f.to_le_bytes());
        }
        bytes.extend([0, 0]);
        let mesh = parse_stl(&bytes).expect("binary");
        assert_eq!(
            mesh.triangle(0),
            Some([[0.0; 3], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]])
        );
        let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
        assert_eq!(
            parse_stl(ascii.as_bytes()).expect("ascii").triangle_count(),
            1
        );
        assert!(parse_stl(b"not a mesh").is_err());
    }
}
