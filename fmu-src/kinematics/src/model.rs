//! The chain model: joint frames (modified DH or a general placement), link inertias, sensor
//! mountings.

use std::fmt;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::KinematicsError;

/// Gravity in the base frame 0, `g_w = [0, 0, −9.81]ᵀ` m/s².
pub const GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// The most joints a [`Chain`] may have ([`Chain::validate`]): the project serves serial arms
/// of 1 to 12 joints.
pub const MAX_JOINTS: usize = 12;

/// Modified-DH parameters of one revolute joint: `a_{i−1}`, `α_{i−1}`, `d_i` and the offset
/// of `θ_i = q_i + theta_offset`.
///
/// Frame i relative to frame i−1 is `Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DhJoint {
    /// `a_{i−1}` \[m\]: distance from z_{i−1} to z_i along x_{i−1}.
    pub a: f64,
    /// `α_{i−1}` \[rad\]: twist from z_{i−1} to z_i about x_{i−1}.
    pub alpha: f64,
    /// `d_i` \[m\]: distance from x_{i−1} to x_i along z_i.
    pub d: f64,
    /// Constant added to the joint coordinate: `θ_i = q_i + theta_offset` \[rad\].
    pub theta_offset: f64,
}

impl DhJoint {
    /// A joint with zero offset.
    pub const fn new(a: f64, alpha: f64, d: f64) -> Self {
        Self {
            a,
            alpha,
            d,
            theta_offset: 0.0,
        }
    }

    /// `^{i−1}R_i = Rx(α_{i−1}) Rz(q + theta_offset)`.
    pub fn rotation(&self, q: f64) -> Rotation3<f64> {
        let (sa, ca) = self.alpha.sin_cos();
        let (st, ct) = (q + self.theta_offset).sin_cos();
        #[rustfmt::skip]
        let m = Matrix3::new(
            ct,      -st,      0.0,
            st * ca,  ct * ca, -sa,
            st * sa,  ct * sa,  ca,
        );
        Rotation3::from_matrix_unchecked(m)
    }

    /// `^{i−1}p_i = [a_{i−1}, −d_i sin α_{i−1}, d_i cos α_{i−1}]ᵀ`: origin of frame i in frame i−1
    /// (independent of q).
    pub fn origin(&self) -> Vector3<f64> {
        let (sa, ca) = self.alpha.sin_cos();
        Vector3::new(self.a, -self.d * sa, self.d * ca)
    }

    /// The pose `^{i−1}T_i` of frame i in frame i−1.
    pub fn isometry(&self, q: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.origin()),
            UnitQuaternion::from_rotation_matrix(&self.rotation(q)),
        )
    }

    /// `Rx(α_{i−1})`, the part of `^{i−1}R_i` that does not turn with the joint: the matrix of
    /// [`Self::rotation`] at `θ_i = 0` with `θ_offset = 0` (the same arithmetic entry by entry,
    /// signed zeros included).
    pub fn twist_rotation(&self) -> Rotation3<f64> {
        DhJoint::new(0.0, self.alpha, 0.0).rotation(0.0)
    }

    /// Whether all four parameters are finite.
    pub fn is_finite(&self) -> bool {
        self.a.is_finite()
            && self.alpha.is_finite()
            && self.d.is_finite()
            && self.theta_offset.is_finite()
    }
}

