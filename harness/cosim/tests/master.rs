//! The master loop against in-process slaves (no FFI).

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

mod common;

use common::{CallLog, FirstOrder, Ramp};
use cosim::master::RunStats;
use cosim::results::RowSink;
use cosim::system::run_master_to_csv;
use cosim::{
    Component, Connection, Master, MasterConfig, MasterError, Order, ParameterValue, Results,
    Status, StepSchedule,
};

fn comp(s: impl cosim::Slave + Send + 'static) -> Component {
    Component {
        slave: Box::new(s),
        parameters: Vec::new(),
    }
}

fn conn(a: &str, av: &str, b: &str, bv: &str) -> Connection {
    Connection {
        from_instance: a.into(),
        from_variable: av.into(),
        to_instance: b.into(),
        to_variable: bv.into(),
    }
}

fn cfg(stop: f64, schedule: StepSchedule, order: Order, record: &[&str]) -> MasterConfig {
    MasterConfig {
        start_time: 0.0,
        stop_time: stop,
        schedule,
        order,
        record: record.iter().map(|s| s.to_string()).collect(),
        record_nothing: false,
        progress: false,
    }
}

fn run(m: &mut Master) -> (Results, Result<RunStats, MasterError>) {
    let mut r = m.new_results();
    let s = m.run(&mut r);
    (r, s)
}

#[test]
fn gauss_seidel_hands_the_new_output_jacobi_the_previous_one() {
    for order in [Order::GaussSeidel, Order::Jacobi] {
        let mut m = Master::new(
            vec![comp(Ramp::new("src", 1.0)), comp(FirstOrder::new("dst"))],
            &[conn("src", "y", "dst", "u")],
            cfg(1.0, StepSchedule::Fixed(0.1), order, &["dst.u", "src.y"]),
        )
        .unwrap();
        let (r, s) = run(&mut m);
        s.unwrap();
        let t = r.time();
        let u = r.column("dst.u").unwrap();
        let y_src = r.column("src.y").unwrap();
        assert_eq!(
            u[0], 0.0,
            "initialization propagates the producer's start output"
        );
        for k in 1..t.len() {
            // The ramp's output is its own end-of-step time: y(t_k) = t_k.
            assert_eq!(y_src[k], t[k]);
            let expected = match order {
                // stepped from t_{k-1} with the producer's new value y(t_k)
                Order::GaussSeidel => t[k],
                // stepped with the value of the previous communication point
                Order::Jacobi => t[k - 1],
            };
            assert_eq!(u[k], expected, "{order:?}, row {k}");
        }
    }
}

#[test]
fn constant_input_gives_the_closed_form_step_response() {
    // u = 1, y(0) = 0: y(t) = 1 − e^(−t) exactly at every communication point, for both
    // orders (the input is constant) and for an irregular step schedule.
    for (order, schedule) in [
        (Order::GaussSeidel, StepSchedule::Fixed(1e-3)),
        (Order::Jacobi, StepSchedule::Fixed(1e-3)),
        (
            Order::GaussSeidel,
            StepSchedule::Sizes(vec![0.013, 0.002, 0.05]),
        ),
    ] {
        let mut src = Ramp::new("src", 0.0);
        src.offset = 1.0;
        let mut m = Master::new(
            vec![comp(src), comp(FirstOrder::new("lag"))],
            &[conn("src", "y", "lag", "u")],
            cfg(2.0, schedule, order, &["lag.y"]),
        )
        .unwrap();
        let (r, s) = run(&mut m);
        s.unwrap();
        let y = r.column("lag.y").unwrap();
        for (t, y) in r.time().iter().zip(&y) {
            assert!((y - (1.0 - (-t).exp())).abs() < 1e-12, "t={t}: {y}");
        }
        assert_eq!(*r.time().last().unwrap(), 2.0);
    }
}

