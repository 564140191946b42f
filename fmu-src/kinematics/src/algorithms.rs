//! Forward kinematics, sensor specific force, RNEA, ABA, CRBA and energies.
//!
//! All functions take the chain by reference and a [`Workspace`] for their intermediates; none
//! allocates once the workspace is sized for the chain ([`Workspace::for_chain`]). Joint
//! vectors `q, qd, qdd, tau` are anything that reads as `&[f64]` of length n (a slice, a `Vec`,
//! a `DVector`, an `SVector`: `AsRef<[f64]>`), joint 1..n; results (`τ`, `q̈`, `M`) are returned
//! by reference into the workspace (Pinocchio's `data.tau`, `data.ddq`, `data.M`).
//!
//! # Panics
//! Every function panics if a joint vector's length is not the chain's n. A workspace sized for
//! another n is resized first (which allocates; size it once for the chain).
//!
//! # Structure exploited on the hot paths
//! Every joint is a revolute joint about its own z axis and the transform from frame i−1 to
//! frame i factors into elementary steps: `^{i−1}R_i = F_i Rz(θ_i)`, `^{i−1}p_i = F_i s_i`, with
//! the fixed rotation `F_i` and the lever `s_i` (in the axes after `F_i`). In modified DH
//! `F_i = Rx(α_{i−1})` and `s_i = [a_{i−1}, 0, d_i]ᵀ`; for a placement `(R, p)`, `F_i = R` and
//! `s_i = Rᵀ p` (three entries). For DH no 3×3 rotation matrix is ever multiplied in the
//! recursions: a vector is turned by two plane rotations (4 products each) and shifted by a
//! lever arm with two non-zero entries, and a spatial inertia `Xᵀ I X` is carried to the parent
//! by a rotation in the x–y plane (θ_i), a shift by `s_i` and a rotation in the y–z plane
//! (α_{i−1}), each on the 21 entries of the symmetric 6×6 matrix ([`SymSpatial`]); a placement's
//! `F_i` is applied as a full 3×3 rotation and its lever with its three entries. The motion
//! subspace is `S = e_z` (index 2), so `U = I^A S` is a column and `D = Sᵀ U` an entry. `F_i`
//! (for DH `sin α`, `cos α`), `s_i` and the links' spatial inertias are cached in the workspace
//! (refreshed when the chain changes).

use nalgebra::{DMatrix, Matrix3, Rotation3, SMatrix, Vector3};

use crate::spatial::{cross_force, join, skew, spatial_inertia};
use crate::{Chain, JointFrame, LinkMotion, SensorPose, Workspace};

/// How much of the forward recursion to run.
const POSITION: u8 = 0;
const VELOCITY: u8 = 1;
const ACCELERATION: u8 = 2;

/// `(sin x, cos x)` to within an ulp, without the C library on the common path: Cody–Waite
/// reduction by π/2 (in up to three steps, as fdlibm's `__ieee754_rem_pio2` for medium
/// arguments) and fdlibm's polynomial kernels on [−π/4, π/4]. Arguments beyond 1e5 in magnitude
/// and non-finite ones go to `f64::sin_cos`. (The kernels and constants — bit for bit, written
/// here in their shortest decimals — are those of fdlibm,
/// Copyright © 1993 Sun Microsystems, "freely distributable"; FreeBSD's form of `__kernel_cos`.)
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    use std::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = 1.570_796_326_734_125_6; // first 33 bits of π/2
    const PIO2_1T: f64 = 6.077_100_506_506_192e-11; // π/2 − PIO2_1
    const PIO2_2: f64 = 6.077_100_506_303_966e-11; // second 33 bits of π/2
    const PIO2_2T: f64 = 2.022_266_248_795_950_6e-21; // π/2 − (PIO2_1 + PIO2_2)
    const PIO2_3: f64 = 2.022_266_248_711_166_5e-21; // third 33 bits of π/2
    const PIO2_3T: f64 = 8.478_427_660_368_9e-32; // π/2 − (PIO2_1 + PIO2_2 + PIO2_3)
    const TO_INT: f64 = 1.5 / f64::EPSILON; // 1.5·2⁵²: (v + TO_INT) − TO_INT rounds v to an integer
    let ax = x.abs();
    if ax <= std::f64::consts::FRAC_PI_4 {
        if x == 0.0 {
            return (x, 1.0);
        }
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    if ax >= 1.0e5 || ax.is_nan() {
        return x.sin_cos();
    }
    let n = (x * FRAC_2_PI + TO_INT) - TO_INT;
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i64;
    let ex = exponent(x);
    let mut r = x - n * PIO2_1;
    let mut w = n * PIO2_1T;
    let mut y0 = r - w;
    if ex - exponent(y0) > 16 {
        // Cancellation: x is close to a multiple of π/2, take the next bits of π/2.
        let t = r;
        w = n * PIO2_2;
        r = t - w;
        w = n * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            let t = r;
            w = n * PIO2_3;
            r = t - w;
            w = n * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// fdlibm's `__kernel_sin(x, y)`: `sin(x + y)` for |x| ≤ π/4, `y` the tail of the reduced
/// argument.
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    const S1: f64 = -1.666_666_666_666_663_2e-1;
    const S2: f64 = 8.333_333_333_322_49e-3;
    const S3: f64 = -1.984_126_982_985_795e-4;
    const S4: f64 = 2.755_731_370_707_006_8e-6;
    const S5: f64 = -2.505_076_025_340_686_3e-8;
    const S6: f64 = 1.589_690_995_211_55e-10;
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// fdlibm's `__kernel_cos(x, y)` (FreeBSD form): `cos(x + y)` for |x| ≤ π/4.
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = 4.166_666_666_666_66e-2;
    const C2: f64 = -1.388_888_888_887_411e-3;
    const C3: f64 = 2.480_158_728_947_673e-5;
    const C4: f64 = -2.755_731_435_139_066_3e-7;
    const C5: f64 = 2.087_572_321_298_175e-9;
    const C6: f64 = -1.135_964_755_778_819_5e-11;
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// A rotation about a coordinate axis by an angle with `(sin, cos) = (s, c)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PlaneRotation {
    /// `sin` of the angle.
    pub(crate) s: f64,
    /// `cos` of the angle.
    pub(crate) c: f64,
}

impl PlaneRotation {
    /// The identity.
    pub(crate) const IDENTITY: Self = Self { s: 0.0, c: 1.0 };

    #[inline(always)]
    fn new(angle: f64) -> Self {
        let (s, c) = sin_cos(angle);
        Self { s, c }
    }

    /// `Rz v`.
    #[inline(always)]
    fn rz(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.c * v.x - self.s * v.y,
            self.s * v.x + self.c * v.y,
            v.z,
        )
    }

    /// `Rzᵀ v`.
    #[inline(always)]
    fn rz_t(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.c * v.x + self.s * v.y,
            -self.s * v.x + self.c * v.y,
            v.z,
        )
    }

    /// `Rx v`.
    #[inline(always)]
    fn rx(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            v.x,
            self.c * v.y - self.s * v.z,
            self.s * v.y + self.c * v.z,
        )
    }

    /// `Rxᵀ v`.
    #[inline(always)]
    fn rx_t(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            v.x,
            self.c * v.y + self.s * v.z,
            -self.s * v.y + self.c * v.z,
        )
    }
}

/// The fixed rotation `F_i` as the recursions apply it. For DH, `Rx(α_{i−1})`: the exact
/// identity for `α = 0`, an exact signed permutation for `α = ±π/2` (`cos α` is 6e-17 in
/// floating point: dropping it is a change below rounding), the plane rotation otherwise; for a
/// placement, its rotation matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Twist {
    /// `α = 0`.
    Zero,
    /// `α = +π/2`: `Rx v = [v_x, −v_z, v_y]`.
    PlusQuarter,
    /// `α = −π/2`: `Rx v = [v_x, v_z, −v_y]`.
    MinusQuarter,
    /// Any other `α`.
    General(PlaneRotation),
    /// A placement's rotation `R` (any rotation; its lever has three entries): the matrix and
    /// the lever are the joint's [`PlacementConstants`].
    Rotation,
}

impl Twist {
    fn new(alpha: f64) -> Self {
        let r = PlaneRotation::new(alpha);
        if r.s == 0.0 && r.c == 1.0 {
            Self::Zero
        } else if r.c.abs() < 2e-16 && r.s == 1.0 {
            Self::PlusQuarter
        } else if r.c.abs() < 2e-16 && r.s == -1.0 {
            Self::MinusQuarter
        } else {
            Self::General(r)
        }
    }
}

/// The operations of the fixed rotation `F` (`Rx(α)` for DH) and the lever `s` the recursions
/// need, implemented per [`Twist`] case so that each case compiles to its own straight-line
/// code. The lever operations default to the DH lever `s = [a, 0, d]`; a placement's
/// ([`FixedRotation`]) has three entries.
trait TwistOps: Copy {
    /// `F v`.
    fn rx(self, v: &Vector3<f64>) -> Vector3<f64>;
    /// `Fᵀ v`.
    fn rx_t(self, v: &Vector3<f64>) -> Vector3<f64>;
    /// The columns of `R F` from the columns of `R`.
    fn right_mul(
        self,
        c0: &Vector3<f64>,
        c1: &Vector3<f64>,
        c2: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>);
    /// `X ← F X Fᵀ` blockwise on a spatial inertia.
    fn congruence(self, x: &mut SymSpatial);
    /// `s × v` for the joint's lever.
    #[inline(always)]
    fn lever_cross(self, j: &JointConstants, v: &Vector3<f64>) -> Vector3<f64> {
        j.lever_cross(v)
    }
    /// Moves the reference point of `x` by the joint's lever (see [`SymSpatial::translate`]).
    #[inline(always)]
    fn translate(self, x: &mut SymSpatial, j: &JointConstants) {
        x.translate(j);
    }
    /// `R F s` from the columns `c0, c1, c2` of `R F`.
    #[inline(always)]
    fn lever_through(
        self,
        j: &JointConstants,
        c0: &Vector3<f64>,
        _c1: &Vector3<f64>,
        c2: &Vector3<f64>,
    ) -> Vector3<f64> {
        c0 * j.sx + c2 * j.sz
    }
}

impl TwistOps for PlaneRotation {
    #[inline(always)]
    fn rx(self, v: &Vector3<f64>) -> Vector3<f64> {
        PlaneRotation::rx(&self, v)
    }
    #[inline(always)]
    fn rx_t(self, v: &Vector3<f64>) -> Vector3<f64> {
        PlaneRotation::rx_t(&self, v)
    }
    #[inline(always)]
    fn right_mul(
        self,
        c0: &Vector3<f64>,
        c1: &Vector3<f64>,
        c2: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        (*c0, c1 * self.c + c2 * self.s, c2 * self.c - c1 * self.s)
    }
    #[inline(always)]
    fn congruence(self, x: &mut SymSpatial) {
        x.rotate::<1, 2, 0>(&self);
    }
}

/// `α = 0`.
#[derive(Clone, Copy)]
struct NoTwist;

