//! Deterministic input signals and output traces for the tests that compare runs bit by bit.

use crate::instance::Instance;
use crate::md::{BaseType, Causality, Lookup};
use crate::{Kind, ffi::*};

/// Set every Real input of `i` to a smooth deterministic function of `t` around its start
/// value (plant: a reference motion; estimator: measurements). The same `t` always gives the
/// same bits.
pub fn set_inputs(i: &mut Instance, t: f64) {
    let inputs: Vec<(u32, f64, usize)> = i
        .fmu
        .md
        .filter(|v| v.causality == Causality::Input && v.base_type == BaseType::Real)
        .enumerate()
        .map(|(k, v)| {
            (
                v.value_reference,
                v.start
                    .as_deref()
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(0.0),
                k,
            )
        })
        .collect();
    if inputs.is_empty() {
        return;
    }
    let kind = i.fmu.kind;
    let vrs: Vec<u32> = inputs.iter().map(|x| x.0).collect();
    let values: Vec<f64> = inputs
        .iter()
        .map(|(vr, start, k)| {
            let name = i.fmu.md.by_vr(*vr).map_or("", |v| v.name.as_str());
            let phase = *k as f64 * 0.7;
            match kind {
                // Positions move ±0.1 rad at 0.5 Hz; velocity/acceleration inputs consistent.
                Kind::Plant if name.starts_with("q_d[") => start + 0.1 * (3.1 * t + phase).sin(),
                Kind::Plant if name.starts_with("qd_d[") => 0.31 * (3.1 * t + phase).cos(),
                Kind::Plant if name.starts_with("qdd_d[") => -0.961 * (3.1 * t + phase).sin(),
                Kind::Plant => 0.0,
                Kind::Estimator if name.starts_with("acc[") && name.ends_with(".z") => {
                    9.81 + 0.2 * (5.0 * t + phase).sin()
                }
                Kind::Estimator if name.starts_with("acc[") => 0.5 * (2.0 * t + phase).sin(),
                Kind::Estimator => start + 0.05 * (1.7 * t + phase).sin(),
                Kind::Trajectory => *start,
            }
        })
        .collect();
    let s = i.set_real(&vrs, &values);
    i.expect_ok("fmi2SetReal(test inputs)", s);
}

/// The bits of every Real, Integer and Boolean output, and of the FMU's last successful time.
pub fn output_bits(i: &mut Instance) -> Vec<u64> {
    let reals = i.vrs(Causality::Output, BaseType::Real);
    let ints = i.vrs(Causality::Output, BaseType::Integer);
    let bools = i.vrs(Causality::Output, BaseType::Boolean);
    let (s, r) = i.get_real(&reals);
    i.expect_ok("fmi2GetReal(outputs)", s);
    let (s, n) = i.get_integer(&ints);
    i.expect_ok("fmi2GetInteger(outputs)", s);
    let (s, b) = i.get_boolean(&bools);
    i.expect_ok("fmi2GetBoolean(outputs)", s);
    let (s, t) = i.get_real_status(fmi2LastSuccessfulTime);
    i.expect_ok("fmi2GetRealStatus(LastSuccessfulTime)", s);
    let mut out: Vec<u64> = r.iter().map(|x| x.to_bits()).collect();
    out.extend(n.iter().map(|x| u64::from(*x as u32)));
    out.extend(b.iter().map(|x| u64::from(*x as u32)));
    out.push(t.to_bits());
    out
}

/// `steps` steps from the instance's time with [`set_inputs`] before each, returning the
/// concatenated [`output_bits`] after each.
pub fn run(i: &mut Instance, steps: usize) -> Vec<u64> {
    let mut trace = Vec::new();
    for _ in 0..steps {
        set_inputs(i, i.time);
        let s = i.step();
        i.expect_ok("fmi2DoStep", s);
        trace.extend(output_bits(i));
    }
    trace
}
