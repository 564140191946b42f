//! Running one ignored test of the current test binary in a child process: for what must not
//! happen inside the shared test process (an environment variable read by the FMU at
//! instantiation, a possible hang, a second process reading a serialized FMU state).

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Run the ignored test `test` of this binary with extra environment variables, killing it
/// after `limit` (a watchdog against a hang, not a performance check). Returns the child's
/// stdout, or why it failed.
pub fn run_child(test: &str, env: &[(&str, &str)], limit: Duration) -> Result<String, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut cmd = Command::new(exe);
    cmd.args([
        "--exact",
        test,
        "--ignored",
        "--nocapture",
        "--test-threads=1",
    ])
    .env("QDDOT_CHILD_TEST", test)
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    for (k, v) in env {
        cmd.env(k, v);
    }
    let mut child = cmd.spawn().map_err(|e| format!("spawn: {e}"))?;
    // Drain the pipes in threads so that a chatty child cannot block on a full pipe.
    let mut so = child.stdout.take().ok_or("no stdout")?;
    let mut se = child.stderr.take().ok_or("no stderr")?;
    let out_t = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = so.read_to_string(&mut s);
        s
    });
    let err_t = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = se.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().map_err(|e| e.to_string())? {
            break Some(st);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let out = out_t.join().unwrap_or_default();
    let err = err_t.join().unwrap_or_default();
    match status {
        None => Err(format!(
            "{test} did not finish within {limit:?} (killed)\n{out}"
        )),
        Some(st) if st.success() && out.contains("1 passed") => Ok(out),
        Some(st) => Err(format!("{test} failed ({st:?}):\n{out}\n{err}")),
    }
}

/// Panic unless this process is the child started by [`run_child`] for `test`.
pub fn only_as_child(test: &str) {
    assert_eq!(
        std::env::var("QDDOT_CHILD_TEST").as_deref(),
        Ok(test),
        "{test} runs as a child process of another test"
    );
}