impl TwistOps for NoTwist {
    #[inline(always)]
    fn rx(self, v: &Vector3<f64>) -> Vector3<f64> {
        *v
    }
    #[inline(always)]
    fn rx_t(self, v: &Vector3<f64>) -> Vector3<f64> {
        *v
    }
    #[inline(always)]
    fn right_mul(
        self,
        c0: &Vector3<f64>,
        c1: &Vector3<f64>,
        c2: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        (*c0, *c1, *c2)
    }
    #[inline(always)]
    fn congruence(self, _: &mut SymSpatial) {}
}

/// `α = +π/2` (`PLUS`) or `−π/2`: `Rx e_y = ±e_z`, `Rx e_z = ∓e_y`.
#[derive(Clone, Copy)]
struct QuarterTwist<const PLUS: bool>;

impl<const PLUS: bool> TwistOps for QuarterTwist<PLUS> {
    #[inline(always)]
    fn rx(self, v: &Vector3<f64>) -> Vector3<f64> {
        if PLUS {
            Vector3::new(v.x, -v.z, v.y)
        } else {
            Vector3::new(v.x, v.z, -v.y)
        }
    }
    #[inline(always)]
    fn rx_t(self, v: &Vector3<f64>) -> Vector3<f64> {
        if PLUS {
            Vector3::new(v.x, v.z, -v.y)
        } else {
            Vector3::new(v.x, -v.z, v.y)
        }
    }
    #[inline(always)]
    fn right_mul(
        self,
        c0: &Vector3<f64>,
        c1: &Vector3<f64>,
        c2: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        if PLUS {
            (*c0, *c2, -c1)
        } else {
            (*c0, -c2, *c1)
        }
    }
    #[inline(always)]
    fn congruence(self, x: &mut SymSpatial) {
        // The plane-rotation formulas with c = 0, s = ±1 (P = y, Q = z, O = x).
        let sign = |v: f64| if PLUS { v } else { -v };
        let quarter_sym = |a: &mut [f64; 6]| {
            let (pp, pq, qq, po, qo) = (
                a[sym(1, 1)],
                a[sym(1, 2)],
                a[sym(2, 2)],
                a[sym(1, 0)],
                a[sym(2, 0)],
            );
            a[sym(1, 1)] = qq;
            a[sym(2, 2)] = pp;
            a[sym(1, 2)] = -pq;
            a[sym(1, 0)] = sign(-qo);
            a[sym(2, 0)] = sign(po);
        };
        quarter_sym(&mut x.a);
        quarter_sym(&mut x.m);
        let b = &mut x.b;
        let (pp, pq, qp, qq) = (b[1][1], b[1][2], b[2][1], b[2][2]);
        let (po, qo, op, oq) = (b[1][0], b[2][0], b[0][1], b[0][2]);
        b[1][1] = qq;
        b[2][2] = pp;
        b[1][2] = -qp;
        b[2][1] = -pq;
        b[1][0] = sign(-qo);
        b[2][0] = sign(po);
        b[0][1] = sign(-oq);
        b[0][2] = sign(op);
    }
}

/// A placement's fixed rotation `F = R` (a full 3×3 rotation) and its three-entry lever
/// `s = Rᵀ p`, cached per joint in the workspace (unused, identity and zero, for a DH joint: its
/// twist and lever are in [`JointConstants`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PlacementConstants {
    /// `F = R`.
    pub(crate) rotation: Matrix3<f64>,
    /// `s = Rᵀ p`.
    pub(crate) lever: Vector3<f64>,
}

impl PlacementConstants {
    pub(crate) const NONE: Self = Self {
        rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        lever: Vector3::new(0.0, 0.0, 0.0),
    };
}

/// The [`TwistOps`] of a placement (its [`PlacementConstants`]).
#[derive(Clone, Copy)]
struct FixedRotation(PlacementConstants);

impl TwistOps for FixedRotation {
    #[inline(always)]
    fn rx(self, v: &Vector3<f64>) -> Vector3<f64> {
        self.0.rotation * v
    }
    #[inline(always)]
    fn rx_t(self, v: &Vector3<f64>) -> Vector3<f64> {
        self.0.rotation.tr_mul(v)
    }
    #[inline(always)]
    fn right_mul(
        self,
        c0: &Vector3<f64>,
        c1: &Vector3<f64>,
        c2: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let f = &self.0.rotation;
        let col = |k: usize| c0 * f[(0, k)] + c1 * f[(1, k)] + c2 * f[(2, k)];
        (col(0), col(1), col(2))
    }
    #[inline(always)]
    fn congruence(self, x: &mut SymSpatial) {
        x.rotate_by(&self.0.rotation);
    }
    #[inline(always)]
    fn lever_cross(self, _: &JointConstants, v: &Vector3<f64>) -> Vector3<f64> {
        self.0.lever.cross(v)
    }
    #[inline(always)]
    fn translate(self, x: &mut SymSpatial, _: &JointConstants) {
        x.translate_by(&self.0.lever);
    }
    #[inline(always)]
    fn lever_through(
        self,
        _: &JointConstants,
        c0: &Vector3<f64>,
        c1: &Vector3<f64>,
        c2: &Vector3<f64>,
    ) -> Vector3<f64> {
        let s = &self.0.lever;
        c0 * s.x + c1 * s.y + c2 * s.z
    }
}

/// Which kinds of joint a chain has: [`DhOnly`] (every joint modified DH) or [`AnyJoint`]. The
/// recursions are compiled for each: without placements the loops carry no code for them (a
/// placement's full-rotation arm in the dispatch of [`with_twist!`] costs the DH path ~10 %
/// through register pressure). The workspace knows which applies (`Workspace::all_dh`).
pub(crate) trait Kinds {
    /// Whether a joint may be a placement.
    const PLACEMENTS: bool;
}

/// Every joint modified DH.
pub(crate) struct DhOnly;

impl Kinds for DhOnly {
    const PLACEMENTS: bool = false;
}

/// DH joints and placements.
pub(crate) struct AnyJoint;

impl Kinds for AnyJoint {
    const PLACEMENTS: bool = true;
}

/// Runs `$body` with `$k` the [`Kinds`] of the workspace's chain (`$ws.all_dh`).
macro_rules! by_kinds {
    ($ws:expr, $k:ident => $body:expr) => {
        if $ws.all_dh {
            type $k = DhOnly;
            $body
        } else {
            type $k = AnyJoint;
            $body
        }
    };
}

/// Runs `$body` with `$t` bound to the [`TwistOps`] implementation of `$twist`; `$placement`
/// (the joint's [`PlacementConstants`], evaluated for a placement only) gives a placement's.
/// For the kinds `$k` = [`DhOnly`] a placement's arm is the identity's code: never run (such a
/// chain has no placement), it keeps the arms' code to the DH cases.
macro_rules! with_twist {
    ($k:ty, $twist:expr, $placement:expr, $t:ident => $body:expr) => {
        match $twist {
            Twist::Zero => {
                let $t = NoTwist;
                $body
            }
            Twist::PlusQuarter => {
                let $t = QuarterTwist::<true>;
                $body
            }
            Twist::MinusQuarter => {
                let $t = QuarterTwist::<false>;
                $body
            }
            Twist::General(r) => {
                let $t = r;
                $body
            }
            Twist::Rotation if <$k as Kinds>::PLACEMENTS => {
                let $t = FixedRotation($placement);
                $body
            }
            Twist::Rotation => {
                let $t = NoTwist;
                $body
            }
        }
    };
}

/// Per-joint constants of the joint frame, cached in the workspace (a placement's rotation
/// and lever are its [`PlacementConstants`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct JointConstants {
    /// The fixed rotation `F_i` (`Rx(α_{i−1})` for DH).
    pub(crate) twist: Twist,
    /// x entry of the DH lever `s_i = [a_{i−1}, 0, d_i]` (in the axes after `Rx(α_{i−1})`).
    pub(crate) sx: f64,
    /// z entry of the DH lever.
    pub(crate) sz: f64,
    /// `^{i−1}p_i` (`F_i s_i`; for DH [`crate::DhJoint::origin`], for a placement its
    /// translation).
    pub(crate) origin: Vector3<f64>,
    /// `θ_i − q_i` ([`JointFrame::theta_offset`]).
    pub(crate) theta_offset: f64,
}

impl JointConstants {
    pub(crate) const IDENTITY: Self = Self {
        twist: Twist::Zero,
        sx: 0.0,
        sz: 0.0,
        origin: Vector3::new(0.0, 0.0, 0.0),
        theta_offset: 0.0,
    };

    /// The constants of a joint frame, and a placement's rotation and lever
    /// ([`PlacementConstants::NONE`] for a DH joint).
    pub(crate) fn of(frame: &JointFrame) -> (Self, PlacementConstants) {
        match frame {
            JointFrame::Dh(joint) => (
                Self {
                    twist: Twist::new(joint.alpha),
                    sx: joint.a,
                    sz: joint.d,
                    origin: joint.origin(),
                    theta_offset: joint.theta_offset,
                },
                PlacementConstants::NONE,
            ),
            JointFrame::Placement {
                rotation,
                translation,
            } => {
                let f = *rotation.matrix();
                (
                    Self {
                        twist: Twist::Rotation,
                        sx: 0.0,
                        sz: 0.0,
                        origin: *translation,
                        theta_offset: 0.0,
                    },
                    PlacementConstants {
                        rotation: f,
                        lever: f.tr_mul(translation),
                    },
                )
            }
        }
    }

    /// `^iX_{i−1}ᵀ f`: a spatial force `[n; f]` from frame i into frame i−1 (`Rz(θ)`, shift by
    /// the lever, `Rx(α)`).
    #[inline(always)]
    fn force_to_parent<T: TwistOps>(&self, t: T, rz: &PlaneRotation, x: &[f64; 6]) -> [f64; 6] {
        let n = rz.rz(&Vector3::new(x[0], x[1], x[2]));
        let f = rz.rz(&Vector3::new(x[3], x[4], x[5]));
        let n = t.rx(&(n + t.lever_cross(self, &f)));
        let f = t.rx(&f);
        [n.x, n.y, n.z, f.x, f.y, f.z]
    }

    /// `s × v` for the DH lever `s = [a, 0, d]`.
    #[inline(always)]
    fn lever_cross(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(-self.sz * v.y, self.sz * v.x - self.sx * v.z, self.sx * v.y)
    }
}

/// Index of `(i, j)` in a packed symmetric 3×3 (upper triangle row by row:
/// xx, xy, xz, yy, yz, zz).
const fn sym(i: usize, j: usize) -> usize {
    let (i, j) = if i <= j { (i, j) } else { (j, i) };
    i * (5 - i) / 2 + j
}

/// A symmetric spatial (rigid-body or articulated) inertia `[A, B; Bᵀ, M]` by its 21 distinct
/// entries: `A`, `M` packed symmetric (see [`sym`]), `B` row by row.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub(crate) struct SymSpatial {
    a: [f64; 6],
    b: [[f64; 3]; 3],
    m: [f64; 6],
}

