//! Harness overhead per communication step per FMU instance (target ≤ 2 µs).
//!
//! - `in_process/N`: a chain of N trivial in-process slaves (`u → y = u`, one Real in and one
//!   out each): what the master itself costs (gather inputs, set, doStep, get, dispatch).
//! - `c_fmu/N`: a chain of N instances of the C test FMU (tests/fixtures/c-fmu) through the
//!   FFI layer: master + wrapper + the FMU's own (tiny) work.
//! - `record`: one step plus recording a row of 2N columns.
//!
//! Criterion reports the time per `Master::step`; divide by N for the per-instance figure.
#![allow(missing_docs)]

#[path = "../tests/common/mod.rs"]
mod common;

use cosim::timing::PassThrough;
use cosim::{Component, Master};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

/// A chain recording `record` (none: nothing recorded).
fn chain(components: Vec<Component>, record: &[&str]) -> Master {
    cosim::timing::chain(components, record).expect("valid chain")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    for n in [1usize, 6] {
        g.throughput(Throughput::Elements(n as u64));
        let comps = (0..n)
            .map(|i| Component {
                slave: Box::new(PassThrough::new(format!("p{i}"))),
                parameters: vec![],
            })
            .collect();
        let mut m = chain(comps, &[]);
        let mut t = 0.0;
        g.bench_with_input(BenchmarkId::new("in_process", n), &n, |b, _| {
            b.iter(|| {
                m.step(t, 1e-3).expect("step");
                t += 1e-3;
            })
        });
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let fmu_path = common::build_c_fmu(dir.path(), &[], |x| x);
    let fmu = cosim::fmi::Fmu::from_file(&fmu_path).expect("load C FMU");
    for n in [1usize, 6] {
        g.throughput(Throughput::Elements(n as u64));
        let comps = (0..n)
            .map(|i| Component {
                slave: Box::new(
                    fmu.instantiate(&format!("c{i}"), false, false)
                        .expect("instantiate"),
                ),
                parameters: vec![],
            })
            .collect();
        let mut m = chain(comps, &[]);
        let mut k = 0u64;
        g.bench_with_input(BenchmarkId::new("c_fmu", n), &n, |b, _| {
            b.iter(|| {
                // The C FMU checks t against its own clock: keep t = k·h.
                m.step(k as f64 * 1e-3, 1e-3).expect("step");
                k += 1;
            })
        });
    }
    {
        let n = 6;
        let comps = (0..n)
            .map(|i| Component {
                slave: Box::new(PassThrough::new(format!("p{i}"))),
                parameters: vec![],
            })
            .collect();
        let mut m = chain(comps, &["*"]);
        let mut r = m.new_results();
        r.reserve_rows(100_000);
        let mut t = 0.0;
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function("in_process_record/6", |b| {
            b.iter(|| {
                m.step(t, 1e-3).expect("step");
                t += 1e-3;
                m.record(t, &mut r);
                if r.len() >= 100_000 {
                    // Start a fresh, preallocated table now and then (as a run does once).
                    r = m.new_results();
                    r.reserve_rows(100_000);
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
