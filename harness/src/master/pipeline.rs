//! The two-stage pipelined run of [`Master::run_pipelined`].
//!
//! Stage 1 is the components whose outputs another component reads (the trajectory and the
//! plant), stepped in step order on a helper thread; stage 2 is the components nobody reads
//! from (the estimators), stepped in step order on the calling thread, which also records.
//! After each communication step stage 1 appends the step's times and all its output
//! buffers to a batch; stage 2 reads them as its producers' outputs of that step. Nothing
//! flows from stage 2 to anyone, so moving its components after stage 1 within a step
//! changes no value any component sees: the rows are those of the Gauss–Seidel run, bit for
//! bit. Stage 1 runs ahead by at most [`BATCH_STEPS`] × [`DEPTH`] steps. One difference: when
//! components of both stages fail in the same communication step, the stage-1 failure is
//! the one reported.

use std::sync::mpsc;
use std::time::Instant;

use super::{
    Kind, Master, MasterError, Node, Order, Progress, Results, RowSink, RunStats, SlaveError,
    StepSchedule,
};

/// Communication steps per batch handed from stage 1 to stage 2.
pub const BATCH_STEPS: usize = 64;

/// Batches in flight (stage 1 waits when stage 2 is this far behind).
pub const DEPTH: usize = 16;

/// Where an input (or a recorded run) of a stage's component is read from.
#[derive(Clone, Copy, Debug)]
enum Src {
    /// `(component of this stage, slot of its output port)`.
    Local(usize, usize),
    /// Offset in the stage-1 snapshot.
    Shadow(usize),
}

/// A recorded run of columns in the pipelined run.
#[derive(Clone, Copy, Debug)]
enum Piece {
    /// `len` values of the stage-1 snapshot from an offset.
    Shadow(usize, usize),
    /// A run of a stage-2 component's output port: (component, kind, first slot, length).
    Local(usize, Kind, usize, usize),
}

/// The components of one stage in step order, with their inputs' sources.
struct Stage {
    global: Vec<usize>,
    nodes: Vec<Node>,
    src: Vec<[Vec<Src>; 3]>,
}

impl Stage {
    /// One communication step of every component of the stage, Gauss–Seidel among them.
    fn step(&mut self, shadow: &[f64], t: f64, h: f64) -> Result<(), MasterError> {
        for i in 0..self.nodes.len() {
            for j in 0..self.src[i][0].len() {
                self.nodes[i].in_r.vals[j] = match self.src[i][0][j] {
                    Src::Local(p, s) => self.nodes[p].out_r.vals[s],
                    Src::Shadow(o) => shadow[o],
                };
            }
            for j in 0..self.src[i][1].len() {
                self.nodes[i].in_i.vals[j] = match self.src[i][1][j] {
                    Src::Local(p, s) => self.nodes[p].out_i.vals[s],
                    // Integers travel exactly as f64.
                    Src::Shadow(o) => shadow[o] as i32,
                };
            }
            for j in 0..self.src[i][2].len() {
                self.nodes[i].in_b.vals[j] = match self.src[i][2][j] {
                    Src::Local(p, s) => self.nodes[p].out_b.vals[s],
                    Src::Shadow(o) => shadow[o] != 0.0,
                };
            }
            let node = &mut self.nodes[i];
            let r: Result<(), SlaveError> = node
                .push_inputs()
                .and_then(|()| node.slave.do_step(t, h))
                .and_then(|()| node.pull_outputs());
            r.map_err(|e| MasterError::slave(&node.name, t, e))?;
        }
        Ok(())
    }

    /// Appends every component's output buffers (Integers and Booleans as f64).
    fn snapshot(&self, out: &mut Vec<f64>) {
        for n in &self.nodes {
            out.extend_from_slice(&n.out_r.vals);
            out.extend(n.out_i.vals.iter().map(|&v| f64::from(v)));
            out.extend(n.out_b.vals.iter().map(|&v| f64::from(u8::from(v))));
        }
    }
}

enum Msg {
    /// Steps, each `[t, t_next, record?, snapshot...]`.
    Batch(Vec<f64>),
    /// Stage 1 stopped: steps taken and the last point, or its error.
    End(Result<(usize, f64), MasterError>),
}

impl Master {
    /// The components whose outputs another component reads (by declaration index): stage 1
    /// of [`Master::run_pipelined`].
    fn feeders(&self) -> Vec<bool> {
        let mut feeds = vec![false; self.nodes.len()];
        for (q, node) in self.nodes.iter().enumerate() {
            let srcs = node
                .in_r
                .src
                .iter()
                .chain(&node.in_i.src)
                .chain(&node.in_b.src);
            for &(p, _) in srcs {
                if p != q {
                    feeds[p] = true;
                }
            }
        }
        feeds
    }

