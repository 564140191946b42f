//! Communication steps that are not whole multiples of the internal step (issue "Runs where
//! users run it", item 1): a master's rounding remainder (OMSimulator's last step to the stop
//! time is ~1.1e-13 s), arbitrary steps (0.37 ms, 1.7 ms), a stop time that is no multiple of
//! the step. `Plant::step` takes whole internal steps on the grid `t_0 + k h` and shorter
//! pieces between its ticks; the sensors sample on the ticks.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-joint indexing

mod common;

use common::{inputs, multisine};
use plant::{Damping, GRID_SNAP, Integrator, JointVector, Plant, PlantConfig, PlantInputs};

const H: f64 = 1e-4; // the default internal step

/// Constant inputs that move the arm: the controller holds home, an external torque on every
/// joint pushes it away (a step response: the elastic modes ring, the arm settles).
fn pushed(p: &Plant) -> PlantInputs {
    let mut u = PlantInputs::at_rest(&p.outputs().q);
    for i in 0..p.n() {
        u.tau_ext[i] = [12.0, -20.0, 8.0, 10.0, -4.0, 3.0, -2.0][i % 7];
    }
    u
}

/// The plant stepped by `steps` (in order) under constant inputs; the states at the ends of
/// the steps, with their times.
fn run_constant(cfg: &PlantConfig, steps: &[f64]) -> Vec<(f64, JointVector)> {
    let mut p = Plant::new(cfg.clone()).unwrap();
    p.set_inputs(&pushed(&p)).unwrap();
    steps
        .iter()
        .map(|&h| {
            p.step(h).unwrap();
            (p.time(), p.state().q.clone())
        })
        .collect()
}

/// `n` steps of `h`.
fn steps_of(h: f64, n: usize) -> Vec<f64> {
    vec![h; n]
}

/// Linear interpolation of the run `fine` (steps of `dt` from 0) at `t`.
fn at(fine: &[(f64, JointVector)], dt: f64, t: f64) -> JointVector {
    let x = t / dt;
    let k = (x.floor() as usize).clamp(1, fine.len() - 1);
    let s = x - k as f64;
    let (a, b) = (&fine[k - 1].1, &fine[k].1);
    a * (1.0 - s) + b * s
}

/// Max over the run's ends of |q − q_ref(t)|, `q_ref` the RK4 run at 10 µs.
fn max_error(run: &[(f64, JointVector)], fine: &[(f64, JointVector)], dt: f64) -> f64 {
    run.iter()
        .map(|(t, q)| (q - at(fine, dt, *t)).amax())
        .fold(0.0, f64::max)
}

/// With inputs held constant (so that the master's step changes nothing but the time grid),
/// the link positions after steps of 0.37 ms, 1.7 ms and random lengths are as accurate as
/// those after 1 ms steps, against RK4 at 10 µs (interpolated linearly: its own error at 10 µs
/// is ~1e-13 rad, the interpolation's ≤ |q̈| dt²/8 ≈ 1e-9 rad at the ~100 rad/s² of the
/// ringing): within 1.5× the 1 ms steps' own error (velocity Verlet, 2nd order; the pieces
/// are shorter steps of the same scheme, so nothing should be worse than on the grid).
#[test]
fn any_step_is_as_accurate_as_whole_steps() {
    let cfg = PlantConfig::default().ideal_sensors();
    let dt_fine = 1e-5;
    let fine_cfg = PlantConfig {
        integrator: Integrator::Rk4,
        internal_step: dt_fine,
        ..cfg.clone()
    };
    let span = 0.3;
    let fine = std::iter::once((0.0, Plant::new(fine_cfg.clone()).unwrap().state().q.clone()))
        .chain(run_constant(&fine_cfg, &steps_of(dt_fine, 30_000)))
        .collect::<Vec<_>>();
    let whole = run_constant(&cfg, &steps_of(1e-3, 300));
    let reference = max_error(&whole, &fine, dt_fine);
    // Random lengths from 1e-13 s to 2.5 ms (a fixed LCG: reproducible).
    let mut seed = 0x2545_f491_u64;
    let mut random = vec![];
    let mut t = 0.0;
    while t < span {
        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
        let h = if u < 0.1 { 1e-13 } else { 2.5e-3 * u };
        random.push(h);
        t += h;
    }
    let moved = (&whole.last().unwrap().1 - &fine[0].1).amax();
    assert!(moved > 1e-3, "the arm moved: {moved}");
    for (label, steps) in [
        ("0.37 ms", steps_of(0.37e-3, (span / 0.37e-3) as usize)),
        ("1.7 ms", steps_of(1.7e-3, (span / 1.7e-3) as usize)),
        ("random", random),
    ] {
        let run = run_constant(&cfg, &steps);
        let e = max_error(&run, &fine, dt_fine);
        println!("{label}: max |q − q_RK4| = {e:.3e} rad (1 ms steps: {reference:.3e} rad)");
        assert!(
            e <= 1.5 * reference + 1e-9,
            "{label}: {e:e} vs {reference:e}"
        );
    }
}

