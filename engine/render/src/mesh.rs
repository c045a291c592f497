//! Triangle meshes: unit primitives, and STL / OBJ files (read by `forcelab-meshes`).

use crate::RenderError;
use nalgebra::Vector3;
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

    /// Loads an STL (binary or ASCII) or OBJ file, chosen by extension
    /// ([`forcelab_meshes::read_mesh`]: a regular file of at most
    /// [`forcelab_files::Cap::MESH`], 256 MiB).
    pub fn load(path: &Path) -> Result<Self, RenderError> {
        let mesh = forcelab_meshes::read_mesh(path).map_err(|e| match e {
            forcelab_meshes::MeshError::Read {
                error: forcelab_files::FileError::Io(e),
                ..
            } => RenderError::io(path, e),
            forcelab_meshes::MeshError::Read { error, .. } => {
                RenderError::mesh(path, error.to_string())
            }
            forcelab_meshes::MeshError::Format { message, .. } => RenderError::mesh(path, message),
        })?;
        Ok(Self::from_triangles(&mesh))
    }

    /// A drawable mesh of `mesh`'s triangles: each corner with the normal the file gives it,
    /// else its triangle's (flat shading).
    pub fn from_triangles(mesh: &forcelab_meshes::TriangleMesh) -> Self {
        let mut out = Self::default();
        let f32s = |p: [f64; 3]| p.map(|v| v as f32);
        for t in 0..mesh.triangle_count() {
            let Some(corners) = mesh.triangle(t) else {
                continue;
            };
            let flat = face_normal(corners.map(f32s));
            for (k, p) in corners.into_iter().enumerate() {
                let normal = mesh.normals.get(3 * t + k).copied().flatten();
                let i = out.push(f32s(p), normal.map_or(flat, f32s));
                out.indices.push(i);
            }
        }
        out
    }

    /// A flat-shaded mesh of indexed triangles (each corner with its triangle's normal);
    /// triangles naming a vertex that does not exist are left out.
    pub fn from_indexed(vertices_m: &[Vector3<f64>], triangles: &[[u32; 3]]) -> Self {
        let mut out = Self::default();
        for triangle in triangles {
            let corner = |i: u32| {
                let v = vertices_m.get(i as usize)?;
                Some([v.x as f32, v.y as f32, v.z as f32])
            };
            let [Some(a), Some(b), Some(c)] = triangle.map(corner) else {
                continue;
            };
            let normal = face_normal([a, b, c]);
            for p in [a, b, c] {
                let i = out.push(p, normal);
                out.indices.push(i);
            }
        }
        out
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
