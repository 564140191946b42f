//! `harness placement`: where to mount the accelerometers (issue 14). For the robot of the
//! request, the sensor layout that minimises the predicted q̈ error of the chosen estimator
//! ([`placement`] crate: linearised measurement model through the chain, steady-state Riccati
//! covariance, averaged over motions sampled within the joint limits; a seeded coordinate
//! descent over admissible points), written as DIR/`layout.json` (the layout file `pack
//! --sensors` takes), DIR/`placement.md` (per link the pose, per joint the predicted q̈ σ of
//! the default and the optimised layout) and DIR/`placement.png` (the same as bars).
//!
//! `--links 2,4,6` (link names or 1-based indices; default: the robot layout's `mounted`
//! links, every link without it) puts sensors on those links only: only their poses are
//! optimised, the prediction runs the other joints encoder-only (`ekf`) or without their rows
//! (`ekf_full`), and layout.json lists them as `mounted` (the plant still simulates a sensor
//! on every link, the unlisted ones at their default pose; the estimators do not read those).
//! A bad list (an unknown link, one given twice, none) is refused before anything is written.
//!
//! Every run also ranks the sensors ([`placement::rank_links`]): a greedy forward selection,
//! for k = 1.. the link whose sensor, at its optimised pose, lowers the mean predicted q̈
//! variance most given the k − 1 chosen before, so that a user with k sensors knows where to
//! put them (placement.md, placement.json, standard output).
//!
//! `--verify` packs the default and the optimised layout (DIR/fmu-default, DIR/fmu; for the
//! default robot target/fmu/default.ssp with the layout and `ekf.sensor_mounted[i]` set as
//! parameters), both with the same links mounted, runs the default study on both for each seed
//! (`harness score`: ekf and kf, the estimators given the true sensors) and appends predicted
//! vs measured q̈ RMSE per joint and the EKF/KF ratios.
//!
//! Collision geometry: the URDF's primitives and its STL meshes, read here
//! ([`crate::robots::load_meshes`], `--package-path`, `ROS_PACKAGE_PATH`); the report says per
//! mesh whether it was read ("mesh not found: URI" keeps that link's previous rule).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context as _;
use kinematics::RobotPreset;
use nalgebra::Vector3;
use placement::{
    Estimator, JointRange, Mounting, Noise, Placement, Predictor, RankStep, Robot, SearchOptions,
    SurfaceRule, optimise_links, rank_links, sample_motions,
};
use plotters::prelude::*;
use robot::RobotModel;
use serde::Serialize;

use crate::pack::pack_into;
use crate::robots::{RobotRequest, preset_joint_params, robot_model};
use crate::score::{ScoreOptions, score};
use crate::workspace::Workspace;

/// Settings of [`run`].
#[derive(Debug, Clone)]
pub struct PlacementOptions {
    /// The robot (its `sensors` file, if any, is the "default" layout compared against).
    pub robot: RobotRequest,
    /// The estimator whose error is minimised.
    pub estimator: Estimator,
    /// `--links`: the links that carry a sensor (names or 1-based indices); `None`: the robot
    /// layout's `mounted` links (every link without a layout file or without the key).
    pub links: Option<Vec<String>>,
    /// Mounting constraints.
    pub mounting: Mounting,
    /// Sampled motions for the prediction.
    pub motions: usize,
    /// Seed of the motions and of the search.
    pub seed: u64,
    /// Output directory.
    pub out: PathBuf,
    /// Pack and co-simulate both layouts.
    pub verify: bool,
    /// Seeds of the verification runs (trajectory and plant).
    pub verify_seeds: Vec<u64>,
    /// Simulated time of each verification run \[s\].
    pub stop_time: f64,
    /// Build the FMU crates before packing (as `pack`).
    pub build: bool,
}

impl Default for PlacementOptions {
    fn default() -> Self {
        Self {
            robot: RobotRequest::default(),
            estimator: Estimator::Ekf,
            links: None,
            mounting: Mounting::default(),
            motions: 32,
            seed: 14,
            out: PathBuf::from("out/placement"),
            verify: false,
            verify_seeds: vec![777, 123, 4242, 1],
            stop_time: 15.0,
            build: true,
        }
    }
}