#[test]
fn communication_points_are_t0_plus_k_h_without_drift() {
    let log = CallLog::default();
    let mut a = FirstOrder::new("a");
    a.log = Some(log.clone());
    let mut m = Master::new(
        vec![comp(a)],
        &[],
        MasterConfig {
            start_time: 0.5,
            ..cfg(10.5, StepSchedule::Fixed(0.1), Order::GaussSeidel, &[])
        },
    )
    .unwrap();
    let (r, s) = run(&mut m);
    assert_eq!(s.unwrap().steps, 100);
    let t = r.time();
    assert_eq!(t.len(), 101);
    for (k, &tk) in t.iter().enumerate().take(100) {
        assert_eq!(tk, 0.5 + k as f64 * 0.1, "point {k}");
    }
    assert_eq!(t[100], 10.5, "the last point is the stop time");
    // Summing 0.1 a hundred times would drift; t0 + k·h does not.
    let summed = (0..100).fold(0.5, |acc, _| acc + 0.1);
    assert_ne!(summed, 10.5);
    let calls = log.lock().unwrap();
    assert_eq!(calls[0], "a.doStep(0.5)");
    assert_eq!(calls[99], format!("a.doStep({})", 0.5 + 99.0 * 0.1));
}

#[test]
fn a_step_that_does_not_divide_the_interval_is_shortened_or_dropped() {
    let mut m = Master::new(
        vec![comp(FirstOrder::new("a"))],
        &[],
        cfg(1.0, StepSchedule::Fixed(0.3), Order::GaussSeidel, &[]),
    )
    .unwrap();
    let (r, s) = run(&mut m);
    s.unwrap();
    assert_eq!(r.time(), vec![0.0, 0.3, 0.6, 3.0 * 0.3, 1.0]);

    // A slave that cannot handle variable steps: stop at the last full step, like fmpy.
    let mut fixed = FirstOrder::new("a");
    fixed.variable_step = false;
    let mut m = Master::new(
        vec![comp(fixed)],
        &[],
        cfg(1.0, StepSchedule::Fixed(0.3), Order::GaussSeidel, &[]),
    )
    .unwrap();
    let (r, s) = run(&mut m);
    s.unwrap();
    assert_eq!(r.time(), vec![0.0, 0.3, 0.6, 3.0 * 0.3]);
}

#[test]
fn variable_schedules_from_a_list_and_a_function() {
    let mut m = Master::new(
        vec![comp(FirstOrder::new("a"))],
        &[],
        cfg(
            1.0,
            StepSchedule::Sizes(vec![0.1, 0.2]),
            Order::GaussSeidel,
            &[],
        ),
    )
    .unwrap();
    let (r, _) = run(&mut m);
    let expected = [0.0, 0.1, 0.1 + 0.2, 0.1 + 0.2 + 0.2, 0.1 + 0.2 + 0.2 + 0.2];
    assert_eq!(&r.time()[..5], &expected);
    assert_eq!(*r.time().last().unwrap(), 1.0);

    let mut m = Master::new(
        vec![comp(FirstOrder::new("a"))],
        &[],
        cfg(
            1.0,
            StepSchedule::Function(Box::new(|_k, t| if t < 0.5 - 1e-12 { 0.25 } else { 0.125 })),
            Order::GaussSeidel,
            &[],
        ),
    )
    .unwrap();
    let (r, _) = run(&mut m);
    assert_eq!(r.time(), vec![0.0, 0.25, 0.5, 0.625, 0.75, 0.875, 1.0]);
}

#[test]
fn producers_step_before_consumers_whatever_the_declaration_order() {
    let log = CallLog::default();
    let mut parts = Vec::new();
    for name in ["c", "b", "a"] {
        let mut s = FirstOrder::new(name);
        s.log = Some(log.clone());
        parts.push(comp(s));
    }
    let mut m = Master::new(
        parts,
        &[conn("b", "y", "c", "u"), conn("a", "y", "b", "u")],
        cfg(0.2, StepSchedule::Fixed(0.1), Order::GaussSeidel, &[]),
    )
    .unwrap();
    assert_eq!(m.order_names(), vec!["a", "b", "c"]);
    let (_, s) = run(&mut m);
    s.unwrap();
    let calls = log.lock().unwrap().clone();
    assert_eq!(
        calls,
        [
            "a.doStep(0)",
            "b.doStep(0)",
            "c.doStep(0)",
            "a.doStep(0.1)",
            "b.doStep(0.1)",
            "c.doStep(0.1)"
        ]
    );
}