/// Along the multi-sine, with the inputs held over each communication step as any master
/// holds them: the link positions at the common times of the 0.1 ms-stepped run differ from it
/// by what the hold costs, which grows with the hold (on average the controller sees its
/// reference H/2 late): 0.37 ms steps no more than 1 ms steps; 1.7 ms steps within
/// 1.7 × 1.5 of them.
#[test]
fn the_trajectory_is_followed_as_with_whole_steps() {
    let cfg = PlantConfig::default().ideal_sensors();
    let traj = multisine();
    let run = |h: f64, n: usize| {
        let mut p = Plant::new(cfg.clone()).unwrap();
        let mut out = vec![];
        for _ in 0..n {
            let r = traj.reference(p.time()).unwrap();
            p.set_inputs(&inputs(&r)).unwrap();
            p.step(h).unwrap();
            out.push((p.time(), p.state().q.clone()));
        }
        out
    };
    let span = 1.0;
    let fine = run(H, 10_000);
    // |q − q_fine| at the run's ends that are ticks of the fine run.
    let deviation = |r: &[(f64, JointVector)]| {
        let mut worst = 0.0_f64;
        let mut common = 0;
        for (t, q) in r {
            let j = (t / H).round();
            if (j * H - t).abs() < 1e-12 && j >= 1.0 && (j as usize) <= fine.len() {
                let (tf, qf) = &fine[j as usize - 1];
                assert!((tf - t).abs() < 1e-12);
                worst = worst.max((q - qf).amax());
                common += 1;
            }
        }
        assert!(common >= 50, "{common} common times");
        worst
    };
    let d1 = deviation(&run(1e-3, 1000));
    let d037 = deviation(&run(0.37e-3, (span / 0.37e-3) as usize));
    let d17 = deviation(&run(1.7e-3, (span / 1.7e-3) as usize));
    println!(
        "deviation from the 0.1 ms run: 0.37 ms {d037:.3e}, 1 ms {d1:.3e}, 1.7 ms {d17:.3e} rad"
    );
    assert!(d037 <= d1, "{d037:e} vs {d1:e}");
    assert!(d17 <= 1.7 * 1.5 * d1, "{d17:e} vs {d1:e}");
}

/// OMSimulator's way to a stop time: 1 ms steps summed into a running time, then the rounding
/// remainder (~1e-13 s) to reach the stop time exactly. Every step is taken; the plant's time
/// ends at the stop time; the state is that of the plain 1 ms run to rounding.
#[test]
fn a_rounding_remainder_is_taken() {
    let cfg = PlantConfig::default();
    let mut p = Plant::new(cfg.clone()).unwrap();
    let mut q = Plant::new(cfg).unwrap();
    let u = pushed(&p);
    p.set_inputs(&u).unwrap();
    q.set_inputs(&u).unwrap();
    let stop = 0.5;
    let mut t: f64 = 0.0;
    while stop - t > 1e-3 * 0.5 {
        p.step(1e-3).unwrap();
        q.step(1e-3).unwrap();
        t += 1e-3;
    }
    let remainder = stop - t;
    assert!(remainder != 0.0 && remainder.abs() < 1e-12, "{remainder:e}");
    // The master's sum ran ahead or behind; the remainder is taken (or, if it lands within
    // GRID_SNAP of a tick, absorbed into it).
    if remainder > 0.0 {
        p.step(remainder).unwrap();
    }
    assert!((p.time() - stop).abs() < 1e-12, "{}", p.time());
    assert!((&p.state().q - &q.state().q).amax() < 1e-12);
    assert_eq!(p.outputs().acc, q.outputs().acc, "no tick in between");
    // Tiny steps: 1.1e-13 s is integrated (the time moves by it), half of GRID_SNAP h is
    // absorbed (the clock stays on the tick), and the plant carries on.
    let t0 = q.time();
    q.step(1.1e-13).unwrap();
    assert!(
        (q.time() - t0 - 1.1e-13).abs() < 4e-16,
        "{:e}",
        q.time() - t0
    );
    let t1 = q.time();
    let mut r = q.clone();
    q.step(1e-4 - 1.1e-13).unwrap(); // back onto the grid
    assert!((q.time() - t0 - 1e-4).abs() < 4e-16);
    let before = r.state().clone();
    r.step(1e-13).unwrap();
    assert!(
        (r.time() - t1 - 1e-13).abs() < 4e-16,
        "between ticks: taken"
    );
    assert!((&r.state().q - &before.q).amax() < 1e-12);
    let mut s = q.clone();
    let on_tick = s.state().clone();
    s.step(0.5 * GRID_SNAP * H).unwrap();
    assert_eq!(s.time(), q.time(), "absorbed at a tick");
    assert_eq!(*s.state(), on_tick);
    for _ in 0..1000 {
        s.step(1e-13).unwrap();
    }
    s.step(1e-3).unwrap();
    assert!(s.outputs().q.iter().all(|x| x.is_finite()));
}

