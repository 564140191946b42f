//! `harness bench-demo`: how fast the default study runs, measured in one process run.
//!
//! 1. The whole [`demo`] (packing first if needed, reported apart), with the wall time of
//!    every stage: load, co-simulation (pipelined on two threads unless `--no-pipeline`;
//!    results.csv written beside it by the CSV writer thread), then the metric and figure jobs
//!    on every core. Real-time factor (RTF) = simulated seconds / wall seconds, for the
//!    co-simulation and for the whole demo (everything after packing and calibrating: load,
//!    co-simulation, CSV, metrics.json, PNGs).
//! 2. The cost of recording: the study system run sequentially recording nothing and
//!    recording the demo's columns (147 for the 7 joints of the default robot; no CSV),
//!    alternated, the fastest of each kept; and the stepping thread's own part (copying a row
//!    of values already read into the row buffer and the CSV hand-over chunk), timed apart.
//! 3. The same system again, every instance wrapped in [`cosim::timing::Timed`], recording nothing: wall
//!    time per communication step spent in each instance's `fmi2DoStep` and in its
//!    `fmi2Set*`/`fmi2Get*` calls, and the rest (the master itself) per step per instance.
//!    The thread's CPU time is given beside the wall time (other engineers' builds share the
//!    machine: CPU time is the figure that does not depend on them).
//! 4. The master's own overhead per step per instance: a chain of
//!    [`cosim::timing::PassThrough`] in-process slaves (no FFI, no work), as in cosim's
//!    `benches/overhead.rs`.
//!
//! Timing a call costs two `Instant::now()` (some 20–50 ns): the per-call figures of 3.
//! include that.

use std::fmt::Write as _;
use std::sync::atomic::Ordering;
use std::time::Instant;

use cosim::system::RunOptions;
use cosim::timing::{Timed, pass_through_chain, thread_cpu_seconds};
use cosim::{Component, StepSchedule};

use crate::demo::{
    DemoError, DemoOptions, DemoReport, DemoTimings, demo, load_study_in, recorded_patterns,
};
use crate::pack::pack;
use crate::workspace::{Workspace, needs_pack};

/// Settings of [`bench_demo`].
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// The demo's settings (its output folder receives the demo's files).
    pub demo: DemoOptions,
    /// Steps of the in-process overhead measurement.
    pub overhead_steps: usize,
    /// Pairs of study runs (recording nothing, recording) for the cost of recording.
    pub recording_repeats: usize,
}

impl Default for BenchOptions {
    fn default() -> Self {
        Self {
            demo: DemoOptions {
                quiet: true,
                out_dir: "out/bench-demo".into(),
                ..DemoOptions::default()
            },
            overhead_steps: 200_000,
            recording_repeats: 2,
        }
    }
}

/// One instance's share of the instrumented run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct InstanceTiming {
    /// Instance name.
    pub instance: String,
    /// Wall time in `fmi2DoStep` per communication step (µs).
    pub do_step_us: f64,
    /// Wall time in the `fmi2Set*`/`fmi2Get*` calls per communication step (µs).
    pub io_us: f64,
}

/// The cost of recording the demo's variables, from study runs without the CSV.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RecordingCost {
    /// Co-simulation wall time recording nothing (s, fastest run).
    pub nothing_wall: f64,
    /// Co-simulation wall time recording the demo's variables (s, fastest run).
    pub recording_wall: f64,
    /// Thread CPU time recording nothing (s, fastest run; NaN when unknown).
    pub nothing_cpu: f64,
    /// Thread CPU time recording (s, fastest run).
    pub recording_cpu: f64,
    /// (recording − nothing) wall time per communication step (µs): the longer `fmi2GetReal`
    /// value-reference lists plus the copy into the table.
    pub wall_us_per_step: f64,
    /// The same on thread CPU time (µs).
    pub cpu_us_per_step: f64,
    /// The stepping thread's part of recording without the `fmi2GetReal` calls:
    /// [`Master::record`] of one row of the values already read into the reused row buffer
    /// and its copy into a [`crate::results::CsvStream`]-sized hand-over chunk (µs per row).
    pub copy_us_per_step: f64,
    /// Recorded columns (without `time`).
    pub columns: usize,
}