#[test]
fn a_cycle_keeps_declaration_order() {
    let mut m = Master::new(
        vec![comp(FirstOrder::new("p")), comp(FirstOrder::new("q"))],
        &[conn("q", "y", "p", "u"), conn("p", "y", "q", "u")],
        cfg(0.1, StepSchedule::Fixed(0.1), Order::GaussSeidel, &[]),
    )
    .unwrap();
    assert_eq!(m.order_names(), vec!["p", "q"]);
    run(&mut m).1.unwrap();
}

#[test]
fn a_failing_step_names_instance_call_status_and_time_and_keeps_the_rows() {
    let dir = tempfile::tempdir().unwrap();
    let mut m = Master::new(
        vec![
            comp(Ramp::new("src", 1.0)),
            Component {
                slave: Box::new(FirstOrder::new("b")),
                parameters: vec![("fail_time".into(), ParameterValue::Real(0.5))],
            },
        ],
        &[conn("src", "y", "b", "u")],
        cfg(1.0, StepSchedule::Fixed(0.1), Order::GaussSeidel, &[]),
    )
    .unwrap();
    let csv = dir.path().join("partial.csv");
    let err = run_master_to_csv(&mut m, &csv).unwrap_err();
    let text = err.to_string();
    match err {
        cosim::system::SystemError::Run { error, rows, .. } => {
            assert_eq!(rows, 6, "t = 0, 0.1, ..., 0.5 were recorded");
            match error {
                MasterError::Slave {
                    instance,
                    call,
                    status,
                    time,
                    message,
                } => {
                    assert_eq!(instance, "b");
                    assert_eq!(call, "fmi2DoStep");
                    assert_eq!(status, Status::Error);
                    assert_eq!(time, 5.0 * 0.1);
                    assert!(message.contains("fail_time"), "{message}");
                }
                other => panic!("{other:?}"),
            }
        }
        other => panic!("{other:?}"),
    }
    for needle in ["\"b\"", "fmi2DoStep", "fmi2Error", "t = 0.5", "partial.csv"] {
        assert!(text.contains(needle), "{needle:?} missing in {text:?}");
    }
    let back = Results::read_csv(&csv).unwrap();
    assert_eq!(back.len(), 6);
    assert_eq!(*back.time().last().unwrap(), 0.5);
}

#[test]
fn record_patterns_select_columns_and_name_them() {
    let build = |record: &[&str]| {
        Master::new(
            vec![comp(Ramp::new("src", 1.0)), comp(FirstOrder::new("b"))],
            &[conn("src", "y", "b", "u")],
            cfg(0.1, StepSchedule::Fixed(0.1), Order::GaussSeidel, record),
        )
        .unwrap()
    };
    assert_eq!(
        build(&[]).column_names(),
        ["src.y", "b.y"],
        "default: every output"
    );
    assert_eq!(
        build(&["b.*"]).column_names(),
        ["b.u", "b.y", "b.y0", "b.fail_time"]
    );
    assert_eq!(
        build(&["y"]).column_names(),
        ["src.y", "b.y"],
        "a bare name matches every instance"
    );
    assert_eq!(build(&["*.y?"]).column_names(), ["b.y0"]);
    assert!(build(&["nothing*"]).column_names().is_empty());
    // One instance only: bare variable names.
    let single = Master::new(
        vec![comp(FirstOrder::new("only"))],
        &[],
        cfg(0.1, StepSchedule::Fixed(0.1), Order::GaussSeidel, &["*"]),
    )
    .unwrap();
    assert_eq!(single.column_names(), ["u", "y", "y0", "fail_time"]);
}

#[test]
fn parameters_are_applied_before_initialization() {
    let mut m = Master::new(
        vec![Component {
            slave: Box::new(FirstOrder::new("a")),
            parameters: vec![("y0".into(), ParameterValue::Real(2.0))],
        }],
        &[],
        cfg(1.0, StepSchedule::Fixed(0.5), Order::GaussSeidel, &["y"]),
    )
    .unwrap();
    let (r, s) = run(&mut m);
    s.unwrap();
    // u = 0: y(t) = 2·e^(−t).
    let y = r.column("y").unwrap();
    for (t, y) in r.time().iter().zip(&y) {
        assert!((y - 2.0 * (-t).exp()).abs() < 1e-14);
    }
}

