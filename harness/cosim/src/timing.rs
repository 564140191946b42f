//! Instruments for measuring a master: [`Timed`] wraps a slave and adds up the wall time of
//! its calls, [`PassThrough`] is the cheapest possible in-process slave (a chain of them
//! measures the master's own overhead), and [`thread_cpu_seconds`] reads the calling thread's
//! CPU time.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use crate::master::{Component, Connection, Master, MasterConfig, Order, StepSchedule};
use crate::model_description::{BaseType, Causality, ScalarVariable, Variability};
use crate::slave::{Slave, SlaveError};

/// CPU time of the calling thread (s), from `/proc/thread-self/schedstat` (Linux); `None`
/// elsewhere.
pub fn thread_cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Cumulative wall time of one instance's calls (ns).
#[derive(Debug, Default)]
pub struct CallTimes {
    /// In `do_step`.
    pub do_step_ns: AtomicU64,
    /// In `set_*` and `get_*`.
    pub io_ns: AtomicU64,
    /// Number of `do_step` calls.
    pub steps: AtomicU64,
}

/// A [`Slave`] that forwards every call and adds the wall time of `do_step` and of the value
/// calls to shared [`CallTimes`].
pub struct Timed {
    inner: Box<dyn Slave + Send>,
    times: Arc<CallTimes>,
}

impl Timed {
    /// Wraps `inner`; the times go to the returned handle as well.
    pub fn new(inner: Box<dyn Slave + Send>) -> (Self, Arc<CallTimes>) {
        let times = Arc::new(CallTimes::default());
        (
            Self {
                inner,
                times: times.clone(),
            },
            times,
        )
    }

    fn io<T>(&mut self, f: impl FnOnce(&mut (dyn Slave + Send)) -> T) -> T {
        let t = Instant::now();
        let r = f(&mut *self.inner);
        self.times
            .io_ns
            .fetch_add(t.elapsed().as_nanos() as u64, Ordering::Relaxed);
        r
    }
}

impl Slave for Timed {
    fn instance_name(&self) -> &str {
        self.inner.instance_name()
    }
    fn variables(&self) -> &[ScalarVariable] {
        self.inner.variables()
    }
    fn can_handle_variable_step(&self) -> bool {
        self.inner.can_handle_variable_step()
    }
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), SlaveError> {
        self.inner.setup_experiment(start, stop)
    }
    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> {
        self.inner.enter_initialization_mode()
    }
    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> {
        self.inner.exit_initialization_mode()
    }
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<(), SlaveError> {
        self.io(|s| s.set_real(vr, v))
    }
    fn get_real(&mut self, vr: &[u32], v: &mut [f64]) -> Result<(), SlaveError> {
        self.io(|s| s.get_real(vr, v))
    }
    fn set_integer(&mut self, vr: &[u32], v: &[i32]) -> Result<(), SlaveError> {
        self.io(|s| s.set_integer(vr, v))
    }
    fn get_integer(&mut self, vr: &[u32], v: &mut [i32]) -> Result<(), SlaveError> {
        self.io(|s| s.get_integer(vr, v))
    }
    fn set_boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<(), SlaveError> {
        self.io(|s| s.set_boolean(vr, v))
    }
    fn get_boolean(&mut self, vr: &[u32], v: &mut [bool]) -> Result<(), SlaveError> {
        self.io(|s| s.get_boolean(vr, v))
    }
    fn set_string(&mut self, vr: &[u32], v: &[&str]) -> Result<(), SlaveError> {
        self.inner.set_string(vr, v)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        let start = Instant::now();
        let r = self.inner.do_step(t, h);
        self.times
            .do_step_ns
            .fetch_add(start.elapsed().as_nanos() as u64, Ordering::Relaxed);
        self.times.steps.fetch_add(1, Ordering::Relaxed);
        r
    }
    fn terminate(&mut self) -> Result<(), SlaveError> {
        self.inner.terminate()
    }
}

/// An in-process slave with one Real input `u` and one output `y = u + 1` (set at `do_step`):
/// the cheapest possible component, for measuring the master itself.
pub struct PassThrough {
    name: String,
    vars: Vec<ScalarVariable>,
    u: f64,
    y: f64,
}

impl PassThrough {
    /// An instance called `name`.
    pub fn new(name: impl Into<String>) -> Self {
        let v = |n: &str, vr, causality| ScalarVariable {
            name: n.into(),
            value_reference: vr,
            description: None,
            causality,
            variability: Variability::Continuous,
            initial: None,
            base_type: BaseType::Real,
            start: None,
            unit: None,
            declared_type: None,
            items: Vec::new(),
        };
        Self {
            name: name.into(),
            vars: vec![v("u", 0, Causality::Input), v("y", 1, Causality::Output)],
            u: 0.0,
            y: 0.0,
        }
    }
}

impl Slave for PassThrough {
    fn instance_name(&self) -> &str {
        &self.name
    }
    fn variables(&self) -> &[ScalarVariable] {
        &self.vars
    }
    fn setup_experiment(&mut self, _: f64, _: Option<f64>) -> Result<(), SlaveError> {
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
    fn set_real(&mut self, _: &[u32], v: &[f64]) -> Result<(), SlaveError> {
        if let Some(&u) = v.first() {
            self.u = u;
        }
        Ok(())
    }
    fn get_real(&mut self, _: &[u32], v: &mut [f64]) -> Result<(), SlaveError> {
        if let Some(y) = v.first_mut() {
            *y = self.y;
        }
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64) -> Result<(), SlaveError> {
        self.y = self.u + 1.0;
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
}

/// A Gauss–Seidel chain `p0.y → p1.u → …` of `n` [`PassThrough`]s, recording `record`
/// patterns (none: nothing recorded), initialized and ready to step from t = 0 with h = 1 ms.
pub fn pass_through_chain(n: usize, record: &[&str]) -> Result<Master, crate::MasterError> {
    let components: Vec<Component> = (0..n)
        .map(|i| Component {
            slave: Box::new(PassThrough::new(format!("p{i}"))),
            parameters: vec![],
        })
        .collect();
    chain(components, record)
}

/// A Gauss–Seidel chain of `components` in their order, each one's `y` driving the next one's
/// `u`, recording `record` patterns (none: nothing recorded), initialized and ready to step
/// from t = 0 with h = 1 ms.
pub fn chain(components: Vec<Component>, record: &[&str]) -> Result<Master, crate::MasterError> {
    let names: Vec<String> = components
        .iter()
        .map(|c| c.slave.instance_name().to_owned())
        .collect();
    let connections: Vec<Connection> = names
        .windows(2)
        .map(|w| Connection {
            from_instance: w[0].clone(),
            from_variable: "y".into(),
            to_instance: w[1].clone(),
            to_variable: "u".into(),
        })
        .collect();
    let config = MasterConfig {
        start_time: 0.0,
        stop_time: 1e9,
        schedule: StepSchedule::Fixed(1e-3),
        order: Order::GaussSeidel,
        record: record.iter().map(|s| s.to_string()).collect(),
        record_nothing: record.is_empty(),
        progress: false,
    };
    let mut m = Master::new(components, &connections, config)?;
    let mut r = m.new_results();
    m.initialize(&mut r)?;
    Ok(m)
}
