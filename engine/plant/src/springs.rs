//! Spring laws shared by the environment and the objects' compliant mounts: a spring that
//! hardens beyond a compression, and the linear segment of it in force at a compression.

/// A spring that hardens: with compression x (m, from the rest position under the surface's
/// weight) the spring pushes back with k₁·x up to x = `depth_m`, and k₁·x_h + k₂·(x − x_h) beyond
/// (k₁ the environment's stiffness, k₂ = `stiffness_n_m`; continuous at x_h). The scene's
/// `hardening_depth_m` and `hardened_stiffness_n_m` (and the `bubble_sheet` preset's) are read
/// straight into this type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringHardening {
    /// Compression x_h at which the spring hardens, m (> 0).
    pub depth_m: f64,
    /// Stiffness k₂ beyond it, N/m (> 0).
    pub stiffness_n_m: f64,
}

/// The linear spring in force at compression `compression_m` (m, positive pressed in):
/// (stiffness N/m, rest coordinate m) of `−k·(q − rest)` on the joint coordinate q = −x, for a
/// spring of stiffness k₁ whose rest coordinate is `rest1_m` (the weight preload,
/// [`crate::environment::spring_rest_m`]). Up to the hardening depth (or without hardening) that is (k₁, rest₁);
/// beyond it k₂ and the rest at which k₂ gives the same force as k₁ at x_h, preload included:
/// `k₂·(x + rest₂) = k₁·rest₁ + k₁·x_h + k₂·(x − x_h)`.
pub fn spring_segment(
    k1: f64,
    rest1_m: f64,
    hardening: Option<SpringHardening>,
    compression_m: f64,
) -> (f64, f64) {
    match hardening {
        Some(h) if compression_m > h.depth_m && h.stiffness_n_m > 0.0 => {
            let k2 = h.stiffness_n_m;
            (k2, (k1 * rest1_m + (k1 - k2) * h.depth_m) / k2)
        }
        _ => (k1, rest1_m),
    }
}