/// `R X Rᵀ` for a symmetric 3×3 `X` (packed) and the rotation `R` in the plane of axes
/// `(P, Q)` (`R e_P = c e_P + s e_Q`, `R e_Q = −s e_P + c e_Q`); axis `O` is fixed.
#[inline(always)]
fn rotate_sym<const P: usize, const Q: usize, const O: usize>(
    x: &mut [f64; 6],
    r: &PlaneRotation,
    (cc, ss, cs): (f64, f64, f64),
) {
    let (pp, pq, qq) = (x[sym(P, P)], x[sym(P, Q)], x[sym(Q, Q)]);
    let (po, qo) = (x[sym(P, O)], x[sym(Q, O)]);
    let cs_pq = 2.0 * cs * pq;
    x[sym(P, P)] = cc * pp - cs_pq + ss * qq;
    x[sym(Q, Q)] = ss * pp + cs_pq + cc * qq;
    x[sym(P, Q)] = cs * (pp - qq) + (cc - ss) * pq;
    x[sym(P, O)] = r.c * po - r.s * qo;
    x[sym(Q, O)] = r.s * po + r.c * qo;
}

/// `R X Rᵀ` for a general 3×3 `X` (row by row), `R` as in [`rotate_sym`].
#[inline(always)]
fn rotate_gen<const P: usize, const Q: usize, const O: usize>(
    x: &mut [[f64; 3]; 3],
    r: &PlaneRotation,
    (cc, ss, cs): (f64, f64, f64),
) {
    let (pp, pq, qp, qq) = (x[P][P], x[P][Q], x[Q][P], x[Q][Q]);
    let (po, qo, op, oq) = (x[P][O], x[Q][O], x[O][P], x[O][Q]);
    let cs_sum = cs * (pq + qp);
    let cs_diff = cs * (pp - qq);
    x[P][P] = cc * pp - cs_sum + ss * qq;
    x[Q][Q] = ss * pp + cs_sum + cc * qq;
    x[P][Q] = cs_diff + cc * pq - ss * qp;
    x[Q][P] = cs_diff - ss * pq + cc * qp;
    x[P][O] = r.c * po - r.s * qo;
    x[Q][O] = r.s * po + r.c * qo;
    x[O][P] = r.c * op - r.s * oq;
    x[O][Q] = r.s * op + r.c * oq;
}

impl SymSpatial {
    /// The rigid-body inertia `[I_c + m c× c×ᵀ, m c×; m c×ᵀ, m 1]` from its 6×6 matrix.
    fn from_matrix(i: &SMatrix<f64, 6, 6>) -> Self {
        Self {
            a: [
                i[(0, 0)],
                i[(0, 1)],
                i[(0, 2)],
                i[(1, 1)],
                i[(1, 2)],
                i[(2, 2)],
            ],
            b: std::array::from_fn(|r| std::array::from_fn(|c| i[(r, 3 + c)])),
            m: [
                i[(3, 3)],
                i[(3, 4)],
                i[(3, 5)],
                i[(4, 4)],
                i[(4, 5)],
                i[(5, 5)],
            ],
        }
    }

    /// Adds 1 to the first entry (tests: a visibly wrong inertia).
    #[cfg(test)]
    pub(crate) fn spoil(&mut self) {
        self.a[0] += 1.0;
    }

    /// `X e_z`, the column of the joint axis: `U = I S` for `S = e_z`.
    #[inline(always)]
    fn column_z(&self) -> [f64; 6] {
        [
            self.a[2],
            self.a[4],
            self.a[5],
            self.b[2][0],
            self.b[2][1],
            self.b[2][2],
        ]
    }

    /// `self −= u wᵀ` on the 21 distinct entries (`u wᵀ` symmetric by construction).
    #[inline(always)]
    fn sub_outer(&mut self, u: &[f64; 6], w: &[f64; 6]) {
        for i in 0..3 {
            for j in i..3 {
                self.a[sym(i, j)] -= u[i] * w[j];
                self.m[sym(i, j)] -= u[3 + i] * w[3 + j];
            }
            for j in 0..3 {
                self.b[i][j] -= u[i] * w[3 + j];
            }
        }
    }

    /// `X c` for a motion vector with zero z entries, `c = [c0, c1, 0, c3, c4, 0]`.
    #[inline(always)]
    fn mul_planar(&self, c: &[f64; 4]) -> [f64; 6] {
        let (a, b, m) = (&self.a, &self.b, &self.m);
        [
            a[0] * c[0] + a[1] * c[1] + b[0][0] * c[2] + b[0][1] * c[3],
            a[1] * c[0] + a[3] * c[1] + b[1][0] * c[2] + b[1][1] * c[3],
            a[2] * c[0] + a[4] * c[1] + b[2][0] * c[2] + b[2][1] * c[3],
            b[0][0] * c[0] + b[1][0] * c[1] + m[0] * c[2] + m[1] * c[3],
            b[0][1] * c[0] + b[1][1] * c[1] + m[1] * c[2] + m[3] * c[3],
            b[0][2] * c[0] + b[1][2] * c[1] + m[2] * c[2] + m[4] * c[3],
        ]
    }

    /// `R X Rᵀ` blockwise for the plane rotation `r` in axes `(P, Q)`.
    #[inline(always)]
    fn rotate<const P: usize, const Q: usize, const O: usize>(&mut self, r: &PlaneRotation) {
        let k = (r.c * r.c, r.s * r.s, r.c * r.s);
        rotate_sym::<P, Q, O>(&mut self.a, r, k);
        rotate_gen::<P, Q, O>(&mut self.b, r, k);
        rotate_sym::<P, Q, O>(&mut self.m, r, k);
    }

    /// Moves the reference point from the child origin to the parent origin, the child origin
    /// being at `s = [sx, 0, sz]` (same axes): `B ← B + s× M`, `A ← A + s× Bᵀ − B_new s×`.
    /// Dispatches on which lever entries are non-zero (the products with an exact zero are
    /// skipped).
    #[inline(always)]
    fn translate(&mut self, j: &JointConstants) {
        match (j.sx != 0.0, j.sz != 0.0) {
            (true, true) => self.translate_with::<true, true>(j.sx, j.sz),
            (false, true) => self.translate_with::<false, true>(j.sx, j.sz),
            (true, false) => self.translate_with::<true, false>(j.sx, j.sz),
            (false, false) => {}
        }
    }

    #[inline(always)]
    fn translate_with<const X: bool, const Z: bool>(&mut self, sx: f64, sz: f64) {
        let b1 = self.b;
        let m = &self.m;
        // B₂ = B₁ + s× M; rows of s× M: [−sz M₁ⱼ, sz M₀ⱼ − sx M₂ⱼ, sx M₁ⱼ].
        let mut b2 = b1;
        for c in 0..3 {
            if Z {
                b2[0][c] -= sz * m[sym(1, c)];
                b2[1][c] += sz * m[sym(0, c)];
            }
            if X {
                b2[1][c] -= sx * m[sym(2, c)];
                b2[2][c] += sx * m[sym(1, c)];
            }
        }
        // A₂ = A₁ + s× B₁ᵀ − B₂ s× (upper triangle), collected by lever entry:
        // (s× B₁ᵀ)(i, j) = [−sz B₁(j,1), sz B₁(j,0) − sx B₁(j,2), sx B₁(j,1)]ᵢ,
        // (B₂ s×)(i, j) = [sz B₂(i,1), sx B₂(i,2) − sz B₂(i,0), −sx B₂(i,1)]ⱼ.
        let a = &mut self.a;
        if Z {
            a[sym(0, 0)] -= sz * (b1[0][1] + b2[0][1]);
            a[sym(0, 1)] += sz * (b2[0][0] - b1[1][1]);
            a[sym(0, 2)] -= sz * b1[2][1];
            a[sym(1, 1)] += sz * (b1[1][0] + b2[1][0]);
            a[sym(1, 2)] += sz * b1[2][0];
        }
        if X {
            a[sym(0, 1)] -= sx * b2[0][2];
            a[sym(0, 2)] += sx * b2[0][1];
            a[sym(1, 1)] -= sx * (b1[1][2] + b2[1][2]);
            a[sym(1, 2)] += sx * (b2[1][1] - b1[2][2]);
            a[sym(2, 2)] += sx * (b1[2][1] + b2[2][1]);
        }
        self.b = b2;
    }

    /// `^iX_λᵀ X ^iX_λ`: the inertia from child frame i into its parent frame.
    #[inline(always)]
    fn move_to_parent<T: TwistOps>(&mut self, j: &JointConstants, t: T, rz: &PlaneRotation) {
        self.rotate::<0, 1, 2>(rz);
        t.translate(self, j);
        t.congruence(self);
    }

    /// The blocks `(A, B, M)` as matrices.
    fn blocks(&self) -> (Matrix3<f64>, Matrix3<f64>, Matrix3<f64>) {
        let unpack = |x: &[f64; 6]| Matrix3::from_fn(|i, j| x[sym(i, j)]);
        let b = Matrix3::from_fn(|i, j| self.b[i][j]);
        (unpack(&self.a), b, unpack(&self.m))
    }

    /// Sets the blocks from matrices (`A`, `M` by their upper triangles).
    fn set_blocks(&mut self, a: &Matrix3<f64>, b: &Matrix3<f64>, m: &Matrix3<f64>) {
        for i in 0..3 {
            for j in i..3 {
                self.a[sym(i, j)] = a[(i, j)];
                self.m[sym(i, j)] = m[(i, j)];
            }
            for j in 0..3 {
                self.b[i][j] = b[(i, j)];
            }
        }
    }

    /// `X ← F X Fᵀ` blockwise for a general rotation `F` (a placement's).
    fn rotate_by(&mut self, f: &Matrix3<f64>) {
        let (a, b, m) = self.blocks();
        let turn = |x: &Matrix3<f64>| f * x * f.transpose();
        self.set_blocks(&turn(&a), &turn(&b), &turn(&m));
    }

    /// [`Self::translate`] for a general lever `s` (three entries): `B ← B + s× M`,
    /// `A ← A + s× Bᵀ − B_new s×`.
    fn translate_by(&mut self, s: &Vector3<f64>) {
        let (a, b, m) = self.blocks();
        let sx = skew(s);
        let b2 = b + sx * m;
        let a2 = a + sx * b.transpose() - b2 * sx;
        self.set_blocks(&a2, &b2, &m);
    }

    /// `self ← base + self` entry by entry (floating-point addition commutes: the same numbers
    /// as `base`'s copy plus `self`, what the ABA computed before it updated in place).
    #[inline(always)]
    fn add_to(&mut self, base: &Self) {
        for k in 0..6 {
            self.a[k] += base.a[k];
            self.m[k] += base.m[k];
        }
        for r in 0..3 {
            for c in 0..3 {
                self.b[r][c] += base.b[r][c];
            }
        }
    }
}

/// Rigid-body data of one link cached in the workspace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BodyConstants {
    /// Spatial inertia at the link frame origin.
    pub(crate) inertia: SymSpatial,
    /// `A = I_c + m c× c×ᵀ` as a matrix.
    pub(crate) a: Matrix3<f64>,
    /// First moment `h = m c`.
    pub(crate) h: Vector3<f64>,
    /// Mass `m`.
    pub(crate) mass: f64,
}

