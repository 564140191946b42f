//! The co-simulation master: fixed (or variable) communication steps, Gauss–Seidel or Jacobi.
//!
//! # Time grid
//! With a fixed step h the communication points are `t_k = t0 + k·h` (computed from k, so no
//! drift accumulates), and the last point is exactly the stop time: a point within 1e-6·h of
//! the stop time is snapped to it; if `(stop − t0)/h` is not an integer the last step is
//! shorter, unless some slave cannot handle variable steps, in which case the run stops at
//! the last full step (with a warning, like fmpy). A variable schedule is a list of step
//! sizes (the last one repeats) or a function `(k, t_k) ↦ h_k`.
//!
//! # Step order
//! Components are sorted topologically along the connections (producer before consumer; ties
//! and cycles keep declaration order; a cycle is reported with a warning, and a consumer that
//! comes before its producer sees the producer's previous output).
//!
//! **Gauss–Seidel** (default). At communication point `t_k`, for each component in
//! topological order: set its inputs from its producers' *current* outputs, call
//! `doStep(t_k, h_k)`, then get its outputs. A producer has already stepped, so its consumer
//! receives the producer's NEW output (the value at `t_{k+1}`) within the same step.
//!
//! **Jacobi** (`--jacobi`, what fmpy.ssp and libcosim's fixed-step algorithm do): at `t_k`,
//! first set every component's inputs from the outputs at `t_k`, then step every component,
//! then get every output. A consumer sees its producer's value one communication step older
//! than under Gauss–Seidel.
//!
//! # Initialization
//! For each component: `setupExperiment(t0, stop)`, parameters (`set_*` in Instantiated),
//! `enterInitializationMode`. Then, in topological order, inputs are set from the producers'
//! initial outputs and the component's outputs are read. Then `exitInitializationMode` for all,
//! outputs are read again and the row at `t0` is recorded. This is the same for both orders.
//!
//! # Errors
//! A failing call ends the run with [`MasterError::Slave`], naming the instance, the FMI call,
//! the status and the communication point; the rows recorded so far stay in the [`Results`]
//! (see [`crate::system`] for the CSV flush).

mod pipeline;

use std::collections::{BTreeSet, HashMap};
use std::time::{Duration, Instant};

use crate::model_description::{BaseType, Causality};
use crate::results::{NoSink, Results, RowSink, glob_match};
use crate::slave::{Slave, SlaveError, Status};

/// The step order within one communication step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum Order {
    /// Sequential along the connections; consumers see new outputs (see module docs).
    #[default]
    GaussSeidel,
    /// Parallel: every component sees the outputs of the previous communication point.
    Jacobi,
}

/// How communication step sizes are chosen.
pub enum StepSchedule {
    /// `t_k = t0 + k·h`.
    Fixed(f64),
    /// `h_k = sizes[min(k, len − 1)]`.
    Sizes(Vec<f64>),
    /// `h_k = f(k, t_k)`.
    Function(Box<dyn FnMut(usize, f64) -> f64 + Send>),
}

impl std::fmt::Debug for StepSchedule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Fixed(h) => write!(f, "Fixed({h})"),
            Self::Sizes(v) => write!(f, "Sizes({v:?})"),
            Self::Function(_) => f.write_str("Function(..)"),
        }
    }
}

impl StepSchedule {
    /// The end of communication step `k` (0-based) from `t`, with the run starting at `t0`
    /// and stopping at `stop`, and the time tolerance `1e-6 h` of that step: `None` at the
    /// end of the run, or when the last step would have to be shorter and not every FMU can
    /// take a variable step (logged). The last step ends exactly at `stop`.
    pub(crate) fn next_step(
        &mut self,
        (t0, k, t, stop): (f64, usize, f64, f64),
        all_can_vary: bool,
    ) -> Result<Option<(f64, f64)>, MasterError> {
        let nominal = match self {
            StepSchedule::Fixed(h) => t0 + (k + 1) as f64 * *h - t,
            StepSchedule::Sizes(v) => v[k.min(v.len() - 1)],
            StepSchedule::Function(f) => f(k, t),
        };
        if !(nominal > 0.0 && nominal.is_finite()) {
            return Err(MasterError::Config(format!(
                "step {k} at t = {t}: step size must be > 0, got {nominal}"
            )));
        }
        let tol = 1e-6 * nominal;
        if t >= stop - tol {
            return Ok(None);
        }
        let mut t_next = match self {
            StepSchedule::Fixed(h) => t0 + (k + 1) as f64 * *h,
            _ => t + nominal,
        };
        if t_next >= stop - tol {
            if t_next > stop + tol && !all_can_vary {
                log::warn!(
                    "stopping at t = {t}: the last step to {stop} would be shorter than {nominal} \
                     and not every FMU can handle a variable communication step size"
                );
                return Ok(None);
            }
            t_next = stop;
        }
        Ok(Some((t_next, tol)))
    }
}

