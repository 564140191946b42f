//! The plant's step as it stood before the speed work of issue 6 ("demo ≥ 50× real time"):
//! the same model written the straightforward way (one C-library `tanh` per joint, the
//! temperature's `sin` and the full voltage formula per internal step, the noise drawn
//! between the filter updates, the sensors' gravity from the base poses, the random streams
//! cloned into the divergence snapshot). [`Plant::step`] must
//! agree with it to rounding (`tests/optimised_step.rs`); the plant bench times both. Compiled
//! with the cargo feature `reference` only (the tests and the bench enable it; the FMU does
//! not carry it). For any n it works in the plant's preallocated buffers, as the optimised
//! step does (neither allocates: the bench compares the steps' arithmetic).

use nalgebra::Vector3;
use rand::Rng;
use rand_distr::StandardNormal;

use super::{Derivative, Params, Plant, PlantState};
use crate::PlantError;
use crate::config::{Integrator, REFERENCE_TEMPERATURE, STANDARD_GRAVITY};

impl Plant {
    /// The reference implementation of [`Plant::step`]: same equations, integrator, internal
    /// step and random draws, written the straightforward way. Kept as the test oracle of the
    /// optimised step and as the benchmark's baseline; a simulation may mix the two freely
    /// (they share the state). It runs on the same bound-chain ABA (full variant), so the
    /// kinematics gains are in both and the bench's ratio shows the plant-side ones only.
    ///
    /// # Errors
    /// As [`Plant::step`].
    pub fn step_reference(&mut self, h: f64) -> Result<(), PlantError> {
        let n = self.whole_substeps(h)?;
        // The snapshot of the optimised step, and the random streams cloned.
        self.save_snapshot();
        let streams = (
            self.sensors.rng_encoder.clone(),
            self.sensors.rng_torque.clone(),
            self.sensors.rng_accel.clone(),
            self.sensors.rng_gyro.clone(),
            self.sensors.rng_gyro_walk.clone(),
        );
        if self.dirty {
            self.refresh_derivative_reference();
        }
        for _ in 0..n {
            match self.config.integrator {
                Integrator::SymplecticEuler => {
                    self.step_symplectic(super::Dynamic(self.n()), self.rates.params.h);
                    self.refresh_derivative_reference();
                }
                Integrator::VelocityVerlet => self.step_verlet_reference(),
                Integrator::Rk4 => {
                    self.step_rk4_reference();
                    self.refresh_derivative_reference();
                }
            }
            self.steps += 1;
            self.update_sensor_filters_reference();
        }
        if !self.state.is_finite() {
            let time = self.time();
            self.restore_snapshot();
            (
                self.sensors.rng_encoder,
                self.sensors.rng_torque,
                self.sensors.rng_accel,
                self.sensors.rng_gyro,
                self.sensors.rng_gyro_walk,
            ) = streams;
            return Err(PlantError::Diverged {
                time,
                restored: self.time(),
            });
        }
        self.sample_outputs();
        Ok(())
    }

    /// The number of internal steps in the communication step `h`: the reference step takes
    /// whole internal steps from a tick of the internal grid only (the pieces of
    /// [`Plant::step`] between ticks are not part of the code it reproduces).
    ///
    /// # Errors
    /// [`PlantError::InvalidStep`] if `h` is not finite and > 0, spans more than 1e8 internal
    /// steps, is not a whole multiple of the internal step (`|n h_i − h| ≤ 1e-6 h_i`), or the
    /// plant is between ticks (the state is untouched).
    fn whole_substeps(&self, h: f64) -> Result<u64, PlantError> {
        let hi = self.rates.params.h;
        let refuse = |reason| {
            Err(PlantError::InvalidStep {
                h,
                internal_step: hi,
                reason,
            })
        };
        if !(h.is_finite() && h > 0.0) {
            return refuse("must be finite and > 0");
        }
        let n = (h / hi).round();
        if n > super::MAX_STEPS_PER_CALL {
            return refuse("is longer than 1e8 internal steps: split it into shorter steps");
        }
        if n < 1.0 || (n * hi - h).abs() > 1e-6 * hi {
            return refuse("must be a whole multiple of the internal step (reference step)");
        }
        if self.partial != 0.0 {
            return refuse("starts between internal steps (reference step: whole steps only)");
        }
        Ok(n as u64)
    }

