//! Is a mesh file a mesh? A `<mesh filename>` that names the URDF itself (a mutation the fuzzer
//! found, and a copy-paste slip), an XML file that is no COLLADA document, or a file of another
//! kind is not. Judged by the extension (STL, OBJ or COLLADA `.dae`) and the first bytes.

use std::io::Read;
use std::path::Path;

/// How many bytes of the head are read to recognise the format.
const HEAD_BYTES: u64 = 4096;

/// `Ok` when the regular file `mesh` looks like a mesh of a format its extension names, and is
/// not the URDF at `urdf`; otherwise what it is instead (a phrase after the path: `is the URDF
/// file itself`).
pub(crate) fn check(mesh: &Path, urdf: &Path) -> Result<(), String> {
    if same_file(mesh, urdf) {
        return Err("is the URDF file itself, not a mesh".to_owned());
    }
    let ext = mesh
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if !matches!(ext.as_str(), "stl" | "obj" | "dae") {
        return Err(format!(
            "has extension \".{ext}\", not a mesh format (STL, OBJ or COLLADA .dae)"
        ));
    }
    let (head, len) = head(mesh).map_err(|e| format!("cannot be read: {e}"))?;
    let text = String::from_utf8_lossy(&head);
    let start = text.trim_start_matches(['\u{feff}', ' ', '\t', '\r', '\n']);
    let xml = start.starts_with('<');
    if text.contains("<robot") && !text.contains("COLLADA") {
        return Err("is a URDF (it has a <robot> element), not a mesh".to_owned());
    }
    let ok = match ext.as_str() {
        "stl" => start.starts_with("solid") || binary_stl(&head, len),
        "obj" => !xml && !head.contains(&0),
        _ => text.contains("COLLADA"),
    };
    if ok {
        return Ok(());
    }
    Err(format!(
        "does not hold a .{ext} mesh (its first bytes are not one)"
    ))
}

/// A binary STL: 80 header bytes, a triangle count, 50 bytes per triangle.
fn binary_stl(head: &[u8], len: u64) -> bool {
    match head.get(80..84) {
        Some(&[a, b, c, d]) => 84 + 50 * u64::from(u32::from_le_bytes([a, b, c, d])) == len,
        _ => false,
    }
}

/// The first [`HEAD_BYTES`] of `path` and its length.
fn head(path: &Path) -> std::io::Result<(Vec<u8>, u64)> {
    let file = std::fs::File::open(path)?;
    let len = file.metadata()?.len();
    let mut head = Vec::new();
    file.take(HEAD_BYTES).read_to_end(&mut head)?;
    Ok((head, len))
}

/// Whether `a` and `b` name the same file (by canonical path, or as written when either cannot
/// be resolved).
fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}
