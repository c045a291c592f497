//! forcelab's mesh files: STL (binary or ASCII) and OBJ read into a list of triangles, each
//! corner with its position and, where the file gives one, its normal. The physics (collision
//! shapes of objects) and the renderer (drawn meshes) read meshes through this one reader.
//!
//! ```
//! let mesh = forcelab_meshes::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
//! assert_eq!(mesh.triangle_count(), 1);
//! ```

#![forbid(unsafe_code)]

mod parse;

use std::path::{Path, PathBuf};

pub use parse::{parse_obj, parse_stl};

/// A triangle soup: three corners per triangle, in order (counter-clockwise seen from outside).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    /// Corner positions, three per triangle, in the file's units.
    pub corners: Vec<[f64; 3]>,
    /// The normal the file gives each corner (OBJ `vn`), if any.
    pub normals: Vec<Option<[f64; 3]>>,
}

impl TriangleMesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.corners.len() / 3
    }

    /// The corners of triangle `t`.
    pub fn triangle(&self, t: usize) -> Option<[[f64; 3]; 3]> {
        let c = self.corners.get(3 * t..3 * t + 3)?;
        Some([c[0], c[1], c[2]])
    }

    /// Appends a triangle with its corners' normals.
    fn push(&mut self, corners: [([f64; 3], Option<[f64; 3]>); 3]) {
        for (p, n) in corners {
            self.corners.push(p);
            self.normals.push(n);
        }
    }
}

/// Why a mesh file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read (missing, not a regular file, over the size cap).
    #[error("{}: cannot read the mesh file: {error}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        error: forcelab_files::FileError,
    },
    /// The file's contents are not a mesh of its format.
    #[error("{}: not a usable mesh: {message}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line where known.
        message: String,
    },
}

/// Reads an STL (binary or ASCII) or OBJ file, chosen by extension: a regular file of at most
/// [`forcelab_files::Cap::MESH`] (256 MiB) with at least one triangle and finite coordinates.
pub fn read_mesh(path: &Path) -> Result<TriangleMesh, MeshError> {
    let format = |message: String| MeshError::Format {
        path: path.to_path_buf(),
        message,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let bytes = forcelab_files::read_bytes(path, forcelab_files::Cap::MESH).map_err(|error| {
        MeshError::Read {
            path: path.to_path_buf(),
            error,
        }
    })?;
    let mesh = match ext.as_str() {
        "stl" => parse_stl(&bytes),
        "obj" => parse_obj(&String::from_utf8_lossy(&bytes)),
        other => Err(format!(
            "unsupported mesh format '.{other}': convert it to STL or OBJ"
        )),
    }
    .map_err(format)?;
    if mesh.corners.is_empty() {
        return Err(format("no triangles".into()));
    }
    if mesh.corners.iter().flatten().any(|v| !v.is_finite()) {
        return Err(format("a vertex coordinate is not a finite number".into()));
    }
    Ok(mesh)
}
