//! The packed default system (target/fmu/default.ssp) runs pipelined on two threads with the
//! rows of the sequential Gauss–Seidel run, bit for bit.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use cosim::results::RowSink;
use cosim::system::{RunOptions, load_ssp};
use harness::pack::pack;
use harness::workspace::{Workspace, needs_pack};

/// Collects the rows handed to a [`RowSink`].
#[derive(Default)]
struct Collect(Vec<Vec<f64>>);

impl RowSink for Collect {
    fn row(&mut self, row: &[f64]) {
        self.0.push(row.to_vec());
    }
}

fn assert_same_rows(a: &Collect, b: &Collect) {
    assert_eq!(a.0.len(), b.0.len(), "rows");
    for (k, (x, y)) in a.0.iter().zip(&b.0).enumerate() {
        let bits = |r: &[f64]| r.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(x), bits(y), "row {k}: {x:?} vs {y:?}");
    }
}

#[test]
fn the_packed_default_system_runs_pipelined_bit_for_bit() {
    let ws = Workspace::locate();
    if needs_pack(&ws) {
        pack(&ws, true).unwrap();
    }
    let stop = if cfg!(debug_assertions) { 0.2 } else { 2.0 };
    let load = || {
        let opts = RunOptions {
            start_time: Some(0.0),
            stop_time: Some(stop),
            ..RunOptions::default()
        };
        load_ssp(&ws.default_ssp(), opts).unwrap()
    };
    let (_pkg, mut m) = load();
    let mut seq = Collect::default();
    m.run_streaming(1, &mut seq).unwrap();
    let (_pkg2, mut m) = load();
    assert_eq!(
        m.pipeline_split(),
        Some(2),
        "trajectory and plant feed the estimators: {:?}",
        m.order_names()
    );
    let mut par = Collect::default();
    m.run_pipelined(1, &mut par).unwrap();
    assert!(m.column_names().len() > 50, "every output recorded");
    assert_eq!(seq.0.len(), (stop / 1e-3).round() as usize + 1);
    assert_same_rows(&seq, &par);
}
