//! The coupled loop trajectory → plant → estimator through the three shared libraries, as a
//! Gauss–Seidel master runs it: at each communication point the trajectory's reference feeds
//! the plant, the plant steps, its sensor outputs feed the estimator, which steps. Connections
//! are made by variable name from the modelDescriptions (`q_d[i]`, `qd_d[i]`, `qdd_d[i]`;
//! `q_meas[i]`, `acc[i].x|y|z`).

use crate::ffi::*;
use crate::fmu::Kind;
use crate::instance::{Instance, Phase};
use crate::md::{BaseType, Causality, Lookup};

/// The three instances and their connections.
#[derive(Debug)]
pub struct Coupled {
    /// `JointTrajectory`.
    pub traj: Instance,
    /// `FlexibleJointArm`.
    pub plant: Instance,
    /// `JointStateEstimator`.
    pub est: Instance,
    traj_to_plant: (Vec<u32>, Vec<u32>),
    plant_to_est: (Vec<u32>, Vec<u32>),
    outputs: [(Vec<u32>, Vec<u32>); 3],
    /// Communication step.
    pub h: f64,
    /// Communication points done.
    pub steps: u64,
}

fn connections(from: &Instance, to: &Instance) -> (Vec<u32>, Vec<u32>) {
    let mut src = Vec::new();
    let mut dst = Vec::new();
    for o in from
        .fmu
        .md
        .filter(|v| v.causality == Causality::Output && v.base_type == BaseType::Real)
    {
        if let Some(i) = to.fmu.md.by_name(&o.name)
            && i.causality == Causality::Input
            && i.base_type == BaseType::Real
        {
            src.push(o.value_reference);
            dst.push(i.value_reference);
        }
    }
    (src, dst)
}

fn outputs(i: &Instance) -> (Vec<u32>, Vec<u32>) {
    (
        i.vrs(Causality::Output, BaseType::Real),
        i.vrs(Causality::Output, BaseType::Integer),
    )
}

fn transfer(from: &mut Instance, to: &mut Instance, (src, dst): &(Vec<u32>, Vec<u32>)) {
    let (s, v) = from.get_real(src);
    from.expect_ok("fmi2GetReal(connected outputs)", s);
    let s = to.set_real(dst, &v);
    to.expect_ok("fmi2SetReal(connected inputs)", s);
}

impl Coupled {
    /// Instantiate the three (names `<prefix>-trajectory` etc.), set the plant's and the
    /// trajectory's `seed`, initialise them in dependency order and hand the plant's initial
    /// measurements to the estimator during its initialization.
    pub fn new(prefix: &str, seed: i32) -> Coupled {
        let mut traj = Instance::new(Kind::Trajectory, &format!("{prefix}-trajectory"));
        let mut plant = Instance::new(Kind::Plant, &format!("{prefix}-plant"));
        let mut est = Instance::new(Kind::Estimator, &format!("{prefix}-estimator"));
        for i in [&mut traj, &mut plant] {
            let vr = i.vr("seed");
            let s = i.set_integer(&[vr], &[seed]);
            i.expect_ok("fmi2SetInteger(seed)", s);
        }
        for i in [&mut traj, &mut plant, &mut est] {
            i.drive(Phase::InitializationMode);
        }
        let traj_to_plant = connections(&traj, &plant);
        let plant_to_est = connections(&plant, &est);
        assert_eq!(traj_to_plant.0.len(), 21, "q_d, qd_d, qdd_d of 7 joints");
        assert_eq!(
            plant_to_est.0.len(),
            49,
            "q_meas, 3 accelerometer and 3 gyroscope axes of 7 links"
        );
        let s = traj.exit();
        traj.expect_ok("fmi2ExitInitializationMode", s);
        transfer(&mut traj, &mut plant, &traj_to_plant);
        let s = plant.exit();
        plant.expect_ok("fmi2ExitInitializationMode", s);
        transfer(&mut plant, &mut est, &plant_to_est);
        let s = est.exit();
        est.expect_ok("fmi2ExitInitializationMode", s);
        let outputs = [outputs(&traj), outputs(&plant), outputs(&est)];
        let h = traj.h;
        Coupled {
            traj,
            plant,
            est,
            traj_to_plant,
            plant_to_est,
            outputs,
            h,
            steps: 0,
        }
    }

    /// One communication step; appends the bits of every Real and Integer output of the three
    /// FMUs after the step to `trace`. Returns the three `fmi2DoStep` statuses.
    pub fn step(&mut self, trace: &mut Vec<u64>) -> [fmi2Status; 3] {
        let t = self.steps as f64 * self.h;
        transfer(&mut self.traj, &mut self.plant, &self.traj_to_plant);
        let sp = self.plant.do_step(t, self.h);
        self.plant.expect_ok("plant fmi2DoStep", sp);
        transfer(&mut self.plant, &mut self.est, &self.plant_to_est);
        let se = self.est.do_step(t, self.h);
        self.est.expect_ok("estimator fmi2DoStep", se);
        let st = self.traj.do_step(t, self.h);
        self.traj.expect_ok("trajectory fmi2DoStep", st);
        self.steps += 1;
        for (inst, (reals, ints)) in [&mut self.traj, &mut self.plant, &mut self.est]
            .into_iter()
            .zip(&self.outputs)
        {
            let (s, r) = inst.get_real(reals);
            inst.expect_ok("fmi2GetReal(outputs)", s);
            trace.extend(r.iter().map(|x| x.to_bits()));
            let (s, n) = inst.get_integer(ints);
            inst.expect_ok("fmi2GetInteger(outputs)", s);
            trace.extend(n.iter().map(|x| u64::from(*x as u32)));
        }
        [st, sp, se]
    }

    /// Terminate the three (statuses checked); they are freed on drop.
    pub fn terminate(&mut self) {
        for i in [&mut self.traj, &mut self.plant, &mut self.est] {
            let s = i.terminate();
            i.expect_ok("fmi2Terminate", s);
        }
    }
}

/// Run the coupled loop for `steps` communication points with `seed`, returning the bit trace
/// of every output after every step.
pub fn run(prefix: &str, seed: i32, steps: usize) -> Vec<u64> {
    let mut c = Coupled::new(prefix, seed);
    let mut trace = Vec::with_capacity(steps * 200);
    for _ in 0..steps {
        c.step(&mut trace);
    }
    c.terminate();
    trace
}