    /// The number of components in stage 1 of [`Master::run_pipelined`]: those whose
    /// outputs another component reads; stage 2 is the others, which nobody reads from.
    /// `None` when either stage would be empty, or under Jacobi.
    pub fn pipeline_split(&self) -> Option<usize> {
        if self.config.order != Order::GaussSeidel {
            return None;
        }
        let first = self.feeders().iter().filter(|&&f| f).count();
        (first > 0 && first < self.nodes.len()).then_some(first)
    }

    /// [`Master::run_streaming`] on two threads when [`Master::pipeline_split`] finds a cut
    /// (see the module docs of `master::pipeline`): the same rows, handed to `sink` in the same
    /// order from the calling thread; otherwise [`Master::run_streaming`] itself. On error
    /// the rows before the failing step were all given to `sink`; the components of stage 1
    /// may have stepped ahead of it.
    pub fn run_pipelined(
        &mut self,
        every: usize,
        sink: &mut dyn RowSink,
    ) -> Result<RunStats, MasterError> {
        if self.pipeline_split().is_none() {
            return self.run_streaming(every, sink);
        }
        let mut row = self.new_results();
        row.reserve_rows(1);
        self.pipelined(&mut row, every, sink, false)
    }

    /// [`Master::run_with_sink`] on two threads when [`Master::pipeline_split`] finds a cut
    /// (else [`Master::run_with_sink`] itself): every recorded row is kept in `results` too.
    pub fn run_with_sink_pipelined(
        &mut self,
        results: &mut Results,
        every: usize,
        sink: &mut dyn RowSink,
    ) -> Result<RunStats, MasterError> {
        if self.pipeline_split().is_none() {
            return self.run_with_sink(results, every, sink);
        }
        if let StepSchedule::Fixed(h) = self.config.schedule {
            let span = self.config.stop_time - self.config.start_time;
            results.reserve_rows((span / h).ceil() as usize / every.max(1) + 3);
        }
        self.pipelined(results, every, sink, true)
    }

