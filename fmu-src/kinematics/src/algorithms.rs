//! Forward kinematics, sensor specific force, RNEA, ABA, CRBA and energies.

use nalgebra::{SMatrix, SVector, Vector3};

use crate::{Chain, SensorPose, Workspace};

/// Forward kinematics with velocity and acceleration recursion (paper eqs. 3b, 3c).
pub fn forward_kinematics<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
) {
    let _ = (chain, ws, q, qd, qdd);
    todo!()
}

/// Specific force `a − g` at a sensor on link `i` (0-based), in sensor axes (paper eqs. 3, 5).
pub fn specific_force<const N: usize>(
    chain: &Chain<N>,
    ws: &Workspace<N>,
    i: usize,
    pose: &SensorPose,
) -> Vector3<f64> {
    let _ = (chain, ws, i, pose);
    todo!()
}

/// Inverse dynamics, link side: `M(q) q̈ + C(q, q̇) q̇ + g(q)`.
pub fn rnea<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
) -> SVector<f64, N> {
    let _ = (chain, ws, q, qd, qdd);
    todo!()
}

/// Forward dynamics by ABA.
pub fn aba<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
    with_rotor: bool,
) -> SVector<f64, N> {
    let _ = (chain, ws, q, qd, tau, with_rotor);
    todo!()
}

/// Joint-space mass matrix by CRBA.
pub fn mass_matrix<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    let _ = (chain, ws, q);
    todo!()
}

/// Gravity torque `g(q)`.
pub fn gravity_torque<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
) -> SVector<f64, N> {
    rnea(chain, ws, q, &SVector::zeros(), &SVector::zeros())
}

/// `C(q, q̇) q̇ + g(q)`.
pub fn coriolis_and_gravity<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> SVector<f64, N> {
    rnea(chain, ws, q, qd, &SVector::zeros())
}

/// Link-side kinetic energy `½ q̇ᵀ M(q) q̇`.
pub fn kinetic_energy<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> f64 {
    let _ = (chain, ws, q, qd);
    todo!()
}

/// Potential energy of the links in gravity.
pub fn potential_energy<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
) -> f64 {
    let _ = (chain, ws, q);
    todo!()
}
