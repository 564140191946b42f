//! [`Replay`]: recorded signals played back as a co-simulation component.
//!
//! A table of rows `(t_k, v_k1 … v_km)` with strictly increasing times becomes a slave with
//! `m` Real outputs (value reference = column index). After initialization its outputs are
//! row 0's; `do_step(t, h)` moves to the row at `t + h` (within `1e-6 h`, the master's time
//! tolerance) and outputs it. Stepped on the recorded times ([`Replay::schedule`]) in
//! Gauss–Seidel order, a consumer therefore receives at the end of each step the values
//! recorded at that step's end, as it did from the producer that was recorded.

use crate::master::StepSchedule;
use crate::model_description::{BaseType, Causality, ScalarVariable, Variability};
use crate::slave::{Slave, SlaveError};

/// Recorded signals as a slave (see the module docs).
#[derive(Debug, Clone)]
pub struct Replay {
    name: String,
    variables: Vec<ScalarVariable>,
    times: Vec<f64>,
    /// Row-major values, `variables.len()` per row.
    values: Vec<f64>,
    row: usize,
}

/// Why a table cannot be replayed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReplayError {
    /// Fewer than two rows.
    #[error("a replay needs at least two rows, got {0}")]
    TooShort(usize),
    /// A time that is not finite or not after the previous one (0-based row).
    #[error("row {row}: time {time} is not finite or not after the previous row's {previous}")]
    Time {
        /// 0-based row.
        row: usize,
        /// Its time.
        time: f64,
        /// The previous row's time.
        previous: f64,
    },
    /// The values are not `names.len()` per row.
    #[error("{values} values for {rows} rows of {columns} columns")]
    Shape {
        /// Values given.
        values: usize,
        /// Rows.
        rows: usize,
        /// Columns.
        columns: usize,
    },
}

impl Replay {
    /// A replay named `name` with outputs `names`, rows at `times`, `values` row-major.
    ///
    /// # Errors
    /// Fewer than two rows, a time not finite or not strictly increasing, a shape mismatch.
    pub fn new(
        name: &str,
        names: &[String],
        times: Vec<f64>,
        values: Vec<f64>,
    ) -> Result<Self, ReplayError> {
        if times.len() < 2 {
            return Err(ReplayError::TooShort(times.len()));
        }
        if let Some(row) = (0..times.len()).find(|&k| {
            !times[k].is_finite()
                || (k > 0
                    && times[k]
                        .partial_cmp(&times[k - 1])
                        .is_none_or(|o| o.is_le()))
        }) {
            return Err(ReplayError::Time {
                row,
                time: times[row],
                previous: if row > 0 { times[row - 1] } else { f64::NAN },
            });
        }
        if values.len() != times.len() * names.len() {
            return Err(ReplayError::Shape {
                values: values.len(),
                rows: times.len(),
                columns: names.len(),
            });
        }
        let variables = names
            .iter()
            .enumerate()
            .map(|(k, n)| ScalarVariable {
                name: n.clone(),
                value_reference: u32::try_from(k).unwrap_or(u32::MAX),
                description: None,
                causality: Causality::Output,
                variability: Variability::Continuous,
                initial: None,
                base_type: BaseType::Real,
                start: None,
                unit: None,
                declared_type: None,
                items: Vec::new(),
            })
            .collect();
        Ok(Self {
            name: name.to_owned(),
            variables,
            times,
            values,
            row: 0,
        })
    }

    /// The recorded times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The communication steps that land on the recorded times: step k goes from `t_k` to
    /// `t_{k+1}` (the master passes `t_{k+1} − t_k`; for neighbouring times that difference is
    /// exact, so each step ends on the recorded time itself).
    pub fn schedule(&self) -> StepSchedule {
        let times = self.times.clone();
        // Past the last row the master only checks the size before it stops: the last one.
        let last = times[times.len() - 1] - times[times.len() - 2];
        StepSchedule::Function(Box::new(move |k, t| {
            times.get(k + 1).map_or(last, |next| next - t)
        }))
    }

    fn width(&self) -> usize {
        self.variables.len()
    }
}

