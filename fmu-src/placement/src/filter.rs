//! The chain EKF's q̈ error as the error of the filter `ekf` actually runs (crate doc, *The
//! filter model*): each joint's steady-state gain from the noise it *assumes* (its own
//! accelerometer's plus the upstream variances it is handed, scaled by
//! `virtual_sensor_variance_scale`, or by the fallback scale downstream of a link whose
//! reading is not used), the true noise, and the upstream joints' errors entering each reading
//! through the message; the stacked error of all joints is then one linear system driven by
//! white noise, whose steady-state covariance solves a discrete Lyapunov equation.

use estimator::discrete::{process_noise, transition};
use nalgebra::{DMatrix, SMatrix, Vector3};

use super::{Message, PlacementError, Predictor, link_at, riccati};

/// Largest number of doubling steps of the Lyapunov equation (2^60 filter steps).
const MAX_DOUBLINGS: usize = 60;

impl Predictor {
    /// `ekf`'s q̈ σ per joint by the filter model (module doc), for the sensor points `x_s` on
    /// the links `mounted` (RMS over the motions).
    pub(crate) fn filter_sigma(
        &self,
        x_s: &[Vector3<f64>],
        mounted: &[bool],
    ) -> Result<Vec<f64>, PlacementError> {
        let n = self.robot.n();
        let nz = &self.noise;
        let ns = 4 * n;
        let f = DMatrix::from_column_slice(4, 4, transition::<4>(nz.h).as_slice());
        let q_ekf =
            DMatrix::from_column_slice(4, 4, process_noise::<4>(nz.h, nz.snap_ekf).as_slice());
        let q_kf =
            DMatrix::from_column_slice(4, 4, process_noise::<4>(nz.h, nz.snap_kf).as_slice());
        let fb = transition::<4>(-nz.accel_delay);
        let tau = nz.encoder_lag;
        let enc = [1.0, -tau, tau * tau, -tau * tau * tau];
        let (sa2, sq2) = (nz.sigma_a.powi(2), nz.sigma_q.powi(2));
        let d1 = riccati::constant_jerk_scaling(1, nz.h);
        let dn = riccati::constant_jerk_scaling(n, nz.h);
        let z = Vector3::z();
        let zx = z.cross_matrix();
        let mut acc = vec![0.0; n];
        for (k, m) in self.motions.iter().enumerate() {
            let mut psi = DMatrix::<f64>::zeros(ns, ns);
            let mut coupling = DMatrix::<f64>::zeros(ns, ns);
            let mut noise = DMatrix::<f64>::zeros(ns, ns);
            // The error (δω, δω̇, δa) of the message into link i, as rows over the stacked
            // posterior errors of the joints before it.
            let mut l = DMatrix::<f64>::zeros(9, ns);
            // The variances the filter hands on (METHOD.md §4.6) and its scale on them.
            let (mut v_w, mut v_wd, mut v_a) = (0.0, 0.0, 0.0);
            let mut kappa = nz.virtual_scale;
            let mut noisy_upstream = false;
            for i in 0..n {
                let joint = &self.robot.joints[i];
                let msg = &self.messages[k][i];
                let rt = joint.rotation(m.q[i]).inverse().into_inner();
                let w_in = rt * msg.w;
                let omega = w_in + z * m.qd[i];
                let rows = if mounted[i] { 4 } else { 1 };
                let mut hm = DMatrix::<f64>::zeros(rows, 4);
                for c in 0..4 {
                    hm[(0, c)] = enc[c];
                }
                let mut r_filter = vec![sq2; rows];
                let mut r_true = vec![sq2; rows];
                if mounted[i] {
                    let jac = self.own_jacobian(k, i, &x_s[i]);
                    for a in 0..3 {
                        for c in 0..4 {
                            hm[(1 + a, c)] = (0..3).map(|v| jac[(a, v)] * fb[(v, c)]).sum();
                        }
                    }
                    let r_f = sa2
                        + kappa
                            * (v_a
                                + x_s[i].norm_squared()
                                    * (v_wd + 4.0 * omega.norm_squared() * v_w));
                    let r_t = if noisy_upstream { 2.0 * sa2 } else { sa2 };
                    for a in 1..4 {
                        r_filter[a] = r_f;
                        r_true[a] = r_t;
                    }
                }
                let qf = if mounted[i] { &q_ekf } else { &q_kf };
                let (fs, qs, hs) = riccati::scale(&d1, &f, qf, &hm);
                let (prior, post) = riccati::steady_state(&fs, &qs, &hs, &r_filter)?;
                let (prior, post) = (riccati::unscale(&d1, &prior), riccati::unscale(&d1, &post));
                // K = P⁻Hᵀ (H P⁻ Hᵀ + R)⁻¹.
                let ph = &prior * hm.transpose();
                let mut s = &hm * &ph;
                for (r, v) in r_filter.iter().enumerate() {
                    s[(r, r)] += v;
                }
                let gain = s
                    .cholesky()
                    .ok_or_else(|| {
                        PlacementError::Riccati("innovation covariance not positive".into())
                    })?
                    .solve(&ph.transpose())
                    .transpose();
                let ikh = DMatrix::<f64>::identity(4, 4) - &gain * &hm;
                let b = 4 * i;
                psi.view_mut((b, b), (4, 4)).copy_from(&(&ikh * &f));
                let mut kr = gain.clone();
                for (c, v) in r_true.iter().enumerate() {
                    kr.column_mut(c).scale_mut(*v);
                }
                // The truth's process noise: the KF's density for every joint (module doc).
                let own = &ikh * &q_kf * ikh.transpose() + kr * gain.transpose();
                noise.view_mut((b, b), (4, 4)).copy_from(&own);
                if mounted[i] && i > 0 {
                    let reading = |d: &SMatrix<f64, 9, 1>| {
                        let msg = Message {
                            w: msg.w + d.fixed_rows::<3>(0),
                            wd: msg.wd + d.fixed_rows::<3>(3),
                            a: msg.a + d.fixed_rows::<3>(6),
                        };
                        link_at(joint, &msg, m.q[i], m.qd[i], m.qdd[i], &x_s[i]).2
                    };
                    let mut jup = DMatrix::<f64>::zeros(3, 9);
                    let eps = 1e-4;
                    for v in 0..9 {
                        let mut d = SMatrix::<f64, 9, 1>::zeros();
                        d[v] = eps;
                        jup.set_column(v, &((reading(&d) - reading(&-d)) / (2.0 * eps)));
                    }
                    let k_acc = gain.columns(1, 3);
                    coupling
                        .view_mut((b, 0), (4, ns))
                        .copy_from(&(k_acc * jup * &l));
                }
                // What link i hands on: the variances…
                let (p11, p22) = (post[(1, 1)], post[(2, 2)]);
                let v_w_next = v_w + p11;
                let v_wd_next = v_wd + p22 + w_in.norm_squared() * p11;
                let lever = if mounted[i] {
                    self.robot.next_origin(i) - x_s[i]
                } else {
                    self.robot.next_origin(i)
                };
                let spread =
                    lever.norm_squared() * (v_wd_next + 4.0 * omega.norm_squared() * v_w_next);
                if mounted[i] {
                    v_a = sa2 + spread;
                    noisy_upstream = true;
                } else {
                    v_a += spread;
                    kappa = nz.fallback_scale;
                }
                v_w = v_w_next;
                v_wd = v_wd_next;
                // …and the error: (δω, δω̇) from the upstream error and this joint's delayed
                // posterior (δq̇, δq̈); δa moved over the lever (measured: the reading's own
                // noise is white, in the next reading's noise; model-based: the upstream δa
                // rotated).
                let mut a9 = DMatrix::<f64>::zeros(9, 9);
                a9.view_mut((0, 0), (3, 3)).copy_from(&rt);
                a9.view_mut((3, 3), (3, 3)).copy_from(&rt);
                a9.view_mut((3, 0), (3, 3)).copy_from(&(-zx * rt * m.qd[i]));
                let mut b9 = DMatrix::<f64>::zeros(9, 2);
                b9.view_mut((0, 0), (3, 1)).copy_from(&z);
                b9.view_mut((3, 0), (3, 1)).copy_from(&w_in.cross(&z));
                b9.view_mut((3, 1), (3, 1)).copy_from(&z);
                let mut lev = DMatrix::<f64>::zeros(3, 6);
                lev.view_mut((0, 0), (3, 3)).copy_from(
                    &(nalgebra::Matrix3::identity() * omega.dot(&lever)
                        + omega * lever.transpose()
                        - 2.0 * lever * omega.transpose()),
                );
                lev.view_mut((0, 3), (3, 3))
                    .copy_from(&(-lever.cross_matrix()));
                let top = a9.rows(0, 6).into_owned();
                let mut da = &lev * &top;
                if !mounted[i] {
                    let mut rot = da.view((0, 6), (3, 3)).into_owned();
                    rot += rt;
                    da.view_mut((0, 6), (3, 3)).copy_from(&rot);
                }
                a9.view_mut((6, 0), (3, 9)).copy_from(&da);
                let bottom = &lev * b9.rows(0, 6);
                b9.view_mut((6, 0), (3, 2)).copy_from(&bottom);
                let mut sel = DMatrix::<f64>::zeros(2, ns);
                for c in 0..4 {
                    sel[(0, b + c)] = fb[(1, c)];
                    sel[(1, b + c)] = fb[(2, c)];
                }
                l = &a9 * &l + &b9 * sel;
            }
            // E = (I − C)⁻¹ (Ψ E⁻ + noise): Φ and the noise's covariance.
            let ic = DMatrix::<f64>::identity(ns, ns) - coupling;
            let lu = ic.lu();
            let fail = || PlacementError::Riccati("singular coupling of the chain".into());
            let phi = lu.solve(&psi).ok_or_else(fail)?;
            let an = lu.solve(&noise).ok_or_else(fail)?;
            let big_n = lu.solve(&an.transpose()).ok_or_else(fail)?.transpose();
            // Scaled, then Σ = Φ Σ Φᵀ + N by doubling.
            let mut a = DMatrix::from_fn(ns, ns, |r, c| dn[r] * phi[(r, c)] / dn[c]);
            let mut sigma = DMatrix::from_fn(ns, ns, |r, c| dn[r] * big_n[(r, c)] * dn[c]);
            let mut converged = false;
            for _ in 0..MAX_DOUBLINGS {
                let next = &sigma + &a * &sigma * a.transpose();
                let change = (&next - &sigma).amax();
                let scale = next.amax();
                sigma = (&next + next.transpose()) * 0.5;
                a = &a * &a;
                if !scale.is_finite() {
                    return Err(PlacementError::Riccati("the chain's error diverges".into()));
                }
                if change <= 1e-12 * scale {
                    converged = true;
                    break;
                }
            }
            if !converged {
                return Err(PlacementError::Riccati(format!(
                    "the chain's error covariance: no convergence in {MAX_DOUBLINGS} doublings"
                )));
            }
            for i in 0..n {
                let j = 4 * i + 2;
                acc[i] += sigma[(j, j)] / (dn[j] * dn[j]);
            }
        }
        let count = self.motions.len() as f64;
        Ok(acc.into_iter().map(|v| (v / count).sqrt()).collect())
    }
}
