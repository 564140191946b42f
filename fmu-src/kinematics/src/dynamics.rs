//! A chain bound to its own workspace, for simulation loops that run the same chain
//! thousands of times a second.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::algorithms::{aba_cached, refresh_bodies, refresh_joints};
use crate::{Chain, Workspace};

/// A chain and a [`Workspace`] whose cached constants (twists, levers, spatial inertias) are
/// the chain's: the chain is owned and only readable, so the per-call checks that the free
/// functions make (every DH parameter and link inertia compared bit for bit, ~20 ns of a
/// 0.43 µs [`crate::aba`] on 7 joints) are not needed.
///
/// Serialises as its chain; the workspace is rebuilt on deserialisation.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "", from = "Chain<N>", into = "Chain<N>")]
pub struct ChainDynamics<const N: usize> {
    chain: Chain<N>,
    ws: Workspace<N>,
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
        Self { chain, ws }
    }

    /// The chain.
    pub fn chain(&self) -> &Chain<N> {
        &self.chain
    }

    /// The workspace as the last algorithm left it (see each method for what it fills).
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
        aba_cached::<N, true>(&self.chain, &mut self.ws, q, qd, tau, with_rotor)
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
        aba_cached::<N, false>(&self.chain, &mut self.ws, q, qd, tau, with_rotor)
    }

    /// [`crate::rnea`] on the bound chain.
    pub fn rnea(
        &mut self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        crate::rnea(&self.chain, &mut self.ws, q, qd, qdd)
    }

    /// [`crate::gravity_torque`] on the bound chain.
    pub fn gravity_torque(&mut self, q: &SVector<f64, N>) -> SVector<f64, N> {
        crate::gravity_torque(&self.chain, &mut self.ws, q)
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