/// How joint frame i sits in frame i−1. Every joint turns about the z axis of its own frame.
///
/// - [`JointFrame::Dh`]: modified DH, `^{i−1}T_i = Rx(α) Tx(a) Rz(q + θ₀) Tz(d)`, so
///   `^{i−1}R_i = Rx(α) Rz(q + θ₀)` and `^{i−1}p_i = Rx(α) [a, 0, d]ᵀ`.
/// - [`JointFrame::Placement`]: a fixed pose of the joint frame in frame i−1 at `q = 0`, then
///   the joint's rotation: `^{i−1}T_i = (rotation, translation) · Rz(q)`, so
///   `^{i−1}R_i = rotation · Rz(q)` and `^{i−1}p_i = translation`. This is what a URDF gives once
///   each joint frame is rotated so that the joint's `<axis>` is its z axis.
///
/// Both read `^{i−1}R_i(q) = fixed_rotation() · Rz(q + theta_offset())`.
///
/// Serde: in a human-readable format (JSON) a DH joint is the object
/// `{"a", "alpha", "d", "theta_offset"}` (the form chains have always had) and a placement the
/// object `{"rotation": [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]], "translation":
/// [x, y, z]}` (the rotation by rows); in a binary format (postcard), the variant index (0 DH,
/// 1 placement) and its numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointFrame {
    /// Modified DH: `^{i−1}T_i = Rx(α) Tx(a) Rz(q + θ₀) Tz(d)`.
    Dh(DhJoint),
    /// A fixed pose of the joint frame in frame i−1 at `q = 0`, then the joint's rotation:
    /// `^{i−1}T_i = (rotation, translation) · Rz(q)`.
    Placement {
        /// `^{i−1}R_i(0)`: the axes of joint frame i in frame i−1 at `q = 0`.
        rotation: Rotation3<f64>,
        /// `^{i−1}p_i`: the origin of joint frame i in frame i−1 \[m\].
        translation: Vector3<f64>,
    },
}

impl From<DhJoint> for JointFrame {
    fn from(j: DhJoint) -> Self {
        Self::Dh(j)
    }
}

/// `Rz(θ)` from `(sin θ, cos θ)`.
fn rz(s: f64, c: f64) -> Matrix3<f64> {
    #[rustfmt::skip]
    let m = Matrix3::new(
        c,   -s,  0.0,
        s,    c,  0.0,
        0.0, 0.0, 1.0,
    );
    m
}

impl JointFrame {
    /// `^{i−1}R_i(q)`: for DH `Rx(α) Rz(q + θ₀)` ([`DhJoint::rotation`]), for a placement
    /// `rotation · Rz(q)`.
    pub fn rotation(&self, q: f64) -> Rotation3<f64> {
        match self {
            Self::Dh(j) => j.rotation(q),
            Self::Placement { rotation, .. } => {
                let (s, c) = q.sin_cos();
                Rotation3::from_matrix_unchecked(rotation.matrix() * rz(s, c))
            }
        }
    }

    /// `^{i−1}p_i`: origin of frame i in frame i−1 (independent of q) \[m\].
    pub fn origin(&self) -> Vector3<f64> {
        match self {
            Self::Dh(j) => j.origin(),
            Self::Placement { translation, .. } => *translation,
        }
    }

    /// The pose `^{i−1}T_i(q)` of frame i in frame i−1.
    pub fn isometry(&self, q: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.origin()),
            UnitQuaternion::from_rotation_matrix(&self.rotation(q)),
        )
    }

    /// The part of `^{i−1}R_i(q) = fixed_rotation() · Rz(q + theta_offset())` that does not
    /// turn with the joint: `Rx(α)` for DH ([`DhJoint::twist_rotation`]), `rotation` for a
    /// placement.
    pub fn fixed_rotation(&self) -> Rotation3<f64> {
        match self {
            Self::Dh(j) => j.twist_rotation(),
            Self::Placement { rotation, .. } => *rotation,
        }
    }

    /// The constant added to the joint coordinate, `θ = q + theta_offset()`: `θ₀` for DH, 0 for
    /// a placement.
    pub fn theta_offset(&self) -> f64 {
        match self {
            Self::Dh(j) => j.theta_offset,
            Self::Placement { .. } => 0.0,
        }
    }

    /// The DH parameters, if the joint is given in modified DH.
    pub fn as_dh(&self) -> Option<&DhJoint> {
        match self {
            Self::Dh(j) => Some(j),
            Self::Placement { .. } => None,
        }
    }

    /// The same joint as a placement: `rotation = fixed_rotation() · Rz(theta_offset())`,
    /// `translation = origin()`, so that `^{i−1}T_i(q)` is the same (to rounding).
    pub fn to_placement(&self) -> Self {
        match self {
            Self::Dh(j) => {
                let (s, c) = j.theta_offset.sin_cos();
                Self::Placement {
                    rotation: Rotation3::from_matrix_unchecked(
                        j.twist_rotation().matrix() * rz(s, c),
                    ),
                    translation: j.origin(),
                }
            }
            Self::Placement { .. } => *self,
        }
    }

    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        match self {
            Self::Dh(j) => j.is_finite(),
            Self::Placement {
                rotation,
                translation,
            } => rotation
                .matrix()
                .iter()
                .chain(translation.iter())
                .all(|v| v.is_finite()),
        }
    }
}