/// A stop time that is no multiple of the step: 1 ms steps to 0.1234567 s, then the shorter
/// last step; the time ends there and the state equals the 0.1 ms-stepped run's there to the
/// integrator's accuracy (both within 1e-9 rad of each other at that time, measured ~1e-11).
#[test]
fn a_stop_time_that_is_no_multiple_of_the_step() {
    let cfg = PlantConfig::default();
    let stop = 0.123_456_7;
    let mut steps = steps_of(1e-3, 123);
    steps.push(stop - 123.0 * 1e-3);
    let a = run_constant(&cfg, &steps);
    let (t, q) = a.last().unwrap();
    assert!((t - stop).abs() < 1e-15, "{t}");
    // The 0.1 ms run to the tick before and a 0.0567 ms piece.
    let mut fine = steps_of(1e-4, 1234);
    fine.push(stop - 1234.0 * 1e-4);
    let b = run_constant(&cfg, &fine);
    let (tb, qb) = b.last().unwrap();
    assert!((tb - stop).abs() < 1e-15);
    let d = (q - qb).amax();
    assert!(d < 1e-9, "{d:e}");
}

/// At rest in equilibrium the plant stays at rest whatever the steps; without controller,
/// friction and damping the energy is conserved with steps of 0.37 ms as with 5 ms steps
/// (max |E − E₀| within 1.5× and 1e-4 of the peak kinetic energy, the bound of
/// `tests/dynamics.rs`).
#[test]
fn at_rest_and_energy_with_any_step() {
    let mut p = Plant::new(PlantConfig::default()).unwrap();
    let q0 = p.outputs().q.clone();
    p.set_inputs(&PlantInputs::at_rest(&q0)).unwrap();
    let mut t = 0.0;
    for k in 0..3000 {
        let h = [0.37e-3, 1.7e-3, 1e-13, 0.05e-3][k % 4];
        p.step(h).unwrap();
        t += h;
    }
    let o = p.outputs();
    assert!((&o.q - &q0).amax() < 1e-9, "{}", (&o.q - &q0).amax());
    assert!(o.qd.amax() < 1e-8 && o.qdd.amax() < 1e-6);
    assert!((o.time - t).abs() < 1e-12, "{} vs {t}", o.time);

    let mut cfg = PlantConfig::default().ideal_sensors();
    cfg.controller.enabled = false;
    cfg.friction.enabled = false;
    cfg.joint.damping = Damping::Explicit { d: vec![0.0; 7] };
    let energy = |h: f64, n: usize| {
        let mut p = Plant::new(cfg.clone()).unwrap();
        let e0 = p.energy().total();
        let (mut dev, mut kinetic) = (0.0_f64, 0.0_f64);
        for _ in 0..n {
            p.step(h).unwrap();
            let e = p.energy();
            dev = dev.max((e.total() - e0).abs());
            kinetic = kinetic.max(e.link_kinetic + e.motor_kinetic);
        }
        (dev, kinetic)
    };
    let (whole, kinetic) = energy(5e-3, 400);
    let (any, _) = energy(0.37e-3, 5405);
    println!("max |E − E0| over 2 s: 5 ms steps {whole:.3e} J, 0.37 ms steps {any:.3e} J");
    assert!(kinetic > 10.0);
    assert!(
        any <= 1.5 * whole + 1e-9 && any < 1e-4 * kinetic,
        "{any:e} vs {whole:e}"
    );
}

