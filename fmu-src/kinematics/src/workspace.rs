//! Preallocated per-link storage shared by all algorithms.

use nalgebra::{DMatrix, Matrix3, Rotation3, Vector3, Vector6};

use crate::algorithms::{
    BodyConstants, JointConstants, PlacementConstants, PlaneRotation, SymSpatial,
};
use crate::{Chain, DhJoint, JointFrame, LinkInertia};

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

/// Reusable workspace for an n-joint chain: per-link motions, cached chain constants, the
/// ABA/CRBA intermediates and the algorithms' results, all allocated once by [`Self::new`]
/// (nothing is allocated by the algorithms while the chain keeps its n).
///
/// An algorithm given a chain of another n first resizes the workspace ([`Self::fit`]), which
/// allocates; `Default` is the empty workspace (n = 0), sized by its first use.
#[derive(Clone, Debug)]
pub struct Workspace {
    /// Per-link motion, index 0..n−1 = link 1..n.
    pub(crate) links: Vec<LinkMotion>,
    /// The joint frames `joint` was computed from (NaN at first, so the first pass always
    /// fills the cache; a changed chain refills it).
    pub(crate) frame_cache: Vec<JointFrame>,
    /// The fixed rotation, the lever `s_i`, `^{i−1}p_i` and `θ_i − q_i` of `frame_cache`.
    pub(crate) joint: Vec<JointConstants>,
    /// A placement's rotation and lever (of `frame_cache`; unused for DH joints).
    pub(crate) placement: Vec<PlacementConstants>,
    /// Whether every joint of `frame_cache` is modified DH (the recursions then run their
    /// DH-only code, `crate::algorithms::DhOnly`).
    pub(crate) all_dh: bool,
    /// The link inertias `body` was computed from (NaN at first).
    pub(crate) link_cache: Vec<LinkInertia>,
    /// Spatial inertia, `I_c + m c× c×ᵀ` and `m c` of `link_cache`.
    pub(crate) body: Vec<BodyConstants>,
    /// `Rz(θ_i)` of the last evaluated configuration.
    pub(crate) rz: Vec<PlaneRotation>,
    /// ABA: velocity-product acceleration `c_i = q̇_i [ω_y, −ω_x, 0, v_y, −v_x, 0]` by its four
    /// non-zero entries.
    pub(crate) c: Vec<[f64; 4]>,
    /// ABA: articulated bias forces `p^A_i`.
    pub(crate) bias_a: Vec<Vector6<f64>>,
    /// ABA: `^iX_{i−1}ᵀ U_i`, `U_i = I^A_i S_i` carried into frame i−1.
    pub(crate) u_vec: Vec<[f64; 6]>,
    /// ABA: `1 / D_i`, `D_i = S_iᵀ U_i` (+ armature).
    pub(crate) d_inv: Vec<f64>,
    /// ABA: `u′_i = τ_i − S_iᵀ p^A_i − U_iᵀ c_i`.
    pub(crate) u: Vec<f64>,
    /// ABA: articulated inertias `I^A_i` of the last keeping call (see `kept`).
    pub(crate) ia: Vec<SymSpatial>,
    /// `Some(with_rotor)` while `ia`, `rz`, `u_vec` and `d_inv` hold the position-only
    /// intermediates of an ABA at the positions whose bits are `kept_q`; `None` once anything
    /// else wrote them.
    pub(crate) kept: Option<bool>,
    /// The bits of the positions of `kept`.
    pub(crate) kept_q: Vec<u64>,
    /// CRBA: motion subspaces `S_i` in the base frame.
    pub(crate) crba_s: Vec<Vector6<f64>>,
    /// CRBA: `F_i = I^c_i S_i`.
    pub(crate) crba_f: Vec<Vector6<f64>>,
    /// RNEA's result `τ`.
    pub(crate) tau: Vec<f64>,
    /// ABA's result `q̈`.
    pub(crate) qdd: Vec<f64>,
    /// CRBA's result `M(q)`, n × n.
    pub(crate) mass: DMatrix<f64>,
}

impl Workspace {
    /// A zeroed workspace for an n-joint chain.
    pub fn new(n: usize) -> Self {
        let nan_joint = JointFrame::Dh(DhJoint {
            a: f64::NAN,
            alpha: f64::NAN,
            d: f64::NAN,
            theta_offset: f64::NAN,
        });
        let nan_link = LinkInertia {
            mass: f64::NAN,
            com: Vector3::repeat(f64::NAN),
            inertia_com: Matrix3::repeat(f64::NAN),
        };
        Self {
            links: vec![LinkMotion::default(); n],
            frame_cache: vec![nan_joint; n],
            joint: vec![JointConstants::IDENTITY; n],
            placement: vec![PlacementConstants::NONE; n],
            all_dh: true,
            link_cache: vec![nan_link; n],
            body: vec![BodyConstants::ZERO; n],
            rz: vec![PlaneRotation::IDENTITY; n],
            c: vec![[0.0; 4]; n],
            bias_a: vec![Vector6::zeros(); n],
            u_vec: vec![[0.0; 6]; n],
            d_inv: vec![0.0; n],
            u: vec![0.0; n],
            ia: vec![SymSpatial::default(); n],
            kept: None,
            kept_q: vec![0; n],
            crba_s: vec![Vector6::zeros(); n],
            crba_f: vec![Vector6::zeros(); n],
            tau: vec![0.0; n],
            qdd: vec![0.0; n],
            mass: DMatrix::zeros(n, n),
        }
    }

    /// A zeroed workspace sized for `chain`.
    pub fn for_chain(chain: &Chain) -> Self {
        Self::new(chain.n())
    }

    /// The number of links the workspace is sized for.
    pub fn n(&self) -> usize {
        self.links.len()
    }

    /// Resizes the workspace for an n-joint chain (a fresh one) unless it has that size
    /// already; the algorithms call it first.
    pub fn fit(&mut self, n: usize) {
        if self.n() != n {
            *self = Self::new(n);
        }
    }

    /// Motion of link `i + 1` (0-based index) from the last algorithm run.
    ///
    /// # Panics
    /// If `i >= n`.
    pub fn link(&self, i: usize) -> &LinkMotion {
        &self.links[i]
    }

    /// All link motions, link 1..n.
    pub fn links(&self) -> &[LinkMotion] {
        &self.links
    }

    /// `[sin θ_i, cos θ_i]` of joint `i + 1` (0-based index; `θ_i = q_i + θ_offset,i`) as the
    /// last algorithm run used them.
    ///
    /// # Panics
    /// If `i >= n`.
    pub fn joint_rotation(&self, i: usize) -> [f64; 2] {
        [self.rz[i].s, self.rz[i].c]
    }
}

impl Default for Workspace {
    /// The empty workspace (n = 0), sized by its first use.
    fn default() -> Self {
        Self::new(0)
    }
}
