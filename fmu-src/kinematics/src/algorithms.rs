//! Forward kinematics, sensor specific force, RNEA, ABA, CRBA and energies.
//!
//! All functions take the chain by reference and a [`Workspace`] for their intermediates; none
//! allocates. Joint vectors `q, qd, qdd, tau` are `&SVector<f64, N>` (joint 1..N).

use nalgebra::{Matrix3, Rotation3, SMatrix, SVector, Vector3, Vector6};

use crate::spatial::{
    cross_force, cross_motion, force_to_parent, inertia_to_parent, join, motion_to_child,
    spatial_inertia,
};
use crate::{Chain, SensorPose, Workspace};

/// How much of the forward recursion to run.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Level {
    Position,
    Velocity,
    Acceleration,
}

const Z: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);

/// `Rx(α) Rz(θ)` from a cached `(sin α, cos α)`; same as [`crate::DhJoint::rotation`].
#[inline]
fn rotation_cached((sa, ca): (f64, f64), theta: f64) -> Rotation3<f64> {
    let (st, ct) = theta.sin_cos();
    #[rustfmt::skip]
    let m = Matrix3::new(
        ct,      -st,      0.0,
        st * ca,  ct * ca, -sa,
        st * sa,  ct * sa,  ca,
    );
    Rotation3::from_matrix_unchecked(m)
}

/// The forward recursion shared by every algorithm. Fills `ws.links` and `ws.parent_rotation`
/// up to `level`; fields above `level` are set to zero.
fn forward_pass<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    level: Level,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
) {
    let mut rot_base = Rotation3::identity();
    let mut pos_base = Vector3::zeros();
    let mut omega = Vector3::zeros();
    let mut omega_dot = Vector3::zeros();
    let mut vel = Vector3::zeros();
    let mut acc = Vector3::zeros();
    for i in 0..N {
        let joint = &chain.joints[i];
        if ws.dh_cache[i] != *joint {
            ws.dh_cache[i] = *joint;
            ws.sin_cos_alpha[i] = joint.alpha.sin_cos();
            ws.origin[i] = joint.origin();
        }
        let r = rotation_cached(ws.sin_cos_alpha[i], q[i] + joint.theta_offset); // ^{i−1}R_i
        let p = ws.origin[i]; // ^{i−1}p_i
        let e = r.matrix().transpose(); // ^iR_{i−1}
        ws.parent_rotation[i] = r;
        pos_base += rot_base * p;
        rot_base *= r;
        if level >= Level::Velocity {
            let omega_in_i = e * omega; // ^iR_{i−1} ω_{i−1}
            // Origin i is fixed on link i−1: v_i = ^iR_{i−1}(v_{i−1} + ω_{i−1} × p_i).
            let vel_i = e * (vel + omega.cross(&p));
            if level >= Level::Acceleration {
                // a_i = ^iR_{i−1}(a_{i−1} + ω̇_{i−1} × p_i + ω_{i−1} × (ω_{i−1} × p_i))
                acc = e * (acc + omega_dot.cross(&p) + omega.cross(&omega.cross(&p)));
                // ω̇_i = ^iR_{i−1} ω̇_{i−1} + (^iR_{i−1} ω_{i−1}) × q̇_i z + q̈_i z   (eq. 3c)
                omega_dot = e * omega_dot + omega_in_i.cross(&(qd[i] * Z)) + qdd[i] * Z;
            }
            // ω_i = ^iR_{i−1} ω_{i−1} + q̇_i z   (eq. 3b)
            omega = omega_in_i + qd[i] * Z;
            vel = vel_i;
        }
        let link = &mut ws.links[i];
        link.rotation_to_base = rot_base;
        link.position = pos_base;
        link.omega = omega;
        link.velocity = vel;
        link.omega_dot = omega_dot;
        link.accel = acc;
    }
}

/// Forward kinematics with velocity and acceleration recursion (paper eqs. 3b, 3c).
///
/// Afterwards [`Workspace::link`]`(i)` holds, for link i+1: `^0R_i`, `^0p_i`, and in frame i
/// `ω_i`, `ω̇_i`, the origin's linear velocity and its linear acceleration **without** gravity.
/// The base is fixed (`ω_0 = ω̇_0 = 0`).
pub fn forward_kinematics<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
) {
    forward_pass(chain, ws, Level::Acceleration, q, qd, qdd);
}