impl Slave for Replay {
    fn instance_name(&self) -> &str {
        &self.name
    }
    fn variables(&self) -> &[ScalarVariable] {
        &self.variables
    }
    fn setup_experiment(&mut self, start: f64, _stop: Option<f64>) -> Result<(), SlaveError> {
        if (start - self.times[0]).abs() > 1e-9 * self.times[0].abs().max(1.0) {
            return Err(SlaveError::local(
                "fmi2SetupExperiment",
                format!(
                    "start time {start} is not the first recorded time {}",
                    self.times[0]
                ),
            ));
        }
        self.row = 0;
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
    fn set_real(&mut self, vr: &[u32], _values: &[f64]) -> Result<(), SlaveError> {
        if vr.is_empty() {
            return Ok(());
        }
        Err(SlaveError::local(
            "fmi2SetReal",
            "a replay has outputs only",
        ))
    }
    fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError> {
        let w = self.width();
        let row = &self.values[self.row * w..(self.row + 1) * w];
        for (&r, v) in vr.iter().zip(values.iter_mut()) {
            *v = *row.get(r as usize).ok_or_else(|| {
                SlaveError::local("fmi2GetReal", format!("no value reference {r}"))
            })?;
        }
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        let target = t + h;
        let tol = 1e-6 * h.abs();
        let next = self.times[self.row..]
            .iter()
            .position(|&tk| (tk - target).abs() <= tol)
            .map(|k| self.row + k);
        match next {
            Some(k) => {
                self.row = k;
                Ok(())
            }
            None => Err(SlaveError::local(
                "fmi2DoStep",
                format!("no recorded row at t = {target} (steps must land on the recorded times)"),
            )),
        }
    }
    fn terminate(&mut self) -> Result<(), SlaveError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    fn names() -> Vec<String> {
        vec!["a".into(), "b".into()]
    }

    #[test]
    fn outputs_follow_the_rows_it_steps_to() {
        let mut r = Replay::new(
            "log",
            &names(),
            vec![0.0, 0.001, 0.0025],
            vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        )
        .unwrap();
        r.setup_experiment(0.0, Some(0.0025)).unwrap();
        let mut v = [0.0; 2];
        r.get_real(&[1, 0], &mut v).unwrap();
        assert_eq!(v, [2.0, 1.0]);
        r.do_step(0.0, 0.001).unwrap();
        r.get_real(&[0, 1], &mut v).unwrap();
        assert_eq!(v, [3.0, 4.0]);
        r.do_step(0.001, 0.0015).unwrap();
        r.get_real(&[0, 1], &mut v).unwrap();
        assert_eq!(v, [5.0, 6.0]);
        assert!(r.do_step(0.0025, 0.001).is_err());
        assert!(r.get_real(&[2], &mut v[..1]).is_err());
    }

    #[test]
    fn a_step_off_the_recorded_times_is_refused() {
        let mut r = Replay::new("log", &names(), vec![0.0, 1.0], vec![0.0; 4]).unwrap();
        r.setup_experiment(0.0, None).unwrap();
        let e = r.do_step(0.0, 0.5).unwrap_err();
        assert!(e.to_string().contains("t = 0.5"), "{e}");
    }

    #[test]
    fn bad_tables_are_refused() {
        assert_eq!(
            Replay::new("log", &names(), vec![0.0], vec![0.0; 2]).unwrap_err(),
            ReplayError::TooShort(1)
        );
        assert!(matches!(
            Replay::new("log", &names(), vec![0.0, 1.0, 1.0], vec![0.0; 6]).unwrap_err(),
            ReplayError::Time { row: 2, .. }
        ));
        assert!(matches!(
            Replay::new("log", &names(), vec![0.0, f64::NAN], vec![0.0; 4]).unwrap_err(),
            ReplayError::Time { row: 1, .. }
        ));
        assert!(matches!(
            Replay::new("log", &names(), vec![0.0, 1.0], vec![0.0; 3]).unwrap_err(),
            ReplayError::Shape { values: 3, .. }
        ));
    }

    #[test]
    fn its_schedule_lands_on_the_recorded_times() {
        let times = vec![0.0, 0.001, 0.002, 0.0037, 0.0051];
        let r = Replay::new("log", &names(), times.clone(), vec![0.0; 10]).unwrap();
        let StepSchedule::Function(mut f) = r.schedule() else {
            panic!("not a function schedule")
        };
        let mut t = times[0];
        for k in 0..times.len() - 1 {
            t += f(k, t);
            assert_eq!(t, times[k + 1], "step {k}");
        }
    }
}
