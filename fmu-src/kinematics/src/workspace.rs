//! Preallocated per-link storage shared by all algorithms.

use nalgebra::{Matrix3, Rotation3, Vector3, Vector6};

use crate::algorithms::{BodyConstants, JointConstants, PlaneRotation, SymSpatial};
use crate::{DhJoint, LinkInertia};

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
    /// Gravity `^iR_0 g` in frame i \[m/s²\] (so `accel − gravity` is what an accelerometer
    /// at the origin reads, paper eq. 3 without the lever terms).
    pub gravity: Vector3<f64>,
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
            gravity: Vector3::zeros(),
        }
    }
}

/// Reusable workspace: per-link motions, cached chain constants and the ABA/CRBA
/// intermediates, all in fixed-size arrays (nothing is allocated by the algorithms).
#[derive(Clone, Debug)]
pub struct Workspace<const N: usize> {
    /// Per-link motion, index 0..N−1 = link 1..N.
    pub(crate) links: [LinkMotion; N],
    /// The DH parameters `joint` was computed from (NaN at first, so the first pass always
    /// fills the cache; a changed chain refills it).
    pub(crate) dh_cache: [DhJoint; N],
    /// `Rx(α_{i−1})`, the lever `s_i = [a_{i−1}, 0, d_i]` and `^{i−1}p_i` of `dh_cache`.
    pub(crate) joint: [JointConstants; N],
    /// The link inertias `body` was computed from (NaN at first).
    pub(crate) link_cache: [LinkInertia; N],
    /// Spatial inertia, `I_c + m c× c×ᵀ` and `m c` of `link_cache`.
    pub(crate) body: [BodyConstants; N],
    /// `Rz(θ_i)` of the last evaluated configuration.
    pub(crate) rz: [PlaneRotation; N],
    /// ABA: velocity-product acceleration `c_i = q̇_i [ω_y, −ω_x, 0, v_y, −v_x, 0]` by its four
    /// non-zero entries.
    pub(crate) c: [[f64; 4]; N],
    /// ABA: articulated bias forces `p^A_i`.
    pub(crate) bias_a: [Vector6<f64>; N],
    /// ABA: `^iX_{i−1}ᵀ U_i`, `U_i = I^A_i S_i` carried into frame i−1.
    pub(crate) u_vec: [[f64; 6]; N],
    /// ABA: `1 / D_i`, `D_i = S_iᵀ U_i` (+ armature).
    pub(crate) d_inv: [f64; N],
    /// ABA: `u′_i = τ_i − S_iᵀ p^A_i − U_iᵀ c_i`.
    pub(crate) u: [f64; N],
    /// ABA: articulated inertias `I^A_i` of the last keeping call (see `kept`).
    pub(crate) ia: [SymSpatial; N],
    /// `(q bits, with_rotor)` for which `ia`, `rz`, `u_vec` and `d_inv` hold the position-only
    /// intermediates of an ABA; `None` once anything else wrote them.
    pub(crate) kept: Option<([u64; N], bool)>,
    /// CRBA: motion subspaces `S_i` in the base frame.
    pub(crate) crba_s: [Vector6<f64>; N],
    /// CRBA: `F_i = I^c_i S_i`.
    pub(crate) crba_f: [Vector6<f64>; N],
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
            joint: [JointConstants::IDENTITY; N],
            link_cache: [LinkInertia {
                mass: f64::NAN,
                com: Vector3::repeat(f64::NAN),
                inertia_com: Matrix3::repeat(f64::NAN),
            }; N],
            body: [BodyConstants::ZERO; N],
            rz: [PlaneRotation::IDENTITY; N],
            c: [[0.0; 4]; N],
            bias_a: [Vector6::zeros(); N],
            u_vec: [[0.0; 6]; N],
            d_inv: [0.0; N],
            u: [0.0; N],
            ia: [SymSpatial::default(); N],
            kept: None,
            crba_s: [Vector6::zeros(); N],
            crba_f: [Vector6::zeros(); N],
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

    /// `[sin θ_i, cos θ_i]` of joint `i + 1` (0-based index; `θ_i = q_i + θ_offset,i`) as the
    /// last algorithm run used them.
    ///
    /// # Panics
    /// If `i >= N`.
    pub fn joint_rotation(&self, i: usize) -> [f64; 2] {
        [self.rz[i].s, self.rz[i].c]
    }
}

impl<const N: usize> Default for Workspace<N> {
    fn default() -> Self {
        Self::new()
    }
}
