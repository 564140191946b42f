//! `Master::run_pipelined` (producers on a helper thread, the components nobody reads from on
//! the calling thread) hands the sink exactly the rows of the sequential Gauss–Seidel run.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

mod common;

use common::{FirstOrder, Ramp};
use cosim::results::RowSink;
use cosim::{Component, Connection, Master, MasterConfig, MasterError, Order, StepSchedule};

/// Collects the rows handed to a [`RowSink`].
#[derive(Default)]
struct Collect(Vec<Vec<f64>>);

impl RowSink for Collect {
    fn row(&mut self, row: &[f64]) {
        self.0.push(row.to_vec());
    }
}

fn comp(s: impl cosim::Slave + Send + 'static) -> Component {
    Component {
        slave: Box::new(s),
        parameters: Vec::new(),
    }
}

fn conn(a: &str, b: &str) -> Connection {
    Connection {
        from_instance: a.into(),
        from_variable: "y".into(),
        to_instance: b.into(),
        to_variable: "u".into(),
    }
}

/// `src → a → b`, with `a → s2` and `b → s1`: the sinks s1, s2 (declared first, so the step
/// order is not the declaration order) read from stage 1. `fail` makes one component fail
/// from a time on; `c_fmu` replaces `a` by an instance of the C test FMU.
fn system(
    schedule: StepSchedule,
    stop: f64,
    fail: Option<(&str, f64)>,
    c_fmu: Option<&cosim::fmi::Fmu>,
) -> Master {
    let mut comps = Vec::new();
    for name in ["s1", "s2", "src", "a", "b"] {
        let c = match name {
            "src" => comp(Ramp::new("src", 2.0)),
            // The C FMU (Integer and Boolean outputs too) as a producer of stage 1.
            "a" if c_fmu.is_some() => Component {
                slave: Box::new(c_fmu.unwrap().instantiate("a", false, false).unwrap()),
                parameters: Vec::new(),
            },
            _ => {
                let mut f = FirstOrder::new(name);
                f.y0 = name.len() as f64 * 0.25;
                if let Some((who, t)) = fail
                    && who == name
                {
                    f.fail_time = t;
                }
                comp(f)
            }
        };
        comps.push(c);
    }
    let config = MasterConfig {
        start_time: 0.0,
        stop_time: stop,
        schedule,
        order: Order::GaussSeidel,
        record: vec!["*".into()],
        record_nothing: false,
        progress: false,
    };
    Master::new(
        comps,
        &[
            conn("src", "a"),
            conn("a", "b"),
            conn("b", "s1"),
            conn("a", "s2"),
        ],
        config,
    )
    .unwrap()
}

/// The rows a run handed to its sink, and how it ended.
type Outcome = (Collect, Result<cosim::master::RunStats, MasterError>);

/// The sequential ([`Master::run_streaming`]) and the pipelined run of `make()`.
fn both(make: impl Fn() -> Master, every: usize) -> (Outcome, Outcome) {
    let mut m = make();
    let mut seq = Collect::default();
    let s = m.run_streaming(every, &mut seq);
    let mut m = make();
    assert_eq!(m.order_names(), ["src", "a", "s2", "b", "s1"]);
    assert_eq!(m.pipeline_split(), Some(3), "src, a, b | s2, s1");
    let mut par = Collect::default();
    let p = m.run_pipelined(every, &mut par);
    ((seq, s), (par, p))
}

fn assert_same_rows(a: &Collect, b: &Collect) {
    assert_eq!(a.0.len(), b.0.len(), "rows");
    for (k, (x, y)) in a.0.iter().zip(&b.0).enumerate() {
        let bits = |r: &[f64]| r.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(x), bits(y), "row {k}: {x:?} vs {y:?}");
    }
}

#[test]
fn the_pipelined_rows_are_the_sequential_rows() {
    // Many batches of 64 steps, a last partial one; recording every 1 and every 7th point;
    // a variable schedule whose last step is shorter.
    for (schedule, stop) in [
        (StepSchedule::Fixed(1e-3), 1.0),
        (StepSchedule::Sizes(vec![0.01, 0.02, 0.03]), 0.995),
    ] {
        for every in [1, 7] {
            let sched = || match &schedule {
                StepSchedule::Fixed(h) => StepSchedule::Fixed(*h),
                StepSchedule::Sizes(v) => StepSchedule::Sizes(v.clone()),
                StepSchedule::Function(_) => unreachable!(),
            };
            let ((seq, s), (par, p)) = both(|| system(sched(), stop, None, None), every);
            let (s, p) = (s.unwrap(), p.unwrap());
            assert_eq!((s.steps, s.end_time), (p.steps, p.end_time));
            assert!(seq.0.len() > 4, "{} rows", seq.0.len());
            assert_same_rows(&seq, &par);
            // Keeping the rows in a table as well.
            let mut m = system(sched(), stop, None, None);
            let mut table = m.new_results();
            let mut kept = Collect::default();
            m.run_with_sink_pipelined(&mut table, every, &mut kept)
                .unwrap();
            assert_same_rows(&seq, &kept);
            let rows = Collect((0..table.len()).map(|k| table.row(k).to_vec()).collect());
            assert_same_rows(&seq, &rows);
        }
    }
}

#[test]
fn a_failing_component_in_either_stage_fails_both_runs_alike() {
    // Stage 2 (s1) and stage 1 (b) failing at t = 0.5: the same error, the same rows before.
    for who in ["s1", "b"] {
        let ((seq, s), (par, p)) = both(
            || system(StepSchedule::Fixed(1e-3), 1.0, Some((who, 0.5)), None),
            1,
        );
        let (s, p) = (s.unwrap_err(), p.unwrap_err());
        assert_eq!(s, p, "{who}");
        assert!(s.to_string().contains(who), "{s}");
        assert_same_rows(&seq, &par);
        assert_eq!(seq.0.len(), 501, "t = 0, 0.001, ..., 0.5");
    }
}

#[test]
fn integer_and_boolean_outputs_cross_the_stages_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = cosim::fmi::Fmu::from_file(&common::build_c_fmu(dir.path(), &[], |x| x)).unwrap();
    let ((seq, s), (par, p)) = both(
        || system(StepSchedule::Fixed(0.01), 2.0, None, Some(&fmu)),
        1,
    );
    s.unwrap();
    p.unwrap();
    assert_same_rows(&seq, &par);
    let m = system(StepSchedule::Fixed(0.01), 2.0, None, Some(&fmu));
    let names = m.column_names();
    let steps = names.iter().position(|n| n == "a.steps").unwrap() + 1;
    assert_eq!(par.0.last().unwrap()[steps], 200.0, "an Integer of stage 1");
}

#[test]
fn without_a_cut_the_pipelined_run_is_the_streaming_run() {
    let make = || {
        Master::new(
            vec![comp(Ramp::new("src", 1.0)), comp(FirstOrder::new("b"))],
            &[conn("src", "b")],
            MasterConfig {
                record: vec!["*".into()],
                order: Order::Jacobi,
                ..MasterConfig::default()
            },
        )
        .unwrap()
    };
    assert_eq!(make().pipeline_split(), None, "Jacobi is never pipelined");
    let (mut a, mut b) = (Collect::default(), Collect::default());
    make().run_streaming(1, &mut a).unwrap();
    make().run_pipelined(1, &mut b).unwrap();
    assert_same_rows(&a, &b);
    // Gauss–Seidel with one component: nothing to cut.
    let single = Master::new(
        vec![comp(Ramp::new("src", 1.0))],
        &[],
        MasterConfig::default(),
    );
    assert_eq!(single.unwrap().pipeline_split(), None);
}