/// What [`bench_demo`] measured.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BenchReport {
    /// Simulated time of the demo (s).
    pub simulated_seconds: f64,
    /// Communication steps of the demo.
    pub steps: usize,
    /// Stage wall times of the demo (s).
    pub demo: DemoTimings,
    /// Simulated s per wall s of the co-simulation (initialization, loop, terminate).
    pub cosim_rtf: f64,
    /// Simulated s per wall s of the whole demo after packing (load, run, CSV, metrics,
    /// plots).
    pub demo_rtf: f64,
    /// The cost of recording.
    pub recording: RecordingCost,
    /// Wall time of the instrumented run's co-simulation (s).
    pub instrumented_wall: f64,
    /// Thread CPU time of the instrumented run's co-simulation (s), when known.
    pub instrumented_cpu: Option<f64>,
    /// Per instance, in step order.
    pub instances: Vec<InstanceTiming>,
    /// Instrumented wall time not spent inside any instance's calls, per step per instance
    /// (µs): the master's own work (and the timers).
    pub master_rest_us: f64,
    /// Master overhead per step per instance with in-process pass-through slaves (ns).
    pub in_process_overhead_ns: f64,
}

impl BenchReport {
    /// The human-readable summary printed by `harness bench-demo`.
    pub fn format(&self) -> String {
        let mut s = String::new();
        let d = &self.demo;
        let _ = writeln!(
            s,
            "demo: {} s simulated, {} steps, h = {} s",
            self.simulated_seconds,
            self.steps,
            if self.steps > 0 {
                self.simulated_seconds / self.steps as f64
            } else {
                f64::NAN
            }
        );
        let _ = writeln!(
            s,
            "  wall (s): pack {:.3} | calibrate {:.3} | load {:.3} | co-simulation {:.3} (csv written beside it: {:.3} busy) | after it: csv end {:.3}, metrics {:.3} + plots {:.3} as jobs on {} threads => post {:.3} | total after pack and calibration {:.3}",
            d.pack,
            d.calibrate,
            d.load,
            d.cosim,
            d.csv,
            d.csv_finish,
            d.metrics,
            d.plots,
            d.threads,
            d.post,
            d.total
        );
        let _ = writeln!(
            s,
            "  REAL-TIME FACTOR: co-simulation {:.1}x ({:.3} s, {}; target >= 50x) | whole demo {:.1}x ({:.3} s: load + co-simulation + csv/json/png)",
            self.cosim_rtf,
            d.cosim,
            if d.pipelined {
                "producers and estimators pipelined on two threads"
            } else {
                "one thread"
            },
            self.demo_rtf,
            d.total
        );
        let r = &self.recording;
        let _ = writeln!(
            s,
            "  for comparison, the sequential co-simulation on one thread (recording, no CSV): {:.3} s ({:.1}x); recording nothing: {:.3} s ({:.1}x)",
            r.recording_wall,
            self.simulated_seconds / r.recording_wall,
            r.nothing_wall,
            self.simulated_seconds / r.nothing_wall
        );
        let _ = writeln!(
            s,
            "recording {} columns: {:.2} µs per step on wall time ({:.3} s recording vs {:.3} s recording nothing, fastest runs), {:.2} µs on CPU time; of which recording the row and copying it into the CSV hand-over chunk {:.3} µs per step (target < 0.5 µs)",
            r.columns,
            r.wall_us_per_step,
            r.recording_wall,
            r.nothing_wall,
            r.cpu_us_per_step,
            r.copy_us_per_step
        );
        let _ = writeln!(
            s,
            "instrumented run (no recording): wall {:.3} s ({:.1}x real time){}",
            self.instrumented_wall,
            self.simulated_seconds / self.instrumented_wall,
            match self.instrumented_cpu {
                Some(c) => format!(
                    ", thread CPU {c:.3} s ({:.1}x real time on CPU time)",
                    self.simulated_seconds / c
                ),
                None => String::new(),
            }
        );
        let per_step_total = 1e6 * self.instrumented_wall / self.steps.max(1) as f64;
        let _ = writeln!(
            s,
            "  per communication step: {per_step_total:.2} µs wall, of which"
        );
        for i in &self.instances {
            let _ = writeln!(
                s,
                "    {:<16} doStep {:>8.2} µs ({:>5.1} %)   set/get {:>6.2} µs",
                i.instance,
                i.do_step_us,
                100.0 * i.do_step_us / per_step_total,
                i.io_us
            );
        }
        let _ = writeln!(
            s,
            "    master (rest)    {:.3} µs per step per instance",
            self.master_rest_us
        );
        let _ = writeln!(
            s,
            "master overhead, in-process pass-through chain: {:.1} ns per step per instance",
            self.in_process_overhead_ns
        );
        s
    }
}