/// A parameter value from an SSP binding or the command line.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum ParameterValue {
    /// `ssv:Real`.
    Real(f64),
    /// `ssv:Integer`.
    Integer(i32),
    /// `ssv:Boolean`.
    Boolean(bool),
    /// `ssv:String`.
    String(String),
}

/// `from_instance.from_variable → to_instance.to_variable`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Connection {
    /// Producer instance.
    pub from_instance: String,
    /// Producer variable (an output).
    pub from_variable: String,
    /// Consumer instance.
    pub to_instance: String,
    /// Consumer variable (an input).
    pub to_variable: String,
}

/// A slave plus the parameters to set before initialization.
pub struct Component {
    /// The slave (an FMU instance or an in-process model).
    pub slave: Box<dyn Slave + Send>,
    /// Parameters set in Instantiated, after `setupExperiment`.
    pub parameters: Vec<(String, ParameterValue)>,
}

/// Run settings.
#[derive(Debug)]
pub struct MasterConfig {
    /// Start time t0.
    pub start_time: f64,
    /// Stop time.
    pub stop_time: f64,
    /// Step sizes.
    pub schedule: StepSchedule,
    /// Gauss–Seidel or Jacobi.
    pub order: Order,
    /// Name patterns of recorded variables (see [`glob_match`]); each pattern is tried on the
    /// full name `instance.variable` and on the bare variable name. Empty: every output
    /// (unless `record_nothing`).
    pub record: Vec<String>,
    /// Record no variable at all (rows hold `time` only); `record` must then be empty.
    pub record_nothing: bool,
    /// Show a progress bar when the run lasts more than a second of wall time.
    pub progress: bool,
}

impl Default for MasterConfig {
    fn default() -> Self {
        Self {
            start_time: 0.0,
            stop_time: 1.0,
            schedule: StepSchedule::Fixed(1e-3),
            order: Order::GaussSeidel,
            record: Vec::new(),
            record_nothing: false,
            progress: false,
        }
    }
}

/// A failed run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MasterError {
    /// The system or the settings are inconsistent.
    #[error("{0}")]
    Config(String),
    /// An FMI call failed.
    #[error("instance {instance:?}: {call} returned {status} at t = {time} s{}", if message.is_empty() { String::new() } else { format!(": {message}") })]
    Slave {
        /// The instance name.
        instance: String,
        /// The FMI function.
        call: &'static str,
        /// Its status.
        status: Status,
        /// The communication point (t_k of the step, or t0 during initialization).
        time: f64,
        /// The FMU's last logged problem, if any.
        message: String,
    },
}

impl MasterError {
    fn slave(instance: &str, time: f64, e: SlaveError) -> Self {
        // An FMU's message often starts with the call's name, which the error names already.
        let message = match e.message.strip_prefix(e.call) {
            Some(rest) if rest.starts_with(": ") => rest[2..].to_owned(),
            _ => e.message,
        };
        Self::Slave {
            instance: instance.to_owned(),
            call: e.call,
            status: e.status,
            time,
            message,
        }
    }
}

/// Where an input value, or a recorded run of values, is read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Src {
    /// `(node, slot)`: a slot of the output port of a node stepped by the same thread.
    Port(usize, usize),
    /// An offset into the snapshot of the outputs another thread stepped (stage 2 of
    /// [`Master::run_pipelined`], which reads stage 1's outputs from it).
    Shadow(usize),
}

/// Values read from (outputs) or written to (inputs) one slave, per access type.
#[derive(Default)]
struct Port<T> {
    vrs: Vec<u32>,
    vals: Vec<T>,
    /// For inputs: where each value comes from.
    src: Vec<Src>,
}

impl<T: Copy + Default> Port<T> {
    fn add_output(&mut self, vr: u32) -> usize {
        self.vrs.push(vr);
        self.vals.push(T::default());
        self.vrs.len() - 1
    }