    /// Rates at `s` into `out`; leaves the workspace holding the link motion of `(q, q̇, q̈)`.
    fn derivative_reference(&mut self, s: &PlantState, out: &mut Derivative) {
        let r = &mut self.rates;
        let p = &r.params;
        let t = &r.targets;
        let [q, qd, th, thd] = s.slices();
        let [_, _, tau_j, tau_m] = out.slices_mut();
        let tau = r.scratch.tau.as_mut_slice();
        for i in 0..q.len() {
            // τ_J = K (θ − q) + D (θ̇ − q̇)
            tau_j[i] = p.k[i] * (th[i] - q[i]) + p.d[i] * (thd[i] - qd[i]);
            tau_m[i] = if p.controller {
                p.kp[i] * (t.theta_d[i] - th[i])
                    + p.kd[i] * (t.theta_dot_d[i] - thd[i])
                    + t.tau_ff[i]
            } else {
                0.0
            };
            tau[i] = tau_j[i] + r.inputs.tau_ext[i];
        }
        // Link side: M(q) q̈ + C q̇ + g = τ_J + τ_ext (ABA).
        let qdd = r.dynamics.aba(&s.q, &s.qd, &r.scratch.tau, false);
        out.qdd.copy_from_slice(qdd);
        // Motor side: B θ̈ = τ_m − τ_J − τ_f(θ̇).
        let [_, theta_ddot, tau_j, tau_m] = out.slices_mut();
        for i in 0..q.len() {
            theta_ddot[i] = (tau_m[i] - tau_j[i] - friction_reference(&r.params, i, thd[i]))
                * r.params.b_inv[i];
        }
    }

    fn refresh_derivative_reference(&mut self) {
        let (state, mut deriv) = (
            std::mem::replace(&mut self.state, PlantState::zeros(0)),
            std::mem::replace(&mut self.deriv, Derivative::zeros(0)),
        );
        self.derivative_reference(&state, &mut deriv);
        (self.state, self.deriv) = (state, deriv);
        self.dirty = false;
    }

    /// Velocity Verlet with a velocity predictor (see [`Plant::step_verlet`]).
    fn step_verlet_reference(&mut self) {
        let h = self.rates.params.h;
        let (s0, a0) = (&self.state, &self.deriv);
        let mut predicted = std::mem::replace(&mut self.work.s2, PlantState::zeros(0));
        let mut a1 = std::mem::replace(&mut self.work.k2, Derivative::zeros(0));
        for i in 0..s0.q.len() {
            predicted.q[i] = s0.q[i] + s0.qd[i] * h + a0.qdd[i] * (0.5 * h * h);
            predicted.qd[i] = s0.qd[i] + a0.qdd[i] * h;
            predicted.theta[i] =
                s0.theta[i] + s0.theta_dot[i] * h + a0.theta_ddot[i] * (0.5 * h * h);
            predicted.theta_dot[i] = s0.theta_dot[i] + a0.theta_ddot[i] * h;
        }
        self.derivative_reference(&predicted, &mut a1);
        let (s, a0) = (&mut self.state, &self.deriv);
        for i in 0..s.q.len() {
            s.qd[i] += (a0.qdd[i] + a1.qdd[i]) * (0.5 * h);
            s.theta_dot[i] += (a0.theta_ddot[i] + a1.theta_ddot[i]) * (0.5 * h);
            s.q[i] = predicted.q[i];
            s.theta[i] = predicted.theta[i];
        }
        self.work.k2 = std::mem::replace(&mut self.deriv, a1);
        self.work.s2 = predicted;
        self.dirty = false;
    }

    /// Classical RK4; stage 1 is `self.deriv`.
    fn step_rk4_reference(&mut self) {
        let h = self.rates.params.h;
        let take_state = |s: &mut PlantState| std::mem::replace(s, PlantState::zeros(0));
        let take_deriv = |d: &mut Derivative| std::mem::replace(d, Derivative::zeros(0));
        let (mut s2, mut s3, mut s4) = (
            take_state(&mut self.work.s2),
            take_state(&mut self.work.s3),
            take_state(&mut self.work.s4),
        );
        let (mut k2, mut k3, mut k4) = (
            take_deriv(&mut self.work.k2),
            take_deriv(&mut self.work.k3),
            take_deriv(&mut self.work.k4),
        );
        let at = |s0: &PlantState, d: &Derivative, v: &PlantState, c: f64, out: &mut PlantState| {
            for i in 0..s0.q.len() {
                out.q[i] = s0.q[i] + v.qd[i] * c;
                out.qd[i] = s0.qd[i] + d.qdd[i] * c;
                out.theta[i] = s0.theta[i] + v.theta_dot[i] * c;
                out.theta_dot[i] = s0.theta_dot[i] + d.theta_ddot[i] * c;
            }
        };
        at(&self.state, &self.deriv, &self.state, 0.5 * h, &mut s2);
        self.derivative_reference(&s2, &mut k2);
        at(&self.state, &k2, &s2, 0.5 * h, &mut s3);
        self.derivative_reference(&s3, &mut k3);
        at(&self.state, &k3, &s3, h, &mut s4);
        self.derivative_reference(&s4, &mut k4);
        let w = h / 6.0;
        let (s0, k1) = (&mut self.state, &self.deriv);
        for i in 0..s0.q.len() {
            let (q, qd, th, thd) = (s0.q[i], s0.qd[i], s0.theta[i], s0.theta_dot[i]);
            s0.q[i] = q + (qd + 2.0 * s2.qd[i] + 2.0 * s3.qd[i] + s4.qd[i]) * w;
            s0.qd[i] = qd + (k1.qdd[i] + 2.0 * k2.qdd[i] + 2.0 * k3.qdd[i] + k4.qdd[i]) * w;
            s0.theta[i] =
                th + (thd + 2.0 * s2.theta_dot[i] + 2.0 * s3.theta_dot[i] + s4.theta_dot[i]) * w;
            s0.theta_dot[i] = thd
                + (k1.theta_ddot[i]
                    + 2.0 * k2.theta_ddot[i]
                    + 2.0 * k3.theta_ddot[i]
                    + k4.theta_ddot[i])
                    * w;
        }
        (self.work.s2, self.work.s3, self.work.s4) = (s2, s3, s4);
        (self.work.k2, self.work.k3, self.work.k4) = (k2, k3, k4);
    }

