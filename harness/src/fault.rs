//! Sensor faults for a study (`harness demo --fault LINK:SENSOR:KIND:TIME[:SIZE[:DURATION]]`):
//! parsed and checked here, injected by the FlexibleJointArm's per-link fault slot
//! (`fault[i].sensor`, `.kind`, `.time`, `.size`, `.duration`; the plant's MODEL.md §4.7).
//!
//! `SENSOR` is `acc` or `gyro`; `KIND` is `stuck` or `dropout` (no size), `bias_step` with
//! `SIZE` (m/s² on an accelerometer, rad/s on a gyroscope), or `noise_burst` with `SIZE` (the
//! noise's factor) and `DURATION` (s). Examples: `4:acc:stuck:8`, `2:acc:bias_step:5:0.5`,
//! `3:acc:noise_burst:6:10:0.5`.

use std::fmt;
use std::str::FromStr;

use cosim::ParameterValue;
use cosim::ssp::Ssd;
use plant::{FaultConfig, FaultKind, FaultSensor};

use crate::fmus::PLANT_INSTANCE;
use crate::systems::set_binding;

/// One fault of a study: the plant's fault slot of `link`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaultSpec {
    /// The link, 1-based.
    pub link: usize,
    /// The fault (never `FaultKind::None`; `size` and `duration` 0 where its kind takes none).
    pub fault: FaultConfig,
}

impl fmt::Display for FaultSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let c = &self.fault;
        write!(
            f,
            "{}:{}:{}:{}",
            self.link,
            c.sensor.as_str(),
            c.kind.as_str(),
            c.time
        )?;
        match c.kind {
            FaultKind::None | FaultKind::Stuck | FaultKind::Dropout => Ok(()),
            FaultKind::BiasStep => write!(f, ":{}", c.size),
            FaultKind::NoiseBurst => write!(f, ":{}:{}", c.size, c.duration),
        }
    }
}

/// A fault specification that cannot be used (the message says why).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("--fault {spec:?}: {message}")]
pub struct FaultError {
    /// The text given.
    pub spec: String,
    /// What is wrong.
    pub message: String,
}

impl FromStr for FaultSpec {
    type Err = FaultError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |message: String| FaultError {
            spec: s.to_owned(),
            message,
        };
        let fields: Vec<&str> = s.split(':').map(str::trim).collect();
        if fields.len() < 4 {
            return Err(bad(
                "expected LINK:SENSOR:KIND:TIME[:SIZE[:DURATION]], e.g. 4:acc:stuck:8".into(),
            ));
        }
        let link: usize = fields[0]
            .parse()
            .ok()
            .filter(|&l| l >= 1)
            .ok_or_else(|| bad(format!("link {:?} is not a number ≥ 1", fields[0])))?;
        let sensor = [FaultSensor::Acc, FaultSensor::Gyro]
            .into_iter()
            .find(|s| s.as_str() == fields[1])
            .ok_or_else(|| bad(format!("sensor {:?} is not acc or gyro", fields[1])))?;
        let number = |k: usize, what: &str| -> Result<f64, FaultError> {
            let v: f64 = fields[k]
                .parse()
                .map_err(|_| bad(format!("{what} {:?} is not a number", fields[k])))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(bad(format!("{what} {v} is not finite")))
            }
        };
        let time = number(3, "time")?;
        if time < 0.0 {
            return Err(bad(format!("time {time} is negative")));
        }
        let want = |count: usize, form: &str| {
            if fields.len() == count {
                Ok(())
            } else {
                Err(bad(format!(
                    "{} takes {form} ({} fields), got {} fields",
                    fields[2],
                    count,
                    fields.len()
                )))
            }
        };
        let (kind, size, duration) = match fields[2] {
            "stuck" => {
                want(4, "LINK:SENSOR:stuck:TIME")?;
                (FaultKind::Stuck, 0.0, 0.0)
            }
            "dropout" => {
                want(4, "LINK:SENSOR:dropout:TIME")?;
                (FaultKind::Dropout, 0.0, 0.0)
            }
            "bias_step" => {
                want(5, "LINK:SENSOR:bias_step:TIME:SIZE")?;
                (FaultKind::BiasStep, number(4, "size")?, 0.0)
            }
            "noise_burst" => {
                want(6, "LINK:SENSOR:noise_burst:TIME:FACTOR:DURATION")?;
                let factor = number(4, "factor")?;
                let duration = number(5, "duration")?;
                if factor < 0.0 || duration < 0.0 {
                    return Err(bad("factor and duration must be ≥ 0".into()));
                }
                (FaultKind::NoiseBurst, factor, duration)
            }
            other => {
                return Err(bad(format!(
                    "kind {other:?} is not stuck, dropout, bias_step or noise_burst"
                )));
            }
        };
        Ok(Self {
            link,
            fault: FaultConfig {
                sensor,
                kind,
                time,
                size,
                duration,
            },
        })
    }
}

/// Checks `faults` for a robot of `n` links (see [`bind_faults`]), before anything runs.
///
/// # Errors
/// As [`bind_faults`].
pub fn check_faults(faults: &[FaultSpec], n: usize) -> Result<(), FaultError> {
    for (k, f) in faults.iter().enumerate() {
        let bad = |message: String| FaultError {
            spec: f.to_string(),
            message,
        };
        if f.link > n {
            return Err(bad(format!("link {} beyond the robot's {n} links", f.link)));
        }
        if faults[..k].iter().any(|g| g.link == f.link) {
            return Err(bad(format!(
                "link {} has a fault already (one per link)",
                f.link
            )));
        }
        if f.fault.sensor == FaultSensor::Gyro {
            return Err(bad(
                "the study's plant has no gyroscopes (gyro.enabled is false)".into(),
            ));
        }
    }
    Ok(())
}