    fn add_input(&mut self, vr: u32, src: Src) {
        self.vrs.push(vr);
        self.vals.push(T::default());
        self.src.push(src);
    }
}

struct Node {
    name: String,
    slave: Box<dyn Slave + Send>,
    parameters: Vec<(String, ParameterValue)>,
    out_r: Port<f64>,
    out_i: Port<i32>,
    out_b: Port<bool>,
    in_r: Port<f64>,
    in_i: Port<i32>,
    in_b: Port<bool>,
}

impl Node {
    /// `set_*` of the input buffers (already gathered).
    fn push_inputs(&mut self) -> Result<(), SlaveError> {
        if !self.in_r.vrs.is_empty() {
            self.slave.set_real(&self.in_r.vrs, &self.in_r.vals)?;
        }
        if !self.in_i.vrs.is_empty() {
            self.slave.set_integer(&self.in_i.vrs, &self.in_i.vals)?;
        }
        if !self.in_b.vrs.is_empty() {
            self.slave.set_boolean(&self.in_b.vrs, &self.in_b.vals)?;
        }
        Ok(())
    }

    /// `get_*` into the output buffers.
    fn pull_outputs(&mut self) -> Result<(), SlaveError> {
        if !self.out_r.vrs.is_empty() {
            self.slave.get_real(&self.out_r.vrs, &mut self.out_r.vals)?;
        }
        if !self.out_i.vrs.is_empty() {
            self.slave
                .get_integer(&self.out_i.vrs, &mut self.out_i.vals)?;
        }
        if !self.out_b.vrs.is_empty() {
            self.slave
                .get_boolean(&self.out_b.vrs, &mut self.out_b.vals)?;
        }
        Ok(())
    }

    /// The sources of the three input ports (Real, Integer, Boolean).
    fn sources(&self) -> [Vec<Src>; 3] {
        [
            self.in_r.src.clone(),
            self.in_i.src.clone(),
            self.in_b.src.clone(),
        ]
    }

    fn set_sources(&mut self, [r, i, b]: [Vec<Src>; 3]) {
        self.in_r.src = r;
        self.in_i.src = i;
        self.in_b.src = b;
    }
}

/// Gathers the inputs of `nodes[n]` from their sources (output ports of `nodes`, or `shadow`:
/// Integers and Booleans travel there as f64) and pushes them (`fmi2Set*`). The one input
/// path of the sequential and the pipelined runs. Allocates nothing.
fn set_inputs(nodes: &mut [Node], n: usize, shadow: &[f64]) -> Result<(), SlaveError> {
    // Index loops: the producers and the consumer are disjoint borrows of `nodes`.
    for j in 0..nodes[n].in_r.src.len() {
        nodes[n].in_r.vals[j] = match nodes[n].in_r.src[j] {
            Src::Port(p, s) => nodes[p].out_r.vals[s],
            Src::Shadow(o) => shadow[o],
        };
    }
    for j in 0..nodes[n].in_i.src.len() {
        nodes[n].in_i.vals[j] = match nodes[n].in_i.src[j] {
            Src::Port(p, s) => nodes[p].out_i.vals[s],
            // Integers travel exactly as f64.
            Src::Shadow(o) => shadow[o] as i32,
        };
    }
    for j in 0..nodes[n].in_b.src.len() {
        nodes[n].in_b.vals[j] = match nodes[n].in_b.src[j] {
            Src::Port(p, s) => nodes[p].out_b.vals[s],
            Src::Shadow(o) => shadow[o] != 0.0,
        };
    }
    nodes[n].push_inputs()
}

/// One Gauss–Seidel communication step of `nodes[n]`: inputs, `doStep(t, h)`, outputs.
fn step_node(
    nodes: &mut [Node],
    n: usize,
    shadow: &[f64],
    t: f64,
    h: f64,
) -> Result<(), MasterError> {
    let r = set_inputs(nodes, n, shadow)
        .and_then(|()| nodes[n].slave.do_step(t, h))
        .and_then(|()| nodes[n].pull_outputs());
    r.map_err(|e| MasterError::slave(&nodes[n].name, t, e))
}

/// The type a variable's values travel as between slaves ([`BaseType::access_type`]): Real,
/// Integer (Enumerations too) or Boolean; `None` for a String, which the master neither
/// connects nor records. Only these three are ever stored in the plan, so a `match` on a
/// stored type takes every type but Real and Boolean as Integer.
fn kind_of(t: BaseType) -> Option<BaseType> {
    match t.access_type() {
        BaseType::String => None,
        other => Some(other),
    }
}

