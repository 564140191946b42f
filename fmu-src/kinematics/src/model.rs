//! The chain model: modified-DH joints, link inertias, sensor mountings.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::KinematicsError;

/// Gravity in the base frame 0, `g_w = [0, 0, −9.81]ᵀ` m/s².
pub const GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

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

/// An immutable serial chain of N revolute joints (joint i turns link i about z_i).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Chain<const N: usize> {
    /// Modified-DH parameters, joint 1..N.
    #[serde(with = "crate::serde_array")]
    pub joints: [DhJoint; N],
    /// Inertial parameters of links 1..N.
    #[serde(with = "crate::serde_array")]
    pub links: [LinkInertia; N],
    /// Reflected rotor inertia `B_i` \[kg m²\] (Pinocchio's "armature"); used by [`crate::aba`]
    /// with `with_rotor = true` and by the flexible-joint plant's motor side.
    #[serde(with = "crate::serde_array")]
    pub rotor_inertia: [f64; N],
    /// Gravity in the base frame \[m/s²\], normally [`GRAVITY`].
    pub gravity: Vector3<f64>,
}

/// A seven-joint arm.
pub type Arm = Chain<7>;

impl<const N: usize> Chain<N> {
    /// Checks every number is finite, masses are positive, inertias are SPD and satisfy the
    /// triangle inequality, and rotor inertias are non-negative.
    pub fn validate(&self) -> Result<(), KinematicsError> {
        for (i, j) in self.joints.iter().enumerate() {
            if !(j.a.is_finite()
                && j.alpha.is_finite()
                && j.d.is_finite()
                && j.theta_offset.is_finite())
            {
                return Err(KinematicsError::NonFinite {
                    what: "DH parameter",
                    index: i,
                });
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
}
