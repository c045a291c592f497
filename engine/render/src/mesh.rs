//! Triangle meshes: unit primitives and STL / OBJ loaders.

use crate::RenderError;
use std::f32::consts::TAU;
use std::path::Path;

/// One mesh vertex: position and unit normal in the mesh frame.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// Position, m.
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
}

/// An indexed triangle mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshData {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Triangle list indices into `vertices`.
    pub indices: Vec<u32>,
}

/// Segments around the circumference of round primitives.
const SEGMENTS: u32 = 32;

impl MeshData {
    /// Appends a vertex and returns its index.
    fn push(&mut self, position: [f32; 3], normal: [f32; 3]) -> u32 {
        let index = self.vertices.len() as u32;
        self.vertices.push(Vertex { position, normal });
        index
    }

    /// Appends a triangle with its face normal on each vertex (flat shading).
    fn push_flat_triangle(&mut self, p: [[f32; 3]; 3]) {
        let normal = face_normal(p);
        for corner in p {
            let i = self.push(corner, normal);
            self.indices.push(i);
        }
    }

    /// Axis-aligned bounds `(min, max)`; zeros for an empty mesh.
    pub fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for v in &self.vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v.position[k]);
                hi[k] = hi[k].max(v.position[k]);
            }
        }
        if self.vertices.is_empty() {
            ([0.0; 3], [0.0; 3])
        } else {
            (lo, hi)
        }
    }

    /// Unit cube centred on the origin (side 1), flat normals.
    pub fn unit_box() -> Self {
        let mut m = Self::default();
        for axis in 0..3 {
            for sign in [-1.0f32, 1.0] {
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                let mut n = [0.0; 3];
                n[axis] = sign;
                let corner = |a: f32, b: f32| {
                    let mut p = [0.0; 3];
                    p[axis] = 0.5 * sign;
                    p[u] = a;
                    p[v] = b * sign;
                    p
                };
                let base = m.push(corner(-0.5, -0.5), n);
                m.push(corner(0.5, -0.5), n);
                m.push(corner(0.5, 0.5), n);
                m.push(corner(-0.5, 0.5), n);
                m.indices
                    .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
            }
        }
        m
    }

    /// Cylinder of radius 1 and length 1 along z, centred on the origin, smooth sides.
    pub fn unit_cylinder() -> Self {
        let mut m = Self::default();
        let ring = |z: f32, m: &mut Self| {
            let first = m.vertices.len() as u32;
            for (c, s) in circle() {
                m.push([c, s, z], [c, s, 0.0]);
            }
            first
        };
        let bottom = ring(-0.5, &mut m);
        let top = ring(0.5, &mut m);
        for i in 0..SEGMENTS {
            let j = (i + 1) % SEGMENTS;
            m.indices.extend([
                bottom + i,
                bottom + j,
                top + j,
                bottom + i,
                top + j,
                top + i,
            ]);
        }
        m.push_disc(0.5, 1.0);
        m.push_disc(-0.5, -1.0);
        m
    }

    /// Cone of base radius 1 at z = 0 and apex at z = 1.
    pub fn unit_cone() -> Self {
        let mut m = Self::default();
        let k = std::f32::consts::FRAC_1_SQRT_2;
        let points: Vec<(f32, f32)> = circle().collect();
        for i in 0..SEGMENTS as usize {
            let (c0, s0) = points[i];
            let (c1, s1) = points[(i + 1) % points.len()];
            let mid = (c0 + c1).hypot(s0 + s1);
            let (cm, sm) = ((c0 + c1) / mid, (s0 + s1) / mid);
            let a = m.push([c0, s0, 0.0], [c0 * k, s0 * k, k]);
            let b = m.push([c1, s1, 0.0], [c1 * k, s1 * k, k]);
            let apex = m.push([0.0, 0.0, 1.0], [cm * k, sm * k, k]);
            m.indices.extend([a, b, apex]);
        }
        m.push_disc(0.0, -1.0);
        m
    }

    /// Sphere of radius 1 centred on the origin.
    pub fn unit_sphere() -> Self {
        let mut m = Self::default();
        let rings = SEGMENTS / 2;
        for r in 0..=rings {
            let phi = std::f32::consts::PI * r as f32 / rings as f32;
            for (c, s) in circle().chain(std::iter::once((1.0, 0.0))) {
                let p = [phi.sin() * c, phi.sin() * s, phi.cos()];
                m.push(p, p);
            }
        }
        let stride = SEGMENTS + 1;
        for r in 0..rings {
            for i in 0..SEGMENTS {
                let a = r * stride + i;
                let b = a + stride;
                m.indices.extend([a, b, b + 1, a, b + 1, a + 1]);
            }
        }
        m
    }

    /// Unit square in the xy plane (−0.5..0.5), normal +z.
    pub fn unit_quad() -> Self {
        let mut m = Self::default();
        for (x, y) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
            m.push([x, y, 0.0], [0.0, 0.0, 1.0]);
        }
        m.indices.extend([0, 1, 2, 0, 2, 3]);
        m
    }

    /// Appends a disc of radius 1 at height `z` facing `nz` (±1).
    fn push_disc(&mut self, z: f32, nz: f32) {
        let n = [0.0, 0.0, nz];
        let centre = self.push([0.0, 0.0, z], n);
        let first = self.vertices.len() as u32;
        for (c, s) in circle() {
            self.push([c, s, z], n);
        }
        for i in 0..SEGMENTS {
            let (a, b) = (first + i, first + (i + 1) % SEGMENTS);
            let tri = if nz > 0.0 {
                [centre, a, b]
            } else {
                [centre, b, a]
            };
            self.indices.extend(tri);
        }
    }

    /// Loads an STL (binary or ASCII) or OBJ file, chosen by extension: a regular file (a FIFO,
    /// device or directory is refused before reading) of at most
    /// [`forcelab_files::Cap::MESH`] (256 MiB).
    pub fn load(path: &Path) -> Result<Self, RenderError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        let bytes =
            forcelab_files::read_bytes(path, forcelab_files::Cap::MESH).map_err(|e| match e {
                forcelab_files::FileError::Io(e) => RenderError::io(path, e),
                other => RenderError::mesh(path, other.to_string()),
            })?;
        let mesh = match ext.as_str() {
            "stl" => parse_stl(&bytes),
            "obj" => parse_obj(&String::from_utf8_lossy(&bytes)),
            other => Err(format!(
                "unsupported mesh format '.{other}': convert it to STL or OBJ"
            )),
        }
        .map_err(|message| RenderError::mesh(path, message))?;
        if mesh.indices.is_empty() {
            return Err(RenderError::mesh(path, "no triangles"));
        }
        Ok(mesh)
    }
}

