//! `harness`: pack the qddot FMUs, run SSP systems, run the default study.
//!
//! ```text
//! harness pack [--no-build] [--robot table_one|panda|FILE.urdf] [--tip LINK] [--joints FILE] [--sensors FILE] [--out DIR]
//! harness run SYSTEM.ssp [--stop-time T] [--step H] [--record PATTERN]... [--out DIR] [--jacobi] [--quiet]
//! harness demo [--stop-time 20] [--step 0.001] [--out out/demo] [--jacobi] [--quiet] [--repack | --no-pack]
//!              [--calibration out/calibration.json] [--recalibrate] [--no-pipeline]
//!              [--robot table_one|panda|FILE.urdf [--tip LINK] [--joints FILE] [--sensors FILE]]
//! harness bench-demo [--stop-time 20] [--step 0.001] [--out out/bench-demo] [--json FILE] [--repack | --no-pack] [--no-pipeline]
//! harness calibrate [--out out/calibration.json] [--temperature-cycle] [--method tracked|single_joint] [--json FILE] [--quiet]
//!                   [--robot table_one|panda|FILE.urdf [--tip LINK] [--joints FILE] [--sensors FILE]]
//! harness placement [--robot R [--tip LINK]] [--estimator ekf|ekf_full] [--reach M] [--out DIR] [--verify [--seeds a,b] [--stop-time T]]
//! harness score [SYSTEM.ssp] [--param INST.VAR=VALUE]... [--robot NAME] [--estimators a,b] [--stop-time T] [--json FILE] [--check]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use clap::{Parser, Subcommand};

use cosim::system::{RunOptions, run_ssp};
use cosim::{Order, StepSchedule};
use harness::bench::{BenchOptions, bench_demo};
use harness::calibrate::{CalibrateOptions, calibrate};
use harness::demo::{DemoOptions, demo};
use harness::pack::pack_into;
use harness::robots::{RobotRequest, robot_model};
use harness::workspace::Workspace;