/// A placement as serde writes it: the rotation by rows, the translation.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlacementRepr {
    rotation: [[f64; 3]; 3],
    translation: [f64; 3],
}

impl PlacementRepr {
    fn new(rotation: &Rotation3<f64>, translation: &Vector3<f64>) -> Self {
        let m = rotation.matrix();
        Self {
            rotation: std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)])),
            translation: [translation.x, translation.y, translation.z],
        }
    }

    fn frame(&self) -> JointFrame {
        let r = &self.rotation;
        #[rustfmt::skip]
        let m = Matrix3::new(
            r[0][0], r[0][1], r[0][2],
            r[1][0], r[1][1], r[1][2],
            r[2][0], r[2][1], r[2][2],
        );
        JointFrame::Placement {
            rotation: Rotation3::from_matrix_unchecked(m),
            translation: Vector3::from(self.translation),
        }
    }
}

/// [`JointFrame`] in a binary format: an externally tagged enum.
#[derive(Serialize, Deserialize)]
enum TaggedFrame {
    #[serde(rename = "dh")]
    Dh(DhJoint),
    #[serde(rename = "placement")]
    Placement(PlacementRepr),
}

impl Serialize for JointFrame {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let human = s.is_human_readable();
        match self {
            Self::Dh(j) if human => j.serialize(s),
            Self::Dh(j) => TaggedFrame::Dh(*j).serialize(s),
            Self::Placement {
                rotation,
                translation,
            } => {
                let p = PlacementRepr::new(rotation, translation);
                if human {
                    p.serialize(s)
                } else {
                    TaggedFrame::Placement(p).serialize(s)
                }
            }
        }
    }
}

/// The keys of a joint object in a human-readable format.
#[derive(Deserialize)]
#[serde(field_identifier, rename_all = "snake_case")]
enum FrameKey {
    A,
    Alpha,
    D,
    ThetaOffset,
    Rotation,
    Translation,
}

/// The DH keys, in the order of [`DhJoint`]'s fields.
const DH_KEYS: [&str; 4] = ["a", "alpha", "d", "theta_offset"];

/// Reads a joint object: the four DH keys, or the two placement keys.
struct FrameVisitor;