    fn pipelined(
        &mut self,
        row: &mut Results,
        every: usize,
        sink: &mut dyn RowSink,
        keep: bool,
    ) -> Result<RunStats, MasterError> {
        let feeds = self.feeders();
        let every = every.max(1);
        let wall = Instant::now();
        let t0 = self.config.start_time;
        let stop = self.config.stop_time;
        self.initialize(row)?;
        if let Some(r) = row.last_row() {
            sink.row(r);
        }
        if !keep {
            row.clear();
        }

        // The two stages, the nodes moved out of `self` (put back below on every path).
        let mut taken: Vec<Option<Node>> = std::mem::take(&mut self.nodes)
            .into_iter()
            .map(Some)
            .collect();
        let mut place = vec![(0usize, 0usize); taken.len()];
        let mut stages = [
            Stage {
                global: Vec::new(),
                nodes: Vec::new(),
                src: Vec::new(),
            },
            Stage {
                global: Vec::new(),
                nodes: Vec::new(),
                src: Vec::new(),
            },
        ];
        for &g in &self.order {
            let s = usize::from(!feeds[g]);
            if let Some(node) = taken[g].take() {
                place[g] = (s, stages[s].nodes.len());
                stages[s].global.push(g);
                stages[s].nodes.push(node);
            }
        }
        // Snapshot offsets of the stage-1 ports.
        let mut offset = Vec::new();
        let mut width = 0;
        for n in &stages[0].nodes {
            let (r, i) = (n.out_r.vals.len(), n.out_i.vals.len());
            offset.push([width, width + r, width + r + n.out_i.vals.len()]);
            width += r + i + n.out_b.vals.len();
        }
        for (s, stage) in stages.iter_mut().enumerate() {
            let src: Vec<[Vec<Src>; 3]> = stage
                .nodes
                .iter()
                .map(|node| {
                    let map = |list: &[(usize, usize)], kind: usize| -> Vec<Src> {
                        list.iter()
                            .map(|&(p, slot)| match place[p] {
                                (0, l) if s == 1 => Src::Shadow(offset[l][kind] + slot),
                                (_, l) => Src::Local(l, slot),
                            })
                            .collect()
                    };
                    [
                        map(&node.in_r.src, 0),
                        map(&node.in_i.src, 1),
                        map(&node.in_b.src, 2),
                    ]
                })
                .collect();
            stage.src = src;
        }
        let pieces: Vec<Piece> = self
            .runs
            .iter()
            .map(|r| match place[r.node] {
                (0, l) => {
                    let k = match r.kind {
                        Kind::Real => 0,
                        Kind::Integer => 1,
                        Kind::Boolean => 2,
                    };
                    Piece::Shadow(offset[l][k] + r.src, r.len)
                }
                (_, l) => Piece::Local(l, r.kind, r.src, r.len),
            })
            .collect();

        let per_step = 3 + width;
        let (tx, rx) = mpsc::sync_channel::<Msg>(DEPTH);
        let (back, spare) = mpsc::sync_channel::<Vec<f64>>(DEPTH + 2);
        let all_can_vary = self.all_can_vary;
        let progress_on = self.config.progress;
        let schedule = &mut self.config.schedule;
        let [first, second] = &mut stages;
        let outcome = std::thread::scope(|scope| {
            let producer = scope.spawn(move || {
                let mut batch = Vec::with_capacity(BATCH_STEPS * per_step);
                let (mut t, mut k) = (t0, 0usize);
                let end = loop {
                    let (t_next, tol) = match schedule.next_step((t0, k, t, stop), all_can_vary) {
                        Ok(Some(next)) => next,
                        Ok(None) => break Ok((k, t)),
                        Err(e) => break Err(e),
                    };
                    if let Err(e) = first.step(&[], t, t_next - t) {
                        break Err(e);
                    }
                    k += 1;
                    let record = t_next >= stop - tol || k.is_multiple_of(every);
                    batch.extend_from_slice(&[t, t_next, f64::from(u8::from(record))]);
                    first.snapshot(&mut batch);
                    t = t_next;
                    if batch.len() >= BATCH_STEPS * per_step {
                        let next = spare
                            .try_recv()
                            .unwrap_or_else(|_| Vec::with_capacity(BATCH_STEPS * per_step));
                        if tx
                            .send(Msg::Batch(std::mem::replace(&mut batch, next)))
                            .is_err()
                        {
                            // Stage 2 stopped (its error is the run's).
                            return;
                        }
                    }
                };
                if !batch.is_empty() && tx.send(Msg::Batch(batch)).is_err() {
                    return;
                }
                let _ = tx.send(Msg::End(end));
            });
            let consumer = (|| -> Result<(usize, f64), MasterError> {
                // Stage 1's outputs of the step being processed.
                let mut shadow = vec![0.0; width];
                let mut progress = Progress::new(progress_on, t0, stop);
                let (mut t, mut k, mut recorded) = (t0, 0usize, 0usize);
                let mut record = |t: f64, shadow: &[f64], second: &Stage| {
                    row.push_row_with(t, |out| {
                        for p in &pieces {
                            match *p {
                                Piece::Shadow(o, len) => out.extend_from_slice(&shadow[o..o + len]),
                                Piece::Local(l, kind, src, len) => {
                                    let node = &second.nodes[l];
                                    let span = src..src + len;
                                    match kind {
                                        Kind::Real => out.extend_from_slice(&node.out_r.vals[span]),
                                        Kind::Integer => out.extend(
                                            node.out_i.vals[span].iter().map(|&v| f64::from(v)),
                                        ),
                                        Kind::Boolean => out.extend(
                                            node.out_b.vals[span]
                                                .iter()
                                                .map(|&v| f64::from(u8::from(v))),
                                        ),
                                    }
                                }
                            }
                        }
                    });
                    if let Some(r) = row.last_row() {
                        sink.row(r);
                    }
                    if !keep {
                        row.clear();
                    }
                };
                loop {
                    match rx.recv() {
                        Ok(Msg::Batch(mut steps)) => {
                            for step in steps.chunks_exact(per_step) {
                                let (ts, tn) = (step[0], step[1]);
                                shadow.copy_from_slice(&step[3..]);
                                second.step(&shadow, ts, tn - ts)?;
                                k += 1;
                                t = tn;
                                if step[2] != 0.0 {
                                    record(t, &shadow, second);
                                    recorded = k;
                                }
                                progress.update(k, t);
                            }
                            steps.clear();
                            let _ = back.try_send(steps);
                        }
                        Ok(Msg::End(end)) => {
                            let (steps, _) = end?;
                            debug_assert_eq!(steps, k);
                            break;
                        }
                        Err(_) => {
                            return Err(MasterError::Config(
                                "the pipeline's first stage stopped without a result".into(),
                            ));
                        }
                    }
                }
                if recorded != k {
                    // Stopped early (a last step the FMUs cannot take): the last point.
                    record(t, &shadow, second);
                }
                progress.finish();
                Ok((k, t))
            })();
            // Dropping the receiver stops a producer still running (after an error here).
            drop(rx);
            if let Err(panic) = producer.join() {
                std::panic::resume_unwind(panic);
            }
            consumer
        });
        // The nodes back in declaration order.
        for stage in stages {
            for (g, node) in stage.global.into_iter().zip(stage.nodes) {
                taken[g] = Some(node);
            }
        }
        self.nodes = taken.into_iter().flatten().collect();
        let (k, t) = outcome?;
        for i in 0..self.order.len() {
            let node = &mut self.nodes[self.order[i]];
            node.slave
                .terminate()
                .map_err(|e| MasterError::slave(&node.name, t, e))?;
        }
        Ok(RunStats {
            steps: k,
            end_time: t,
            wall_seconds: wall.elapsed().as_secs_f64(),
        })
    }
}