/// Specific force `a − g` at a sensor fixed on link `i` (0-based: `i = 0` is link 1), written
/// in the sensor's axes, from the workspace filled by [`forward_kinematics`] (or [`rnea`],
/// [`aba`]).
///
/// `^i a_S = ^i a_i + ω̇_i × ^iX_S + ω_i × (ω_i × ^iX_S) − ^iR_0 g` (paper eq. 3, with eq. 7 for
/// `^iX_S`), then `^S a = ^S R_i · ^i a_S`.
///
/// # Panics
/// If `i >= N`.
pub fn specific_force<const N: usize>(
    chain: &Chain<N>,
    ws: &Workspace<N>,
    i: usize,
    pose: &SensorPose,
) -> Vector3<f64> {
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
/// If `i >= N`.
pub fn sensor_position<const N: usize>(
    ws: &Workspace<N>,
    i: usize,
    pose: &SensorPose,
) -> Vector3<f64> {
    let link = &ws.links[i];
    link.position + link.rotation_to_base * pose.position()
}

/// Inverse dynamics of the link side by the recursive Newton–Euler algorithm:
/// `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` (no rotor inertia; add `B q̈` for the rigid-joint limit).
///
/// Afterwards the workspace holds the forward kinematics of `(q, q̇, q̈)` as
/// [`forward_kinematics`] leaves it.
pub fn rnea<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
) -> SVector<f64, N> {
    forward_pass(chain, ws, Level::Acceleration, q, qd, qdd);
    // Newton–Euler per link (frame i), gravity entering as a base acceleration −g; forces
    // f_i, moments n_i exerted on link i by link i−1, accumulated from the tip.
    let mut tau = SVector::<f64, N>::zeros();
    let mut f_child = Vector3::zeros(); // ^{i+1}f_{i+1}
    let mut n_child = Vector3::zeros(); // ^{i+1}n_{i+1}
    for i in (0..N).rev() {
        let link = &ws.links[i];
        let body = &chain.links[i];
        let a_g = link.accel
            - link
                .rotation_to_base
                .inverse_transform_vector(&chain.gravity);
        let (w, wd, c) = (&link.omega, &link.omega_dot, &body.com);
        let a_c = a_g + wd.cross(c) + w.cross(&w.cross(c));
        let force = body.mass * a_c;
        let moment = body.inertia_com * wd + w.cross(&(body.inertia_com * w));
        let (f_from_child, n_from_child) = if i + 1 < N {
            let r = &ws.parent_rotation[i + 1]; // ^iR_{i+1}
            let p = ws.origin[i + 1]; // ^ip_{i+1}
            let f = r * f_child;
            (f, r * n_child + p.cross(&f))
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        f_child = force + f_from_child;
        n_child = moment + c.cross(&force) + n_from_child;
        tau[i] = n_child.z;
    }
    tau
}

/// Forward dynamics by Featherstone's articulated-body algorithm (O(N)):
/// `q̈ = M⁻¹(τ − C q̇ − g)`, with `M` replaced by `M + diag(B)` when `with_rotor` (the
/// rigid-joint limit; Pinocchio's "armature", added to each joint's `D_i`).
///
/// Afterwards the workspace holds the forward kinematics of `(q, q̇, q̈)` with the returned q̈,
/// so [`specific_force`] can be read without another pass.
///
/// The chain should pass [`Chain::validate`]: with a massless link the result is not finite
/// (no panic).
pub fn aba<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
    with_rotor: bool,
) -> SVector<f64, N> {
    forward_pass(chain, ws, Level::Velocity, q, qd, qd);
    // Pass 1: spatial velocities, velocity-product accelerations c_i = v_i ×m S q̇_i,
    // rigid-body inertias and bias forces p_i = v_i ×f I_i v_i.
    for i in 0..N {
        let link = &ws.links[i];
        let v = join(&link.omega, &link.velocity);
        let s_qd = Vector6::new(0.0, 0.0, qd[i], 0.0, 0.0, 0.0);
        let inertia = spatial_inertia(&chain.links[i]);
        ws.v[i] = v;
        ws.c[i] = cross_motion(&v, &s_qd);
        ws.bias_a[i] = cross_force(&v, &(inertia * v));
        ws.inertia_a[i] = inertia;
    }
    // Pass 2: articulated inertias from the tip, S = [0, 0, 1, 0, 0, 0]ᵀ.
    for i in (0..N).rev() {
        let u_vec: Vector6<f64> = ws.inertia_a[i].column(2).into_owned();
        let armature = if with_rotor {
            chain.rotor_inertia[i]
        } else {
            0.0
        };
        let d = u_vec[2] + armature;
        let u = tau[i] - ws.bias_a[i][2];
        ws.u_vec[i] = u_vec;
        ws.d[i] = d;
        ws.u[i] = u;
        if i > 0 {
            let ia = ws.inertia_a[i] - u_vec * (u_vec.transpose() / d);
            let pa = ws.bias_a[i] + ia * ws.c[i] + u_vec * (u / d);
            let e: Matrix3<f64> = ws.parent_rotation[i].matrix().transpose();
            let r = ws.origin[i];
            ws.inertia_a[i - 1] += inertia_to_parent(&e, &r, &ia);
            ws.bias_a[i - 1] += force_to_parent(&e, &r, &pa);
        }
    }
    // Pass 3: accelerations from the base, a_0 = −a_g = [0; −g].
    let mut qdd = SVector::<f64, N>::zeros();
    let mut a_parent = join(&Vector3::zeros(), &(-chain.gravity));
    for i in 0..N {
        let e: Matrix3<f64> = ws.parent_rotation[i].matrix().transpose();
        let r = ws.origin[i];
        let a_prime = motion_to_child(&e, &r, &a_parent) + ws.c[i];
        qdd[i] = (ws.u[i] - ws.u_vec[i].dot(&a_prime)) / ws.d[i];
        let mut a = a_prime;
        a[2] += qdd[i];
        a_parent = a;
        // Classical acceleration of origin i without gravity: spatial a + ω × v, plus g.
        let link = &mut ws.links[i];
        let omega_dot = Vector3::new(a[0], a[1], a[2]);
        let a_lin = Vector3::new(a[3], a[4], a[5]);
        link.omega_dot = omega_dot;
        link.accel = a_lin
            + link.omega.cross(&link.velocity)
            + link
                .rotation_to_base
                .inverse_transform_vector(&chain.gravity);
    }
    qdd
}