/// The sensors sample on the ticks of the internal grid, whatever the master's steps: the
/// accelerometers (filter and noise at the internal rate) read the same after one 0.4 ms step
/// as after 0.35 ms + 0.05 ms; between ticks they hold the last tick's samples (at 0.35 ms:
/// those of 0.3 ms), while the truth outputs are those of the step's end. Every sensor effect
/// on except the encoder's and torque sensor's read noise (drawn at every communication point,
/// so a run with more points draws more).
#[test]
fn sensors_sample_on_the_internal_grid() {
    let mut cfg = PlantConfig::default();
    cfg.encoder.noise = false;
    cfg.torque_sensor.noise = false;
    let mut a = Plant::new(cfg.clone()).unwrap();
    let u = pushed(&a);
    a.set_inputs(&u).unwrap();
    let mut b = a.clone();
    let mut c = a.clone();
    a.step(0.35e-3).unwrap();
    b.step(0.3e-3).unwrap();
    c.step(0.4e-3).unwrap();
    let (oa, ob) = (a.outputs().clone(), b.outputs().clone());
    for i in 0..7 {
        assert!(
            (oa.acc[i] - ob.acc[i]).amax() < 1e-12,
            "held sample, link {i}"
        );
    }
    assert!((&oa.theta_meas - &ob.theta_meas).amax() < 1e-12);
    assert!((oa.time - 0.35e-3).abs() < 1e-18);
    assert!((&oa.q - &ob.q).amax() > 1e-12, "the truth moved on");
    assert!((oa.acc_true[1] - ob.acc_true[1]).amax() > 1e-9);
    a.set_inputs(&u).unwrap();
    a.step(0.05e-3).unwrap();
    let (oa, oc) = (a.outputs(), c.outputs());
    assert!((oa.time - oc.time).abs() < 1e-18);
    // The samples of the tick at 0.4 ms: the same noise draws and filter states; the states
    // there differ by the integration (two 0.05 ms pieces against one 0.1 ms step, through the
    // steep smooth Coulomb friction near rest: ~1e-5 m/s² here), far below the accelerometer
    // noise (σ ≈ 0.2 m/s² per internal sample before the low-pass): a shifted noise stream
    // would differ by ~0.1 m/s².
    for i in 0..7 {
        let d = (oa.acc[i] - oc.acc[i]).amax();
        assert!(d < 1e-3, "link {i}: {d:e}");
    }
    // Two 0.05 ms pieces against one 0.1 ms step: velocity Verlet's local error h³ q⃛ / 12
    // with the q⃛ ~ 1e6 rad/s³ of the wrist's 300 Hz mode ringing right after the torque step
    // (measured 3.4e-8 rad).
    let dq = (&oa.q - &oc.q).amax();
    assert!(dq < 2e-7, "{dq:e}");
    // A filtered sample moves only at a tick: 0.4 ms + 1.1e-13 s shows the 0.4 ms samples.
    let before = c.outputs().acc.clone();
    c.step(1.1e-13).unwrap();
    assert_eq!(c.outputs().acc, before);
}

/// The pieces work with every integrator and a non-default internal step, from a start time
/// that is no multiple of it; a step after a refused one continues from the same state.
#[test]
fn every_integrator_and_internal_step() {
    for integrator in [
        Integrator::VelocityVerlet,
        Integrator::SymplecticEuler,
        Integrator::Rk4,
    ] {
        for hi in [1e-4, 3e-5] {
            let cfg = PlantConfig {
                integrator,
                internal_step: hi,
                start_time: 0.123_456,
                ..PlantConfig::default()
            };
            let steps: Vec<f64> = (0..400)
                .map(|k| [0.37e-3, 1.7e-3, 1e-13, 1e-3][k % 4])
                .collect();
            let odd = run_constant(&cfg, &steps);
            let (t, q) = odd.last().unwrap();
            let total: f64 = steps.iter().sum();
            assert!((t - 0.123_456 - total).abs() < 1e-12, "{integrator:?} {hi}");
            assert!(q.iter().all(|x| x.is_finite()));
            // Against the same span in whole internal steps and one last piece.
            let n = (total / hi).floor();
            let mut grid = steps_of(hi, n as usize);
            grid.push(total - n * hi);
            let (tg, qg) = run_constant(&cfg, &grid).last().unwrap().clone();
            assert!((tg - t).abs() < 1e-12);
            let d = (q - &qg).amax();
            assert!(d < 1e-6, "{integrator:?} h = {hi}: {d:e}");
        }
    }
}