/// Binds `faults` to the plant of `ssd` (joint count `n`): per fault its link's slot.
///
/// # Errors
/// A link beyond `n`, two faults on one link (the plant has one slot per link), a gyroscope
/// fault (the study's plant has no gyroscopes).
pub fn bind_faults(ssd: &mut Ssd, faults: &[FaultSpec], n: usize) -> Result<(), FaultError> {
    check_faults(faults, n)?;
    for f in faults {
        let c = &f.fault;
        let i = f.link;
        let text = |v: &str| ParameterValue::String(v.to_owned());
        set_binding(
            ssd,
            PLANT_INSTANCE,
            &format!("fault[{i}].sensor"),
            text(c.sensor.as_str()),
        );
        set_binding(
            ssd,
            PLANT_INSTANCE,
            &format!("fault[{i}].kind"),
            text(c.kind.as_str()),
        );
        set_binding(
            ssd,
            PLANT_INSTANCE,
            &format!("fault[{i}].time"),
            ParameterValue::Real(c.time),
        );
        set_binding(
            ssd,
            PLANT_INSTANCE,
            &format!("fault[{i}].size"),
            ParameterValue::Real(c.size),
        );
        set_binding(
            ssd,
            PLANT_INSTANCE,
            &format!("fault[{i}].duration"),
            ParameterValue::Real(c.duration),
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    #[test]
    fn specs_parse_and_print_back() {
        for text in [
            "4:acc:stuck:8",
            "2:acc:bias_step:5:0.5",
            "3:acc:noise_burst:6:10:0.5",
            "1:gyro:dropout:0",
        ] {
            let f: FaultSpec = text.parse().unwrap();
            assert_eq!(f.to_string(), text);
        }
        let f: FaultSpec = "2:acc:bias_step:5:0.5".parse().unwrap();
        assert_eq!((f.fault.kind, f.fault.size), (FaultKind::BiasStep, 0.5));
        assert_eq!(
            (f.link, f.fault.sensor, f.fault.time),
            (2, FaultSensor::Acc, 5.0)
        );
    }

    #[test]
    fn bad_specs_say_what_is_wrong() {
        for (text, expect) in [
            ("4:acc:stuck", "expected LINK:SENSOR:KIND:TIME"),
            ("0:acc:stuck:8", "link \"0\""),
            ("x:acc:stuck:8", "link \"x\""),
            ("4:mag:stuck:8", "sensor \"mag\""),
            ("4:acc:melt:8", "kind \"melt\""),
            ("4:acc:stuck:-1", "negative"),
            ("4:acc:stuck:nan", "not finite"),
            ("4:acc:stuck:8:1", "stuck takes"),
            ("4:acc:bias_step:8", "bias_step takes"),
            ("4:acc:noise_burst:8:2", "noise_burst takes"),
            ("4:acc:noise_burst:8:-2:1", "≥ 0"),
            ("4:acc:bias_step:8:abc", "size \"abc\""),
        ] {
            let e = text.parse::<FaultSpec>().unwrap_err();
            assert!(e.to_string().contains(expect), "{text}: {e}");
            assert!(e.to_string().contains(text), "{text}: {e}");
        }
    }

    #[test]
    fn faults_bind_to_their_links_slot_and_bad_ones_are_refused() {
        let mut ssd = Ssd {
            name: "s".into(),
            system_name: "root".into(),
            components: vec![cosim::ssp::SspComponent {
                name: PLANT_INSTANCE.into(),
                source: "resources/FlexibleJointArm.fmu".into(),
                component_type: None,
                connectors: vec![],
                parameters: vec![],
            }],
            connections: vec![],
            start_time: None,
            stop_time: None,
            step_size: None,
        };
        let faults: Vec<FaultSpec> = ["4:acc:stuck:8", "2:acc:noise_burst:5:3:0.25"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        bind_faults(&mut ssd, &faults, 7).unwrap();
        let p = &ssd.components[0].parameters;
        let get = |n: &str| p.iter().find(|(k, _)| k == n).map(|(_, v)| v.clone());
        assert_eq!(
            get("fault[4].kind"),
            Some(ParameterValue::String("stuck".into()))
        );
        assert_eq!(get("fault[4].time"), Some(ParameterValue::Real(8.0)));
        assert_eq!(
            get("fault[2].kind"),
            Some(ParameterValue::String("noise_burst".into()))
        );
        assert_eq!(get("fault[2].size"), Some(ParameterValue::Real(3.0)));
        assert_eq!(get("fault[2].duration"), Some(ParameterValue::Real(0.25)));
        assert_eq!(get("fault[1].kind"), None);

        for (list, expect) in [
            (vec!["8:acc:stuck:1"], "beyond the robot's 7 links"),
            (vec!["3:acc:stuck:1", "3:acc:dropout:2"], "one per link"),
            (vec!["3:gyro:stuck:1"], "no gyroscopes"),
        ] {
            let f: Vec<FaultSpec> = list.iter().map(|s| s.parse().unwrap()).collect();
            let e = bind_faults(&mut ssd.clone(), &f, 7).unwrap_err();
            assert!(e.to_string().contains(expect), "{e}");
        }
    }
}
