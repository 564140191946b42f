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
    BaseType, Master, MasterError, Node, Order, Piece, PieceSrc, Progress, Results, RowSink,
    RunStats, Src, StepSchedule, record_row, step_node,
};

/// Communication steps per batch handed from stage 1 to stage 2.
pub const BATCH_STEPS: usize = 64;

/// Batches in flight (stage 1 waits when stage 2 is this far behind).
pub const DEPTH: usize = 16;

/// The components of one stage in step order (their input sources re-pointed into the
/// stage: [`Src::Port`] of a node of the stage, or [`Src::Shadow`] of stage 1's snapshot).
struct Stage {
    global: Vec<usize>,
    nodes: Vec<Node>,
}

impl Stage {
    /// One communication step of every component of the stage, Gauss–Seidel among them.
    fn step(&mut self, shadow: &[f64], t: f64, h: f64) -> Result<(), MasterError> {
        for i in 0..self.nodes.len() {
            step_node(&mut self.nodes, i, shadow, t, h)?;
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
            for src in srcs {
                if let Src::Port(p, _) = *src
                    && p != q
                {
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

        // The two stages, the nodes moved out of `self` (put back below on every path, their
        // sources restored).
        let sources: Vec<[Vec<Src>; 3]> = self.nodes.iter().map(Node::sources).collect();
        let mut taken: Vec<Option<Node>> = std::mem::take(&mut self.nodes)
            .into_iter()
            .map(Some)
            .collect();
        let mut place = vec![(0usize, 0usize); taken.len()];
        let mut stages = [
            Stage {
                global: Vec::new(),
                nodes: Vec::new(),
            },
            Stage {
                global: Vec::new(),
                nodes: Vec::new(),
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
        // Snapshot offsets of the stage-1 ports (Real, Integer, Boolean).
        let mut offset = Vec::new();
        let mut width = 0;
        for n in &stages[0].nodes {
            let (r, i) = (n.out_r.vals.len(), n.out_i.vals.len());
            offset.push([width, width + r, width + r + i]);
            width += r + i + n.out_b.vals.len();
        }
        let port = |kind: BaseType| match kind {
            BaseType::Real => 0,
            BaseType::Boolean => 2,
            _ => 1,
        };
        for (s, stage) in stages.iter_mut().enumerate() {
            for node in &mut stage.nodes {
                let remap = |list: &[Src], kind: usize| -> Vec<Src> {
                    list.iter()
                        .map(|&src| match src {
                            Src::Port(p, slot) => match place[p] {
                                (0, l) if s == 1 => Src::Shadow(offset[l][kind] + slot),
                                (_, l) => Src::Port(l, slot),
                            },
                            shadow => shadow,
                        })
                        .collect()
                };
                let [r, i, b] = node.sources();
                node.set_sources([remap(&r, 0), remap(&i, 1), remap(&b, 2)]);
            }
        }
        let pieces: Vec<Piece> = self
            .pieces
            .iter()
            .map(|p| match p.src {
                PieceSrc::Port(n, kind, first) => match place[n] {
                    (0, l) => Piece {
                        src: PieceSrc::Shadow(offset[l][port(kind)] + first),
                        len: p.len,
                    },
                    (_, l) => Piece {
                        src: PieceSrc::Port(l, kind, first),
                        len: p.len,
                    },
                },
                PieceSrc::Shadow(_) => *p,
            })
            .collect();

        let per_step = 3 + width;
        let (tx, rx) = mpsc::sync_channel::<Msg>(DEPTH);
        // Every batch buffer the run needs, allocated now: DEPTH in the channel, one being
        // filled, one being read. The consumer hands each read buffer back and the producer
        // waits for one when none is free, so the steps allocate nothing.
        let (back, spare) = mpsc::sync_channel::<Vec<f64>>(DEPTH + 2);
        for _ in 0..DEPTH + 1 {
            let _ = back.try_send(Vec::with_capacity(BATCH_STEPS * per_step));
        }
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
                        let Ok(next) = spare.recv() else {
                            // Stage 2 stopped (its error is the run's).
                            return;
                        };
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
                    row.push_row_with(t, |out| record_row(&pieces, &second.nodes, shadow, out));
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
            // Dropping the receiver and the buffer return stops a producer still running
            // (after an error here), whether it waits to send or for a free buffer.
            drop(rx);
            drop(back);
            if let Err(panic) = producer.join() {
                std::panic::resume_unwind(panic);
            }
            consumer
        });
        // The nodes back in declaration order, with their own sources.
        for stage in stages {
            for (g, mut node) in stage.global.into_iter().zip(stage.nodes) {
                node.set_sources(sources[g].clone());
                taken[g] = Some(node);
            }
        }
        self.nodes = taken.into_iter().flatten().collect();
        let (k, t) = outcome?;
        self.finish(k, t, wall)
    }
}
