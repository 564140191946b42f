//! The measuring tools (behind `harness bench-demo`): the timing wrapper and the pass-through
//! chain.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use std::sync::atomic::Ordering;

use cosim::timing::{PassThrough, Timed, pass_through_chain, thread_cpu_seconds};
use cosim::{Component, Connection, Master, MasterConfig, Order, StepSchedule};

#[test]
fn timed_slaves_forward_every_call_and_count_their_steps() {
    let mut handles = Vec::new();
    let components: Vec<Component> = (0..3)
        .map(|i| {
            let (t, h) = Timed::new(Box::new(PassThrough::new(format!("p{i}"))));
            handles.push(h);
            Component {
                slave: Box::new(t),
                parameters: vec![],
            }
        })
        .collect();
    let connections: Vec<Connection> = (1..3)
        .map(|i| Connection {
            from_instance: format!("p{}", i - 1),
            from_variable: "y".into(),
            to_instance: format!("p{i}"),
            to_variable: "u".into(),
        })
        .collect();
    let mut m = Master::new(
        components,
        &connections,
        MasterConfig {
            start_time: 0.0,
            stop_time: 0.1,
            schedule: StepSchedule::Fixed(0.01),
            order: Order::GaussSeidel,
            record: vec!["p2.y".into()],
            record_nothing: false,
            progress: false,
        },
    )
    .unwrap();
    let mut r = m.new_results();
    let stats = m.run(&mut r).unwrap();
    assert_eq!(stats.steps, 10);
    for h in &handles {
        assert_eq!(h.steps.load(Ordering::Relaxed), 10);
        assert!(h.do_step_ns.load(Ordering::Relaxed) > 0);
    }
    // Values still flow: after each Gauss–Seidel step p2.y = 3 (each stage adds 1 to 0).
    assert_eq!(r.column("p2.y").unwrap().last().copied(), Some(3.0));
    // The middle and last instances are set and read each step; the first is only read.
    assert!(handles[1].io_ns.load(Ordering::Relaxed) > 0);
}

#[test]
fn pass_through_chain_steps_and_cpu_time_advances() {
    let mut m = pass_through_chain(4, &["p3.y"]).unwrap();
    let cpu0 = thread_cpu_seconds();
    let mut r = m.new_results();
    // Busy for at least 100 ms of wall time (the kernel updates the run time at ticks and
    // context switches, so a shorter burst may not show yet).
    let wall = std::time::Instant::now();
    let mut k = 0usize;
    while wall.elapsed() < std::time::Duration::from_millis(100) {
        for _ in 0..1000 {
            m.step(k as f64 * 1e-3, 1e-3).unwrap();
            k += 1;
        }
    }
    m.record(k as f64 * 1e-3, &mut r);
    assert_eq!(r.column("p3.y").unwrap(), vec![4.0]);
    if let (Some(a), Some(b)) = (cpu0, thread_cpu_seconds()) {
        assert!(b > a, "the thread's CPU time grows: {a} -> {b}");
        assert!(
            b - a <= wall.elapsed().as_secs_f64() + 0.01,
            "CPU ≤ wall for one thread"
        );
    }
}