impl BodyConstants {
    pub(crate) const ZERO: Self = Self {
        inertia: SymSpatial {
            a: [0.0; 6],
            b: [[0.0; 3]; 3],
            m: [0.0; 6],
        },
        a: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        h: Vector3::new(0.0, 0.0, 0.0),
        mass: 0.0,
    };
}

/// The bits in which two joint frames differ (0: identical, NaN included; another kind of frame
/// differs always).
#[inline(always)]
fn frame_bits_differ(a: &JointFrame, b: &JointFrame) -> u64 {
    let bits = |x: f64, y: f64| x.to_bits() ^ y.to_bits();
    match (a, b) {
        (JointFrame::Dh(a), JointFrame::Dh(b)) => {
            bits(a.a, b.a)
                | bits(a.alpha, b.alpha)
                | bits(a.d, b.d)
                | bits(a.theta_offset, b.theta_offset)
        }
        (
            JointFrame::Placement {
                rotation: ra,
                translation: ta,
            },
            JointFrame::Placement {
                rotation: rb,
                translation: tb,
            },
        ) => ra
            .matrix()
            .iter()
            .chain(ta.iter())
            .zip(rb.matrix().iter().chain(tb.iter()))
            .fold(0, |acc, (x, y)| acc | bits(*x, *y)),
        _ => 1,
    }
}

/// Refreshes the workspace's per-joint constants if the chain's joint frames changed.
#[inline]
pub(crate) fn refresh_joints(chain: &Chain, ws: &mut Workspace) {
    // Compared bit for bit, no early exit (a chain with a NaN is cached like any other).
    let changed = ws
        .frame_cache
        .iter()
        .zip(&chain.joints)
        .fold(0, |acc, (a, b)| acc | frame_bits_differ(a, b))
        != 0;
    if changed {
        for (i, joint) in chain.joints.iter().enumerate() {
            ws.frame_cache[i] = *joint;
            (ws.joint[i], ws.placement[i]) = JointConstants::of(joint);
        }
        ws.all_dh = chain.joints.iter().all(|j| j.as_dh().is_some());
    }
}

/// Refreshes the workspace's rigid-body inertias if the chain's links changed.
#[inline]
pub(crate) fn refresh_bodies(chain: &Chain, ws: &mut Workspace) {
    // Compared bit for bit as for the joints.
    let differ = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0_u64, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits()))
    };
    let changed = ws
        .link_cache
        .iter()
        .zip(&chain.links)
        .fold(0_u64, |acc, (a, b)| {
            acc | (a.mass.to_bits() ^ b.mass.to_bits())
                | differ(a.com.as_slice(), b.com.as_slice())
                | differ(a.inertia_com.as_slice(), b.inertia_com.as_slice())
        })
        != 0;
    if changed {
        for (i, link) in chain.links.iter().enumerate() {
            ws.link_cache[i] = *link;
            let inertia = spatial_inertia(link);
            ws.body[i] = BodyConstants {
                inertia: SymSpatial::from_matrix(&inertia),
                a: inertia.fixed_view::<3, 3>(0, 0).into_owned(),
                h: link.mass * link.com,
                mass: link.mass,
            };
        }
    }
}

/// A joint-space input of the forward recursion: given values, or zeros (the same arithmetic
/// as a vector of zeros, without one).
pub(crate) trait JointInput: Copy {
    /// Entry `i`.
    fn at(self, i: usize) -> f64;
}

impl JointInput for &[f64] {
    #[inline(always)]
    fn at(self, i: usize) -> f64 {
        self[i]
    }
}

/// Every entry 0.
#[derive(Clone, Copy)]
pub(crate) struct Zeros;

impl JointInput for Zeros {
    #[inline(always)]
    fn at(self, _: usize) -> f64 {
        0.0
    }
}

/// The joint vector `v` as a slice, checked to have `n` entries.
///
/// # Panics
/// If it has another length.
#[inline(always)]
#[track_caller]
pub(crate) fn joints<'a>(name: &str, v: &'a (impl AsRef<[f64]> + ?Sized), n: usize) -> &'a [f64] {
    let v = v.as_ref();
    assert!(
        v.len() == n,
        "kinematics: `{name}` has {} entries, the chain {n} joints",
        v.len()
    );
    v
}

/// One link of the forward recursion, `rz = Rz(θ_i)`: updates the base pose (unless `!POSE`),
/// gravity in the link frame and the motion of link i from link i−1 (eqs. 3b, 3c and the
/// origin's velocity and acceleration), and writes them into `link`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn forward_link<const LEVEL: u8, const POSE: bool, T: TwistOps>(
    t: T,
    j: &JointConstants,
    rz: PlaneRotation,
    qd: f64,
    qdd: f64,
    rot_base: &mut Matrix3<f64>,
    pos_base: &mut Vector3<f64>,
    m: &mut Motion,
    link: &mut LinkMotion,
) {
    if POSE {
        // ^0R_i = ^0R_{i−1} F Rz(θ), ^0p_i = ^0p_{i−1} + ^0R_{i−1} F s, column by column.
        let r = &mut *rot_base;
        let (c0, c1, c2) = (
            r.column(0).into_owned(),
            r.column(1).into_owned(),
            r.column(2).into_owned(),
        );
        let (c0x, c1x, c2x) = t.right_mul(&c0, &c1, &c2);
        *pos_base += t.lever_through(j, &c0x, &c1x, &c2x);
        let c0z = c0x * rz.c + c1x * rz.s;
        let c1z = c1x * rz.c - c0x * rz.s;
        r.set_column(0, &c0z);
        r.set_column(1, &c1z);
        r.set_column(2, &c2x);
    }
    let (omega, omega_dot, vel, acc, grav) = m;
    // ^iR_0 g = Rz(θ)ᵀ Fᵀ ^{i−1}R_0 g.
    *grav = rz.rz_t(&t.rx_t(grav));
    if LEVEL >= VELOCITY {
        // In the axes after F (origin i−1): ω̃ = Fᵀ ω_{i−1}; the origin i sits at s.
        let w = t.rx_t(omega);
        // v_i = ^iR_{i−1}(v_{i−1} + ω_{i−1} × p_i) = Rzᵀ(Fᵀ v_{i−1} + ω̃ × s).
        let v_s = t.rx_t(vel) - t.lever_cross(j, &w);
        let omega_in_i = rz.rz_t(&w); // ^iR_{i−1} ω_{i−1}
        if LEVEL >= ACCELERATION {
            // a_i = ^iR_{i−1}(a_{i−1} + ω̇_{i−1} × p_i + ω_{i−1} × (ω_{i−1} × p_i))
            let wd = t.rx_t(omega_dot);
            let w_x_s = -t.lever_cross(j, &w);
            *acc = rz.rz_t(&(t.rx_t(acc) - t.lever_cross(j, &wd) + w.cross(&w_x_s)));
            // ω̇_i = ^iR_{i−1} ω̇_{i−1} + (^iR_{i−1} ω_{i−1}) × q̇_i z + q̈_i z   (eq. 3c)
            let wd_i = rz.rz_t(&wd);
            *omega_dot = Vector3::new(
                wd_i.x + omega_in_i.y * qd,
                wd_i.y - omega_in_i.x * qd,
                wd_i.z + qdd,
            );
        }
        // ω_i = ^iR_{i−1} ω_{i−1} + q̇_i z   (eq. 3b)
        *omega = Vector3::new(omega_in_i.x, omega_in_i.y, omega_in_i.z + qd);
        *vel = rz.rz_t(&v_s);
    }
    if POSE {
        link.rotation_to_base = Rotation3::from_matrix_unchecked(*rot_base);
        link.position = *pos_base;
    }
    link.gravity = *grav;
    link.omega = *omega;
    link.velocity = *vel;
    link.omega_dot = *omega_dot;
    link.accel = *acc;
}

/// The motion carried along the forward recursion: `ω`, `ω̇`, `v`, `a` of the last link (in
/// its frame) and gravity in its frame.
type Motion = (
    Vector3<f64>,
    Vector3<f64>,
    Vector3<f64>,
    Vector3<f64>,
    Vector3<f64>,
);

/// The forward recursion shared by every algorithm. Fills `ws.links` and `ws.rz` up to
/// `LEVEL`; fields above `LEVEL` are set to zero. The workspace has the chain's size and `q`
/// its n entries (the callers' guarantee).
#[inline(always)]
fn forward_pass<const LEVEL: u8>(
    chain: &Chain,
    ws: &mut Workspace,
    q: &[f64],
    qd: impl JointInput,
    qdd: impl JointInput,
) {
    refresh_joints(chain, ws);
    ws.kept = None;
    by_kinds!(ws, K => forward_loop::<LEVEL, K>(chain, ws, q, qd, qdd));
}

/// [`forward_pass`]'s loop for the joint kinds `K`.
#[inline(always)]
fn forward_loop<const LEVEL: u8, K: Kinds>(
    chain: &Chain,
    ws: &mut Workspace,
    q: &[f64],
    qd: impl JointInput,
    qdd: impl JointInput,
) {
    let mut rot_base = Matrix3::identity();
    let mut pos_base = Vector3::zeros();
    let mut m = (
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
        chain.gravity,
    );
    let n = q.len();
    let Workspace {
        links,
        joint,
        placement,
        rz: rzs,
        ..
    } = ws;
    let (links, joint, placement, rzs) =
        (&mut links[..n], &joint[..n], &placement[..n], &mut rzs[..n]);
    for i in 0..n {
        let j = &joint[i];
        let rz = PlaneRotation::new(q[i] + j.theta_offset);
        rzs[i] = rz;
        with_twist!(K, j.twist, placement[i], t => forward_link::<LEVEL, true, _>(
            t,
            j,
            rz,
            qd.at(i),
            qdd.at(i),
            &mut rot_base,
            &mut pos_base,
            &mut m,
            &mut links[i],
        ));
    }
}

/// Forward kinematics with velocity and acceleration recursion (paper eqs. 3b, 3c).
///
/// Afterwards [`Workspace::link`]`(i)` holds, for link i+1: `^0R_i`, `^0p_i`, and in frame i
/// `ω_i`, `ω̇_i`, the origin's linear velocity and its linear acceleration **without** gravity.
/// The base is fixed (`ω_0 = ω̇_0 = 0`).
///
/// # Panics
/// If a joint vector's length is not the chain's n.
pub fn forward_kinematics(
    chain: &Chain,
    ws: &mut Workspace,
    q: &(impl AsRef<[f64]> + ?Sized),
    qd: &(impl AsRef<[f64]> + ?Sized),
    qdd: &(impl AsRef<[f64]> + ?Sized),
) {
    let n = chain.n();
    let (q, qd, qdd) = (
        joints("q", q, n),
        joints("qd", qd, n),
        joints("qdd", qdd, n),
    );
    ws.fit(n);
    forward_pass::<ACCELERATION>(chain, ws, q, qd, qdd);
}

