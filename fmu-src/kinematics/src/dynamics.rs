//! A chain bound to its own workspace, for simulation loops that run the same chain
//! thousands of times a second.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::algorithms::{
    KEEP, PLAIN, PlaneRotation, ROTATED, SAME_Q, aba_cached, refresh_bodies, refresh_joints,
};
use crate::{Chain, Workspace};

/// A chain and a [`Workspace`] whose cached constants (twists, levers, spatial inertias) are
/// the chain's: the chain is owned and only readable, so the per-call checks that the free
/// functions make (every DH parameter and link inertia compared bit for bit, ~20 ns of a
/// 0.43 µs [`crate::aba`] on 7 joints) are not needed.
///
/// [`Self::rnea`] and [`Self::gravity_torque`] run on a second workspace, so that the main one
/// keeps what the last ABA left (its link motion, and for [`Self::aba_link_motion_same_q`] its
/// position-only intermediates).
///
/// Serialises as its chain; the workspaces are rebuilt on deserialisation.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "", from = "Chain<N>", into = "Chain<N>")]
pub struct ChainDynamics<const N: usize> {
    chain: Chain<N>,
    ws: Workspace<N>,
    aux: Workspace<N>,
}

impl<const N: usize> From<Chain<N>> for ChainDynamics<N> {
    fn from(chain: Chain<N>) -> Self {
        Self::new(chain)
    }
}

impl<const N: usize> From<ChainDynamics<N>> for Chain<N> {
    fn from(d: ChainDynamics<N>) -> Self {
        d.chain
    }
}

impl<const N: usize> ChainDynamics<N> {
    /// Binds `chain` to a fresh workspace with the chain's constants cached.
    pub fn new(chain: Chain<N>) -> Self {
        let mut ws = Workspace::new();
        refresh_joints(&chain, &mut ws);
        refresh_bodies(&chain, &mut ws);
        Self {
            chain,
            aux: ws.clone(),
            ws,
        }
    }

    /// The chain.
    pub fn chain(&self) -> &Chain<N> {
        &self.chain
    }

    /// The workspace as the last ABA left it (see each method for what it fills).
    pub fn workspace(&self) -> &Workspace<N> {
        &self.ws
    }

    /// [`crate::aba`] without the cache checks: `q̈`, and the workspace holds the forward
    /// kinematics of `(q, q̇, q̈)` as `aba` leaves it.
    pub fn aba(
        &mut self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        with_rotor: bool,
    ) -> SVector<f64, N> {
        aba_cached::<N, true, PLAIN>(&self.chain, &mut self.ws, q, qd, tau, with_rotor)
    }

    /// [`Self::aba`] without the links' base poses: the same `q̈`, and every field of the
    /// links' [`crate::LinkMotion`] but `rotation_to_base` and `position` (which keep the
    /// values of an earlier call) holds the motion of `(q, q̇, q̈)`: what the specific force
    /// at a sensor needs (`accel − gravity + ω̇ × x + ω × (ω × x)`, paper eq. 3). Saves the
    /// base-frame rotation products (~7 % of the ABA).
    pub fn aba_link_motion(
        &mut self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        with_rotor: bool,
    ) -> SVector<f64, N> {
        aba_cached::<N, false, PLAIN>(&self.chain, &mut self.ws, q, qd, tau, with_rotor)
    }

    /// [`Self::aba_link_motion`] with the joint rotations given: `rotations[i] = [sin θ_i,
    /// cos θ_i]` for `θ_i = q_i + θ_offset,i` (the caller's guarantee; e.g. carried from the
    /// previous step by angle addition), so the ABA computes no sine or cosine. The result is
    /// the ABA's at the angles of those sines and cosines.
    pub fn aba_link_motion_rotated(
        &mut self,
        q: &SVector<f64, N>,
        rotations: &[[f64; 2]; N],
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        with_rotor: bool,
    ) -> SVector<f64, N> {
        for (rz, [s, c]) in self.ws.rz.iter_mut().zip(rotations) {
            *rz = PlaneRotation { s: *s, c: *c };
        }
        aba_cached::<N, false, ROTATED>(&self.chain, &mut self.ws, q, qd, tau, with_rotor)
    }

    /// [`Self::aba_link_motion`] that also keeps its position-only intermediates (the joint
    /// rotations, the articulated inertias `I^A_i`, `Xᵀ U_i`, `1 / D_i`) for a following
    /// [`Self::aba_link_motion_same_q`] at the same `q`. Storing them costs ~5 % of the ABA.
    pub fn aba_link_motion_keep(
        &mut self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        with_rotor: bool,
    ) -> SVector<f64, N> {
        aba_cached::<N, false, KEEP>(&self.chain, &mut self.ws, q, qd, tau, with_rotor)
    }

    /// [`Self::aba_link_motion`] at the `q` (bit for bit) and `with_rotor` of the last call,
    /// if that was [`Self::aba_link_motion_keep`]: then only what depends on `q̇` and `τ` is
    /// recomputed (velocities, bias forces, accelerations: about half the ABA), with the same
    /// operations on the same numbers, so the result is the same bit for bit. Any other call
    /// in between, or another `q`, falls back to [`Self::aba_link_motion_keep`].
    pub fn aba_link_motion_same_q(
        &mut self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        with_rotor: bool,
    ) -> SVector<f64, N> {
        let key: [u64; N] = q.map(f64::to_bits).into();
        if self.ws.kept == Some((key, with_rotor)) {
            aba_cached::<N, false, SAME_Q>(&self.chain, &mut self.ws, q, qd, tau, with_rotor)
        } else {
            self.aba_link_motion_keep(q, qd, tau, with_rotor)
        }
    }

