//! The CSV format: quoted headers equal to the variable names, time first, exact numbers.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

use cosim::Results;
use cosim::model_description::BaseType as ColumnKind;
use cosim::results::CsvStream;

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

/// Significant decimal digits of a float literal (`-1.25e-7` → `125`).
fn digits(s: &str) -> String {
    let mantissa = s.split(['e', 'E']).next().unwrap();
    let d: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    d.trim_start_matches('0').trim_end_matches('0').to_owned()
}

#[test]
fn reals_are_the_shortest_round_trip_and_special_values_read_back() {
    // Seeded xorshift64 over raw bit patterns: every exponent range, subnormals included.
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    let mut values = vec![
        0.0,
        -0.0,
        1.0,
        0.1,
        1e-7,
        123456.0,
        5e-324,
        f64::MAX,
        f64::MIN_POSITIVE,
    ];
    for _ in 0..20_000 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let v = f64::from_bits(x);
        if v.is_finite() {
            values.push(v);
        }
    }
    let n = values.len();
    let mut r = Results::new(vec!["v".into()], vec![ColumnKind::Real]);
    for (k, v) in values.iter().enumerate() {
        r.push_row(k as f64, [*v]);
    }
    let mut buf = Vec::new();
    r.write_csv_to(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let lines: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(lines.len(), n);
    for (line, v) in lines.iter().zip(&values) {
        let field = line.split(',').nth(1).unwrap();
        let back: f64 = field.parse().unwrap();
        assert_eq!(back.to_bits(), v.to_bits(), "{field} for {v:?}");
        // As short as core::fmt's shortest representation (an independent algorithm).
        assert_eq!(
            digits(field).len(),
            digits(&format!("{v:?}")).len(),
            "{field} vs {v:?}"
        );
    }
    let mut s = Results::new(vec!["v".into()], vec![ColumnKind::Real]);
    for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        s.push_row(0.5, [v]);
    }
    let mut buf = Vec::new();
    s.write_csv_to(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let fields: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(fields, ["NaN", "inf", "-inf"]);
    assert!(fields[0].parse::<f64>().unwrap().is_nan());
    assert_eq!(fields[2].parse::<f64>().unwrap(), f64::NEG_INFINITY);
}

/// A table of `rows` rows over Real, Integer and Boolean columns with awkward values.
fn mixed_table(rows: usize) -> Results {
    let mut r = Results::new(
        vec!["a".into(), "n".into(), "flag".into(), "q\"uote".into()],
        vec![
            ColumnKind::Real,
            ColumnKind::Integer,
            ColumnKind::Boolean,
            ColumnKind::Real,
        ],
    );
    let special = [f64::NAN, f64::INFINITY, -0.0, 5e-324, 1.0 / 3.0, -2.5e17];
    for k in 0..rows {
        let i = k as i32 - 300;
        r.push_row(
            k as f64 * 1e-3,
            [
                (k as f64 * 0.37).sin() * 10f64.powi(k as i32 % 40 - 20),
                f64::from(i * 7919),
                f64::from(u8::from(k % 3 == 0)),
                special[k % special.len()],
            ],
        );
    }
    r
}

#[test]
fn the_streamed_csv_is_the_written_csv_over_many_chunks_and_keeps_the_columns() {
    let dir = tempfile::tempdir().unwrap();
    // Row counts around the writer's chunk size (256 rows), and none.
    for rows in [0usize, 1, 255, 256, 257, 2000] {
        let r = mixed_table(rows);
        let mut want = Vec::new();
        r.write_csv_to(&mut want).unwrap();
        let path = dir.path().join(format!("deep/{rows}/s.csv"));
        let mut s = CsvStream::create_keeping_columns(&path, r.names(), r.kinds(), 10).unwrap();
        for k in 0..r.len() {
            s.push(r.row(k));
        }
        let (stats, columns) = s.finish_with_columns().unwrap();
        assert_eq!(stats.rows, rows);
        assert_eq!(std::fs::read(&path).unwrap(), want, "{rows} rows");
        let columns = columns.unwrap();
        let direct = r.columns();
        assert_eq!(columns.names(), r.names());
        assert_eq!(columns.time(), r.time().as_slice());
        for name in r.names() {
            let (a, b) = (columns.get(name).unwrap(), r.column(name).unwrap());
            assert_eq!(a.len(), rows);
            // Bit for bit (NaN included).
            assert!(
                a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{name}"
            );
            assert_eq!(direct.get(name).unwrap().len(), rows);
        }
    }
}

#[test]
fn a_stream_dropped_without_finish_still_writes_every_row() {
    let dir = tempfile::tempdir().unwrap();
    let r = mixed_table(700);
    let path = dir.path().join("dropped.csv");
    {
        let mut s = CsvStream::for_results(&path, &r).unwrap();
        for k in 0..r.len() {
            s.push(r.row(k));
        }
    }
    let mut want = Vec::new();
    r.write_csv_to(&mut want).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), want);
}

#[test]
fn a_stream_into_an_unwritable_place_fails_at_creation() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a_file");
    std::fs::write(&file, "x").unwrap();
    // A path below a regular file cannot be created.
    let r = mixed_table(3);
    assert!(CsvStream::for_results(&file.join("sub/r.csv"), &r).is_err());
}

#[test]
fn a_stream_over_a_longer_old_file_leaves_nothing_of_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("old.csv");
    std::fs::write(&path, vec![b'x'; 1 << 20]).unwrap();
    let r = mixed_table(10);
    let mut s = CsvStream::for_results(&path, &r).unwrap();
    for k in 0..r.len() {
        s.push(r.row(k));
    }
    s.finish().unwrap();
    let mut want = Vec::new();
    r.write_csv_to(&mut want).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), want);
}