/// Specific force `a − g` at a sensor fixed on link `i` (0-based: `i = 0` is link 1), written
/// in the sensor's axes, from the workspace filled by [`forward_kinematics`] (or [`rnea`],
/// [`aba`]).
///
/// `^i a_S = ^i a_i + ω̇_i × ^iX_S + ω_i × (ω_i × ^iX_S) − ^iR_0 g` (paper eq. 3, with eq. 7 for
/// `^iX_S`), then `^S a = ^S R_i · ^i a_S`.
///
/// # Panics
/// If `i >= n`.
pub fn specific_force(chain: &Chain, ws: &Workspace, i: usize, pose: &SensorPose) -> Vector3<f64> {
    let link = &ws.links[i];
    let x = pose.position();
    let a_point = link.accel + link.omega_dot.cross(&x) + link.omega.cross(&link.omega.cross(&x));
    let g_in_i = link
        .rotation_to_base
        .inverse_transform_vector(&chain.gravity);
    pose.rotation()
        .inverse_transform_vector(&(a_point - g_in_i))
}

/// Position of a sensor point on link `i` (0-based) in the base frame, from the last
/// forward pass: `^0p_i + ^0R_i ^iX_S`.
///
/// # Panics
/// If `i >= n`.
pub fn sensor_position(ws: &Workspace, i: usize, pose: &SensorPose) -> Vector3<f64> {
    let link = &ws.links[i];
    link.position + link.rotation_to_base * pose.position()
}

/// Inverse dynamics of the link side by the recursive Newton–Euler algorithm:
/// `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` (no rotor inertia; add `B q̈` for the rigid-joint limit).
/// Returns `τ` (joint 1..n, held by the workspace).
///
/// Afterwards the workspace holds the forward kinematics of `(q, q̇, q̈)` as
/// [`forward_kinematics`] leaves it.
///
/// # Panics
/// If a joint vector's length is not the chain's n.
pub fn rnea<'w>(
    chain: &Chain,
    ws: &'w mut Workspace,
    q: &(impl AsRef<[f64]> + ?Sized),
    qd: &(impl AsRef<[f64]> + ?Sized),
    qdd: &(impl AsRef<[f64]> + ?Sized),
) -> &'w [f64] {
    let n = chain.n();
    let (q, qd, qdd) = (
        joints("q", q, n),
        joints("qd", qd, n),
        joints("qdd", qdd, n),
    );
    ws.fit(n);
    rnea_with(chain, ws, q, qd, qdd)
}

/// [`rnea`] on checked inputs and a sized workspace, `q̇` and `q̈` given or zero.
fn rnea_with<'w>(
    chain: &Chain,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: impl JointInput,
    qdd: impl JointInput,
) -> &'w [f64] {
    forward_pass::<ACCELERATION>(chain, ws, q, qd, qdd);
    by_kinds!(ws, K => newton_euler::<K>(chain, ws));
    &ws.tau
}

/// RNEA's backward pass for the joint kinds `K`, from the workspace's forward kinematics into
/// `ws.tau`.
#[inline(always)]
fn newton_euler<K: Kinds>(chain: &Chain, ws: &mut Workspace) {
    let n = ws.n();
    // Newton–Euler per link (frame i), gravity entering as a base acceleration −g; forces
    // f_i, moments n_i exerted on link i by link i−1, accumulated from the tip.
    let mut f_child = Vector3::zeros(); // ^{i+1}f_{i+1}
    let mut n_child = Vector3::zeros(); // ^{i+1}n_{i+1}
    let (links, bodies, joint, placement, rzs, tau) = (
        &ws.links[..n],
        &chain.links[..n],
        &ws.joint[..n],
        &ws.placement[..n],
        &ws.rz[..n],
        &mut ws.tau[..n],
    );
    for i in (0..n).rev() {
        let link = &links[i];
        let body = &bodies[i];
        let a_g = link.accel
            - link
                .rotation_to_base
                .inverse_transform_vector(&chain.gravity);
        let (w, wd, c) = (&link.omega, &link.omega_dot, &body.com);
        let a_c = a_g + wd.cross(c) + w.cross(&w.cross(c));
        let force = body.mass * a_c;
        let moment = body.inertia_com * wd + w.cross(&(body.inertia_com * w));
        let (f_from_child, n_from_child) = if i + 1 < n {
            // ^iR_{i+1} = F_{i+1} Rz(θ_{i+1}); ^ip_{i+1} = F_{i+1} s_{i+1}.
            let jc = &joint[i + 1];
            let rz = &rzs[i + 1];
            with_twist!(K, jc.twist, placement[i + 1], t => {
                let f = t.rx(&rz.rz(&f_child));
                (f, t.rx(&rz.rz(&n_child)) + jc.origin.cross(&f))
            })
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        f_child = force + f_from_child;
        n_child = moment + c.cross(&force) + n_from_child;
        tau[i] = n_child.z;
    }
}

/// Forward dynamics by Featherstone's articulated-body algorithm (O(n)):
/// `q̈ = M⁻¹(τ − C q̇ − g)`, with `M` replaced by `M + diag(B)` when `with_rotor` (the
/// rigid-joint limit; Pinocchio's "armature", added to each joint's `D_i`). Returns `q̈`
/// (joint 1..n, held by the workspace).
///
/// Afterwards the workspace holds the forward kinematics of `(q, q̇, q̈)` with the returned q̈,
/// so [`specific_force`] can be read without another pass.
///
/// The chain should pass [`Chain::validate`]: with a massless link the result is not finite
/// (no panic).
///
/// Featherstone, *RBDA* (2008) table 7.1, specialised to revolute joints about z (see the
/// module doc): `S = e_z`, the inertia congruences done by plane rotations for DH joints.
///
/// # Panics
/// If a joint vector's length is not the chain's n.
pub fn aba<'w>(
    chain: &Chain,
    ws: &'w mut Workspace,
    q: &(impl AsRef<[f64]> + ?Sized),
    qd: &(impl AsRef<[f64]> + ?Sized),
    tau: &(impl AsRef<[f64]> + ?Sized),
    with_rotor: bool,
) -> &'w [f64] {
    let n = chain.n();
    let (q, qd, tau) = (
        joints("q", q, n),
        joints("qd", qd, n),
        joints("tau", tau, n),
    );
    ws.fit(n);
    refresh_joints(chain, ws);
    refresh_bodies(chain, ws);
    aba_cached::<true, PLAIN>(chain, ws, q, qd, tau, with_rotor);
    &ws.qdd
}

/// [`aba_cached`] computes everything and keeps nothing for a later call.
pub(crate) const PLAIN: u8 = 0;
/// [`aba_cached`] computes everything and keeps the articulated inertias `I^A_i` with the key
/// `(q, with_rotor)` for a later [`SAME_Q`] call.
pub(crate) const KEEP: u8 = 1;
/// [`aba_cached`] reuses what the last [`KEEP`] call left: the joint rotations, `I^A_i`,
/// `Xᵀ U_i` and `1 / D_i` (all functions of `q` alone), and recomputes only what depends on
/// `q̇` and `τ`: the same operations on the same numbers, so the same result bit for bit. The
/// caller checks the key ([`Workspace::kept`]).
pub(crate) const SAME_Q: u8 = 2;
/// [`aba_cached`] computes everything but the joint rotations, which the caller has written
/// into `ws.rz` (keeps nothing).
pub(crate) const ROTATED: u8 = 3;

/// [`aba`] on a workspace of the chain's size whose cached constants are those of `chain`
/// (the caller's guarantee: [`crate::ChainDynamics`] owns both), joint vectors of n entries;
/// writes `q̈` into `ws.qdd`. Without `POSE` the links' base poses are not updated; `MODE` is
/// [`PLAIN`], [`KEEP`], [`SAME_Q`] or [`ROTATED`].
#[inline(always)]
pub(crate) fn aba_cached<const POSE: bool, const MODE: u8>(
    chain: &Chain,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    with_rotor: bool,
) {
    match ws.n() {
        7 => {
            by_kinds!(ws, K => aba_of::<POSE, MODE, K>(Fixed::<7>, chain, ws, q, qd, tau, with_rotor))
        }
        n => {
            by_kinds!(ws, K => aba_of::<POSE, MODE, K>(Dynamic(n), chain, ws, q, qd, tau, with_rotor))
        }
    }
}

/// The number of joints the ABA's passes run over: a constant ([`Fixed`], for the 7-joint
/// presets: the passes compile as for a const-generic chain) or the chain's n at run time
/// ([`Dynamic`]). Both give the same operations on the same numbers.
pub(crate) trait Length: Copy {
    /// The number of joints.
    fn get(self) -> usize;
}

/// A number of joints known at compile time.
#[derive(Clone, Copy)]
pub(crate) struct Fixed<const N: usize>;

impl<const N: usize> Length for Fixed<N> {
    #[inline(always)]
    fn get(self) -> usize {
        N
    }
}

/// A number of joints known at run time.
#[derive(Clone, Copy)]
pub(crate) struct Dynamic(usize);

impl Length for Dynamic {
    #[inline(always)]
    fn get(self) -> usize {
        self.0
    }
}

/// [`aba_cached`] for the joint kinds `K` of the chain.
#[inline(always)]
fn aba_of<const POSE: bool, const MODE: u8, K: Kinds>(
    len: impl Length,
    chain: &Chain,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    with_rotor: bool,
) {
    let n = len.get();
    // Pass 1 (with the forward recursion): spatial velocities v_i = [ω_i; v_i],
    // velocity-product accelerations c_i = v_i ×m S q̇_i, rigid-body inertias and bias forces
    // p_i = v_i ×f I_i v_i.
    let mut rot_base = Matrix3::identity();
    let mut pos_base = Vector3::zeros();
    let mut m = (
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
        chain.gravity,
    );
    {
        let Workspace {
            links,
            joint,
            placement,
            rz: rzs,
            body,
            c,
            bias_a,
            ..
        } = &mut *ws;
        let (links, joint, placement, rzs, body, c, bias_a) = (
            &mut links[..n],
            &joint[..n],
            &placement[..n],
            &mut rzs[..n],
            &body[..n],
            &mut c[..n],
            &mut bias_a[..n],
        );
        let (q, qd) = (&q[..n], &qd[..n]);
        for i in 0..n {
            let j = &joint[i];
            let rz = if MODE == SAME_Q || MODE == ROTATED {
                rzs[i]
            } else {
                PlaneRotation::new(q[i] + j.theta_offset)
            };
            rzs[i] = rz;
            with_twist!(K, j.twist, placement[i], t => forward_link::<VELOCITY, POSE, _>(
                t,
                j,
                rz,
                qd[i],
                0.0,
                &mut rot_base,
                &mut pos_base,
                &mut m,
                &mut links[i],
            ));
            let (w, v) = (&m.0, &m.2);
            let body = &body[i];
            // c_i = q̇ [ω × z; v × z] = q̇ [ω_y, −ω_x, 0, v_y, −v_x, 0].
            c[i] = [qd[i] * w.y, -qd[i] * w.x, qd[i] * v.y, -qd[i] * v.x];
            // I v = [A ω + h × v; m v + ω × h].
            let nv = body.a * w + body.h.cross(v);
            let f = v * body.mass + w.cross(&body.h);
            bias_a[i] = cross_force(&join(w, v), &join(&nv, &f));
        }
    }
    // Pass 2: articulated inertias from the tip, S = e_z. Carried to the parent unprojected,
    // `Xᵀ I^a X = Xᵀ I^A X − (Xᵀ U)(Xᵀ U)ᵀ / D` and `Xᵀ p^a = Xᵀ(p^A + I^A c) + (Xᵀ U) u′ / D`
    // with `u′ = u − Uᵀ c`: the congruence does not wait for the division. What link i hands
    // to its parent is carried in locals (`ia`, updated in place, and `carry_p`): a round trip
    // through memory would stall on store forwarding. I^A_i = I_i + carry, p^A_i = p_i + carry_p.
    if MODE == SAME_Q {
        bias_pass::<K>(len, ws, tau);
    } else {
        articulated_pass::<MODE, K>(len, chain, ws, tau, with_rotor);
        ws.kept = if MODE == KEEP {
            for (k, x) in ws.kept_q.iter_mut().zip(q) {
                *k = x.to_bits();
            }
            Some(with_rotor)
        } else {
            None
        };
    }
    acceleration_pass::<K>(len, chain, ws);
}