/// A run of consecutive recorded columns, read with one slice copy: `len` values of an
/// output port from slot `first`, or `len` values of the shadow snapshot from `first`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Piece {
    src: PieceSrc,
    len: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PieceSrc {
    /// `(node, access type, first slot)`.
    Port(usize, BaseType, usize),
    /// First offset in the shadow snapshot.
    Shadow(usize),
}

/// Merges the recorded columns `(node, access type, slot)`, in column order, into runs of
/// consecutive slots of one port.
fn record_pieces(columns: &[(usize, BaseType, usize)]) -> Vec<Piece> {
    let mut pieces: Vec<Piece> = Vec::new();
    for &(node, kind, slot) in columns {
        match pieces.last_mut() {
            Some(Piece {
                src: PieceSrc::Port(n, k, first),
                len,
            }) if *n == node && *k == kind && *first + *len == slot => *len += 1,
            _ => pieces.push(Piece {
                src: PieceSrc::Port(node, kind, slot),
                len: 1,
            }),
        }
    }
    pieces
}

/// Appends one row of recorded values (without the time) to `out`: a few slice copies from
/// the output ports of `nodes` and from `shadow`. The one recording path of the sequential
/// and the pipelined runs.
fn record_row(pieces: &[Piece], nodes: &[Node], shadow: &[f64], out: &mut Vec<f64>) {
    for p in pieces {
        match p.src {
            PieceSrc::Shadow(first) => out.extend_from_slice(&shadow[first..first + p.len]),
            PieceSrc::Port(n, kind, first) => {
                let node = &nodes[n];
                let span = first..first + p.len;
                match kind {
                    BaseType::Real => out.extend_from_slice(&node.out_r.vals[span]),
                    BaseType::Boolean => out.extend(
                        node.out_b.vals[span]
                            .iter()
                            .map(|&v| f64::from(u8::from(v))),
                    ),
                    // Integer (see `kind_of`).
                    _ => out.extend(node.out_i.vals[span].iter().map(|&v| f64::from(v))),
                }
            }
        }
    }
}

/// Statistics of a finished run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RunStats {
    /// Communication steps taken.
    pub steps: usize,
    /// Last communication point reached.
    pub end_time: f64,
    /// Wall-clock time of the stepping loop (initialization included).
    pub wall_seconds: f64,
}

/// The master: owns the slaves, the connection plan and the preallocated value buffers.
pub struct Master {
    nodes: Vec<Node>,
    order: Vec<usize>,
    kinds: Vec<BaseType>,
    pieces: Vec<Piece>,
    column_names: Vec<String>,
    config: MasterConfig,
    all_can_vary: bool,
}

impl std::fmt::Debug for Master {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Master")
            .field("order", &self.order_names())
            .field("columns", &self.column_names)
            .field("config", &self.config)
            .finish()
    }
}

