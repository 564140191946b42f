//! A small job pool: independent jobs run on every core, each thread taking the next job not
//! yet taken (post-processing of a run: metrics, figures).

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// A unit of work for [`run_jobs`].
pub type Job<'a, T> = Box<dyn FnOnce() -> T + Send + 'a>;

/// Threads for [`run_jobs`]: the machine's parallelism (at least 1, at most 8).
pub fn job_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().clamp(1, 8))
}

/// Runs `jobs` on `threads` threads (the calling one included), each thread taking the next
/// job not yet taken; returns each job's output and wall time (s), in job order. A panicking
/// job panics the caller (after the other threads finished).
pub fn run_jobs<'a, T: Send>(jobs: Vec<Job<'a, T>>, threads: usize) -> Vec<(T, f64)> {
    let n = jobs.len();
    let slots: Vec<Mutex<Option<Job<'a, T>>>> =
        jobs.into_iter().map(|j| Mutex::new(Some(j))).collect();
    let outputs: Vec<Mutex<Option<(T, f64)>>> = (0..n).map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    let work = || {
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= n {
                break;
            }
            let job = slots[i].lock().map_or(None, |mut s| s.take());
            if let Some(job) = job {
                let t = Instant::now();
                let out = job();
                let seconds = t.elapsed().as_secs_f64();
                if let Ok(mut slot) = outputs[i].lock() {
                    *slot = Some((out, seconds));
                }
            }
        }
    };
    std::thread::scope(|scope| {
        let helpers: Vec<_> = (1..threads.clamp(1, n.max(1)))
            .map(|_| scope.spawn(work))
            .collect();
        work();
        for h in helpers {
            if let Err(panic) = h.join() {
                std::panic::resume_unwind(panic);
            }
        }
    });
    outputs
        .into_iter()
        .filter_map(|m| m.into_inner().ok().flatten())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_job_runs_once_and_outputs_keep_job_order() {
        let jobs: Vec<Job<'_, usize>> = (0..20usize)
            .map(|i| Box::new(move || i * i) as Job<'_, usize>)
            .collect();
        let out: Vec<usize> = run_jobs(jobs, 3).into_iter().map(|(v, _)| v).collect();
        assert_eq!(out, (0..20).map(|i| i * i).collect::<Vec<_>>());
        assert!(run_jobs::<usize>(Vec::new(), 4).is_empty());
    }
}