#[test]
fn inconsistent_systems_are_rejected_with_a_reason() {
    let try_new =
        |conns: &[Connection], schedule: StepSchedule, params: Vec<(String, ParameterValue)>| {
            let mut m = Master::new(
                vec![
                    comp(Ramp::new("src", 1.0)),
                    Component {
                        slave: Box::new(FirstOrder::new("b")),
                        parameters: params,
                    },
                ],
                conns,
                cfg(1.0, schedule, Order::GaussSeidel, &[]),
            )?;
            let mut r = m.new_results();
            m.run(&mut r).map(drop)
        };
    let msg = |r: Result<(), MasterError>| r.unwrap_err().to_string();
    let ok = StepSchedule::Fixed(0.1);
    assert!(
        msg(try_new(
            &[conn("src", "nope", "b", "u")],
            StepSchedule::Fixed(0.1),
            vec![]
        ))
        .contains("\"nope\"")
    );
    assert!(
        msg(try_new(
            &[conn("zzz", "y", "b", "u")],
            StepSchedule::Fixed(0.1),
            vec![]
        ))
        .contains("\"zzz\"")
    );
    assert!(
        msg(try_new(
            &[conn("src", "y", "b", "y")],
            StepSchedule::Fixed(0.1),
            vec![]
        ))
        .contains("not an input")
    );
    assert!(
        msg(try_new(
            &[conn("src", "y", "b", "u"), conn("src", "y", "b", "u")],
            StepSchedule::Fixed(0.1),
            vec![]
        ))
        .contains("already driven")
    );
    assert!(msg(try_new(&[], StepSchedule::Fixed(-0.1), vec![])).contains("> 0"));
    assert!(
        msg(try_new(
            &[],
            ok,
            vec![("y0".into(), ParameterValue::String("x".into()))]
        ))
        .contains("y0")
    );
}

#[test]
fn recording_every_kth_point_keeps_t0_the_multiples_and_the_last_point() {
    // 1 s at 0.1 s with every = 3: rows at k = 0, 3, 6, 9 and the last one, k = 10.
    let mut m = Master::new(
        vec![comp(Ramp::new("src", 1.0))],
        &[],
        cfg(1.0, StepSchedule::Fixed(0.1), Order::GaussSeidel, &["y"]),
    )
    .unwrap();
    let mut r = m.new_results();
    let stats = m.run_recording_every(&mut r, 3).unwrap();
    assert_eq!(stats.steps, 10);
    let t = r.time();
    let expected = [0.0, 0.3, 0.6, 0.9, 1.0];
    assert_eq!(t.len(), expected.len(), "{t:?}");
    for (a, b) in t.iter().zip(expected) {
        assert!((a - b).abs() < 1e-12, "{t:?}");
    }
    // The ramp's output is its end-of-step time: the values belong to their rows.
    assert_eq!(r.column("y").unwrap(), t);

    // every = 5 divides the 10 steps: the last point is not recorded twice; every = 0 is 1.
    for (every, rows) in [(5, 3), (0, 11), (1, 11)] {
        let mut m = Master::new(
            vec![comp(Ramp::new("src", 1.0))],
            &[],
            cfg(1.0, StepSchedule::Fixed(0.1), Order::GaussSeidel, &["y"]),
        )
        .unwrap();
        let mut r = m.new_results();
        m.run_recording_every(&mut r, every).unwrap();
        assert_eq!(r.len(), rows, "every = {every}: {:?}", r.time());
    }
}