impl<'de> Visitor<'de> for FrameVisitor {
    type Value = JointFrame;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(
            "a joint: {\"a\", \"alpha\", \"d\", \"theta_offset\"} (modified DH) or \
             {\"rotation\", \"translation\"} (placement)",
        )
    }

    fn visit_map<M: MapAccess<'de>>(self, mut map: M) -> Result<JointFrame, M::Error> {
        let mut dh: [Option<f64>; 4] = [None; 4];
        let mut rotation: Option<[[f64; 3]; 3]> = None;
        let mut translation: Option<[f64; 3]> = None;
        while let Some(key) = map.next_key::<FrameKey>()? {
            let slot = match key {
                FrameKey::A => 0,
                FrameKey::Alpha => 1,
                FrameKey::D => 2,
                FrameKey::ThetaOffset => 3,
                FrameKey::Rotation => {
                    if rotation.is_some() {
                        return Err(de::Error::duplicate_field("rotation"));
                    }
                    rotation = Some(map.next_value()?);
                    continue;
                }
                FrameKey::Translation => {
                    if translation.is_some() {
                        return Err(de::Error::duplicate_field("translation"));
                    }
                    translation = Some(map.next_value()?);
                    continue;
                }
            };
            if dh[slot].is_some() {
                return Err(de::Error::duplicate_field(DH_KEYS[slot]));
            }
            dh[slot] = Some(map.next_value()?);
        }
        if rotation.is_none() && translation.is_none() {
            let mut v = [0.0; 4];
            for (k, name) in DH_KEYS.iter().enumerate() {
                v[k] = dh[k].ok_or_else(|| de::Error::missing_field(name))?;
            }
            return Ok(JointFrame::Dh(DhJoint {
                a: v[0],
                alpha: v[1],
                d: v[2],
                theta_offset: v[3],
            }));
        }
        if dh.iter().any(Option::is_some) {
            return Err(de::Error::custom(
                "a joint is either modified DH (a, alpha, d, theta_offset) or a placement \
                 (rotation, translation), not both",
            ));
        }
        let rotation = rotation.ok_or_else(|| de::Error::missing_field("rotation"))?;
        let translation = translation.ok_or_else(|| de::Error::missing_field("translation"))?;
        Ok(PlacementRepr {
            rotation,
            translation,
        }
        .frame())
    }
}

impl<'de> Deserialize<'de> for JointFrame {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        if d.is_human_readable() {
            d.deserialize_map(FrameVisitor)
        } else {
            Ok(match TaggedFrame::deserialize(d)? {
                TaggedFrame::Dh(j) => Self::Dh(j),
                TaggedFrame::Placement(p) => p.frame(),
            })
        }
    }
}

/// Sensor mounting on link i in the paper's four DH-style parameters (paper eq. 7).
///
/// `^iX_S = [r, −d sin α, d cos α]ᵀ`, `^iR_S = Rx(α) Rz(θ)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorPose {
    /// `d_S` \[m\].
    pub d: f64,
    /// `θ_S` \[rad\].
    pub theta: f64,
    /// `r_S` \[m\].
    pub r: f64,
    /// `α_S` \[rad\].
    pub alpha: f64,
}

impl SensorPose {
    /// The pose whose point [`Self::position`] is `^iX_S = [x, y, z]` (link frame i), with spin
    /// `θ_S = theta`: `r_S = x`, `d_S = √(y² + z²)`, `α_S = atan2(−y, z)`, so that
    /// `[r_S, −d_S sin α_S, d_S cos α_S] = [x, y, z]` (eq. 7 solved for the parameters; the
    /// sensor's z axis points away from the link's x axis through the point).
    ///
    /// `√(y² + z²)` with `sqrt` (IEEE, correctly rounded everywhere), not `hypot`: the C
    /// library's `hypot` is not, and differs by an ulp between glibc and Windows' msvcrt
    /// (`hypot(0.2, −0.175)`), which made the FMUs' start values, hence their GUIDs, differ
    /// between the linux64 and win64 binaries (found by `tests/win64`).
    pub fn from_position([x, y, z]: [f64; 3], theta: f64) -> Self {
        Self {
            d: (y * y + z * z).sqrt(),
            theta,
            r: x,
            alpha: (-y).atan2(z),
        }
    }

    /// `^iX_S = [r_S, −d_S sin α_S, d_S cos α_S]ᵀ` (eq. 7): sensor point in link frame i.
    pub fn position(&self) -> Vector3<f64> {
        let (sa, ca) = self.alpha.sin_cos();
        Vector3::new(self.r, -self.d * sa, self.d * ca)
    }