fn report_steps(report: &DemoReport) -> usize {
    // The demo records every communication point and the row at t0.
    report.rows.saturating_sub(1)
}

/// Runs the measurements described in the module docs.
pub fn bench_demo(ws: &Workspace, opts: &BenchOptions) -> Result<BenchReport, DemoError> {
    let started = Instant::now();
    if opts.demo.workspace_fmus(ws)
        && !opts.demo.no_pack
        && (opts.demo.force_pack || needs_pack(ws))
    {
        pack(ws, true)?;
    }
    let pack_seconds = started.elapsed().as_secs_f64();
    let fmu_dir = opts.demo.fmus(ws);
    let demo_opts = DemoOptions {
        no_pack: true,
        ..opts.demo.clone()
    };
    let report = demo(ws, &demo_opts)?;
    let mut timings = report.timings;
    timings.pack = pack_seconds;
    let simulated = report.simulated_seconds;

    // 2. the cost of recording: the study run recording nothing and recording the demo's
    // variables (no CSV), alternated twice, the fastest of each kept.
    let run_opts = |record_nothing: bool| RunOptions {
        start_time: Some(0.0),
        stop_time: Some(opts.demo.stop_time),
        schedule: StepSchedule::Fixed(opts.demo.step),
        order: opts.demo.order,
        record: if record_nothing {
            Vec::new()
        } else {
            recorded_patterns()
        },
        record_nothing,
        progress: false,
        fmu_logging: false,
        parameters: Vec::new(),
    };
    let mut best = [(f64::INFINITY, f64::INFINITY); 2];
    let mut copy_us = f64::NAN;
    for _ in 0..opts.recording_repeats.max(1) {
        for (k, record_nothing) in [true, false].into_iter().enumerate() {
            let (_pkg, mut master) = load_study_in(
                &fmu_dir,
                &report.calibration_file,
                run_opts(record_nothing),
                |c| c,
            )?;
            let mut results = master.new_results();
            let cpu0 = thread_cpu_seconds();
            let stats = master
                .run(&mut results)
                .map_err(|e| DemoError::System(e.into()))?;
            let cpu = thread_cpu_seconds()
                .zip(cpu0)
                .map_or(f64::NAN, |(b, a)| b - a);
            best[k].0 = best[k].0.min(stats.wall_seconds);
            best[k].1 = best[k].1.min(cpu);
            if !record_nothing {
                // The stepping thread's part alone, as in the demo (`Master::run_streaming`):
                // as many rows again copied into the reused row buffer and from there into a
                // hand-over chunk of `CsvStream`'s size (without the channel: a writer thread
                // that falls behind would make this measure the writer).
                let n = results.len();
                let mut row = master.new_results();
                row.reserve_rows(1);
                let width = row.names().len() + 1;
                let mut chunk: Vec<f64> = Vec::with_capacity(256 * width);
                let t = Instant::now();
                for k in 0..n {
                    master.record(k as f64, &mut row);
                    if let Some(r) = row.last_row() {
                        if chunk.len() + width > chunk.capacity() {
                            std::hint::black_box(&chunk);
                            chunk.clear();
                        }
                        chunk.extend_from_slice(r);
                    }
                    row.clear();
                }
                std::hint::black_box(&chunk);
                let us = 1e6 * t.elapsed().as_secs_f64() / n.max(1) as f64;
                copy_us = if copy_us.is_nan() {
                    us
                } else {
                    copy_us.min(us)
                };
            }
        }
    }
    let steps_f = report_steps(&report).max(1) as f64;
    let recording = RecordingCost {
        nothing_wall: best[0].0,
        recording_wall: best[1].0,
        nothing_cpu: best[0].1,
        recording_cpu: best[1].1,
        wall_us_per_step: 1e6 * (best[1].0 - best[0].0) / steps_f,
        cpu_us_per_step: 1e6 * (best[1].1 - best[0].1) / steps_f,
        copy_us_per_step: copy_us,
        columns: (report.metrics.estimators.len() * 3 + 3) * report.metrics.joints,
    };

    // 3. instrumented run.
    let mut handles = Vec::new();
    let (_pkg, mut master) = load_study_in(
        &fmu_dir,
        &report.calibration_file,
        RunOptions {
            start_time: Some(0.0),
            stop_time: Some(opts.demo.stop_time),
            schedule: StepSchedule::Fixed(opts.demo.step),
            order: opts.demo.order,
            record: Vec::new(),
            record_nothing: true,
            progress: false,
            fmu_logging: false,
            parameters: Vec::new(),
        },
        |c| {
            let name = c.slave.instance_name().to_owned();
            let (timed, times) = Timed::new(c.slave);
            handles.push((name, times));
            Component {
                slave: Box::new(timed),
                parameters: c.parameters,
            }
        },
    )?;
    let mut results = master.new_results();
    let cpu0 = thread_cpu_seconds();
    let stats = master
        .run(&mut results)
        .map_err(|e| DemoError::System(e.into()))?;
    let cpu = thread_cpu_seconds().zip(cpu0).map(|(b, a)| b - a);
    let steps = stats.steps.max(1) as f64;
    let order: Vec<String> = master
        .order_names()
        .into_iter()
        .map(str::to_owned)
        .collect();
    let mut instances = Vec::new();
    let mut inside = 0.0;
    for name in &order {
        if let Some((_, t)) = handles.iter().find(|(n, _)| n == name) {
            let step = t.do_step_ns.load(Ordering::Relaxed) as f64 * 1e-3 / steps;
            let io = t.io_ns.load(Ordering::Relaxed) as f64 * 1e-3 / steps;
            inside += step + io;
            instances.push(InstanceTiming {
                instance: name.clone(),
                do_step_us: step,
                io_us: io,
            });
        }
    }
    let per_step_us = 1e6 * stats.wall_seconds / steps;
    let master_rest_us = (per_step_us - inside) / order.len().max(1) as f64;

    // 4. in-process master overhead.
    let n = 6;
    let mut chain = pass_through_chain(n, &[]).map_err(|e| DemoError::System(e.into()))?;
    let t = Instant::now();
    for k in 0..opts.overhead_steps {
        chain
            .step(k as f64 * 1e-3, 1e-3)
            .map_err(|e| DemoError::System(e.into()))?;
    }
    let in_process_overhead_ns =
        t.elapsed().as_secs_f64() * 1e9 / (opts.overhead_steps.max(1) * n) as f64;

    Ok(BenchReport {
        simulated_seconds: simulated,
        steps: stats.steps,
        cosim_rtf: simulated / timings.cosim,
        demo_rtf: simulated / timings.total,
        demo: timings,
        recording,
        instrumented_wall: stats.wall_seconds,
        instrumented_cpu: cpu,
        instances,
        master_rest_us,
        in_process_overhead_ns,
    })
}
