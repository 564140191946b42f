//! The plant's step as it stood before the speed work of issue 6 ("demo ≥ 50× real time"):
//! the same model written the straightforward way (one C-library `tanh` per joint, the
//! temperature's `sin` and the full voltage formula per internal step, the noise drawn
//! between the filter updates, the sensors' gravity from the base poses, the random streams
//! cloned into the divergence snapshot). [`Plant::step`] must
//! agree with it to rounding (`tests/optimised_step.rs`); the plant bench times both. Compiled
//! with the cargo feature `reference` only (the tests and the bench enable it; the FMU does
//! not carry it).

use nalgebra::Vector3;
use rand::Rng;
use rand_distr::StandardNormal;

use super::{Derivative, Params, Plant, PlantState, Vector7};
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
        let n = self.checked_substeps(h)?;
        let saved = (self.state, self.deriv, self.steps, self.sensors.clone());
        if self.dirty {
            self.refresh_derivative_reference();
        }
        for _ in 0..n {
            match self.config.integrator {
                Integrator::SymplecticEuler => {
                    self.step_symplectic();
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
        let s = &self.state;
        let finite = |v: &Vector7| v.iter().all(|x| x.is_finite());
        if !(finite(&s.q) && finite(&s.qd) && finite(&s.theta) && finite(&s.theta_dot)) {
            let time = self.time();
            (self.state, self.deriv, self.steps, self.sensors) = saved;
            return Err(PlantError::Diverged {
                time,
                restored: self.time(),
            });
        }
        self.sample_outputs();
        Ok(())
    }

    /// Rates at `s`; leaves the workspace holding the link motion of `(q, q̇, q̈)`.
    fn derivative_reference(&mut self, s: &PlantState) -> Derivative {
        let p = &self.params;
        // τ_J = K (θ − q) + D (θ̇ − q̇)
        let tau_j = p.k.component_mul(&(s.theta - s.q)) + p.d.component_mul(&(s.theta_dot - s.qd));
        let tau_m = if p.controller {
            let t = &self.targets;
            p.kp.component_mul(&(t.theta_d - s.theta))
                + p.kd.component_mul(&(t.theta_dot_d - s.theta_dot))
                + t.tau_ff
        } else {
            Vector7::zeros()
        };
        // Link side: M(q) q̈ + C q̇ + g = τ_J + τ_ext (ABA).
        let qdd = self
            .dynamics
            .aba(&s.q, &s.qd, &(tau_j + self.inputs.tau_ext), false);
        // Motor side: B θ̈ = τ_m − τ_J − τ_f(θ̇).
        let theta_ddot =
            (tau_m - tau_j - friction_reference(p, &s.theta_dot)).component_mul(&p.b_inv);
        Derivative {
            qdd,
            theta_ddot,
            tau_j,
            tau_m,
        }
    }

    fn refresh_derivative_reference(&mut self) {
        let s = self.state;
        self.deriv = self.derivative_reference(&s);
        self.dirty = false;
    }

    /// Velocity Verlet with a velocity predictor (see [`Plant::step_verlet`]).
    fn step_verlet_reference(&mut self) {
        let h = self.params.h;
        let s0 = self.state;
        let a0 = self.deriv;
        let predicted = PlantState {
            q: s0.q + s0.qd * h + a0.qdd * (0.5 * h * h),
            qd: s0.qd + a0.qdd * h,
            theta: s0.theta + s0.theta_dot * h + a0.theta_ddot * (0.5 * h * h),
            theta_dot: s0.theta_dot + a0.theta_ddot * h,
        };
        let a1 = self.derivative_reference(&predicted);
        self.state = PlantState {
            qd: s0.qd + (a0.qdd + a1.qdd) * (0.5 * h),
            theta_dot: s0.theta_dot + (a0.theta_ddot + a1.theta_ddot) * (0.5 * h),
            ..predicted
        };
        self.deriv = a1;
        self.dirty = false;
    }

    /// Classical RK4; stage 1 is `self.deriv`.
    fn step_rk4_reference(&mut self) {
        let h = self.params.h;
        let s0 = self.state;
        let k1 = self.deriv;
        let at = |d: &Derivative, v: &PlantState, c: f64| PlantState {
            q: s0.q + v.qd * c,
            qd: s0.qd + d.qdd * c,
            theta: s0.theta + v.theta_dot * c,
            theta_dot: s0.theta_dot + d.theta_ddot * c,
        };
        let s2 = at(&k1, &s0, 0.5 * h);
        let k2 = self.derivative_reference(&s2);
        let s3 = at(&k2, &s2, 0.5 * h);
        let k3 = self.derivative_reference(&s3);
        let s4 = at(&k3, &s3, h);
        let k4 = self.derivative_reference(&s4);
        let w = h / 6.0;
        self.state = PlantState {
            q: s0.q + (s0.qd + 2.0 * s2.qd + 2.0 * s3.qd + s4.qd) * w,
            qd: s0.qd + (k1.qdd + 2.0 * k2.qdd + 2.0 * k3.qdd + k4.qdd) * w,
            theta: s0.theta
                + (s0.theta_dot + 2.0 * s2.theta_dot + 2.0 * s3.theta_dot + s4.theta_dot) * w,
            theta_dot: s0.theta_dot
                + (k1.theta_ddot + 2.0 * k2.theta_ddot + 2.0 * k3.theta_ddot + k4.theta_ddot) * w,
        };
    }

    /// Accelerometer voltage of sensor `i`, axis `ax` before the low-pass, for specific force
    /// `f` \[m/s²\] at temperature `temp` with white-noise sample `noise` \[g\]:
    /// `V = V_0 + S (1 + TC_S ΔT) a + S (b + δ ΔT) + S n`, `ΔT = T − 25 °C`.
    fn voltage_reference(&self, i: usize, ax: usize, f: f64, temp: f64, noise: f64) -> f64 {
        let a = &self.config.accelerometer;
        let p = &self.params;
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
        let link = self.dynamics.workspace().link(i);
        let x = &self.params.sensor_x[i];
        let a = link.accel + link.omega_dot.cross(x) + link.omega.cross(&link.omega.cross(x))
            - link
                .rotation_to_base
                .inverse_transform_vector(&self.chain().gravity);
        self.params.sensor_r[i].inverse_transform_vector(&a)
    }

    /// One internal step of every sensor filter, from the workspace of the new state.
    fn update_sensor_filters_reference(&mut self) {
        let temp = self.temperature_at(self.time());
        let filter_enc = self.config.encoder.filter;
        let filter_acc = self.config.accelerometer.filter;
        let p = &self.params;
        if filter_enc {
            for j in 0..super::N {
                p.encoder_lpf
                    .step(&mut self.sensors.encoder[j], self.state.theta[j]);
            }
        } else {
            self.sensors.encoder = self.state.theta;
        }
        for i in 0..super::N {
            let f = self.specific_force_reference(i);
            self.sensors.accel_true[i] = f;
            for ax in 0..3 {
                let sigma = self.params.accel_sigma[ax];
                let n = if sigma > 0.0 {
                    sigma * self.sensors.rng_accel.sample::<f64, _>(StandardNormal)
                } else {
                    0.0
                };
                let v = self.voltage_reference(i, ax, f[ax], temp, n);
                self.sensors.accel_voltage[i][ax] = if filter_acc {
                    self.params
                        .accel_lpf
                        .step(&mut self.sensors.accel_state[i][ax], v)
                } else {
                    v
                };
            }
        }
    }
}

/// `τ_f(θ̇) = F_v θ̇ + F_c tanh(θ̇ / v_s)` (zero when friction is disabled: F_v = F_c = 0).
pub(super) fn friction_reference(p: &Params, v: &Vector7) -> Vector7 {
    Vector7::from_fn(|i, _| p.fv[i] * v[i] + p.fc[i] * (v[i] / p.vs).tanh())
}