impl Master {
    /// Resolves names to value references, sorts the components and plans the buffers.
    pub fn new(
        components: Vec<Component>,
        connections: &[Connection],
        config: MasterConfig,
    ) -> Result<Self, MasterError> {
        let cfg = |m: String| MasterError::Config(m);
        if config
            .stop_time
            .partial_cmp(&config.start_time)
            .is_none_or(|o| o.is_lt())
            || !config.start_time.is_finite()
            || !config.stop_time.is_finite()
        {
            return Err(cfg(format!(
                "stop time {} must be finite and not before start time {}",
                config.stop_time, config.start_time
            )));
        }
        match &config.schedule {
            StepSchedule::Fixed(h) if !(*h > 0.0 && h.is_finite()) => {
                return Err(cfg(format!("communication step must be > 0, got {h}")));
            }
            StepSchedule::Sizes(v)
                if v.is_empty() || v.iter().any(|h| !(*h > 0.0 && h.is_finite())) =>
            {
                return Err(cfg(
                    "step size list must be non-empty with every h > 0".into()
                ));
            }
            _ => {}
        }
        let mut nodes: Vec<Node> = components
            .into_iter()
            .map(|c| Node {
                name: c.slave.instance_name().to_owned(),
                slave: c.slave,
                parameters: c.parameters,
                out_r: Port::default(),
                out_i: Port::default(),
                out_b: Port::default(),
                in_r: Port::default(),
                in_i: Port::default(),
                in_b: Port::default(),
            })
            .collect();
        let mut index = HashMap::new();
        for (i, n) in nodes.iter().enumerate() {
            if index.insert(n.name.clone(), i).is_some() {
                return Err(cfg(format!("duplicate instance name {:?}", n.name)));
            }
        }
        let all_can_vary = nodes.iter().all(|n| n.slave.can_handle_variable_step());

        // Output slots, deduplicated per (node, kind, vr).
        let mut out_slot: HashMap<(usize, BaseType, u32), usize> = HashMap::new();
        let mut slot = |nodes: &mut [Node], node: usize, kind: BaseType, vr: u32| -> usize {
            *out_slot
                .entry((node, kind, vr))
                .or_insert_with(|| match kind {
                    BaseType::Real => nodes[node].out_r.add_output(vr),
                    BaseType::Boolean => nodes[node].out_b.add_output(vr),
                    _ => nodes[node].out_i.add_output(vr),
                })
        };

        let lookup = |nodes: &[Node],
                      inst: &str,
                      var: &str|
         -> Result<(usize, u32, BaseType, Causality), MasterError> {
            let &i = index
                .get(inst)
                .ok_or_else(|| cfg(format!("connection names unknown instance {inst:?}")))?;
            let v = nodes[i]
                .slave
                .variables()
                .iter()
                .find(|v| v.name == var)
                .ok_or_else(|| cfg(format!("instance {inst:?} has no variable {var:?}")))?;
            let k = kind_of(v.base_type).ok_or_else(|| {
                cfg(format!(
                    "{inst}.{var}: String variables cannot be connected"
                ))
            })?;
            Ok((i, v.value_reference, k, v.causality))
        };

        let mut edges = BTreeSet::new();
        let mut seen_inputs = HashMap::new();
        for c in connections {
            let (p, pvr, pk, pc) = lookup(&nodes, &c.from_instance, &c.from_variable)?;
            let (q, qvr, qk, qc) = lookup(&nodes, &c.to_instance, &c.to_variable)?;
            let what = format!(
                "{}.{} -> {}.{}",
                c.from_instance, c.from_variable, c.to_instance, c.to_variable
            );
            if pk != qk {
                return Err(cfg(format!("{what}: type mismatch ({pk:?} to {qk:?})")));
            }
            if qc != Causality::Input {
                return Err(cfg(format!(
                    "{what}: the end is not an input (causality {qc})"
                )));
            }
            if !matches!(
                pc,
                Causality::Output
                    | Causality::Parameter
                    | Causality::CalculatedParameter
                    | Causality::Local
            ) {
                log::warn!("{what}: the start has causality {pc}");
            }
            if let Some(prev) = seen_inputs.insert((q, qk, qvr), what.clone()) {
                return Err(cfg(format!("{what}: input already driven by {prev}")));
            }
            let s = slot(&mut nodes, p, pk, pvr);
            match qk {
                BaseType::Real => nodes[q].in_r.add_input(qvr, Src::Port(p, s)),
                BaseType::Boolean => nodes[q].in_b.add_input(qvr, Src::Port(p, s)),
                _ => nodes[q].in_i.add_input(qvr, Src::Port(p, s)),
            }
            if p != q {
                edges.insert((p, q));
            }
        }

        let order = topological_order(nodes.len(), &edges, &nodes);

        // Recorded columns, in declaration order of instances then variables.
        let prefix = nodes.len() > 1;
        let mut columns = Vec::new();
        let mut column_names = Vec::new();
        let mut matched = vec![false; config.record.len()];
        if config.record_nothing && !config.record.is_empty() {
            return Err(cfg(format!(
                "record_nothing with record patterns {:?}",
                config.record
            )));
        }
        for i in (0..nodes.len()).filter(|_| !config.record_nothing) {
            let vars: Vec<_> = nodes[i]
                .slave
                .variables()
                .iter()
                .map(|v| (v.name.clone(), v.value_reference, v.base_type, v.causality))
                .collect();
            for (name, vr, ty, causality) in vars {
                let full = format!("{}.{}", nodes[i].name, name);
                let wanted = if config.record.is_empty() {
                    causality == Causality::Output
                } else {
                    let mut any = false;
                    for (m, p) in matched.iter_mut().zip(&config.record) {
                        if glob_match(p, &full) || glob_match(p, &name) {
                            *m = true;
                            any = true;
                        }
                    }
                    any
                };
                if !wanted {
                    continue;
                }
                let Some(kind) = kind_of(ty) else {
                    log::warn!("{full}: String variables are not recorded");
                    continue;
                };
                let idx = slot(&mut nodes, i, kind, vr);
                columns.push((i, kind, idx));
                column_names.push(if prefix { full } else { name });
            }
        }
        for (m, p) in matched.iter().zip(&config.record) {
            if !m {
                log::warn!("record pattern {p:?} matches no variable");
            }
        }
        Ok(Self {
            nodes,
            order,
            kinds: columns.iter().map(|c| c.1).collect(),
            pieces: record_pieces(&columns),
            column_names,
            config,
            all_can_vary,
        })
    }

