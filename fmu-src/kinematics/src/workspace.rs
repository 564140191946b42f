//! Preallocated per-link storage shared by all algorithms.

use nalgebra::{Matrix6, Rotation3, Vector3, Vector6};

use crate::DhJoint;

/// Motion of link i after [`crate::forward_kinematics`] (or [`crate::rnea`], [`crate::aba`]).
///
/// Everything but `rotation_to_base` and `position` is written in link frame i.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkMotion {
    /// `^0R_i`: axes of frame i in the base frame.
    pub rotation_to_base: Rotation3<f64>,
    /// `^0p_i`: origin of frame i in the base frame \[m\].
    pub position: Vector3<f64>,
    /// `ω_i` in frame i \[rad/s\] (paper eq. 3b).
    pub omega: Vector3<f64>,
    /// `ω̇_i` in frame i \[rad/s²\] (paper eq. 3c).
    pub omega_dot: Vector3<f64>,
    /// Linear velocity of the origin of frame i, in frame i \[m/s\].
    pub velocity: Vector3<f64>,
    /// Linear acceleration of the origin of frame i, in frame i, WITHOUT gravity \[m/s²\].
    pub accel: Vector3<f64>,
}

impl Default for LinkMotion {
    fn default() -> Self {
        Self {
            rotation_to_base: Rotation3::identity(),
            position: Vector3::zeros(),
            omega: Vector3::zeros(),
            omega_dot: Vector3::zeros(),
            velocity: Vector3::zeros(),
            accel: Vector3::zeros(),
        }
    }
}

/// Reusable workspace: per-link rotations, motions and the ABA/CRBA intermediates, all in
/// fixed-size arrays (nothing is allocated by the algorithms).
#[derive(Clone, Debug)]
pub struct Workspace<const N: usize> {
    /// Per-link motion, index 0..N−1 = link 1..N.
    pub(crate) links: [LinkMotion; N],
    /// The DH parameters the cached values below were computed from (NaN at first, so the
    /// first pass always fills the cache; a changed chain refills it).
    pub(crate) dh_cache: [DhJoint; N],
    /// `(sin α_{i−1}, cos α_{i−1})` of `dh_cache`.
    pub(crate) sin_cos_alpha: [(f64, f64); N],
    /// `^{i−1}p_i` of `dh_cache`.
    pub(crate) origin: [Vector3<f64>; N],
    /// `^{i−1}R_i` of the last evaluated configuration.
    pub(crate) parent_rotation: [Rotation3<f64>; N],
    /// Spatial quantities (angular part first): velocity-product acceleration `c_i` (ABA),
    /// `F_i = I^c_i S_i` (CRBA).
    pub(crate) c: [Vector6<f64>; N],
    /// Articulated-body inertias `I^A_i`.
    pub(crate) inertia_a: [Matrix6<f64>; N],
    /// Articulated bias forces `p^A_i`.
    pub(crate) bias_a: [Vector6<f64>; N],
    /// `U_i = I^A_i S_i`.
    pub(crate) u_vec: [Vector6<f64>; N],
    /// `D_i = S_iᵀ U_i` (+ armature).
    pub(crate) d: [f64; N],
    /// `u_i = τ_i − S_iᵀ p^A_i`.
    pub(crate) u: [f64; N],
    /// Spatial velocities `v_i` (ABA), motion subspaces `S_i` in the base frame (CRBA).
    pub(crate) v: [Vector6<f64>; N],
}

impl<const N: usize> Workspace<N> {
    /// A zeroed workspace for an N-joint chain.
    pub fn new() -> Self {
        Self {
            links: [LinkMotion::default(); N],
            dh_cache: [DhJoint {
                a: f64::NAN,
                alpha: f64::NAN,
                d: f64::NAN,
                theta_offset: f64::NAN,
            }; N],
            sin_cos_alpha: [(0.0, 1.0); N],
            origin: [Vector3::zeros(); N],
            parent_rotation: [Rotation3::identity(); N],
            c: [Vector6::zeros(); N],
            inertia_a: [Matrix6::zeros(); N],
            bias_a: [Vector6::zeros(); N],
            u_vec: [Vector6::zeros(); N],
            d: [0.0; N],
            u: [0.0; N],
            v: [Vector6::zeros(); N],
        }
    }

    /// Motion of link `i + 1` (0-based index) from the last algorithm run.
    ///
    /// # Panics
    /// If `i >= N`.
    pub fn link(&self, i: usize) -> &LinkMotion {
        &self.links[i]
    }

    /// All link motions, link 1..N.
    pub fn links(&self) -> &[LinkMotion; N] {
        &self.links
    }
}

impl<const N: usize> Default for Workspace<N> {
    fn default() -> Self {
        Self::new()
    }
}
