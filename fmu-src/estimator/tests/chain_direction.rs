//! Issue 13, item 1, "measure both directions": `ekf_full` (one filter, every cross-covariance)
//! against a chain that carries only the cross-covariances of links up to `k` apart. The second
//! is emulated on `ekf_full` itself (feature `reference`, `EkfFull::band_covariance`): after
//! every step the covariances between links more than `k` apart are dropped, which is all such
//! a chain can hold. Dropped either plainly (zeroed) or bounded (the diagonal inflated so that
//! `P` stays an upper bound, positive semi-definite). Seeded studies of `tests/support`
//! (Table I and the Panda, seeds 1–4, 15 s, true sensors, scored from 1 s); q̈ RMSE per joint
//! over the KF's.
//!
//! `cargo test --release -p estimator --test chain_direction -- --nocapture` prints the table.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

mod support;

use estimator::{EstimatorKind, JointStateEstimator, Measurement};
use kinematics::RobotPreset;
use support::{H, Study};

const DURATION: f64 = 15.0;
const SCORE_FROM: f64 = 1.0;

fn median(v: &[f64; 7]) -> f64 {
    let mut s = *v;
    s.sort_by(f64::total_cmp);
    s[3]
}

/// `(k, bounded)`: the covariances kept up to `k` links apart; None: the full filter.
type Band = Option<(usize, bool)>;

/// `(median, worst)` over the joints of `ekf_full`'s q̈ RMSE (with `P` banded to `band`) over
/// the KF's, and the divergence or numeric resets seen.
fn run(study: &Study, band: Band) -> ((f64, f64), u32) {
    let mut full =
        JointStateEstimator::new(study.estimator(EstimatorKind::EkfFull)).expect("ekf_full");
    let mut kf = JointStateEstimator::new(study.estimator(EstimatorKind::Kf)).expect("kf");
    let (mut se, mut se_kf) = ([0.0; 7], [0.0; 7]);
    study.drive(DURATION, |k, out| {
        let m = Measurement {
            q_meas: out.q_meas.as_slice().to_vec(),
            acc: out.acc.clone(),
        };
        let e = full.step(H, &m).clone();
        let ek = kf.step(H, &m);
        if let (Some((k, bound)), Some(f)) = (band, full.ekf_full_mut()) {
            f.band_covariance(k, bound);
        }
        if (k + 1) as f64 * H >= SCORE_FROM {
            for i in 0..7 {
                se[i] += (e.qdd[i] - out.qdd[i]).powi(2);
                se_kf[i] += (ek.qdd[i] - out.qdd[i]).powi(2);
            }
        }
    });
    let c = &full.estimate().counters;
    let resets = c.divergence_resets.iter().chain(&c.numeric_resets).sum();
    let ratio: [f64; 7] = std::array::from_fn(|i| (se[i] / se_kf[i]).sqrt());
    (
        (median(&ratio), ratio.iter().copied().fold(0.0, f64::max)),
        resets,
    )
}

/// The full filter against chains keeping the cross-covariances of links up to 1, 3 and 5
/// apart (bounded), and of neighbours only, plainly zeroed. Asserted, on every study: the full
/// filter's median q̈ ratio is below every banded one's with k ≤ 3 (the choice of `METHOD.md`
/// §12 rests on it), and the bounded k = 5 chain is not better than the full filter.
#[test]
fn full_covariance_against_chains_of_neighbour_cross_covariances() {
    let bands: [Band; 5] = [
        None,
        Some((1, false)),
        Some((1, true)),
        Some((3, true)),
        Some((5, true)),
    ];
    println!(
        "robot     seed | q̈/KF median, worst [resets]: full | k=1 zeroed | k=1 | k=3 | k=5 (bounded)"
    );
    let mut failures = Vec::new();
    for robot in [RobotPreset::TableOne, RobotPreset::Panda] {
        for seed in 1..=4 {
            let study = Study::new(robot, seed);
            let r: Vec<((f64, f64), u32)> = bands.iter().map(|&b| run(&study, b)).collect();
            let cells: Vec<String> = r
                .iter()
                .map(|((m, w), n)| {
                    if *m > 100.0 {
                        format!("{m:.1e}, {w:.1e} [{n}]")
                    } else {
                        format!("{m:.3}, {w:.3} [{n}]")
                    }
                })
                .collect();
            println!("{robot:<9} {seed:>4} | {}", cells.join(" | "));
            let full = r[0].0.0;
            if !(r[1..4].iter().all(|b| full < b.0.0) && full <= r[4].0.0 * (1.0 + 1e-3)) {
                failures.push(format!("{robot} {seed}: {cells:?}"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}