    /// Instance names in step order.
    pub fn order_names(&self) -> Vec<&str> {
        self.order
            .iter()
            .map(|&i| self.nodes[i].name.as_str())
            .collect()
    }

    /// Names of the recorded columns (without `time`).
    pub fn column_names(&self) -> &[String] {
        &self.column_names
    }

    /// The run settings.
    pub fn config(&self) -> &MasterConfig {
        &self.config
    }

    /// An empty [`Results`] with this master's columns.
    pub fn new_results(&self) -> Results {
        Results::new(self.column_names.clone(), self.kinds.clone())
    }

    fn set_inputs(&mut self, n: usize) -> Result<(), SlaveError> {
        set_inputs(&mut self.nodes, n, &[])
    }

    fn get_outputs(&mut self, n: usize) -> Result<(), SlaveError> {
        self.nodes[n].pull_outputs()
    }

    fn apply_parameters(&mut self, n: usize) -> Result<(), MasterError> {
        let node = &mut self.nodes[n];
        let t0 = self.config.start_time;
        for (name, value) in &node.parameters {
            set_parameter(&mut *node.slave, name, value, t0)?;
        }
        Ok(())
    }

    /// Instantiated → stepComplete: setup, parameters, initialization (see module docs).
    /// Records the row at t0 into `results`.
    pub fn initialize(&mut self, results: &mut Results) -> Result<(), MasterError> {
        let t0 = self.config.start_time;
        let stop = Some(self.config.stop_time);
        for n in 0..self.nodes.len() {
            let name = self.nodes[n].name.clone();
            self.nodes[n]
                .slave
                .setup_experiment(t0, stop)
                .map_err(|e| MasterError::slave(&name, t0, e))?;
            self.apply_parameters(n)?;
            self.nodes[n]
                .slave
                .enter_initialization_mode()
                .map_err(|e| MasterError::slave(&name, t0, e))?;
        }
        let order = self.order.clone();
        for &n in &order {
            self.set_inputs(n)
                .map_err(|e| MasterError::slave(&self.nodes[n].name, t0, e))?;
            self.get_outputs(n)
                .map_err(|e| MasterError::slave(&self.nodes[n].name, t0, e))?;
        }
        for &n in &order {
            self.nodes[n]
                .slave
                .exit_initialization_mode()
                .map_err(|e| MasterError::slave(&self.nodes[n].name, t0, e))?;
        }
        for &n in &order {
            self.get_outputs(n)
                .map_err(|e| MasterError::slave(&self.nodes[n].name, t0, e))?;
        }
        self.record(t0, results);
        Ok(())
    }

    /// One communication step from `t` to `t + h` in the configured order. Allocates nothing.
    pub fn step(&mut self, t: f64, h: f64) -> Result<(), MasterError> {
        match self.config.order {
            Order::GaussSeidel => {
                for k in 0..self.order.len() {
                    step_node(&mut self.nodes, self.order[k], &[], t, h)?;
                }
            }
            Order::Jacobi => {
                for k in 0..self.order.len() {
                    let n = self.order[k];
                    self.set_inputs(n)
                        .map_err(|e| MasterError::slave(&self.nodes[n].name, t, e))?;
                }
                for k in 0..self.order.len() {
                    let n = self.order[k];
                    let node = &mut self.nodes[n];
                    node.slave
                        .do_step(t, h)
                        .map_err(|e| MasterError::slave(&node.name, t, e))?;
                }
                for k in 0..self.order.len() {
                    let n = self.order[k];
                    self.get_outputs(n)
                        .map_err(|e| MasterError::slave(&self.nodes[n].name, t, e))?;
                }
            }
        }
        Ok(())
    }