/// The measured figures of one layout over the verification seeds.
#[derive(Debug, Clone, Serialize)]
pub struct Measured {
    /// Per seed, per joint: the estimator's q̈ RMSE \[rad/s²\].
    pub ekf: Vec<Vec<f64>>,
    /// Per seed, per joint: the KF's q̈ RMSE.
    pub kf: Vec<Vec<f64>>,
}

impl Measured {
    /// Per joint, the RMS over the seeds of the estimator's q̈ RMSE.
    pub fn ekf_rms(&self) -> Vec<f64> {
        rms_over(&self.ekf)
    }

    /// Per joint, the RMS over the seeds of the KF's q̈ RMSE.
    pub fn kf_rms(&self) -> Vec<f64> {
        rms_over(&self.kf)
    }

    /// Per seed `(median, worst)` of the joints' ratio estimator / KF.
    pub fn ratios(&self) -> Vec<(f64, f64)> {
        self.ekf
            .iter()
            .zip(&self.kf)
            .map(|(e, k)| {
                let mut r: Vec<f64> = e.iter().zip(k).map(|(a, b)| a / b).collect();
                r.sort_by(f64::total_cmp);
                (median(&r), *r.last().unwrap_or(&f64::NAN))
            })
            .collect()
    }

    /// Per joint, the ratio estimator / KF of the RMS over the seeds.
    pub fn joint_ratios(&self) -> Vec<f64> {
        self.ekf_rms()
            .iter()
            .zip(rms_over(&self.kf))
            .map(|(a, b)| a / b)
            .collect()
    }
}

fn rms_over(runs: &[Vec<f64>]) -> Vec<f64> {
    let n = runs.first().map_or(0, Vec::len);
    (0..n)
        .map(|j| (runs.iter().map(|r| r[j] * r[j]).sum::<f64>() / runs.len() as f64).sqrt())
        .collect()
}

fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