    /// `^iR_S = Rx(α_S) Rz(θ_S)`: sensor axes in link frame i.
    pub fn rotation(&self) -> Rotation3<f64> {
        DhJoint {
            a: 0.0,
            alpha: self.alpha,
            d: 0.0,
            theta_offset: self.theta,
        }
        .rotation(0.0)
    }

    /// The derivatives of eq. 7 by the four parameters, for fitting them (calibration).
    pub fn derivatives(&self) -> SensorPoseDerivatives {
        let (sa, ca) = self.alpha.sin_cos();
        let (st, ct) = self.theta.sin_cos();
        #[rustfmt::skip]
        let rotation_by_theta = Matrix3::new(
            -st,      -ct,      0.0,
            ct * ca,  -st * ca, 0.0,
            ct * sa,  -st * sa, 0.0,
        );
        #[rustfmt::skip]
        let rotation_by_alpha = Matrix3::new(
            0.0,      0.0,      0.0,
            -st * sa, -ct * sa, -ca,
            st * ca,  ct * ca,  -sa,
        );
        SensorPoseDerivatives {
            position_by_d: Vector3::new(0.0, -sa, ca),
            position_by_r: Vector3::new(1.0, 0.0, 0.0),
            position_by_alpha: Vector3::new(0.0, -self.d * ca, -self.d * sa),
            rotation_by_theta,
            rotation_by_alpha,
        }
    }

    /// Whether all four parameters are finite.
    pub fn is_finite(&self) -> bool {
        self.d.is_finite() && self.theta.is_finite() && self.r.is_finite() && self.alpha.is_finite()
    }
}

/// The derivatives of a sensor's mounting (eq. 7) by its parameters `(d_S, θ_S, r_S, α_S)`
/// ([`SensorPose::derivatives`]); `^iX_S` does not depend on `θ_S`, `^iR_S` not on `d_S`, `r_S`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorPoseDerivatives {
    /// `∂^iX_S/∂d_S = [0, −sin α_S, cos α_S]ᵀ`.
    pub position_by_d: Vector3<f64>,
    /// `∂^iX_S/∂r_S = [1, 0, 0]ᵀ`.
    pub position_by_r: Vector3<f64>,
    /// `∂^iX_S/∂α_S = [0, −d_S cos α_S, −d_S sin α_S]ᵀ`.
    pub position_by_alpha: Vector3<f64>,
    /// `∂^iR_S/∂θ_S = Rx(α_S) Rz′(θ_S)`, `Rz′(θ) = ∂Rz(θ)/∂θ`.
    pub rotation_by_theta: Matrix3<f64>,
    /// `∂^iR_S/∂α_S = Rx′(α_S) Rz(θ_S)`, `Rx′(α) = ∂Rx(α)/∂α`.
    pub rotation_by_alpha: Matrix3<f64>,
}

/// Inertial parameters of one link, written in the link's own frame i.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinkInertia {
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass `^ic_i` in frame i \[m\].
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, in the axes of frame i \[kg m²\].
    pub inertia_com: Matrix3<f64>,
}

impl LinkInertia {
    /// Checks one link: finite, `mass > 0`, symmetric positive-definite inertia whose principal
    /// moments satisfy the triangle inequality (a physically realisable body).
    pub fn validate(&self, link: usize) -> Result<(), KinematicsError> {
        if !self.mass.is_finite() || self.com.iter().any(|v| !v.is_finite()) {
            return Err(KinematicsError::NonFinite {
                what: "link inertia",
                index: link,
            });
        }
        if self.inertia_com.iter().any(|v| !v.is_finite()) {
            return Err(KinematicsError::NonFinite {
                what: "link inertia",
                index: link,
            });
        }
        if self.mass <= 0.0 {
            return Err(KinematicsError::NonPositiveMass {
                link,
                mass: self.mass,
            });
        }
        let i = &self.inertia_com;
        let scale = i.abs().max().max(f64::MIN_POSITIVE);
        if (i - i.transpose()).abs().max() > 1e-12 * scale {
            return Err(KinematicsError::InertiaNotSymmetric { link });
        }
        let eig = i.symmetric_eigenvalues();
        if eig.iter().any(|&l| l <= 0.0) {
            return Err(KinematicsError::InertiaNotPositiveDefinite { link });
        }
        let tol = 1e-12 * scale;
        let (l0, l1, l2) = (eig[0], eig[1], eig[2]);
        if l0 + l1 < l2 - tol || l1 + l2 < l0 - tol || l2 + l0 < l1 - tol {
            return Err(KinematicsError::TriangleInequality { link });
        }
        Ok(())
    }
}

