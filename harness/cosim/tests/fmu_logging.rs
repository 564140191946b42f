//! FMU log messages reach the `log` facade, tagged with the instance name (own test binary:
//! it installs a global capturing logger).

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

mod common;

use std::sync::Mutex;

use cosim::Slave;
use cosim::fmi::Fmu;

static SEEN: Mutex<Vec<(log::Level, String, String)>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata<'_>) -> bool {
        true
    }
    fn log(&self, r: &log::Record<'_>) {
        SEEN.lock()
            .unwrap()
            .push((r.level(), r.target().to_owned(), r.args().to_string()));
    }
    fn flush(&self) {}
}

#[test]
fn fmu_messages_are_formatted_and_forwarded_with_the_instance_name() {
    log::set_logger(&Capture).unwrap();
    log::set_max_level(log::LevelFilter::Trace);
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::from_file(&common::build_c_fmu(dir.path(), &[], |x| x)).unwrap();
    let mut inst = fmu.instantiate("arm #1", false, true).unwrap();
    let mut y = [0.0];
    assert!(inst.get_real(&[42], &mut y).is_err());
    drop(inst);
    let seen = SEEN.lock().unwrap();
    let fmu_msgs: Vec<_> = seen.iter().filter(|(_, t, _)| t == "fmu").collect();
    let uri = fmu.resource_uri().to_owned();
    assert!(
        fmu_msgs.iter().any(|(l, _, m)| *l == log::Level::Info
            && m == &format!("[arm #1] [logAll] instantiated arm #1, 100% C, resources at {uri}")),
        "{fmu_msgs:?}"
    );
    assert!(
        fmu_msgs.iter().any(|(l, _, m)| *l == log::Level::Error
            && m == "[arm #1] [logAll] fmi2GetReal: unknown value reference 42"),
        "{fmu_msgs:?}"
    );
}
