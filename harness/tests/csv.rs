//! The CSV format: quoted headers equal to the variable names, time first, exact numbers.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

use harness::Results;
use harness::results::ColumnKind;

#[test]
fn header_is_quoted_time_first_and_values_round_trip() {
    let mut r = Results::new(
        vec![
            "plant.q[1]".into(),
            "ekf.acc[2].x".into(),
            "n".into(),
            "flag".into(),
            "we\"ird".into(),
        ],
        vec![
            ColumnKind::Real,
            ColumnKind::Real,
            ColumnKind::Integer,
            ColumnKind::Boolean,
            ColumnKind::Real,
        ],
    );
    let tricky = [0.1 + 0.2, 1e-300, -2.5e17, f64::MIN_POSITIVE, 1.0 / 3.0];
    r.push_row(0.0, [tricky[0], tricky[1], 3.0, 1.0, tricky[2]]);
    r.push_row(0.001, [tricky[3], tricky[4], -7.0, 0.0, 0.0]);
    let mut buf = Vec::new();
    r.write_csv_to(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        r#""time","plant.q[1]","ekf.acc[2].x","n","flag","we""ird""#
    );
    assert_eq!(lines.len(), 3);
    let fields: Vec<&str> = lines[1].split(',').collect();
    assert_eq!(fields[3], "3", "Integers without a decimal point");
    assert_eq!(fields[4], "1", "Booleans as 0/1");
    // Every Real parses back to the identical bits.
    for (f, want) in fields[1..3]
        .iter()
        .chain(&fields[5..6])
        .zip([tricky[0], tricky[1], tricky[2]])
    {
        assert_eq!(f.parse::<f64>().unwrap().to_bits(), want.to_bits(), "{f}");
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nested/r.csv");
    r.write_csv(&path).unwrap();
    let back = Results::read_csv(&path).unwrap();
    assert_eq!(back.names(), r.names());
    assert_eq!(back.time(), vec![0.0, 0.001]);
    assert_eq!(
        back.column("ekf.acc[2].x").unwrap(),
        vec![1e-300, 1.0 / 3.0]
    );
    assert_eq!(back.column("n").unwrap(), vec![3.0, -7.0]);
}

#[test]
fn malformed_csv_is_rejected_with_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.csv");
    std::fs::write(&p, "\"time\",\"a\"\n0,1\n0.1\n").unwrap();
    let e = Results::read_csv(&p).unwrap_err().to_string();
    assert!(e.contains("line 3"), "{e}");
    std::fs::write(&p, "\"t\",\"a\"\n").unwrap();
    assert!(Results::read_csv(&p).is_err(), "first column must be time");
}