#[derive(Parser)]
#[command(
    name = "harness",
    version,
    about = "qddot co-simulation harness (FMI 2.0 CS master)"
)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Build the FMU crates (release; for Windows too when the x86_64-pc-windows-gnu target
    /// and mingw-w64 are installed) and write target/fmu/*.fmu, target/fmu/default.ssp and
    /// target/fmu/calibration.ssp; with --robot, the same for that robot into
    /// target/fmu/<robot>/ (each FMU carrying the robot as resources/robot.json).
    Pack {
        /// Do not run cargo build; package the libraries already in target/release (and the
        /// Windows DLLs already in target/x86_64-pc-windows-gnu/release).
        #[arg(long)]
        no_build: bool,
        #[command(flatten)]
        robot: RobotArgs,
        /// Output directory (default: target/fmu for the default robot, else
        /// target/fmu/<robot name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Less output.
        #[arg(long)]
        quiet: bool,
    },
    /// Run an SSP system (a .ssp zip or a folder with SystemStructure.ssd) and write a CSV.
    Run {
        /// The system.
        system: PathBuf,
        /// Start time (s) (default: the SSD's DefaultExperiment, else 0).
        #[arg(long)]
        start_time: Option<f64>,
        /// Stop time (s) (default: the SSD's DefaultExperiment, else 1).
        #[arg(long)]
        stop_time: Option<f64>,
        /// Fixed communication step (s).
        #[arg(long, default_value_t = 1e-3)]
        step: f64,
        /// Variable steps instead: comma-separated step sizes, the last one repeating.
        #[arg(long, value_delimiter = ',', conflicts_with = "step")]
        step_sizes: Option<Vec<f64>>,
        /// Record variables matching this glob (`*`, `?`), tried on `inst.var` and on `var`.
        /// Repeatable. Default: every output.
        #[arg(long = "record", value_name = "PATTERN")]
        record: Vec<String>,
        /// Output folder (results.csv).
        #[arg(long, default_value = "out/run")]
        out: PathBuf,
        /// Jacobi instead of Gauss–Seidel.
        #[arg(long)]
        jacobi: bool,
        /// No progress bar, warnings and errors only.
        #[arg(long)]
        quiet: bool,
        /// Pass loggingOn=true to fmi2Instantiate.
        #[arg(long)]
        fmu_logging: bool,
        /// Override a parameter: `instance.variable=value` (repeatable; wins over the SSP).
        #[arg(long = "param", value_name = "INST.VAR=VALUE")]
        param: Vec<String>,
    },
    /// The default study: pack if needed, calibrate if needed, run the study system (default.ssp
    /// plus the calibrated and nominal EKFs), print RMSE tables, write CSV, metrics.json and plots.
    Demo {
        /// Stop time (s).
        #[arg(long, default_value_t = 20.0)]
        stop_time: f64,
        /// Communication step (s).
        #[arg(long, default_value_t = 1e-3)]
        step: f64,
        /// Output folder (default out/demo; with --robot, out/<robot>/demo).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Jacobi instead of Gauss–Seidel.
        #[arg(long)]
        jacobi: bool,
        /// No progress bar, warnings and errors only.
        #[arg(long)]
        quiet: bool,
        /// Pack even if target/fmu looks up to date.
        #[arg(long, conflicts_with = "no_pack")]
        repack: bool,
        /// Never pack: run target/fmu/default.ssp as it is.
        #[arg(long)]
        no_pack: bool,
        /// The calibration file of the `ekf` instance (reused when newer than the packed
        /// FMUs, else written by a calibration run first; default out/calibration.json, with
        /// --robot out/<robot>/calibration.json).
        #[arg(long)]
        calibration: Option<PathBuf>,
        #[command(flatten)]
        robot: RobotArgs,

        /// Calibrate even if the calibration file is fresh.
        #[arg(long)]
        recalibrate: bool,
        /// A sensor fault the plant injects: `LINK:SENSOR:KIND:TIME[:SIZE[:DURATION]]`, e.g.
        /// `4:acc:stuck:8`, `2:acc:bias_step:5:0.5`, `3:acc:noise_burst:6:10:0.5`, `5:acc:dropout:9`
        /// (repeatable, one per link).
        #[arg(long = "fault", value_name = "LINK:SENSOR:KIND:TIME[:SIZE[:DURATION]]")]
        fault: Vec<harness::fault::FaultSpec>,
        /// Step every component on one thread (default: the trajectory and the plant on a
        /// second thread, pipelined with the estimators; the same results).
        #[arg(long)]
        no_pipeline: bool,
    },
    /// Measure the default study's speed in one run: real-time factor of the co-simulation and
    /// of the whole demo, doStep time per instance, master overhead per step per instance.
    BenchDemo {
        /// Stop time (s).
        #[arg(long, default_value_t = 20.0)]
        stop_time: f64,
        /// Communication step (s).
        #[arg(long, default_value_t = 1e-3)]
        step: f64,
        /// Output folder of the demo's files.
        #[arg(long, default_value = "out/bench-demo")]
        out: PathBuf,
        /// Also write the numbers as JSON to this file.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Pack even if target/fmu looks up to date.
        #[arg(long, conflicts_with = "no_pack")]
        repack: bool,
        /// Never pack: run target/fmu/default.ssp as it is.
        #[arg(long)]
        no_pack: bool,
        /// Run the demo's co-simulation on one thread (see `demo --no-pipeline`).
        #[arg(long)]
        no_pipeline: bool,
    },
    /// Calibrate the accelerometers' poses and biases (target/fmu/calibration.ssp, 217 s
    /// simulated), write the calibration file and score it against the plant's true sensors.
    Calibrate {
        /// The calibration file (default out/calibration.json; with --temperature-cycle
        /// out/calibration_temperature_cycle.json, so that the demo's cache is not replaced).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The plant's temperature cycle on (25 ± 25 °C) instead of a constant 25 °C.
        #[arg(long)]
        temperature_cycle: bool,
        /// calibration.method: tracked (default) | single_joint.
        #[arg(long)]
        method: Option<String>,
        /// Also write the report as JSON to this file.
        #[arg(long)]
        json: Option<PathBuf>,
        /// No progress bar, warnings and errors only.
        #[arg(long)]
        quiet: bool,
        /// Never pack: run target/fmu/calibration.ssp as it is.
        #[arg(long)]
        no_pack: bool,
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// Where to mount the accelerometers (issue 14): the admissible sensor layout minimising
    /// the predicted q̈ error of the estimator; writes DIR/layout.json (for `pack --sensors`),
    /// DIR/placement.md and DIR/placement.png; --verify packs and co-simulates it.
    Placement {
        #[command(flatten)]
        robot: RobotArgs,
        /// The estimator whose error is minimised: ekf | ekf_full.
        #[arg(long, default_value = "ekf")]
        estimator: String,
        /// Sensors on these links only (link names or 1-based indices, comma-separated; the
        /// others unmounted); default: the layout's `mounted` links, else every link.
        #[arg(long, value_delimiter = ',')]
        links: Option<Vec<String>>,
        /// Largest distance of a sensor from its link frame's origin (m).
        #[arg(long, default_value_t = placement::Mounting::default().reach)]
        reach: f64,
        /// Smallest distance of a sensor from its joint's and the next joint's axis (m).
        #[arg(long, default_value_t = placement::Mounting::default().axis_margin)]
        axis_margin: f64,
        /// Where the URDF gives collision boxes, cylinders or spheres: the largest distance of a
        /// sensor from their surface (a bracket; m, finite, >= 0).
        #[arg(long, default_value_t = placement::Mounting::default().bracket)]
        bracket: f64,
        /// Output folder (default out/placement, with --robot out/<robot>/placement).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Pack the default and the optimised layout and co-simulate the default study on both.
        #[arg(long)]
        verify: bool,
        /// --verify: the seeds (trajectory and plant).
        #[arg(long, value_delimiter = ',', default_value = "777,123,4242,1")]
        seeds: Vec<u64>,
        /// --verify: simulated time per run (s).
        #[arg(long, default_value_t = 15.0)]
        stop_time: f64,
        /// --verify: do not rebuild the FMU crates before packing.
        #[arg(long)]
        no_build: bool,
    },
    /// One scored run: run a system (default target/fmu/default.ssp) and write per estimator
    /// and joint the q̇/q̈ RMSE, maximum error, lag and consistency as JSON.
    Score(harness::score::ScoreArgs),
    /// Estimate from a recorded log: run the robot's packed JointStateEstimator on a CSV of
    /// `time`, `q_meas[i]`, `acc[i].x/y/z` (a `harness run` results file is one) and write its
    /// estimates (q_hat, qd_hat, qdd_hat, their std, …) per row as CSV.
    Estimate {
        /// The log (CSV with a header; other columns are ignored).
        #[arg(long)]
        input: PathBuf,
        /// The estimates (CSV); written only when the whole log was estimated.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        robot: RobotArgs,
        /// The estimator (an item of the FMU's `estimator`: ekf, kf, fd_butterworth, fd, …;
        /// default: the FMU's, ekf).
        #[arg(long)]
        estimator: Option<String>,
        /// A calibration file (qddot-calibration/1, from `harness calibrate`) for the sensors.
        #[arg(long)]
        calibration: Option<PathBuf>,
        /// Set an estimator parameter: `NAME=VALUE` (repeatable; e.g. `S_snap=1e6`).
        #[arg(long = "param", value_name = "NAME=VALUE")]
        param: Vec<String>,
        /// Take the measurement columns of this instance only (e.g. `plant` for a results
        /// file that also recorded the estimators' inputs).
        #[arg(long)]
        source: Option<String>,
        /// Smoothing: `lag=SECONDS` (the FMU's fixed-lag smoother, outputs `*_smooth[i]` at
        /// t − SECONDS, up to 0.1) or `rts` (a full forward–backward pass over the log, by the
        /// estimator crate in-process; smoothed outputs at the same time).
        #[arg(long, value_name = "rts|lag=SECONDS")]
        smooth: Option<harness::estimate::Smooth>,
        /// An estimator configuration (JSON, what the FMU's `config_json` takes): the FMU's
        /// `config_json`, or the configuration of `--smooth rts`.
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Use the packed FMUs as they are (fail if missing).
        #[arg(long)]
        no_pack: bool,
        /// No progress messages.
        #[arg(long)]
        quiet: bool,
    },
}

/// Where the outputs of `req`'s robot go: `out` for the default robot, `out/<robot>` otherwise.
fn out_root(req: &RobotRequest) -> PathBuf {
    if req.is_default() {
        PathBuf::from("out")
    } else {
        PathBuf::from("out").join(req.name())
    }
}

/// The packed FMUs of `req`'s robot: `None` for the default robot (the demo and calibration
/// pack target/fmu themselves), else target/fmu/<robot>, packed first (the robot's inputs
/// read and checked before anything is written) when missing, older than the sources or the
/// robot's files, or when `repack`.
fn robot_fmus(
    ws: &Workspace,
    req: &RobotRequest,
    repack: bool,
    no_pack: bool,
) -> anyhow::Result<Option<PathBuf>> {
    if req.is_default() {
        return Ok(None);
    }
    let dir = ws.robot_fmu_dir(req);
    let inputs: Vec<PathBuf> = req
        .robot
        .iter()
        .map(PathBuf::from)
        .filter(|p| p.is_file())
        .chain(req.joints.iter().cloned())
        .chain(req.sensors.iter().cloned())
        .collect();
    if !no_pack && (repack || harness::workspace::needs_pack_in(ws, &dir, &inputs)) {
        let model = robot_model(req)?;
        pack_into(ws, true, &dir, model.as_ref())?;
    }
    Ok(Some(dir))
}

/// The robot a command is for (`pack`, `demo`, `calibrate`).
#[derive(clap::Args)]
struct RobotArgs {
    /// The robot: `table_one` (the default), `panda`, or the path of a URDF file (`demo` and
    /// `calibrate`: its FMUs are target/fmu/<robot>, packed first when missing or stale).
    #[arg(long)]
    robot: Option<String>,
    /// The URDF link the chain ends at (default: the unique deepest link reached through
    /// revolute/continuous joints).
    #[arg(long)]
    tip: Option<String>,
    /// What URDF does not say (stiffness, rotor inertia, friction, controller gains, home):
    /// a joints file (see fmu-src/robot/README.md); default: derived from the robot.
    #[arg(long)]
    joints: Option<PathBuf>,
    /// Where each link's accelerometer sits: a layout file (see fmu-src/robot/README.md);
    /// default: derived from each link's geometry.
    #[arg(long)]
    sensors: Option<PathBuf>,
    /// Where `package://NAME/…` collision mesh filenames are looked for (repeatable; DIR/NAME/…,
    /// or DIR/… when DIR ends in NAME), before the folders of ROS_PACKAGE_PATH (`placement`).
    #[arg(long = "package-path")]
    package_path: Vec<PathBuf>,
}

impl From<RobotArgs> for RobotRequest {
    fn from(a: RobotArgs) -> Self {
        Self {
            robot: a.robot,
            tip: a.tip,
            joints: a.joints,
            sensors: a.sensors,
            package_path: a.package_path,
        }
    }
}

fn order(jacobi: bool) -> Order {
    if jacobi {
        Order::Jacobi
    } else {
        Order::GaussSeidel
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let quiet = match &cli.command {
        Cmd::Pack { quiet, .. }
        | Cmd::Run { quiet, .. }
        | Cmd::Demo { quiet, .. }
        | Cmd::Calibrate { quiet, .. } => *quiet,
        Cmd::Score(a) => a.quiet,
        Cmd::Estimate { quiet, .. } => *quiet,
        Cmd::BenchDemo { .. } => true,
        Cmd::Placement { .. } => false,
    };
    cosim::logging::init(quiet, &["QDDOT_LOG", "RUST_LOG"]);
    match real_main(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", error_chain(&e));
            ExitCode::FAILURE
        }
    }
}

/// The error and its causes as one line, `what: where: why`, each thing said once: a cause
/// whose text the message so far already contains (an error that prints its source) is
/// left out.
fn error_chain(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if text.is_empty() || line.contains(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    line
}

fn real_main(cli: Cli) -> anyhow::Result<ExitCode> {
    let ws = Workspace::locate();
    match cli.command {
        Cmd::Pack {
            no_build,
            robot,
            out,
            ..
        } => {
            let req = RobotRequest::from(robot);
            // Every input is read and checked before anything is built or written.
            let model = robot_model(&req)?;
            let dir = out.unwrap_or_else(|| ws.robot_fmu_dir(&req));
            let report = pack_into(&ws, !no_build, &dir, model.as_ref())?;
            for f in report
                .fmus
                .iter()
                .chain([&report.ssp, &report.calibration_ssp])
            {
                println!("{}", f.display());
            }
        }
        Cmd::Run {
            system,
            start_time,
            stop_time,
            step,
            step_sizes,
            record,
            out,
            jacobi,
            quiet,
            fmu_logging,
            param,
        } => {
            let schedule = match step_sizes {
                Some(v) => StepSchedule::Sizes(v),
                None => StepSchedule::Fixed(step),
            };
            let csv = out.join("results.csv");
            let outcome = run_ssp(
                &system,
                RunOptions {
                    start_time,
                    stop_time,
                    schedule,
                    order: order(jacobi),
                    record,
                    record_nothing: false,
                    progress: !quiet,
                    fmu_logging,
                    parameters: param,
                },
                &csv,
            )
            .context("running the system")?;
            println!(
                "{} steps to t = {} s in {:.3} s wall; {} columns -> {}",
                outcome.stats.steps,
                outcome.stats.end_time,
                outcome.stats.wall_seconds,
                outcome.results.names().len(),
                csv.display()
            );
        }
        Cmd::Demo {
            stop_time,
            step,
            out,
            jacobi,
            quiet,
            repack,
            no_pack,
            calibration,
            recalibrate,
            no_pipeline,
            robot,
            fault,
        } => {
            let req = RobotRequest::from(robot);
            let fmu_dir = robot_fmus(&ws, &req, repack, no_pack)?;
            let out_root = out_root(&req);
            let out = out.unwrap_or_else(|| out_root.join("demo"));
            let calibration = calibration.unwrap_or_else(|| out_root.join("calibration.json"));
            let report = demo(
                &ws,
                &DemoOptions {
                    stop_time,
                    step,
                    out_dir: out,
                    order: order(jacobi),
                    quiet,
                    force_pack: repack,
                    no_pack,
                    calibration_file: calibration,
                    recalibrate,
                    pipeline: !no_pipeline,
                    fmu_dir,
                    faults: fault,
                    ..DemoOptions::default()
                },
            )?;
            match &report.calibration {
                Some(c) => {
                    print!("{}", c.format());
                    println!("wrote {}\n", c.file.display());
                }
                None => println!(
                    "calibration: reusing {} (newer than the packed FMUs; --recalibrate to redo it)\n",
                    report.calibration_file.display()
                ),
            }
            let t = &report.timings;
            println!(
                "default study: {stop_time} s at h = {step} s ({:?}), co-simulation {:.2} s wall \
                 ({:.1}x real time, results.csv written beside it); load {:.2} s; after the run \
                 {:.2} s (metrics {:.2} s + plots {:.2} s of jobs on {} threads); whole demo \
                 {:.1}x real time",
                order(jacobi),
                report.wall_seconds,
                report.simulated_seconds / t.cosim,
                t.load,
                t.post,
                t.metrics,
                t.plots,
                t.threads,
                report.simulated_seconds / t.total,
            );
            print!("{}", report.table);
            for f in &report.files {
                println!("wrote {}", f.display());
            }
        }
        Cmd::BenchDemo {
            stop_time,
            step,
            out,
            json,
            repack,
            no_pack,
            no_pipeline,
        } => {
            let report = bench_demo(
                &ws,
                &BenchOptions {
                    demo: DemoOptions {
                        stop_time,
                        step,
                        out_dir: out,
                        quiet: true,
                        force_pack: repack,
                        no_pack,
                        pipeline: !no_pipeline,
                        ..DemoOptions::default()
                    },
                    ..BenchOptions::default()
                },
            )?;
            print!("{}", report.format());
            if let Some(path) = json {
                std::fs::write(&path, serde_json::to_string_pretty(&report)?)
                    .with_context(|| format!("writing {}", path.display()))?;
            }
        }
        Cmd::Calibrate {
            out,
            temperature_cycle,
            method,
            json,
            quiet,
            no_pack,
            robot,
        } => {
            let req = RobotRequest::from(robot);
            let fmu_dir = robot_fmus(&ws, &req, false, no_pack)?;
            let out = out.unwrap_or_else(|| {
                out_root(&req).join(if temperature_cycle {
                    "calibration_temperature_cycle.json"
                } else {
                    "calibration.json"
                })
            });
            let report = calibrate(
                &ws,
                &CalibrateOptions {
                    out,
                    temperature_cycle,
                    method,
                    quiet,
                    pack_if_needed: !no_pack,
                    fmu_dir,
                    ..CalibrateOptions::default()
                },
            )?;
            print!("{}", report.format());
            println!("wrote {}", report.file.display());
            if let Some(path) = json {
                std::fs::write(&path, serde_json::to_string_pretty(&report)?)
                    .with_context(|| format!("writing {}", path.display()))?;
            }
        }
        Cmd::Placement {
            robot,
            estimator,
            links,
            reach,
            axis_margin,
            bracket,
            out,
            verify,
            seeds,
            stop_time,
            no_build,
        } => {
            let req = RobotRequest::from(robot);
            let out = out.unwrap_or_else(|| out_root(&req).join("placement"));
            let report = harness::placement::run(
                &ws,
                &harness::placement::PlacementOptions {
                    robot: req,
                    estimator: estimator.parse()?,
                    links,
                    mounting: placement::Mounting {
                        reach,
                        axis_margin,
                        bracket,
                    },
                    out,
                    verify,
                    verify_seeds: seeds,
                    stop_time,
                    build: !no_build,
                    ..harness::placement::PlacementOptions::default()
                },
            )?;
            print!("{}", harness::placement::format_report(&report));
            for f in &report.files {
                println!("wrote {}", f.display());
            }
        }
        Cmd::Score(args) => {
            if !harness::score::run_cli(&ws, &args)? {
                return Ok(ExitCode::from(2));
            }
        }
        Cmd::Estimate {
            input,
            out,
            robot,
            estimator,
            calibration,
            param,
            source,
            smooth,
            config,
            no_pack,
            quiet: _,
        } => {
            let req = RobotRequest::from(robot);
            let rts = smooth == Some(harness::estimate::Smooth::Rts);
            // `--smooth rts` runs the estimator crate in-process (the robot's model, no FMU);
            // otherwise the robot's packed FMUs (packed here when stale).
            let (fmu_dir, model) = if rts {
                (ws.fmu_dir(), harness::robots::robot_model(&req)?)
            } else {
                let dir = match robot_fmus(&ws, &req, false, no_pack)? {
                    Some(dir) => dir,
                    None => {
                        if !no_pack && harness::workspace::needs_pack(&ws) {
                            log::info!("target/fmu is missing or stale: packing first");
                            harness::pack::pack(&ws, true)?;
                        }
                        ws.fmu_dir()
                    }
                };
                (dir, None)
            };
            let report = harness::estimate::estimate(&harness::estimate::EstimateOptions {
                input: input.clone(),
                out: out.clone(),
                fmu_dir,
                estimator,
                calibration,
                parameters: param,
                source,
                smooth,
                config,
                robot: model,
            })
            .with_context(|| format!("estimate {}", input.display()))?;
            log::info!(
                "{}: {} rows, {} joints, {} columns{}",
                out.display(),
                report.rows,
                report.joints,
                report.columns,
                if rts {
                    " (filtered and RTS-smoothed)"
                } else {
                    ""
                }
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