    /// Appends the current values of the recorded variables as the row at `t`: a few slice
    /// copies from the output buffers (already read by one `get_*` per instance and type)
    /// into `results`' flat buffer. Allocates nothing when `results` has room reserved.
    pub fn record(&self, t: f64, results: &mut Results) {
        results.push_row_with(t, |row| record_row(&self.pieces, &self.nodes, &[], row));
    }

    /// [`Master::record`], hands the row to `sink`, and forgets it unless `keep`.
    fn record_into(&self, t: f64, results: &mut Results, sink: &mut dyn RowSink, keep: bool) {
        self.record(t, results);
        if let Some(row) = results.last_row() {
            sink.row(row);
        }
        if !keep {
            results.clear();
        }
    }

    /// Initializes, steps to the stop time recording every communication point, terminates.
    /// On error the rows recorded so far stay in `results`.
    pub fn run(&mut self, results: &mut Results) -> Result<RunStats, MasterError> {
        self.run_recording_every(results, 1)
    }

    /// [`Master::run`], recording only the row at t0, every `every`-th communication point
    /// (k = every, 2·every, …) and the last one (`every` = 0 is taken as 1). For long runs whose
    /// history is not needed (the calibration sequence: 217 000 steps).
    pub fn run_recording_every(
        &mut self,
        results: &mut Results,
        every: usize,
    ) -> Result<RunStats, MasterError> {
        self.run_with_sink(results, every, &mut NoSink)
    }

    /// [`Master::run_recording_every`], handing every recorded row to `sink` as soon as it is
    /// recorded (the row at t0 included). On error the rows recorded so far are in `results`
    /// and were all given to `sink`.
    pub fn run_with_sink(
        &mut self,
        results: &mut Results,
        every: usize,
        sink: &mut dyn RowSink,
    ) -> Result<RunStats, MasterError> {
        self.run_inner(results, every, sink, true)
    }

    /// [`Master::run_with_sink`] without keeping the rows: each row is recorded into one
    /// reused row buffer and handed to `sink` (which then holds the only copy: e.g. a
    /// [`crate::results::CsvStream`] keeping columns). No table of the whole run is built on
    /// the stepping thread, so its memory is not first touched there.
    pub fn run_streaming(
        &mut self,
        every: usize,
        sink: &mut dyn RowSink,
    ) -> Result<RunStats, MasterError> {
        let mut row = self.new_results();
        row.reserve_rows(1);
        self.run_inner(&mut row, every, sink, false)
    }

    fn run_inner(
        &mut self,
        results: &mut Results,
        every: usize,
        sink: &mut dyn RowSink,
        keep: bool,
    ) -> Result<RunStats, MasterError> {
        let every = every.max(1);
        let wall = Instant::now();
        let t0 = self.config.start_time;
        let stop = self.config.stop_time;
        if let StepSchedule::Fixed(h) = self.config.schedule
            && keep
        {
            results.reserve_rows(((stop - t0) / h).ceil() as usize / every + 3);
        }
        self.initialize(results)?;
        if let Some(row) = results.last_row() {
            sink.row(row);
        }
        if !keep {
            results.clear();
        }
        let mut progress = Progress::new(self.config.progress, t0, stop);
        let mut t = t0;
        let mut k = 0usize;
        let mut recorded = 0usize;
        while let Some((t_next, tol)) = self
            .config
            .schedule
            .next_step((t0, k, t, stop), self.all_can_vary)?
        {
            self.step(t, t_next - t)?;
            t = t_next;
            k += 1;
            if t >= stop - tol || k.is_multiple_of(every) {
                self.record_into(t, results, sink, keep);
                recorded = k;
            }
            progress.update(k, t);
        }
        if recorded != k {
            // Stopped early (a last step the FMUs cannot take): the last point reached.
            self.record_into(t, results, sink, keep);
        }
        progress.finish();
        self.finish(k, t, wall)
    }

    /// The end of a run that reached `t` in `steps` steps: every component terminated in step
    /// order, and the run's statistics.
    fn finish(&mut self, steps: usize, t: f64, wall: Instant) -> Result<RunStats, MasterError> {
        for i in 0..self.order.len() {
            let node = &mut self.nodes[self.order[i]];
            node.slave
                .terminate()
                .map_err(|e| MasterError::slave(&node.name, t, e))?;
        }
        Ok(RunStats {
            steps,
            end_time: t,
            wall_seconds: wall.elapsed().as_secs_f64(),
        })
    }
}

