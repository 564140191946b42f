//! A chain bound to its own workspace, for simulation loops that run the same chain
//! thousands of times a second.

use serde::{Deserialize, Serialize};

use crate::algorithms::{
    KEEP, PLAIN, PlaneRotation, ROTATED, SAME_Q, aba_cached, joints, refresh_bodies, refresh_joints,
};
use crate::{Chain, Workspace};

/// A chain and a [`Workspace`] whose cached constants (fixed rotations, levers, spatial
/// inertias) are the chain's: the chain is owned and only readable, so the per-call checks
/// that the free functions make (every joint parameter and link inertia compared bit for bit,
/// ~20 ns of a 0.43 µs [`crate::aba`] on 7 joints) are not needed.
///
/// [`Self::rnea`] and [`Self::gravity_torque`] run on a second workspace, so that the main one
/// keeps what the last ABA left (its link motion, and for [`Self::aba_link_motion_same_q`] its
/// position-only intermediates). Results are returned by reference into the workspaces.
///
/// Serialises as its chain; the workspaces are rebuilt on deserialisation.
///
/// # Panics
/// Every method panics if a joint vector's length is not the chain's n.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(from = "Chain", into = "Chain")]
pub struct ChainDynamics {
    chain: Chain,
    ws: Workspace,
    aux: Workspace,
}

impl From<Chain> for ChainDynamics {
    fn from(chain: Chain) -> Self {
        Self::new(chain)
    }
}

impl From<ChainDynamics> for Chain {
    fn from(d: ChainDynamics) -> Self {
        d.chain
    }
}

impl ChainDynamics {
    /// Binds `chain` to a fresh workspace (sized for it) with the chain's constants cached.
    pub fn new(chain: Chain) -> Self {
        let mut ws = Workspace::for_chain(&chain);
        refresh_joints(&chain, &mut ws);
        refresh_bodies(&chain, &mut ws);
        Self {
            chain,
            aux: ws.clone(),
            ws,
        }
    }

    /// The chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The number of joints n.
    pub fn n(&self) -> usize {
        self.chain.n()
    }

    /// The workspace as the last ABA left it (see each method for what it fills).
    pub fn workspace(&self) -> &Workspace {
        &self.ws
    }

    /// [`crate::aba`] without the cache checks: `q̈`, and the workspace holds the forward
    /// kinematics of `(q, q̇, q̈)` as `aba` leaves it.
    pub fn aba(
        &mut self,
        q: &(impl AsRef<[f64]> + ?Sized),
        qd: &(impl AsRef<[f64]> + ?Sized),
        tau: &(impl AsRef<[f64]> + ?Sized),
        with_rotor: bool,
    ) -> &[f64] {
        let n = self.n();
        let (q, qd, tau) = (
            joints("q", q, n),
            joints("qd", qd, n),
            joints("tau", tau, n),
        );
        aba_cached::<true, PLAIN>(&self.chain, &mut self.ws, q, qd, tau, with_rotor);
        &self.ws.qdd
    }

    /// [`Self::aba`] without the links' base poses: the same `q̈`, and every field of the
    /// links' [`crate::LinkMotion`] but `rotation_to_base` and `position` (which keep the
    /// values of an earlier call) holds the motion of `(q, q̇, q̈)`: what the specific force
    /// at a sensor needs (`accel − gravity + ω̇ × x + ω × (ω × x)`, paper eq. 3). Saves the
    /// base-frame rotation products (~7 % of the ABA).
    pub fn aba_link_motion(
        &mut self,
        q: &(impl AsRef<[f64]> + ?Sized),
        qd: &(impl AsRef<[f64]> + ?Sized),
        tau: &(impl AsRef<[f64]> + ?Sized),
        with_rotor: bool,
    ) -> &[f64] {
        let n = self.n();
        let (q, qd, tau) = (
            joints("q", q, n),
            joints("qd", qd, n),
            joints("tau", tau, n),
        );
        aba_cached::<false, PLAIN>(&self.chain, &mut self.ws, q, qd, tau, with_rotor);
        &self.ws.qdd
    }