/// An immutable serial chain of n revolute joints (joint i turns link i about z_i), n =
/// `joints.len()`; the three per-joint vectors have the same length ([`Chain::validate`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Chain {
    /// How joint frame i sits in frame i−1, joint 1..n.
    pub joints: Vec<JointFrame>,
    /// Inertial parameters of links 1..n.
    pub links: Vec<LinkInertia>,
    /// Reflected rotor inertia `B_i` \[kg m²\] (Pinocchio's "armature"), joint 1..n; used by
    /// [`crate::aba`] with `with_rotor = true` and by the flexible-joint plant's motor side.
    pub rotor_inertia: Vec<f64>,
    /// Gravity in the base frame \[m/s²\], normally [`GRAVITY`].
    pub gravity: Vector3<f64>,
}

impl Chain {
    /// The number of joints n (`joints.len()`).
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// Checks the sizes (1 ≤ n ≤ [`MAX_JOINTS`], one link and one rotor inertia per joint),
    /// that every number is finite, that a placement's rotation is one (orthonormal to 1e-9,
    /// determinant +1), masses are positive, inertias are SPD and satisfy the triangle
    /// inequality, and rotor inertias are non-negative.
    pub fn validate(&self) -> Result<(), KinematicsError> {
        let n = self.joints.len();
        if !(1..=MAX_JOINTS).contains(&n) {
            return Err(KinematicsError::JointCount { n });
        }
        for (what, len) in [
            ("links", self.links.len()),
            ("rotor_inertia", self.rotor_inertia.len()),
        ] {
            if len != n {
                return Err(KinematicsError::LengthMismatch { what, len, n });
            }
        }
        for (i, j) in self.joints.iter().enumerate() {
            if !j.is_finite() {
                return Err(KinematicsError::NonFinite {
                    what: match j {
                        JointFrame::Dh(_) => "DH parameter",
                        JointFrame::Placement { .. } => "joint placement",
                    },
                    index: i,
                });
            }
            if let JointFrame::Placement { rotation, .. } = j {
                let m = rotation.matrix();
                let orthonormal = (m.transpose() * m - Matrix3::identity()).amax() <= 1e-9;
                if !orthonormal || m.determinant() <= 0.0 {
                    return Err(KinematicsError::NotARotation { joint: i });
                }
            }
        }
        for (i, l) in self.links.iter().enumerate() {
            l.validate(i)?;
        }
        for (i, &b) in self.rotor_inertia.iter().enumerate() {
            if !b.is_finite() {
                return Err(KinematicsError::NonFinite {
                    what: "rotor inertia",
                    index: i,
                });
            }
            if b < 0.0 {
                return Err(KinematicsError::NegativeRotorInertia { joint: i, value: b });
            }
        }
        if self.gravity.iter().any(|v| !v.is_finite()) {
            return Err(KinematicsError::NonFinite {
                what: "gravity",
                index: 0,
            });
        }
        Ok(())
    }

    /// The same chain with every joint written as a placement ([`JointFrame::to_placement`]):
    /// the same kinematics and dynamics, to rounding.
    pub fn to_placements(&self) -> Self {
        Self {
            joints: self.joints.iter().map(JointFrame::to_placement).collect(),
            ..self.clone()
        }
    }
}