/// ABA pass 2 without the inertias: the bias forces from the tip with `I^A_i`, `Xᵀ U_i`,
/// `1 / D_i` and the rotations a [`KEEP`] call left (the same operations as
/// [`articulated_pass`] on them).
#[inline(always)]
fn bias_pass<K: Kinds>(len: impl Length, ws: &mut Workspace, tau: &[f64]) {
    let n = len.get();
    let Workspace {
        ia,
        bias_a,
        c,
        joint,
        placement,
        rz: rzs,
        u_vec: tus,
        d_inv: d_invs,
        u: us,
        ..
    } = ws;
    let (ia, bias_a, c, joint, placement, rzs, tus, d_invs, us, tau) = (
        &ia[..n],
        &bias_a[..n],
        &c[..n],
        &joint[..n],
        &placement[..n],
        &rzs[..n],
        &tus[..n],
        &d_invs[..n],
        &mut us[..n],
        &tau[..n],
    );
    let mut carry_p = [0.0; 6];
    for i in (0..n).rev() {
        let ia = &ia[i];
        let bias = &bias_a[i];
        let pa: [f64; 6] = if i + 1 < n {
            std::array::from_fn(|k| bias[k] + carry_p[k])
        } else {
            std::array::from_fn(|k| bias[k])
        };
        let u_vec = ia.column_z();
        let c = &c[i];
        let u_c = (u_vec[0] * c[0] + u_vec[1] * c[1]) + (u_vec[3] * c[2] + u_vec[4] * c[3]);
        let u_prime = (tau[i] - pa[2]) - u_c;
        us[i] = u_prime;
        if i > 0 {
            let (jc, rz) = (&joint[i], &rzs[i]);
            let ic = ia.mul_planar(c);
            let p_ic: [f64; 6] = std::array::from_fn(|k| pa[k] + ic[k]);
            let tp = with_twist!(K, jc.twist, placement[i], t => jc.force_to_parent(t, rz, &p_ic));
            let (tu, d_inv) = (&tus[i], d_invs[i]);
            let ud = u_prime * d_inv;
            carry_p = std::array::from_fn(|k| tp[k] + tu[k] * ud);
        }
    }
}

/// ABA pass 2: articulated inertias and bias forces from the tip (keeping `I^A_i` if `KEEP`).
#[inline(always)]
fn articulated_pass<const MODE: u8, K: Kinds>(
    len: impl Length,
    chain: &Chain,
    ws: &mut Workspace,
    tau: &[f64],
    with_rotor: bool,
) {
    let n = len.get();
    let Workspace {
        ia: kept,
        body,
        bias_a,
        c,
        joint,
        placement,
        rz: rzs,
        u_vec: tus,
        d_inv: d_invs,
        u: us,
        ..
    } = ws;
    let (kept, body, bias_a, c, joint, placement, rzs) = (
        &mut kept[..n],
        &body[..n],
        &bias_a[..n],
        &c[..n],
        &joint[..n],
        &placement[..n],
        &rzs[..n],
    );
    let (tus, d_invs, us, tau, rotor) = (
        &mut tus[..n],
        &mut d_invs[..n],
        &mut us[..n],
        &tau[..n],
        &chain.rotor_inertia[..n],
    );
    // What link i hands to its parent, then (in place) the parent's I^A.
    let mut ia = SymSpatial::default();
    let mut carry_p = [0.0; 6];
    for i in (0..n).rev() {
        let bias = &bias_a[i];
        let pa: [f64; 6] = if i + 1 < n {
            // I^A_i = I_i + carry.
            ia.add_to(&body[i].inertia);
            std::array::from_fn(|k| bias[k] + carry_p[k])
        } else {
            ia = body[i].inertia;
            std::array::from_fn(|k| bias[k])
        };
        if MODE == KEEP {
            kept[i] = ia;
        }
        let u_vec = ia.column_z();
        let armature = if with_rotor { rotor[i] } else { 0.0 };
        let d_inv = 1.0 / (u_vec[2] + armature);
        let c = &c[i];
        // u′ = τ − Sᵀ p^A − Uᵀ c.
        let u_c = (u_vec[0] * c[0] + u_vec[1] * c[1]) + (u_vec[3] * c[2] + u_vec[4] * c[3]);
        let u_prime = (tau[i] - pa[2]) - u_c;
        let (jc, rz) = (&joint[i], &rzs[i]);
        // Xᵀ U, kept for pass 3: U · a′_i = (Xᵀ U) · a_{i−1} + Uᵀ c.
        let tu = with_twist!(K, jc.twist, placement[i], t => jc.force_to_parent(t, rz, &u_vec));
        tus[i] = tu;
        d_invs[i] = d_inv;
        us[i] = u_prime;
        if i > 0 {
            let ic = ia.mul_planar(c);
            let p_ic: [f64; 6] = std::array::from_fn(|k| pa[k] + ic[k]);
            let tp = with_twist!(K, jc.twist, placement[i], t => {
                ia.move_to_parent(jc, t, rz);
                jc.force_to_parent(t, rz, &p_ic)
            });
            let w: [f64; 6] = std::array::from_fn(|k| tu[k] * d_inv);
            ia.sub_outer(&tu, &w);
            let ud = u_prime * d_inv;
            carry_p = std::array::from_fn(|k| tp[k] + tu[k] * ud);
        }
    }
}

/// ABA pass 3: accelerations from the base into `ws.qdd`, and the links' `ω̇`, `accel`.
#[inline(always)]
fn acceleration_pass<K: Kinds>(len: impl Length, chain: &Chain, ws: &mut Workspace) {
    // Pass 3: accelerations from the base, a_0 = −a_g = [0; −g];
    // q̈_i = (u′_i − (Xᵀ U_i) · a_{i−1}) / D_i, a_i = X a_{i−1} + c_i + S q̈_i.
    let n = len.get();
    let Workspace {
        u_vec: tus,
        u: us,
        d_inv: d_invs,
        qdd: qdds,
        joint,
        placement,
        rz: rzs,
        c,
        links,
        ..
    } = ws;
    let (tus, us, d_invs, qdds, joint, placement, rzs, c, links) = (
        &tus[..n],
        &us[..n],
        &d_invs[..n],
        &mut qdds[..n],
        &joint[..n],
        &placement[..n],
        &rzs[..n],
        &c[..n],
        &mut links[..n],
    );
    let mut a_w = Vector3::zeros();
    let mut a_v = -chain.gravity;
    for i in 0..n {
        let tu = &tus[i];
        // Pairwise sum: three short chains instead of one long one (pass 3 is latency-bound).
        let ua = (tu[0] * a_w.x + tu[1] * a_w.y)
            + (tu[2] * a_w.z + tu[3] * a_v.x)
            + (tu[4] * a_v.y + tu[5] * a_v.z);
        let qdd = (us[i] - ua) * d_invs[i];
        qdds[i] = qdd;
        // a′_i = ^iX_{i−1} a_{i−1} + c_i: Fᵀ, shift by −s, Rz(θ)ᵀ.
        let (jc, rz) = (&joint[i], &rzs[i]);
        let (w1, v1) = with_twist!(K, jc.twist, placement[i], t => {
            let w1 = t.rx_t(&a_w);
            (w1, t.rx_t(&a_v) - t.lever_cross(jc, &w1))
        });
        let c = &c[i];
        let w2 = rz.rz_t(&w1);
        let v2 = rz.rz_t(&v1);
        let aw = Vector3::new(w2.x + c[0], w2.y + c[1], w2.z + qdd);
        let av = Vector3::new(v2.x + c[2], v2.y + c[3], v2.z);
        a_w = aw;
        a_v = av;
        // Classical acceleration of origin i without gravity: spatial a + ω × v, plus g
        // (`^iR_0 g` from the forward recursion).
        let link = &mut links[i];
        link.omega_dot = aw;
        link.accel = av + link.omega.cross(&link.velocity) + link.gravity;
    }
}

/// Joint-space mass matrix `M(q)` (n × n, held by the workspace) of the link side by the
/// composite-rigid-body algorithm (no rotor inertia: add `diag(B)` for the rigid-joint limit).
///
/// # Panics
/// If `q`'s length is not the chain's n.
pub fn mass_matrix<'w>(
    chain: &Chain,
    ws: &'w mut Workspace,
    q: &(impl AsRef<[f64]> + ?Sized),
) -> &'w DMatrix<f64> {
    let n = chain.n();
    let q = joints("q", q, n);
    ws.fit(n);
    forward_pass::<POSITION>(chain, ws, q, Zeros, Zeros);
    // Everything in the base frame, spatial vectors at the base origin. A set of rigid bodies
    // is a rigid body, so the composite inertia of links i..n is the suffix sum of
    // (m, h = m c, I_O about the base origin). Joint i's motion subspace is S_i = [z_i; p_i × z_i]
    // and H_ij = S_jᵀ I^c_i S_i for j ≤ i.
    let (mut mass, mut h, mut inertia_o) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for i in (0..n).rev() {
        let link = &ws.links[i];
        let body = &chain.links[i];
        let r = link.rotation_to_base.matrix();
        let c = link.position + r * body.com;
        // I_O = R I_c Rᵀ − m [c]×², with [c]×² = c cᵀ − |c|² 1.
        let cc = c * c.transpose() - Matrix3::from_diagonal_element(c.norm_squared());
        inertia_o += r * body.inertia_com * r.transpose() - body.mass * cc;
        mass += body.mass;
        h += body.mass * c;
        let z: Vector3<f64> = r.column(2).into_owned();
        let v = link.position.cross(&z);
        // F_i = I^c_i S_i = [I_O z + h × v; z × h + m v].
        ws.crba_s[i] = join(&z, &v);
        ws.crba_f[i] = join(&(inertia_o * z + h.cross(&v)), &(z.cross(&h) + mass * v));
    }
    for i in 0..n {
        for j in 0..=i {
            let h_ij = ws.crba_s[j].dot(&ws.crba_f[i]);
            ws.mass[(i, j)] = h_ij;
            ws.mass[(j, i)] = h_ij;
        }
    }
    &ws.mass
}