    /// [`crate::rnea`] on the bound chain (on the second workspace).
    pub fn rnea(
        &mut self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        crate::rnea(&self.chain, &mut self.aux, q, qd, qdd)
    }

    /// [`crate::gravity_torque`] on the bound chain (on the second workspace).
    pub fn gravity_torque(&mut self, q: &SVector<f64, N>) -> SVector<f64, N> {
        crate::gravity_torque(&self.chain, &mut self.aux, q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{aba, presets, specific_force};

    fn state(k: f64) -> [SVector<f64, 7>; 3] {
        [
            SVector::from_fn(|i, _| 0.3 * (k + i as f64).sin()),
            SVector::from_fn(|i, _| 1.5 * (0.7 * k + i as f64).cos()),
            SVector::from_fn(|i, _| 10.0 * (1.3 * k - i as f64).sin()),
        ]
    }

    /// Both ABAs of the bound chain give the free function's `q̈` bit for bit and its link
    /// motion (the link-motion variant all but the base poses); gravity in the link frames
    /// is `^iR_0 g` from the base poses; a serde round trip keeps all of it.
    #[test]
    fn bound_chain_aba_equals_the_free_aba() {
        for chain in [presets::table_one(), presets::panda()] {
            let mut bound = ChainDynamics::new(chain.clone());
            let json = serde_json::to_string(&bound).unwrap();
            let mut restored: ChainDynamics<7> = serde_json::from_str(&json).unwrap();
            assert_eq!(restored.chain(), &chain);
            let mut ws = Workspace::new();
            for k in 0..50 {
                let [q, qd, tau] = state(f64::from(k));
                let with_rotor = k % 2 == 0;
                let expected = aba(&chain, &mut ws, &q, &qd, &tau, with_rotor);
                assert_eq!(bound.aba(&q, &qd, &tau, with_rotor), expected);
                assert_eq!(bound.workspace().links(), ws.links());
                assert_eq!(
                    restored.aba_link_motion(&q, &qd, &tau, with_rotor),
                    expected
                );
                for (ours, theirs) in restored.workspace().links().iter().zip(ws.links()) {
                    let without_pose = |l: &crate::LinkMotion| {
                        (l.omega, l.omega_dot, l.velocity, l.accel, l.gravity)
                    };
                    assert_eq!(without_pose(ours), without_pose(theirs));
                    let g = theirs
                        .rotation_to_base
                        .inverse_transform_vector(&chain.gravity);
                    assert!((theirs.gravity - g).amax() < 1e-14);
                }
                // Keep, then the same q with other velocities and torques: bit for bit the
                // plain ABA's; an rnea in between does not disturb it (second workspace).
                restored.aba_link_motion_keep(&q, &tau, &qd, with_rotor);
                restored.rnea(&tau, &qd, &q);
                let [_, qd2, tau2] = state(f64::from(k) + 0.5);
                let same_q = restored.aba_link_motion_same_q(&q, &qd2, &tau2, with_rotor);
                assert_eq!(same_q, aba(&chain, &mut ws, &q, &qd2, &tau2, with_rotor));
                for (ours, theirs) in restored.workspace().links().iter().zip(ws.links()) {
                    assert_eq!(ours.omega_dot, theirs.omega_dot);
                    assert_eq!(ours.accel, theirs.accel);
                }
                // It did reuse the kept inertias: spoiled, they change the result.
                restored.ws.ia[3].spoil();
                let spoiled = restored.aba_link_motion_same_q(&q, &qd2, &tau2, with_rotor);
                assert!((spoiled - same_q).amax() > 1e-6);
                // Another q falls back to the full computation.
                let q3 = q.map(|x| x + 1e-3);
                let other = restored.aba_link_motion_same_q(&q3, &qd2, &tau2, with_rotor);
                assert_eq!(other, aba(&chain, &mut ws, &q3, &qd2, &tau2, with_rotor));
                // And so does another with_rotor at the kept q.
                let flipped = restored.aba_link_motion_same_q(&q3, &qd2, &tau2, !with_rotor);
                assert_eq!(flipped, aba(&chain, &mut ws, &q3, &qd2, &tau2, !with_rotor));
                // Given the rotations the plain ABA used: the same result bit for bit.
                let rot: [[f64; 2]; 7] = std::array::from_fn(|i| ws.joint_rotation(i));
                let rotated = restored.aba_link_motion_rotated(&q3, &rot, &qd2, &tau2, false);
                assert_eq!(rotated, aba(&chain, &mut ws, &q3, &qd2, &tau2, false));
                // Back to this step's state for the check below.
                restored.aba_link_motion(&q, &qd, &tau, with_rotor);
                aba(&chain, &mut ws, &q, &qd, &tau, with_rotor);
                // The sensor's specific force from `accel − gravity` (no base pose) equals
                // the free function's.
                let pose = crate::SensorPose {
                    d: 0.1,
                    theta: 0.3,
                    r: 0.05,
                    alpha: -0.4,
                };
                let link = restored.workspace().link(4);
                let x = pose.position();
                let a = (link.accel - link.gravity)
                    + link.omega_dot.cross(&x)
                    + link.omega.cross(&link.omega.cross(&x));
                let ours = pose.rotation().inverse_transform_vector(&a);
                let theirs = specific_force(&chain, &ws, 4, &pose);
                assert!((ours - theirs).amax() < 1e-12, "{}", (ours - theirs).amax());
            }
        }
    }
}
