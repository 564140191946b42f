//! Shared test support: in-process slaves and the C test FMU (tests/fixtures/c-fmu).
#![allow(dead_code)]
#![allow(clippy::unwrap_used)] // test support may unwrap

use std::path::{Path, PathBuf};
use std::process::Command;

use cosim::model_description::{BaseType, Causality, Initial, ScalarVariable, Variability};
use cosim::{Slave, SlaveError};

/// `tests/fixtures/c-fmu` of the workspace (this file serves the tests of `cosim` and of
/// `harness`: the first ancestor of the package holding it).
pub fn fixture_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .map(|d| d.join("tests/fixtures/c-fmu"))
        .find(|d| d.is_dir())
        .expect("tests/fixtures/c-fmu in an ancestor of the package")
}

/// Compiles `first_order.c` with the system C compiler (`$CC` or `cc`) and zips it into
/// `<dir>/FirstOrder.fmu`. `edit_xml` may alter the modelDescription.
pub fn build_c_fmu(
    dir: &Path,
    cflags: &[&str],
    edit_xml: impl FnOnce(String) -> String,
) -> PathBuf {
    let so = dir.join("FirstOrder.so");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let out = Command::new(&cc)
        .args(["-shared", "-fPIC", "-O2", "-Wall", "-o"])
        .arg(&so)
        .arg(fixture_dir().join("first_order.c"))
        .args(cflags)
        .arg("-lm")
        .output()
        .expect("a C compiler ($CC or cc) is needed for the C FMU tests");
    assert!(
        out.status.success(),
        "cc failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let xml = std::fs::read_to_string(fixture_dir().join("modelDescription.xml")).unwrap();
    let xml = edit_xml(xml);
    let so = std::fs::read(&so).unwrap();
    let fmu = dir.join("FirstOrder.fmu");
    cosim::archive::write_fmu(
        &cosim::archive::FmuContents {
            model_description: &xml,
            binaries: vec![(cosim::archive::Platform::Linux64, &so)],
            documentation: Some("<html><body>FirstOrder</body></html>"),
            resources: Vec::new(),
        },
        &fmu,
    )
    .unwrap();
    fmu
}

fn var(name: &str, vr: u32, ty: BaseType, causality: Causality) -> ScalarVariable {
    ScalarVariable {
        name: name.into(),
        value_reference: vr,
        description: None,
        causality,
        variability: match (ty, causality) {
            (_, Causality::Parameter) => Variability::Fixed,
            (BaseType::Real, _) => Variability::Continuous,
            _ => Variability::Discrete,
        },
        initial: None::<Initial>,
        base_type: ty,
        start: None,
        unit: None,
        declared_type: None,
        items: Vec::new(),
    }
}

/// Every call made on an in-process slave, for order checks.
pub type CallLog = std::sync::Arc<std::sync::Mutex<Vec<String>>>;

/// Output `y = offset + slope·t`, evaluated at the end of each step (so after
/// `doStep(t, h)` it is `offset + slope·(t + h)`, and after initialization `offset + slope·t0`).
pub struct Ramp {
    pub name: String,
    pub vars: Vec<ScalarVariable>,
    pub t: f64,
    pub slope: f64,
    pub offset: f64,
    pub log: Option<CallLog>,
}

impl Ramp {
    pub fn new(name: &str, slope: f64) -> Self {
        Self {
            name: name.into(),
            vars: vec![
                var("y", 0, BaseType::Real, Causality::Output),
                var("offset", 1, BaseType::Real, Causality::Parameter),
            ],
            t: 0.0,
            slope,
            offset: 0.0,
            log: None,
        }
    }
}

impl Slave for Ramp {
    fn instance_name(&self) -> &str {
        &self.name
    }
    fn variables(&self) -> &[ScalarVariable] {
        &self.vars
    }
    fn setup_experiment(&mut self, start: f64, _stop: Option<f64>) -> Result<(), SlaveError> {
        self.t = start;
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<(), SlaveError> {
        for (r, x) in vr.iter().zip(v) {
            match r {
                1 => self.offset = *x,
                _ => {
                    return Err(SlaveError::local(
                        "fmi2SetReal",
                        format!("vr {r} not settable"),
                    ));
                }
            }
        }
        Ok(())
    }
    fn get_real(&mut self, vr: &[u32], v: &mut [f64]) -> Result<(), SlaveError> {
        for (r, x) in vr.iter().zip(v) {
            *x = match r {
                0 => self.offset + self.slope * self.t,
                1 => self.offset,
                _ => return Err(SlaveError::local("fmi2GetReal", "bad vr")),
            };
        }
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        if let Some(l) = &self.log {
            l.lock().unwrap().push(format!("{}.doStep({t})", self.name));
        }
        self.t = t + h;
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
}

/// In-process twin of the C FMU's core: `y' = u − y`, `y(t+h) = u + (y − u)·e^(−h)`;
/// Real vrs u=0, y=1, y0=2, fail_time=3. Optionally refuses variable steps and logs calls.
pub struct FirstOrder {
    pub name: String,
    pub vars: Vec<ScalarVariable>,
    pub u: f64,
    pub y: f64,
    pub y0: f64,
    pub fail_time: f64,
    pub time: f64,
    pub variable_step: bool,
    pub log: Option<CallLog>,
}

impl FirstOrder {
    pub fn new(name: &str) -> Self {
        Self {
            name: name.into(),
            vars: vec![
                var("u", 0, BaseType::Real, Causality::Input),
                var("y", 1, BaseType::Real, Causality::Output),
                var("y0", 2, BaseType::Real, Causality::Parameter),
                var("fail_time", 3, BaseType::Real, Causality::Parameter),
            ],
            u: 0.0,
            y: 0.0,
            y0: 0.0,
            fail_time: f64::INFINITY,
            time: 0.0,
            variable_step: true,
            log: None,
        }
    }
}

impl Slave for FirstOrder {
    fn instance_name(&self) -> &str {
        &self.name
    }
    fn variables(&self) -> &[ScalarVariable] {
        &self.vars
    }
    fn can_handle_variable_step(&self) -> bool {
        self.variable_step
    }
    fn setup_experiment(&mut self, start: f64, _stop: Option<f64>) -> Result<(), SlaveError> {
        self.time = start;
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> {
        self.y = self.y0;
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> {
        self.y = self.y0;
        Ok(())
    }
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<(), SlaveError> {
        for (r, x) in vr.iter().zip(v) {
            match r {
                0 => self.u = *x,
                2 => self.y0 = *x,
                3 => self.fail_time = *x,
                _ => {
                    return Err(SlaveError::local(
                        "fmi2SetReal",
                        format!("vr {r} not settable"),
                    ));
                }
            }
        }
        Ok(())
    }
    fn get_real(&mut self, vr: &[u32], v: &mut [f64]) -> Result<(), SlaveError> {
        for (r, x) in vr.iter().zip(v) {
            *x = match r {
                0 => self.u,
                1 => self.y,
                2 => self.y0,
                3 => self.fail_time,
                _ => return Err(SlaveError::local("fmi2GetReal", "bad vr")),
            };
        }
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        if let Some(l) = &self.log {
            l.lock().unwrap().push(format!("{}.doStep({t})", self.name));
        }
        if t >= self.fail_time {
            return Err(SlaveError {
                call: "fmi2DoStep",
                status: cosim::Status::Error,
                message: format!("fail_time {} reached", self.fail_time),
            });
        }
        self.y = self.u + (self.y - self.u) * (-h).exp();
        self.time = t + h;
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
}