/// Gravity torque `g(q)` (RNEA at rest), held by the workspace.
///
/// # Panics
/// If `q`'s length is not the chain's n.
pub fn gravity_torque<'w>(
    chain: &Chain,
    ws: &'w mut Workspace,
    q: &(impl AsRef<[f64]> + ?Sized),
) -> &'w [f64] {
    let n = chain.n();
    let q = joints("q", q, n);
    ws.fit(n);
    rnea_with(chain, ws, q, Zeros, Zeros)
}

/// `C(q, q̇) q̇ + g(q)` (RNEA with `q̈ = 0`), held by the workspace.
///
/// # Panics
/// If a joint vector's length is not the chain's n.
pub fn coriolis_and_gravity<'w>(
    chain: &Chain,
    ws: &'w mut Workspace,
    q: &(impl AsRef<[f64]> + ?Sized),
    qd: &(impl AsRef<[f64]> + ?Sized),
) -> &'w [f64] {
    let n = chain.n();
    let (q, qd) = (joints("q", q, n), joints("qd", qd, n));
    ws.fit(n);
    rnea_with(chain, ws, q, qd, Zeros)
}

/// Link-side kinetic energy `T = ½ q̇ᵀ M(q) q̇ = Σ ½ m_i |v_ci|² + ½ ω_iᵀ I_ci ω_i` \[J\]
/// (no rotor; the plant adds `½ θ̇ᵀ B θ̇`).
///
/// # Panics
/// If a joint vector's length is not the chain's n.
pub fn kinetic_energy(
    chain: &Chain,
    ws: &mut Workspace,
    q: &(impl AsRef<[f64]> + ?Sized),
    qd: &(impl AsRef<[f64]> + ?Sized),
) -> f64 {
    let n = chain.n();
    let (q, qd) = (joints("q", q, n), joints("qd", qd, n));
    ws.fit(n);
    forward_pass::<VELOCITY>(chain, ws, q, qd, Zeros);
    let mut t = 0.0;
    for (link, body) in ws.links.iter().zip(chain.links.iter()) {
        let v_c = link.velocity + link.omega.cross(&body.com);
        t += 0.5 * body.mass * v_c.norm_squared()
            + 0.5 * link.omega.dot(&(body.inertia_com * link.omega));
    }
    t
}

/// Potential energy of the links in gravity, `V = −Σ m_i gᵀ ^0c_i` \[J\] (zero at the base
/// origin), so that `g(q) = ∂V/∂q`.
///
/// # Panics
/// If `q`'s length is not the chain's n.
pub fn potential_energy(
    chain: &Chain,
    ws: &mut Workspace,
    q: &(impl AsRef<[f64]> + ?Sized),
) -> f64 {
    let n = chain.n();
    let q = joints("q", q, n);
    ws.fit(n);
    forward_pass::<POSITION>(chain, ws, q, Zeros, Zeros);
    ws.links
        .iter()
        .zip(chain.links.iter())
        .map(|(link, body)| {
            let c_base = link.position + link.rotation_to_base * body.com;
            -body.mass * chain.gravity.dot(&c_base)
        })
        .sum()
}