/// What [`run`] computed and wrote.
#[derive(Debug, Clone, Serialize)]
pub struct PlacementReport {
    /// The robot's name.
    pub robot: String,
    /// Link names 1..n.
    pub links: Vec<String>,
    /// The estimator.
    pub estimator: Estimator,
    /// The mounting constraints.
    pub mounting: Mounting,
    /// Per link 1..n: whether the surface rule applied (collision primitives), or the link
    /// had only meshes (not read) or no collision geometry.
    pub surface: Vec<SurfaceRule>,
    /// Per collision mesh: "link i (NAME): mesh read: …" / "mesh not found: URI" / unreadable.
    pub meshes: Vec<String>,
    /// The optimiser's outcome.
    pub placement: Placement,
    /// Which sensors matter most: step k of the greedy forward selection
    /// ([`placement::rank_links`]); step 0 has none (the KF).
    pub ranking: Vec<RankStep>,
    /// Wall time of the optimisation and the ranking (prediction and search) \[s\].
    pub wall_seconds: f64,
    /// Verification: the default layout's runs.
    pub measured_default: Option<Measured>,
    /// Verification: the optimised layout's runs.
    pub measured: Option<Measured>,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// The robot model of the request (the default robot as its preset's model, so that its
/// layout is [`robot::model::default_layout`] as for any other robot).
fn model_of(req: &RobotRequest) -> anyhow::Result<RobotModel> {
    if let Some(m) = robot_model(req)? {
        return Ok(m);
    }
    let preset = RobotPreset::TableOne;
    Ok(RobotModel::from_chain(
        preset.as_str(),
        &format!("preset {}", preset.as_str()),
        preset.chain(),
        preset_joint_params(preset),
        None,
    )?)
}

/// The placement's view of a robot model.
pub fn placement_robot(model: &RobotModel) -> Robot {
    Robot {
        joints: model.chain.joints.clone(),
        ranges: model
            .joints
            .iter()
            .map(|j| {
                let [lower, upper] = j
                    .limits
                    .position
                    .unwrap_or([-std::f64::consts::PI, std::f64::consts::PI]);
                JointRange {
                    lower,
                    upper,
                    velocity: j.limits.velocity,
                    acceleration: j.limits.acceleration,
                }
            })
            .collect(),
        gravity: model.chain.gravity,
        link_names: model.link_names.clone(),
        collision: model.collision.clone(),
    }
}

/// The layout file (`qddot-layout/1`) of the points, keyed by link name: a pose for each link
/// that has one, and `mounted` (those links) unless every link has one.
pub fn layout_json(links: &[String], points: &[Option<[f64; 3]>]) -> String {
    let mut sensors = serde_json::Map::new();
    for (name, p) in links.iter().zip(points) {
        if let Some(p) = p {
            sensors.insert(
                name.clone(),
                serde_json::json!({ "position": p, "theta": 0.0 }),
            );
        }
    }
    let mut doc = serde_json::json!({
        "format": robot::files::LAYOUT_FORMAT,
        "sensors": sensors,
    });
    if points.iter().any(Option::is_none) {
        let mounted: Vec<&String> = links
            .iter()
            .zip(points)
            .filter(|(_, p)| p.is_some())
            .map(|(l, _)| l)
            .collect();
        doc["mounted"] = serde_json::json!(mounted);
    }
    let mut s = serde_json::to_string_pretty(&doc).unwrap_or_default();
    s.push('\n');
    s
}

/// Computes the placement, writes the files and, with `verify`, co-simulates both layouts.
///
/// # Errors
/// A refused robot, no admissible pose on some link (the error names it), a failing pack or
/// run, a file that cannot be written.
pub fn run(ws: &Workspace, opts: &PlacementOptions) -> anyhow::Result<PlacementReport> {
    let bracket = opts.mounting.bracket;
    if !bracket.is_finite() || bracket < 0.0 {
        anyhow::bail!("--bracket {bracket}: must be a finite distance >= 0 (m)");
    }
    let mut model = model_of(&opts.robot)?;
    let meshes: Vec<String> = crate::robots::load_meshes(&opts.robot, &mut model)
        .iter()
        .map(|m| {
            format!(
                "link {} ({}): {m}",
                m.link + 1,
                model.link_names.get(m.link).map_or("", String::as_str)
            )
        })
        .collect();
    // The default robot: its default study's mounting (target/fmu/default.ssp, the plant's
    // nominal poses) is the layout compared against.
    let default_study = opts.robot.is_default();
    if default_study {
        model.sensors = estimator::config::default_sensor_poses();
    }
    // The links that carry a sensor: checked before anything is written.
    let mounted = match &opts.links {
        Some(keys) => {
            // `--links ""` is no link at all.
            let keys: Vec<String> = if keys.iter().all(|k| k.trim().is_empty()) {
                Vec::new()
            } else {
                keys.iter().map(|k| k.trim().to_owned()).collect()
            };
            robot::files::links_of(&keys, &model.link_names).map_err(|m| {
                let given = keys.join(",");
                let sep = if given.is_empty() { "" } else { " " };
                anyhow::anyhow!("--links{sep}{given}: {m}")
            })?
        }
        None => model.mounted.clone(),
    };
    model.mounted.clone_from(&mounted);
    let robot = placement_robot(&model);
    let surface: Vec<SurfaceRule> = (0..robot.n()).map(|i| robot.surface_rule(i)).collect();
    let start: Vec<Vector3<f64>> = model.sensors.iter().map(|s| s.position()).collect();
    let t0 = Instant::now();
    let motions = sample_motions(&robot.ranges, opts.motions, opts.seed);
    let predictor = Predictor::new(robot, Noise::default(), opts.estimator, motions)?;
    let search = SearchOptions {
        seed: opts.seed,
        ..SearchOptions::default()
    };
    let placement = optimise_links(&predictor, &opts.mounting, &start, &mounted, &search)?;
    let ranking = rank_links(&predictor, &placement)?;
    let wall_seconds = t0.elapsed().as_secs_f64();
    std::fs::create_dir_all(&opts.out)
        .with_context(|| format!("creating {}", opts.out.display()))?;
    let layout = opts.out.join("layout.json");
    std::fs::write(&layout, layout_json(&model.link_names, &placement.points))
        .with_context(|| format!("writing {}", layout.display()))?;
    let mut report = PlacementReport {
        robot: model.name.clone(),
        links: model.link_names.clone(),
        estimator: opts.estimator,
        mounting: opts.mounting,
        surface,
        meshes,
        placement,
        ranking,
        wall_seconds,
        measured_default: None,
        measured: None,
        files: vec![layout.clone()],
    };
    if opts.verify {
        let mut build = opts.build;
        // The systems: the default robot's target/fmu/default.ssp with the optimised layout set
        // on the plant (nominal and true poses, the true ones by `true_layout` as a pack does;
        // the scored estimators are rebound to the plant's true sensors), else the robot packed
        // with each layout.
        let mut systems: Vec<(PathBuf, Vec<String>)> = Vec::new();
        if default_study {
            if crate::workspace::needs_pack(ws) {
                crate::pack::pack(ws, build).context("packing target/fmu")?;
            }
            // The same links mounted in both systems; the optimised poses on those.
            let unmounted: Vec<String> = (0..mounted.len())
                .filter(|&i| !mounted[i])
                .map(|i| format!("ekf.sensor_mounted[{}]=false", i + 1))
                .collect();
            let poses = report.placement.poses();
            let nominal: Vec<kinematics::SensorPose> = poses
                .iter()
                .zip(&model.sensors)
                .map(|(p, d)| p.unwrap_or(*d))
                .collect();
            let truth = robot::model::true_layout(&nominal);
            let mut sets = unmounted.clone();
            for (i, (n, t)) in nominal.iter().zip(&truth).enumerate() {
                if !mounted[i] {
                    continue;
                }
                for (which, p) in [("acc_nominal", n), ("acc_true", t)] {
                    for (field, v) in [
                        ("d", p.d),
                        ("theta", p.theta),
                        ("r", p.r),
                        ("alpha", p.alpha),
                    ] {
                        sets.push(format!("plant.{which}[{}].{field}={v:?}", i + 1));
                    }
                }
            }
            systems.push((ws.default_ssp(), unmounted));
            systems.push((ws.default_ssp(), sets));
        } else {
            let mut opt_req = opts.robot.clone();
            opt_req.sensors = Some(layout.clone());
            let opt_model = robot_model(&opt_req)?.context("the optimised layout's robot")?;
            for (m, dir) in [
                (&model, opts.out.join("fmu-default")),
                (&opt_model, opts.out.join("fmu")),
            ] {
                pack_into(ws, build, &dir, Some(m))
                    .with_context(|| format!("packing {}", dir.display()))?;
                build = false;
                systems.push((dir.join("default.ssp"), Vec::new()));
            }
        }
        let measure = |system: &Path, sets: &[String]| -> anyhow::Result<Measured> {
            let mut out = Measured {
                ekf: Vec::new(),
                kf: Vec::new(),
            };
            for seed in &opts.verify_seeds {
                let mut parameters = vec![
                    format!("trajectory.seed={seed}"),
                    format!("plant.seed={seed}"),
                ];
                parameters.extend(sets.iter().cloned());
                if opts.estimator == Estimator::EkfFull {
                    parameters.push("ekf.estimator=ekf_full".into());
                }
                let r = score(
                    ws,
                    &ScoreOptions {
                        system: Some(system.to_path_buf()),
                        parameters,
                        estimators: Some(vec!["ekf".into(), "kf".into()]),
                        stop_time: Some(opts.stop_time),
                        no_pack: true,
                        ..ScoreOptions::default()
                    },
                )
                .with_context(|| format!("scoring {} (seed {seed})", system.display()))?;
                let qdd = |name: &str| -> anyhow::Result<Vec<f64>> {
                    Ok(r.estimators
                        .get(name)
                        .with_context(|| format!("no {name} in the score"))?
                        .qdd
                        .iter()
                        .map(|s| s.rmse)
                        .collect())
                };
                out.ekf.push(qdd("ekf")?);
                out.kf.push(qdd("kf")?);
            }
            Ok(out)
        };
        report.measured_default = Some(measure(&systems[0].0, &systems[0].1)?);
        report.measured = Some(measure(&systems[1].0, &systems[1].1)?);
    }
    let md = opts.out.join("placement.md");
    std::fs::write(&md, markdown(&report, &model))
        .with_context(|| format!("writing {}", md.display()))?;
    report.files.push(md);
    let png = opts.out.join("placement.png");
    bar_chart(&png, &report).with_context(|| format!("writing {}", png.display()))?;
    report.files.push(png);
    let json = opts.out.join("placement.json");
    std::fs::write(&json, serde_json::to_string_pretty(&report)?)
        .with_context(|| format!("writing {}", json.display()))?;
    report.files.push(json);
    Ok(report)
}

fn fmt_point(p: &[f64; 3]) -> String {
    format!("({:+.3}, {:+.3}, {:+.3})", p[0], p[1], p[2])
}

fn fmt_opt_point(p: &Option<[f64; 3]>) -> String {
    p.as_ref().map_or_else(|| "no sensor".to_owned(), fmt_point)
}

/// The links of a ranking step, `(none: kf)` for step 0.
fn fmt_links(step: &RankStep, names: &[String]) -> String {
    if step.links.is_empty() {
        return "(none: kf)".to_owned();
    }
    step.links
        .iter()
        .map(|&l| {
            let name = &names[l - 1];
            if *name == format!("link{l}") {
                l.to_string()
            } else {
                format!("{l} ({name})")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Worst and median over the joints of the ratio of `sigma` to the KF's.
fn kf_ratios(sigma: &[f64], kf: &[f64]) -> (f64, f64) {
    let r: Vec<f64> = sigma.iter().zip(kf).map(|(a, b)| a / b).collect();
    (r.iter().copied().fold(0.0, f64::max), placement::median(&r))
}

/// The ranking as markdown table rows (header included).
fn ranking_rows(r: &PlacementReport) -> String {
    let mut s = String::new();
    let kf = &r.placement.predicted_kf;
    let _ = writeln!(
        s,
        "| k sensors | links | predicted RMS q̈ σ over the joints | predicted worst q̈ σ | predicted median q̈ σ | worst / KF | median / KF |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for step in &r.ranking {
        let (rw, rm) = kf_ratios(&step.predicted, kf);
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.3} | {:.3} | {rw:.3} | {rm:.3} |",
            step.k(),
            fmt_links(step, &r.links),
            step.objective.sqrt(),
            step.worst(),
            step.median()
        );
    }
    s
}

/// `placement.md`.
pub fn markdown(r: &PlacementReport, model: &RobotModel) -> String {
    let p = &r.placement;
    let mut s = String::new();
    let _ = writeln!(s, "# Sensor placement: {} ({})\n", r.robot, model.source);
    let subset = p.mounted.iter().any(|&m| !m);
    let _ = writeln!(
        s,
        "Estimator `{}`; mountable: within {} m of the link frame's origin, at least {} m off \
         the link's own and the next joint's axis{}. Orientation θ_S = 0 (the default convention). \
         Optimised in {:.2} s ({} layouts evaluated, {} sweeps).\n",
        r.estimator,
        r.mounting.reach,
        r.mounting.axis_margin,
        if r.surface
            .iter()
            .any(|s| matches!(s, SurfaceRule::Primitives { .. }))
        {
            format!(
                "; on a link with collision primitives outside them and within {} m of their \
                 surface (the column \"collision\")",
                r.mounting.bracket
            )
        } else {
            String::new()
        },
        r.wall_seconds,
        p.evaluations,
        p.sweeps
    );
    if subset {
        let listed: Vec<String> = (0..p.mounted.len())
            .filter(|&i| p.mounted[i])
            .map(|i| format!("{} ({})", i + 1, r.links[i]))
            .collect();
        let _ = writeln!(
            s,
            "Sensors on links {} only (`mounted` in layout.json): `ekf` runs the other joints on \
             their encoders (the KF's snap density), `ekf_full` has no rows for the other links \
             (the sensors further out still see their joints; the joints beyond the last sensor \
             are encoder-only). The plant still simulates a sensor on every link; the estimators \
             do not read the unlisted ones. The default layout compared against has its sensors \
             on the same links.\n",
            listed.join(", ")
        );
    }
    let _ = writeln!(s, "## Poses (link frame i, m)\n");
    let _ = writeln!(
        s,
        "| link | default ^iX_S | optimised ^iX_S | |X_S| | collision |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for (i, name) in r.links.iter().enumerate() {
        let norm = p.points[i].map_or(String::new(), |x| {
            format!("{:.3}", (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt())
        });
        let _ = writeln!(
            s,
            "| {} {name} | {} | {} | {norm} | {} |",
            i + 1,
            fmt_opt_point(&p.start[i]),
            fmt_opt_point(&p.points[i]),
            r.surface.get(i).map_or(String::new(), ToString::to_string)
        );
    }
    if !r.meshes.is_empty() {
        let _ = writeln!(s, "\nCollision meshes:\n");
        for m in &r.meshes {
            let _ = writeln!(s, "- {m}");
        }
    }
    let _ = writeln!(s, "\n## Predicted q̈ σ per joint (rad/s²)\n");
    let verify = r.measured.as_ref().zip(r.measured_default.as_ref());
    if verify.is_some() {
        let _ = writeln!(
            s,
            "| joint | predicted KF | predicted default | predicted optimised | measured KF | measured default | measured optimised | optimised: measured/predicted − 1 | EKF/KF default | EKF/KF optimised |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    } else {
        let _ = writeln!(s, "| joint | KF (no sensor) | default | optimised |");
        let _ = writeln!(s, "|---|---|---|---|");
    }
    for j in 0..r.links.len() {
        match verify {
            Some((m, md)) => {
                let (mo, mdf) = (m.ekf_rms()[j], md.ekf_rms()[j]);
                let _ = writeln!(
                    s,
                    "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:+.0} % | {:.3} | {:.3} |",
                    j + 1,
                    p.predicted_kf[j],
                    p.predicted_start[j],
                    p.predicted[j],
                    m.kf_rms()[j],
                    mdf,
                    mo,
                    100.0 * (mo / p.predicted[j] - 1.0),
                    md.joint_ratios()[j],
                    m.joint_ratios()[j]
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "| {} | {:.3} | {:.3} | {:.3} |",
                    j + 1,
                    p.predicted_kf[j],
                    p.predicted_start[j],
                    p.predicted[j]
                );
            }
        }
    }
    let _ = writeln!(
        s,
        "\n## Which sensors matter most\n\nGreedy forward selection over the optimised sensors: \
         step k adds the link whose sensor, at its optimised pose, lowers the mean predicted q̈ \
         variance most given the k − 1 before it (poses not re-optimised per k; ratios per joint \
         to the predicted KF).\n"
    );
    s.push_str(&ranking_rows(r));
    if let Some((m, md)) = verify {
        let _ = writeln!(
            s,
            "\nMeasured: the default study (`harness score`, {} and kf, true sensors), RMS over the \
             seeds' q̈ RMSE. EKF/KF q̈ ratio per seed (median over joints, worst joint):\n",
            r.estimator
        );
        let _ = writeln!(s, "| layout | per seed (median / worst) |");
        let _ = writeln!(s, "|---|---|");
        for (name, mm) in [("default", md), ("optimised", m)] {
            let cells: Vec<String> = mm
                .ratios()
                .iter()
                .map(|(a, b)| format!("{a:.3} / {b:.3}"))
                .collect();
            let _ = writeln!(s, "| {name} | {} |", cells.join(", "));
        }
    }
    s
}

static FONT: std::sync::Once = std::sync::Once::new();

/// `placement.png`: predicted q̈ σ per joint, default vs optimised (and measured, if verified).
fn bar_chart(path: &Path, r: &PlacementReport) -> anyhow::Result<()> {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
    let p = &r.placement;
    let mut series: Vec<(String, Vec<f64>, RGBColor)> = Vec::new();
    if p.mounted.iter().any(|&m| !m) {
        series.push((
            "predicted, no sensor (KF)".into(),
            p.predicted_kf.clone(),
            RGBColor(120, 120, 120),
        ));
    }
    series.extend([
        (
            "predicted, default".into(),
            p.predicted_start.clone(),
            RGBColor(0, 114, 178),
        ),
        (
            "predicted, optimised".into(),
            p.predicted.clone(),
            RGBColor(213, 94, 0),
        ),
    ]);
    if let (Some(m), Some(md)) = (&r.measured, &r.measured_default) {
        series.push((
            "measured, default".into(),
            md.ekf_rms(),
            RGBColor(86, 180, 233),
        ));
        series.push((
            "measured, optimised".into(),
            m.ekf_rms(),
            RGBColor(230, 159, 0),
        ));
    }
    let n = r.links.len();
    let top = series
        .iter()
        .flat_map(|(_, v, _)| v.iter().copied())
        .fold(0.0_f64, f64::max)
        * if series.len() > 4 || p.mounted.iter().any(|&m| !m) {
            1.5 // room for the legend above the bars
        } else {
            1.15
        };
    let root = BitMapBackend::new(path, (900, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "{}: q̈ σ per joint ({}), default vs optimised layout",
                r.robot, r.estimator
            ),
            ("sans-serif", 20),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(0.5f64..n as f64 + 0.5, 0.0..top.max(1e-3))
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc("joint")
        .y_desc("q̈ σ [rad/s²]")
        .x_labels(n)
        .x_label_formatter(&|v| format!("{}", v.round() as i64))
        .disable_x_mesh()
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let k = series.len() as f64;
    let width = 0.8 / k;
    for (si, (label, values, color)) in series.iter().enumerate() {
        let c = *color;
        chart
            .draw_series(values.iter().enumerate().map(|(j, v)| {
                let x0 = j as f64 + 1.0 - 0.4 + si as f64 * width;
                Rectangle::new([(x0, 0.0), (x0 + width * 0.9, *v)], c.filled())
            }))
            .map_err(|e| anyhow::anyhow!("{e}"))?
            .label(label.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], c.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(())
}

/// The command's summary on standard output.
pub fn format_report(r: &PlacementReport) -> String {
    let p = &r.placement;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "placement ({}, {}): optimised and ranked in {:.2} s wall on one core ({} layouts, {} sweeps)",
        r.robot, r.estimator, r.wall_seconds, p.evaluations, p.sweeps
    );
    if p.mounted.iter().any(|&m| !m) {
        let listed: Vec<String> = (0..p.mounted.len())
            .filter(|&i| p.mounted[i])
            .map(|i| (i + 1).to_string())
            .collect();
        let _ = writeln!(
            s,
            "sensors on links {} only ({})",
            listed.join(","),
            match r.estimator {
                Estimator::Ekf => "the other joints encoder-only",
                Estimator::EkfFull => "no rows for the other links",
            }
        );
    }
    // Only robots with collision geometry: the presets' output is what it was.
    if r.surface.iter().any(|x| *x != SurfaceRule::NoGeometry) {
        for (i, rule) in r.surface.iter().enumerate() {
            let _ = writeln!(s, "link {} ({}): {rule}", i + 1, r.links[i]);
        }
        for m in &r.meshes {
            let _ = writeln!(s, "{m}");
        }
    }
    let _ = writeln!(
        s,
        "joint  predicted KF  predicted default  predicted optimised  measured KF  measured default  measured optimised  meas/pred-1  measured EKF/KF"
    );
    for j in 0..r.links.len() {
        let (mk, md, mo) = match (&r.measured_default, &r.measured) {
            (Some(d), Some(m)) => (m.kf_rms()[j], d.ekf_rms()[j], m.ekf_rms()[j]),
            _ => (f64::NAN, f64::NAN, f64::NAN),
        };
        let _ = writeln!(
            s,
            "{:>5}  {:>12.3}  {:>17.3}  {:>19.3}  {:>11.3}  {:>16.3}  {:>18.3}  {:>+10.0} %  {:>15.3}",
            j + 1,
            p.predicted_kf[j],
            p.predicted_start[j],
            p.predicted[j],
            mk,
            md,
            mo,
            100.0 * (mo / p.predicted[j] - 1.0),
            mo / mk
        );
    }
    for (name, m) in [("default", &r.measured_default), ("optimised", &r.measured)] {
        if let Some(m) = m {
            let cells: Vec<String> = m
                .ratios()
                .iter()
                .map(|(a, b)| format!("{a:.3}/{b:.3}"))
                .collect();
            let _ = writeln!(
                s,
                "EKF/KF q̈ ratio, {name} layout, per seed (median/worst joint): {}",
                cells.join("  ")
            );
        }
    }
    let _ = writeln!(
        s,
        "which sensors matter most (greedy: each step adds the link lowering the mean predicted q̈ variance most):"
    );
    let _ = writeln!(
        s,
        "{:>9}  {:<28}  {:>11}  {:>13}  {:>14}  {:>10}  {:>11}",
        "k sensors",
        "links",
        "pred. RMS σ",
        "pred. worst σ",
        "pred. median σ",
        "worst / KF",
        "median / KF"
    );
    for step in &r.ranking {
        let (rw, rm) = kf_ratios(&step.predicted, &p.predicted_kf);
        let _ = writeln!(
            s,
            "{:>9}  {:<28}  {:>11.3}  {:>13.3}  {:>14.3}  {:>10.3}  {:>11.3}",
            step.k(),
            fmt_links(step, &r.links),
            step.objective.sqrt(),
            step.worst(),
            step.median(),
            rw,
            rm
        );
    }
    s
}