/// Joint-space mass matrix of the link side by the composite-rigid-body algorithm
/// (no rotor inertia: add `diag(B)` for the rigid-joint limit).
pub fn mass_matrix<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    forward_pass(chain, ws, Level::Position, q, q, q);
    // Everything in the base frame, spatial vectors at the base origin. A set of rigid bodies
    // is a rigid body, so the composite inertia of links i..N is the suffix sum of
    // (m, h = m c, I_O about the base origin). Joint i's motion subspace is S_i = [z_i; p_i × z_i]
    // and H_ij = S_jᵀ I^c_i S_i for j ≤ i.
    let (mut mass, mut h, mut inertia_o) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for i in (0..N).rev() {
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
        ws.v[i] = join(&z, &v);
        ws.c[i] = join(&(inertia_o * z + h.cross(&v)), &(z.cross(&h) + mass * v));
    }
    let mut m = SMatrix::<f64, N, N>::zeros();
    for i in 0..N {
        for j in 0..=i {
            let h_ij = ws.v[j].dot(&ws.c[i]);
            m[(i, j)] = h_ij;
            m[(j, i)] = h_ij;
        }
    }
    m
}

/// Gravity torque `g(q)` (RNEA at rest).
pub fn gravity_torque<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
) -> SVector<f64, N> {
    let zero = SVector::zeros();
    rnea(chain, ws, q, &zero, &zero)
}

/// `C(q, q̇) q̇ + g(q)` (RNEA with `q̈ = 0`).
pub fn coriolis_and_gravity<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> SVector<f64, N> {
    rnea(chain, ws, q, qd, &SVector::zeros())
}

/// Link-side kinetic energy `T = ½ q̇ᵀ M(q) q̇ = Σ ½ m_i |v_ci|² + ½ ω_iᵀ I_ci ω_i` \[J\]
/// (no rotor; the plant adds `½ θ̇ᵀ B θ̇`).
pub fn kinetic_energy<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> f64 {
    forward_pass(chain, ws, Level::Velocity, q, qd, qd);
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
pub fn potential_energy<const N: usize>(
    chain: &Chain<N>,
    ws: &mut Workspace<N>,
    q: &SVector<f64, N>,
) -> f64 {
    forward_pass(chain, ws, Level::Position, q, q, q);
    ws.links
        .iter()
        .zip(chain.links.iter())
        .map(|(link, body)| {
            let c_base = link.position + link.rotation_to_base * body.com;
            -body.mass * chain.gravity.dot(&c_base)
        })
        .sum()
}