/// The textbook ABA on general 6×6 spatial algebra (Plücker transforms built from
/// `^{i−1}R_i` and `^{i−1}p_i` of [`JointFrame::rotation`], [`JointFrame::origin`]), the way it
/// stood before the structured version: the unit tests check [`aba`] against it (compiled for
/// them only). Own storage.
#[cfg(test)]
fn aba_reference(chain: &Chain, q: &[f64], qd: &[f64], tau: &[f64], with_rotor: bool) -> Vec<f64> {
    use crate::spatial::{cross_motion, force_to_parent, inertia_to_parent, motion_to_child};
    use nalgebra::Vector6;
    let n = chain.n();
    let z = Vector3::new(0.0, 0.0, 1.0);
    let mut e_all = vec![Matrix3::identity(); n];
    let mut r_all = vec![Vector3::zeros(); n];
    let mut c_all = vec![Vector6::zeros(); n];
    let mut ia_all = vec![SMatrix::<f64, 6, 6>::zeros(); n];
    let mut pa_all = vec![Vector6::zeros(); n];
    let (mut omega, mut vel) = (Vector3::zeros(), Vector3::zeros());
    for i in 0..n {
        let joint = &chain.joints[i];
        let r = *joint.rotation(q[i]).matrix(); // ^{i−1}R_i
        let p = joint.origin();
        let e = r.transpose();
        vel = e * (vel + omega.cross(&p));
        omega = e * omega + qd[i] * z;
        let v = join(&omega, &vel);
        let inertia = spatial_inertia(&chain.links[i]);
        e_all[i] = e;
        r_all[i] = p;
        c_all[i] = cross_motion(&v, &Vector6::new(0.0, 0.0, qd[i], 0.0, 0.0, 0.0));
        pa_all[i] = cross_force(&v, &(inertia * v));
        ia_all[i] = inertia;
    }
    let mut u_all = vec![Vector6::zeros(); n];
    let mut d_all = vec![0.0; n];
    let mut uu_all = vec![0.0; n];
    for i in (0..n).rev() {
        let u_vec: Vector6<f64> = ia_all[i].column(2).into_owned();
        let armature = if with_rotor {
            chain.rotor_inertia[i]
        } else {
            0.0
        };
        let d = u_vec[2] + armature;
        let u = tau[i] - pa_all[i][2];
        u_all[i] = u_vec;
        d_all[i] = d;
        uu_all[i] = u;
        if i > 0 {
            let ia = ia_all[i] - u_vec * (u_vec.transpose() / d);
            let pa = pa_all[i] + ia * c_all[i] + u_vec * (u / d);
            let to_parent = inertia_to_parent(&e_all[i], &r_all[i], &ia);
            ia_all[i - 1] += to_parent;
            pa_all[i - 1] += force_to_parent(&e_all[i], &r_all[i], &pa);
        }
    }
    let mut qdd = vec![0.0; n];
    let mut a_parent = join(&Vector3::zeros(), &(-chain.gravity));
    for i in 0..n {
        let mut a = motion_to_child(&e_all[i], &r_all[i], &a_parent) + c_all[i];
        qdd[i] = (uu_all[i] - u_all[i].dot(&a)) / d_all[i];
        a[2] += qdd[i];
        a_parent = a;
    }
    qdd
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DhJoint, LinkInertia};
    use nalgebra::{Rotation3, UnitQuaternion};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A twist that is 0, ±π/2 (the special cases of [`Twist`]) or general, at random.
    fn random_twist(rng: &mut ChaCha8Rng) -> f64 {
        match rng.random_range(0..4) {
            0 => 0.0,
            1 => std::f64::consts::FRAC_PI_2,
            2 => -std::f64::consts::FRAC_PI_2,
            _ => rng.random_range(-3.2..3.2),
        }
    }

    /// A lever entry (`a` or `d`) that is exactly zero a third of the time.
    fn random_lever(rng: &mut ChaCha8Rng, max: f64) -> f64 {
        if rng.random_range(0..3) == 0 {
            0.0
        } else {
            rng.random_range(-max..max)
        }
    }

    /// A random rotation (uniform enough: a random unit quaternion).
    fn random_rotation(rng: &mut ChaCha8Rng) -> Rotation3<f64> {
        let q = nalgebra::Quaternion::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        UnitQuaternion::from_quaternion(q).to_rotation_matrix()
    }

    /// A random joint frame: DH with general parameters, or (if `placements`) as often a
    /// placement with a random rotation and translation.
    fn random_joint(rng: &mut ChaCha8Rng, placements: bool) -> JointFrame {
        if placements && rng.random::<bool>() {
            JointFrame::Placement {
                rotation: random_rotation(rng),
                translation: Vector3::new(
                    rng.random_range(-0.3..0.3),
                    rng.random_range(-0.3..0.3),
                    rng.random_range(-0.4..0.4),
                ),
            }
        } else {
            JointFrame::Dh(DhJoint {
                a: random_lever(rng, 0.3),
                alpha: random_twist(rng),
                d: random_lever(rng, 0.4),
                theta_offset: rng.random_range(-3.2..3.2),
            })
        }
    }

    /// A random but physical n-joint chain.
    fn random_chain(rng: &mut ChaCha8Rng, n: usize, placements: bool) -> Chain {
        let joints = (0..n).map(|_| random_joint(rng, placements)).collect();
        let links = (0..n)
            .map(|_| {
                let rot = Rotation3::from_euler_angles(
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-1.5..1.5),
                    rng.random_range(-3.0..3.0),
                );
                let (l0, l1): (f64, f64) =
                    (rng.random_range(0.01..0.1), rng.random_range(0.01..0.1));
                // Principal moments satisfying the triangle inequality.
                let l2 = rng.random_range((l0 - l1).abs() + 1e-3..l0 + l1);
                let d = Matrix3::from_diagonal(&Vector3::new(l0, l1, l2));
                let inertia = rot.matrix() * d * rot.matrix().transpose();
                LinkInertia {
                    mass: rng.random_range(0.3..5.0),
                    com: Vector3::new(
                        rng.random_range(-0.15..0.15),
                        rng.random_range(-0.15..0.15),
                        rng.random_range(-0.15..0.15),
                    ),
                    inertia_com: (inertia + inertia.transpose()) * 0.5,
                }
            })
            .collect();
        Chain {
            joints,
            links,
            rotor_inertia: (0..n).map(|_| rng.random_range(0.0..0.5)).collect(),
            gravity: crate::GRAVITY,
        }
    }

    fn random_vector(rng: &mut ChaCha8Rng, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| rng.random_range(-scale..scale)).collect()
    }

    fn amax(v: &[f64]) -> f64 {
        v.iter().fold(0.0, |m, x| m.max(x.abs()))
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
    }

    /// The structured ABA equals the general 6×6 one on random chains of 1, 2, 3, 7 and 12
    /// joints (DH, and DH mixed with placements of random rotations) and random states, with
    /// and without rotor inertia, to rounding (1e-12 relative); one workspace serves them all.
    #[test]
    fn structured_aba_equals_general_spatial_aba() {
        let mut rng = ChaCha8Rng::seed_from_u64(0xaba);
        let mut ws = Workspace::new(7);
        let mut worst: f64 = 0.0;
        let mut placements_seen = 0;
        for k in 0..600 {
            let n = [1, 2, 3, 7, 12][k % 5];
            let chain = random_chain(&mut rng, n, k % 3 != 0);
            chain.validate().expect("random chain is physical");
            placements_seen += chain.joints.iter().filter(|j| j.as_dh().is_none()).count();
            let q = random_vector(&mut rng, n, 3.2);
            let qd = random_vector(&mut rng, n, 3.0);
            let tau = random_vector(&mut rng, n, 20.0);
            let with_rotor = k % 2 == 1;
            let fast = aba(&chain, &mut ws, &q, &qd, &tau, with_rotor).to_vec();
            let reference = aba_reference(&chain, &q, &qd, &tau, with_rotor);
            let rel = max_diff(&fast, &reference) / amax(&reference).max(1.0);
            worst = worst.max(rel);
        }
        assert!(placements_seen > 500, "{placements_seen}");
        assert!(worst < 1e-12, "worst relative difference {worst:e}");
    }

    /// The workspace's cached link inertias follow a chain edited between calls (inertia,
    /// centre of mass, mass; a NaN and back), as its cached joint constants do (a DH
    /// parameter, a DH joint replaced by a placement).
    #[test]
    fn aba_follows_edited_link_inertias() {
        let mut chain = crate::presets::panda();
        let mut ws = Workspace::for_chain(&chain);
        let q = [0.3, -0.4, 0.5, -1.8, 0.2, 1.5, -0.7];
        let qd = [0.4; 7];
        let tau = [2.0; 7];
        let first = aba(&chain, &mut ws, &q, &qd, &tau, false).to_vec();
        let edits: [fn(&mut Chain); 5] = [
            |c| c.links[3].mass *= 1.5,
            |c| c.links[5].com.y += 0.02,
            |c| c.links[0].inertia_com[(2, 2)] *= 2.0,
            |c| {
                if let JointFrame::Dh(j) = &mut c.joints[2] {
                    j.d += 0.05;
                }
            },
            |c| {
                c.joints[4] = JointFrame::Placement {
                    rotation: Rotation3::from_euler_angles(0.3, -0.2, 1.1),
                    translation: Vector3::new(0.05, -0.1, 0.2),
                }
            },
        ];
        for edit in edits {
            edit(&mut chain);
            let ours = aba(&chain, &mut ws, &q, &qd, &tau, false).to_vec();
            let reference = aba_reference(&chain, &q, &qd, &tau, false);
            assert!(max_diff(&ours, &reference) < 1e-12 * amax(&reference).max(1.0));
            assert!(max_diff(&ours, &first) > 1e-6);
        }
        let saved = chain.links[4].mass;
        chain.links[4].mass = f64::NAN;
        assert!(
            aba(&chain, &mut ws, &q, &qd, &tau, false)
                .iter()
                .any(|v| !v.is_finite())
        );
        chain.links[4].mass = saved;
        let ours = aba(&chain, &mut ws, &q, &qd, &tau, false).to_vec();
        let reference = aba_reference(&chain, &q, &qd, &tau, false);
        assert!(max_diff(&ours, &reference) < 1e-12 * amax(&reference).max(1.0));
    }

    /// The ABA run over a compile-time number of joints (`Fixed`, the 7-joint chains') and over
    /// the run-time one (`Dynamic`) gives the same result bit for bit, for each kind of chain
    /// and each mode; as do the DH-only and the any-joint code of a DH chain.
    #[test]
    fn fixed_and_dynamic_lengths_and_kinds_give_the_same_bits() {
        let mut rng = ChaCha8Rng::seed_from_u64(0xf1ed);
        for k in 0..40 {
            let chain = random_chain(&mut rng, 7, k % 2 == 1);
            let (q, qd, tau) = (
                random_vector(&mut rng, 7, 3.0),
                random_vector(&mut rng, 7, 2.0),
                random_vector(&mut rng, 7, 10.0),
            );
            let mut fixed = Workspace::for_chain(&chain);
            refresh_joints(&chain, &mut fixed);
            refresh_bodies(&chain, &mut fixed);
            let mut dynamic = fixed.clone();
            let mut any = fixed.clone();
            let rotor = k % 3 == 0;
            by_kinds!(fixed, K => aba_of::<true, KEEP, K>(Fixed::<7>, &chain, &mut fixed, &q, &qd, &tau, rotor));
            by_kinds!(dynamic, K => aba_of::<true, KEEP, K>(Dynamic(7), &chain, &mut dynamic, &q, &qd, &tau, rotor));
            aba_of::<true, KEEP, AnyJoint>(Dynamic(7), &chain, &mut any, &q, &qd, &tau, rotor);
            let bits = |ws: &Workspace| -> Vec<u64> {
                ws.qdd
                    .iter()
                    .chain(
                        ws.links
                            .iter()
                            .flat_map(|l| l.omega_dot.iter().chain(l.accel.iter())),
                    )
                    .map(|x| x.to_bits())
                    .collect()
            };
            assert_eq!(bits(&fixed), bits(&dynamic), "chain {k}");
            assert_eq!(bits(&fixed), bits(&any), "chain {k}");
            let (qd2, tau2) = (
                random_vector(&mut rng, 7, 2.0),
                random_vector(&mut rng, 7, 5.0),
            );
            aba_of::<false, SAME_Q, AnyJoint>(
                Fixed::<7>, &chain, &mut fixed, &q, &qd2, &tau2, rotor,
            );
            aba_of::<false, SAME_Q, AnyJoint>(
                Dynamic(7),
                &chain,
                &mut dynamic,
                &q,
                &qd2,
                &tau2,
                rotor,
            );
            assert_eq!(bits(&fixed), bits(&dynamic), "chain {k}, same q");
        }
    }

    /// A workspace sized for one chain serves a chain of another length (it is resized), and
    /// gives what a fresh one gives.
    #[test]
    fn a_workspace_follows_a_chain_of_another_length() {
        let mut rng = ChaCha8Rng::seed_from_u64(0x515e);
        let mut ws = Workspace::new(12);
        for n in [12, 3, 7, 1, 12] {
            let chain = random_chain(&mut rng, n, true);
            let (q, qd, tau) = (
                random_vector(&mut rng, n, 3.0),
                random_vector(&mut rng, n, 2.0),
                random_vector(&mut rng, n, 10.0),
            );
            let ours = aba(&chain, &mut ws, &q, &qd, &tau, true).to_vec();
            assert_eq!(ws.n(), n);
            assert_eq!(ws.links().len(), n);
            let mut fresh = Workspace::for_chain(&chain);
            assert_eq!(ours, aba(&chain, &mut fresh, &q, &qd, &tau, true));
        }
    }

    /// Integrating the Table I arm and the Panda for 1 s (semi-implicit Euler, 0.1 ms, joint
    /// PD towards a moving target) with either ABA gives the same trajectory to 1e-12.
    #[test]
    fn structured_aba_follows_the_general_one_over_a_simulated_second() {
        for chain in [crate::presets::table_one(), crate::presets::panda()] {
            let mut ws = Workspace::for_chain(&chain);
            let (mut q, mut qd) = (vec![0.2; 7], vec![0.0; 7]);
            let (mut q_ref, mut qd_ref) = (q.clone(), qd.clone());
            let h = 1e-4;
            let mut worst: f64 = 0.0;
            for k in 0..10_000 {
                let t = k as f64 * h;
                let target: Vec<f64> = (0..7).map(|i| (2.0 * t + i as f64).sin()).collect();
                let torque = |q: &[f64], qd: &[f64]| -> Vec<f64> {
                    (0..7)
                        .map(|i| (target[i] - q[i]) * 50.0 - qd[i] * 5.0)
                        .collect()
                };
                let a = aba(&chain, &mut ws, &q, &qd, &torque(&q, &qd), true).to_vec();
                let a_ref = aba_reference(&chain, &q_ref, &qd_ref, &torque(&q_ref, &qd_ref), true);
                for i in 0..7 {
                    qd[i] += a[i] * h;
                    q[i] += qd[i] * h;
                    qd_ref[i] += a_ref[i] * h;
                    q_ref[i] += qd_ref[i] * h;
                }
                worst = worst
                    .max(max_diff(&q, &q_ref))
                    .max(max_diff(&qd, &qd_ref) * 0.1);
            }
            assert!(amax(&qd) > 0.1, "the arm moved");
            assert!(worst < 1e-12, "worst difference {worst:e}");
        }
    }

    /// Distance in ulps between two doubles of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// Our `sin_cos` is within 1 ulp of the C library's on small, medium, near-multiple-of-π/2
    /// and special arguments, and bit-identical where it delegates.
    #[test]
    fn sin_cos_is_within_an_ulp_of_the_c_library() {
        let mut rng = ChaCha8Rng::seed_from_u64(0x51c0);
        let mut args: Vec<f64> = Vec::new();
        for _ in 0..200_000 {
            args.push(rng.random_range(-4.0..4.0));
        }
        for _ in 0..100_000 {
            args.push(rng.random_range(-1.0e5..1.0e5));
        }
        for k in -2000_i32..=2000 {
            // Close to multiples of π/2 (the reduction's cancellation cases).
            let m = f64::from(k) * std::f64::consts::FRAC_PI_2;
            args.extend([m, m.next_up(), m.next_down(), m + 1e-9, m - 3e-13]);
        }
        args.extend([
            0.0,
            -0.0,
            1e-300,
            -1e-20,
            std::f64::consts::FRAC_PI_4,
            std::f64::consts::FRAC_PI_4.next_up(),
            1e5,
            2e5,
            -7.5e6,
            1e300,
        ]);
        let mut worst = 0;
        for &x in &args {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            for (ours, libm) in [(s, s0), (c, c0)] {
                let close = if ours.signum() == libm.signum() {
                    ulps(ours, libm) <= 1
                } else {
                    // A sign change is only possible for results that round to about zero.
                    (ours - libm).abs() <= 2.0 * f64::MIN_POSITIVE
                };
                assert!(close, "x = {x:e}: {ours:e} vs {libm:e}");
                if ours.signum() == libm.signum() {
                    worst = worst.max(ulps(ours, libm));
                }
            }
        }
        assert!(worst <= 1);
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }

    /// The structured congruences and the shift (DH: plane rotations; a placement: its full
    /// rotation and three-entry lever) equal the explicit 6×6 Plücker congruence `Xᵀ I X` of
    /// `inertia_to_parent`.
    #[test]
    fn inertia_to_parent_by_plane_rotations_equals_the_general_congruence() {
        let mut rng = ChaCha8Rng::seed_from_u64(0x5f5);
        for k in 0..400 {
            let g = SMatrix::<f64, 6, 6>::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let i6 = g + g.transpose();
            let mut joint = random_joint(&mut rng, k % 2 == 1);
            if let JointFrame::Dh(j) = &mut joint {
                j.theta_offset = 0.0;
            }
            let theta: f64 = rng.random_range(-3.2..3.2);
            let e = joint.rotation(theta).matrix().transpose();
            let expected = crate::spatial::inertia_to_parent(&e, &joint.origin(), &i6);
            let mut s = SymSpatial::from_matrix(&i6);
            let (jc, pc) = JointConstants::of(&joint);
            with_twist!(AnyJoint, jc.twist, pc, t => s.move_to_parent(&jc, t, &PlaneRotation::new(theta)));
            let got = SymSpatial::from_matrix(&expected);
            let diff =
                s.a.iter()
                    .chain(s.m.iter())
                    .chain(s.b.iter().flatten())
                    .zip(
                        got.a
                            .iter()
                            .chain(got.m.iter())
                            .chain(got.b.iter().flatten()),
                    )
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
            assert!(diff < 1e-13, "{diff:e}");
        }
    }
}