    /// [`Self::aba_link_motion`] with the joint rotations given: `rotations[i] = [sin θ_i,
    /// cos θ_i]` for `θ_i = q_i + θ_offset,i` (the caller's guarantee; e.g. carried from the
    /// previous step by angle addition), so the ABA computes no sine or cosine. The result is
    /// the ABA's at the angles of those sines and cosines.
    ///
    /// # Panics
    /// Also if `rotations` has not n entries.
    pub fn aba_link_motion_rotated(
        &mut self,
        q: &(impl AsRef<[f64]> + ?Sized),
        rotations: &[[f64; 2]],
        qd: &(impl AsRef<[f64]> + ?Sized),
        tau: &(impl AsRef<[f64]> + ?Sized),
        with_rotor: bool,
    ) -> &[f64] {
        let n = self.n();
        let (q, qd, tau) = (
            joints("q", q, n),
            joints("qd", qd, n),
            joints("tau", tau, n),
        );
        assert!(
            rotations.len() == n,
            "kinematics: `rotations` has {} entries, the chain {n} joints",
            rotations.len()
        );
        for (rz, [s, c]) in self.ws.rz.iter_mut().zip(rotations) {
            *rz = PlaneRotation { s: *s, c: *c };
        }
        aba_cached::<false, ROTATED>(&self.chain, &mut self.ws, q, qd, tau, with_rotor);
        &self.ws.qdd
    }

    /// [`Self::aba_link_motion`] that also keeps its position-only intermediates (the joint
    /// rotations, the articulated inertias `I^A_i`, `Xᵀ U_i`, `1 / D_i`) for a following
    /// [`Self::aba_link_motion_same_q`] at the same `q`. Storing them costs ~5 % of the ABA.
    pub fn aba_link_motion_keep(
        &mut self,
        q: &(impl AsRef<[f64]> + ?Sized),
        qd: &(impl AsRef<[f64]> + ?Sized),
        tau: &(impl AsRef<[f64]> + ?Sized),
        with_rotor: bool,
    ) -> &[f64] {
        let n = self.n();
        let (q, qd, tau) = (
            joints("q", q, n),
            joints("qd", qd, n),
            joints("tau", tau, n),
        );
        aba_cached::<false, KEEP>(&self.chain, &mut self.ws, q, qd, tau, with_rotor);
        &self.ws.qdd
    }

    /// [`Self::aba_link_motion`] at the `q` (bit for bit) and `with_rotor` of the last call,
    /// if that was [`Self::aba_link_motion_keep`]: then only what depends on `q̇` and `τ` is
    /// recomputed (velocities, bias forces, accelerations: about half the ABA), with the same
    /// operations on the same numbers, so the result is the same bit for bit. Any other call
    /// in between, or another `q`, falls back to [`Self::aba_link_motion_keep`].
    pub fn aba_link_motion_same_q(
        &mut self,
        q: &(impl AsRef<[f64]> + ?Sized),
        qd: &(impl AsRef<[f64]> + ?Sized),
        tau: &(impl AsRef<[f64]> + ?Sized),
        with_rotor: bool,
    ) -> &[f64] {
        let n = self.n();
        let (q, qd, tau) = (
            joints("q", q, n),
            joints("qd", qd, n),
            joints("tau", tau, n),
        );
        let same = self.ws.kept == Some(with_rotor)
            && self.ws.kept_q.iter().zip(q).all(|(k, x)| *k == x.to_bits());
        if same {
            aba_cached::<false, SAME_Q>(&self.chain, &mut self.ws, q, qd, tau, with_rotor);
        } else {
            aba_cached::<false, KEEP>(&self.chain, &mut self.ws, q, qd, tau, with_rotor);
        }
        &self.ws.qdd
    }

    /// [`crate::rnea`] on the bound chain (on the second workspace).
    pub fn rnea(
        &mut self,
        q: &(impl AsRef<[f64]> + ?Sized),
        qd: &(impl AsRef<[f64]> + ?Sized),
        qdd: &(impl AsRef<[f64]> + ?Sized),
    ) -> &[f64] {
        crate::rnea(&self.chain, &mut self.aux, q, qd, qdd)
    }