#[test]
fn record_nothing_records_the_time_only_and_rejects_patterns_beside_it() {
    let build = |record: &[&str], nothing: bool| {
        Master::new(
            vec![comp(Ramp::new("src", 1.0)), comp(FirstOrder::new("b"))],
            &[conn("src", "y", "b", "u")],
            MasterConfig {
                record_nothing: nothing,
                ..cfg(0.3, StepSchedule::Fixed(0.1), Order::GaussSeidel, record)
            },
        )
    };
    let mut m = build(&[], true).unwrap();
    assert!(m.column_names().is_empty());
    let (r, s) = run(&mut m);
    assert_eq!(s.unwrap().steps, 3);
    assert_eq!(r.len(), 4);
    assert_eq!(
        r.row(3),
        [0.3],
        "time only; the last point is the stop time"
    );
    let Err(MasterError::Config(e)) = build(&["b.y"], true) else {
        panic!("record_nothing with a pattern must be rejected");
    };
    assert!(e.contains("record_nothing"), "{e}");
}

/// Collects the rows handed to a [`RowSink`].
#[derive(Default)]
struct Collect(Vec<Vec<f64>>);

impl RowSink for Collect {
    fn row(&mut self, row: &[f64]) {
        self.0.push(row.to_vec());
    }
}

#[test]
fn the_sink_gets_every_recorded_row_as_recorded_also_when_the_run_fails() {
    // Columns of two instances interleaved with an input (b.u, a slot of its own) between
    // outputs: the row copies must put every value in its column.
    let mut b = FirstOrder::new("b");
    b.y0 = 0.5;
    let mut m = Master::new(
        vec![comp(Ramp::new("src", 2.0)), comp(b)],
        &[conn("src", "y", "b", "u")],
        cfg(1.0, StepSchedule::Fixed(0.1), Order::GaussSeidel, &["*"]),
    )
    .unwrap();
    let mut r = m.new_results();
    let mut sink = Collect::default();
    m.run_with_sink(&mut r, 3, &mut sink).unwrap();
    assert_eq!(sink.0.len(), r.len());
    for (k, row) in sink.0.iter().enumerate() {
        assert_eq!(row.as_slice(), r.row(k));
    }
    // The recorded values against their definitions: src.y = 2t, b.u = src.y (Gauss–Seidel:
    // the new output), b.y0 = 0.5.
    let names = m.column_names().to_vec();
    let at = |row: &[f64], name: &str| row[1 + names.iter().position(|n| n == name).unwrap()];
    for row in &sink.0 {
        let t = row[0];
        assert!((at(row, "src.y") - 2.0 * t).abs() < 1e-12, "{row:?}");
        assert_eq!(at(row, "b.u"), at(row, "src.y"));
        assert_eq!(at(row, "b.y0"), 0.5);
    }
    // A failing step: the rows recorded before it reached the sink.
    let mut failing = FirstOrder::new("b");
    failing.fail_time = 0.45;
    let mut m = Master::new(
        vec![comp(Ramp::new("src", 1.0)), comp(failing)],
        &[conn("src", "y", "b", "u")],
        cfg(1.0, StepSchedule::Fixed(0.1), Order::GaussSeidel, &[]),
    )
    .unwrap();
    let mut r = m.new_results();
    let mut sink = Collect::default();
    assert!(m.run_with_sink(&mut r, 1, &mut sink).is_err());
    assert_eq!(sink.0.len(), r.len());
    assert!(r.len() >= 2, "{} rows", r.len());
}

#[test]
fn run_jobs_runs_every_job_once_and_returns_them_in_order() {
    use cosim::jobs::{Job, run_jobs};
    use std::sync::atomic::{AtomicUsize, Ordering};
    for threads in [1, 2, 5] {
        let calls = AtomicUsize::new(0);
        let jobs: Vec<Job<'_, usize>> = (0..23usize)
            .map(|i| {
                let calls = &calls;
                Box::new(move || {
                    calls.fetch_add(1, Ordering::Relaxed);
                    i * i
                }) as Job<'_, usize>
            })
            .collect();
        let out: Vec<usize> = run_jobs(jobs, threads).into_iter().map(|o| o.0).collect();
        assert_eq!(out, (0..23).map(|i| i * i).collect::<Vec<_>>());
        assert_eq!(calls.load(Ordering::Relaxed), 23);
    }
    assert!(run_jobs::<()>(Vec::new(), 2).is_empty());
}