/// Sets the parameter `name` of `slave` (found by name in its variables) to `value`, typed by
/// the variable: an Integer value is accepted for a Real variable, an item's name (a String
/// value, as an SSP `ssv:Enumeration` gives it) or its value for an Enumeration. An unknown name or a type
/// mismatch is [`MasterError::Config`]; a failing call is [`MasterError::Slave`] at `t0`.
pub fn set_parameter(
    slave: &mut dyn Slave,
    name: &str,
    value: &ParameterValue,
    t0: f64,
) -> Result<(), MasterError> {
    let Some(var) = slave.variables().iter().find(|v| v.name == name) else {
        return Err(MasterError::Config(format!(
            "instance {:?} has no parameter {name:?}",
            slave.instance_name()
        )));
    };
    let (vr, base_type) = ([var.value_reference], var.base_type);
    let r = match (base_type, value) {
        (BaseType::Real, ParameterValue::Real(x)) => slave.set_real(&vr, &[*x]),
        (BaseType::Real, ParameterValue::Integer(x)) => slave.set_real(&vr, &[f64::from(*x)]),
        (BaseType::Integer | BaseType::Enumeration, ParameterValue::Integer(x)) => {
            slave.set_integer(&vr, &[*x])
        }
        (BaseType::Enumeration, ParameterValue::String(item)) => {
            let x = var.enumeration_value(item).map_err(|e| {
                MasterError::Config(format!("{}.{name}: {e}", slave.instance_name()))
            })?;
            slave.set_integer(&vr, &[x])
        }
        (BaseType::Boolean, ParameterValue::Boolean(x)) => slave.set_boolean(&vr, &[*x]),
        (BaseType::String, ParameterValue::String(x)) => slave.set_string(&vr, &[x]),
        _ => {
            return Err(MasterError::Config(format!(
                "{}.{name}: a {base_type} variable cannot take {value:?}",
                slave.instance_name()
            )));
        }
    };
    r.map_err(|e| MasterError::slave(slave.instance_name(), t0, e))
}

/// Kahn's algorithm; among ready nodes the lowest declaration index goes first. Nodes left
/// in cycles are appended in declaration order.
fn topological_order(n: usize, edges: &BTreeSet<(usize, usize)>, nodes: &[Node]) -> Vec<usize> {
    let mut indegree = vec![0usize; n];
    for &(_, q) in edges {
        indegree[q] += 1;
    }
    let mut ready: BTreeSet<usize> = (0..n).filter(|&i| indegree[i] == 0).collect();
    let mut order = Vec::with_capacity(n);
    while let Some(i) = ready.pop_first() {
        order.push(i);
        for &(p, q) in edges.range((i, 0)..(i + 1, 0)) {
            debug_assert_eq!(p, i);
            indegree[q] -= 1;
            if indegree[q] == 0 {
                ready.insert(q);
            }
        }
    }
    if order.len() < n {
        let rest: Vec<usize> = (0..n).filter(|i| !order.contains(i)).collect();
        let names: Vec<&str> = rest.iter().map(|&i| nodes[i].name.as_str()).collect();
        log::warn!(
            "the connections form a cycle through {names:?}: stepping them in declaration order; \
             a consumer stepped before its producer sees the previous step's output"
        );
        order.extend(rest);
    }
    order
}

/// A progress bar that appears only after one second of wall time.
struct Progress {
    enabled: bool,
    started: Instant,
    bar: Option<indicatif::ProgressBar>,
    t0: f64,
    stop: f64,
}

impl Progress {
    fn new(enabled: bool, t0: f64, stop: f64) -> Self {
        Self {
            enabled,
            started: Instant::now(),
            bar: None,
            t0,
            stop,
        }
    }

    fn update(&mut self, k: usize, t: f64) {
        if !self.enabled || !k.is_multiple_of(512) {
            return;
        }
        let pos = ((t - self.t0) * 1000.0).round() as u64;
        match &self.bar {
            Some(bar) => bar.set_position(pos),
            None if self.started.elapsed() > Duration::from_secs(1) => {
                let len = ((self.stop - self.t0) * 1000.0).round() as u64;
                let bar = indicatif::ProgressBar::new(len);
                if let Ok(style) = indicatif::ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {pos}/{len} ms simulated, eta {eta}",
                ) {
                    bar.set_style(style.progress_chars("=> "));
                }
                bar.set_position(pos);
                self.bar = Some(bar);
            }
            None => {}
        }
    }

    fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