    /// [`crate::gravity_torque`] on the bound chain (on the second workspace).
    pub fn gravity_torque(&mut self, q: &(impl AsRef<[f64]> + ?Sized)) -> &[f64] {
        crate::gravity_torque(&self.chain, &mut self.aux, q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{JointFrame, aba, presets, specific_force};

    fn state(n: usize, k: f64) -> [Vec<f64>; 3] {
        [
            (0..n).map(|i| 0.3 * (k + i as f64).sin()).collect(),
            (0..n).map(|i| 1.5 * (0.7 * k + i as f64).cos()).collect(),
            (0..n).map(|i| 10.0 * (1.3 * k - i as f64).sin()).collect(),
        ]
    }

    fn amax_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
    }

    /// The presets, the Panda written as placements, its first three joints, and a 12-joint
    /// chain of both presets' joints and links with every other joint a placement.
    fn chains() -> Vec<Chain> {
        let (t, p) = (presets::table_one(), presets::panda());
        let mut three = p.clone();
        three.joints.truncate(3);
        three.links.truncate(3);
        three.rotor_inertia.truncate(3);
        let mut twelve = t.clone();
        twelve.joints.extend(&p.joints[..5]);
        twelve.links.extend(&p.links[..5]);
        twelve.rotor_inertia.extend(&p.rotor_inertia[..5]);
        for (i, j) in twelve.joints.iter_mut().enumerate() {
            if i % 2 == 1 {
                *j = j.to_placement();
            }
        }
        let placements = p.to_placements();
        assert!(
            placements
                .joints
                .iter()
                .all(|j| matches!(j, JointFrame::Placement { .. }))
        );
        vec![t, p, placements, three, twelve]
    }

    /// Both ABAs of the bound chain give the free function's `q̈` bit for bit and its link
    /// motion (the link-motion variant all but the base poses); gravity in the link frames
    /// is `^iR_0 g` from the base poses; a serde round trip keeps all of it. On 3, 7 and 12
    /// joints, DH and placements.
    #[test]
    fn bound_chain_aba_equals_the_free_aba() {
        for chain in chains() {
            chain.validate().unwrap();
            let n = chain.n();
            let mut bound = ChainDynamics::new(chain.clone());
            let json = serde_json::to_string(&bound).unwrap();
            let mut restored: ChainDynamics = serde_json::from_str(&json).unwrap();
            assert_eq!(restored.chain(), &chain);
            let mut ws = Workspace::for_chain(&chain);
            for k in 0..50 {
                let [q, qd, tau] = state(n, f64::from(k));
                let with_rotor = k % 2 == 0;
                let expected = aba(&chain, &mut ws, &q, &qd, &tau, with_rotor).to_vec();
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
                let [_, qd2, tau2] = state(n, f64::from(k) + 0.5);
                let same_q = restored
                    .aba_link_motion_same_q(&q, &qd2, &tau2, with_rotor)
                    .to_vec();
                assert_eq!(same_q, aba(&chain, &mut ws, &q, &qd2, &tau2, with_rotor));
                for (ours, theirs) in restored.workspace().links().iter().zip(ws.links()) {
                    assert_eq!(ours.omega_dot, theirs.omega_dot);
                    assert_eq!(ours.accel, theirs.accel);
                }
                // It did reuse the kept inertias: spoiled, they change the result.
                restored.ws.ia[n / 2].spoil();
                let spoiled = restored
                    .aba_link_motion_same_q(&q, &qd2, &tau2, with_rotor)
                    .to_vec();
                assert!(amax_diff(&spoiled, &same_q) > 1e-6);
                // Another q falls back to the full computation.
                let q3: Vec<f64> = q.iter().map(|x| x + 1e-3).collect();
                let other = restored
                    .aba_link_motion_same_q(&q3, &qd2, &tau2, with_rotor)
                    .to_vec();
                assert_eq!(other, aba(&chain, &mut ws, &q3, &qd2, &tau2, with_rotor));
                // And so does another with_rotor at the kept q.
                let flipped = restored
                    .aba_link_motion_same_q(&q3, &qd2, &tau2, !with_rotor)
                    .to_vec();
                assert_eq!(flipped, aba(&chain, &mut ws, &q3, &qd2, &tau2, !with_rotor));
                // Given the rotations the plain ABA used: the same result bit for bit.
                let rot: Vec<[f64; 2]> = (0..n).map(|i| ws.joint_rotation(i)).collect();
                let rotated = restored
                    .aba_link_motion_rotated(&q3, &rot, &qd2, &tau2, false)
                    .to_vec();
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
                let i = n - 1;
                let link = restored.workspace().link(i);
                let x = pose.position();
                let a = (link.accel - link.gravity)
                    + link.omega_dot.cross(&x)
                    + link.omega.cross(&link.omega.cross(&x));
                let ours = pose.rotation().inverse_transform_vector(&a);
                let theirs = specific_force(&chain, &ws, i, &pose);
                assert!((ours - theirs).amax() < 1e-12, "{}", (ours - theirs).amax());
            }
        }
    }

    /// A joint vector of the wrong length is a panic that names it.
    #[test]
    #[should_panic(expected = "`qd` has 6 entries, the chain 7 joints")]
    fn a_wrong_length_is_refused() {
        let mut bound = ChainDynamics::new(presets::panda());
        bound.aba(&[0.0; 7], &[0.0; 6], &[0.0; 7], false);
    }
}