/// (cos, sin) of `SEGMENTS` evenly spaced angles.
fn circle() -> impl Iterator<Item = (f32, f32)> {
    (0..SEGMENTS).map(|i| {
        let a = TAU * i as f32 / SEGMENTS as f32;
        (a.cos(), a.sin())
    })
}

/// Unit normal of a counter-clockwise triangle (+z for a degenerate one).
fn face_normal(p: [[f32; 3]; 3]) -> [f32; 3] {
    let e1 = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
    let e2 = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
    let n = [
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if len > 0.0 {
        [n[0] / len, n[1] / len, n[2] / len]
    } else {
        [0.0, 0.0, 1.0]
    }
}

/// Parses an STL file: binary when its size matches the triangle count, ASCII otherwise.
pub fn parse_stl(bytes: &[u8]) -> Result<MeshData, String> {
    if bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if 84 + count * 50 == bytes.len() {
            return Ok(parse_stl_binary(&bytes[84..], count));
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| "neither binary nor ASCII STL")?;
    parse_stl_ascii(text)
}

/// Binary STL body: `count` records of normal, three vertices and an attribute word.
fn parse_stl_binary(body: &[u8], count: usize) -> MeshData {
    let f = |at: usize| f32::from_le_bytes([body[at], body[at + 1], body[at + 2], body[at + 3]]);
    let mut mesh = MeshData::default();
    for t in 0..count {
        let rec = t * 50 + 12;
        let p = [0, 1, 2].map(|v| [0, 1, 2].map(|k| f(rec + v * 12 + k * 4)));
        mesh.push_flat_triangle(p);
    }
    mesh
}

/// ASCII STL: every three `vertex x y z` lines make a triangle.
fn parse_stl_ascii(text: &str) -> Result<MeshData, String> {
    if !text.trim_start().starts_with("solid") {
        return Err("neither binary nor ASCII STL".into());
    }
    let mut mesh = MeshData::default();
    let mut corners = Vec::with_capacity(3);
    for (n, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() != Some("vertex") {
            continue;
        }
        corners.push(parse_xyz(words, n + 1)?);
        if corners.len() == 3 {
            mesh.push_flat_triangle([corners[0], corners[1], corners[2]]);
            corners.clear();
        }
    }
    Ok(mesh)
}

/// Three floats from `words`, with the line number in the error.
fn parse_xyz<'a>(
    mut words: impl Iterator<Item = &'a str>,
    line: usize,
) -> Result<[f32; 3], String> {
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

/// OBJ: `v`, `vn` and polygonal `f` records (fan-triangulated); faces without normals are flat.
pub fn parse_obj(text: &str) -> Result<MeshData, String> {
    let (mut positions, mut normals) = (Vec::new(), Vec::new());
    let mut mesh = MeshData::default();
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
    positions: &[[f32; 3]],
    normals: &[[f32; 3]],
    line: usize,
) -> Result<([f32; 3], Option<[f32; 3]>), String> {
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
    items: &[[f32; 3]],
    line: usize,
) -> Result<Option<[f32; 3]>, String> {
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
fn push_obj_face(
    mesh: &mut MeshData,
    corners: &[([f32; 3], Option<[f32; 3]>)],
    line: usize,
) -> Result<(), String> {
    if corners.len() < 3 {
        return Err(format!("line {line}: a face needs 3 corners"));
    }
    for k in 1..corners.len() - 1 {
        let tri = [corners[0], corners[k], corners[k + 1]];
        let flat = face_normal(tri.map(|c| c.0));
        for (p, n) in tri {
            let i = mesh.push(p, n.unwrap_or(flat));
            mesh.indices.push(i);
        }
    }
    Ok(())
}