    /// Accelerometer voltage of sensor `i`, axis `ax` before the low-pass, for specific force
    /// `f` \[m/s²\] at temperature `temp` with white-noise sample `noise` \[g\]:
    /// `V = V_0 + S (1 + TC_S ΔT) a + S (b + δ ΔT) + S n`, `ΔT = T − 25 °C`.
    fn voltage_reference(&self, i: usize, ax: usize, f: f64, temp: f64, noise: f64) -> f64 {
        let a = &self.config.accelerometer;
        let p = &self.rates.params;
        let dt = temp - REFERENCE_TEMPERATURE;
        let (tc, drift) = if a.temperature_effects {
            (a.sensitivity_tempco, p.drift_g[i][ax])
        } else {
            (0.0, 0.0)
        };
        a.zero_g_voltage
            + a.sensitivity * (1.0 + tc * dt) * (f / STANDARD_GRAVITY)
            + a.sensitivity * (p.bias_g[i][ax] + drift * dt + noise)
    }

    /// Specific force at true sensor `i` from the workspace (paper eq. 3:
    /// `^i a_i + ω̇_i × ^iX_S + ω_i × (ω_i × ^iX_S) − ^iR_0 g`, then `^S R_i`).
    fn specific_force_reference(&self, i: usize) -> Vector3<f64> {
        let link = self.rates.dynamics.workspace().link(i);
        let x = &self.rates.params.sensor_x[i];
        let a = link.accel + link.omega_dot.cross(x) + link.omega.cross(&link.omega.cross(x))
            - link
                .rotation_to_base
                .inverse_transform_vector(&self.chain().gravity);
        self.rates.params.sensor_r[i].inverse_transform_vector(&a)
    }

    /// One internal step of every sensor filter, from the workspace of the new state.
    fn update_sensor_filters_reference(&mut self) {
        let temp = self.temperature_at(self.time());
        let filter_enc = self.config.encoder.filter;
        let filter_acc = self.config.accelerometer.filter;
        let p = &self.rates.params;
        if filter_enc {
            for j in 0..self.state.theta.len() {
                p.encoder_lpf
                    .step(&mut self.sensors.encoder[j], self.state.theta[j]);
            }
        } else {
            self.sensors.encoder.copy_from(&self.state.theta);
        }
        let t = self.time();
        for i in 0..self.sensors.accel_true.len() {
            let f = self.specific_force_reference(i);
            self.sensors.accel_true[i] = f;
            let fault = self.rates.params.faults[i];
            for ax in 0..3 {
                let sigma = self.rates.params.accel_sigma[ax];
                let n = if sigma > 0.0 {
                    sigma
                        * self.sensors.rng_accel.sample::<f64, _>(StandardNormal)
                        * fault.noise_factor(false, t)
                } else {
                    0.0
                };
                let v = self.voltage_reference(i, ax, f[ax], temp, n);
                let out = if filter_acc {
                    self.rates
                        .params
                        .accel_lpf
                        .step(&mut self.sensors.accel_state[i][ax], v)
                } else {
                    v
                };
                if !fault.holds(false, t) {
                    self.sensors.accel_voltage[i][ax] = out;
                }
            }
        }
        // The gyros are new since the code this step reproduces: the optimised step's.
        if self.rates.params.gyro {
            self.update_gyros(super::Dynamic(self.n()), temp, t);
        }
    }
}

/// `τ_f(θ̇_i) = F_v θ̇_i + F_c tanh(θ̇_i / v_s)` of joint `i` (zero when friction is disabled:
/// F_v = F_c = 0).
pub(super) fn friction_reference(p: &Params, i: usize, v: f64) -> f64 {
    p.fv[i] * v + p.fc[i] * (v / p.vs).tanh()
}
