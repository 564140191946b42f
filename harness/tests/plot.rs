//! Figures: the M4 decimation keeps exactly the samples that decide a curve's pixels, and the
//! decimated picture is the picture of every sample.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use harness::plot::{Panel, Series, YAxis, decimate_m4, render_panels_with};

/// Deterministic pseudo-random numbers in [0, 1) (an LCG; the tests need no statistics).
fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut x = seed;
    move || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn m4_keeps_first_lowest_highest_last_of_every_pixel_column_in_time_order() {
    let mut r = lcg(7);
    let n = 5000;
    // Non-decreasing pixel columns with runs of 1..=12 samples; values with NaNs and ties.
    let mut xs = Vec::with_capacity(n);
    let mut x = -3;
    while xs.len() < n {
        let run = 1 + (r() * 12.0) as usize;
        xs.extend(std::iter::repeat_n(x, run.min(n - xs.len())));
        x += 1 + (r() * 2.0) as i32;
    }
    let values: Vec<f64> = (0..n)
        .map(|_| match (r() * 20.0) as u32 {
            0 => f64::NAN,
            1 => 0.5,
            _ => r() - 0.5,
        })
        .collect();
    let keep = f64::is_finite;
    let mut kept = Vec::new();
    decimate_m4(&xs, &values, keep, &mut kept);
    // Brute force: group the kept samples by column and pick the four by their definition.
    let mut want = Vec::new();
    let mut k = 0;
    while k < n {
        let mut j = k;
        while j < n && xs[j] == xs[k] {
            j += 1;
        }
        let col: Vec<usize> = (k..j).filter(|&i| keep(values[i])).collect();
        if let (Some(&first), Some(&last)) = (col.first(), col.last()) {
            // The first occurrence of the extreme values (ties keep the earlier sample).
            let low = *col
                .iter()
                .min_by(|a, b| values[**a].total_cmp(&values[**b]).then(a.cmp(b)))
                .unwrap();
            let high = *col
                .iter()
                .max_by(|a, b| values[**a].total_cmp(&values[**b]).then(b.cmp(a)))
                .unwrap();
            let mut four = vec![first, low, high, last];
            four.sort_unstable();
            four.dedup();
            want.extend(four);
        }
        k = j;
    }
    assert_eq!(kept, want);
    assert!(kept.len() < n / 2, "{} of {n} kept", kept.len());
    assert!(kept.iter().all(|&k| values[k].is_finite()));
}

/// A multi-sine of 20 000 samples plus `noise` times uniform noise (white, per sample).
fn signal(n: usize, seed: u64, scale: f64, noise: f64) -> Vec<f64> {
    let mut r = lcg(seed);
    (0..n)
        .map(|k| {
            let t = k as f64 * 1e-3;
            scale * ((2.0 * t).sin() + 0.3 * (37.0 * t).sin() + noise * (r() - 0.5))
        })
        .collect()
}

fn noisy_series(n: usize, seed: u64, scale: f64) -> Vec<f64> {
    signal(n, seed, scale, 0.2)
}

fn panel(series: Vec<Series>, reference: bool, y_axis: YAxis, window: Option<(f64, f64)>) -> Panel {
    Panel {
        title: "test".into(),
        y_label: "y [1]".into(),
        window,
        series,
        first_is_reference: reference,
        y_axis,
        notes: vec!["a note".into()],
        scale_from: Some(0.5),
    }
}

fn differing_pixels(a: &[u8], b: &[u8]) -> usize {
    assert_eq!(a.len(), b.len());
    a.chunks_exact(3)
        .zip(b.chunks_exact(3))
        .filter(|(p, q)| p != q)
        .count()
}

#[test]
fn decimated_one_pixel_curves_paint_exactly_the_pixels_of_every_sample() {
    // 20 000 samples on ~1100 pixel columns (the demo's density), a NaN gap, a zoom window
    // and a log axis with non-positive values (not drawn).
    let n = 20_000;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
    let mut a = noisy_series(n, 1, 1.0);
    a[5000..5100].fill(f64::NAN);
    let series = vec![
        Series {
            label: "a".into(),
            values: a,
        },
        Series {
            label: "b".into(),
            values: noisy_series(n, 2, 0.7),
        },
    ];
    let log_series: Vec<Series> = (0..3)
        .map(|i| Series {
            label: format!("e{i}"),
            values: noisy_series(n, 10 + i, 1.0)
                .iter()
                .map(|v| v.abs().powi(3) * 10f64.powi(i as i32) - 1e-3)
                .collect(),
        })
        .collect();
    let panels = [
        panel(series.clone(), false, YAxis::Auto, None),
        panel(series, false, YAxis::Auto, Some((9.0, 9.5))),
        panel(log_series, false, YAxis::Log, None),
    ];
    let fast = render_panels_with(&time, &panels, 1200, 300, true).unwrap();
    let every = render_panels_with(&time, &panels, 1200, 300, false).unwrap();
    assert_eq!(fast.len(), 1200 * 900 * 3);
    // Not a blank picture: the curves cover many pixels.
    let coloured = fast
        .chunks_exact(3)
        .filter(|p| p[0] != p[1] || p[1] != p[2])
        .count();
    assert!(coloured > 10_000, "{coloured} coloured pixels");
    assert_eq!(differing_pixels(&fast, &every), 0);
}

#[test]
fn the_decimated_thick_reference_differs_from_every_sample_by_few_edge_pixels() {
    let n = 20_000;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
    let series = vec![
        Series {
            // A smooth truth (the demo's truth has no measurement noise).
            label: "truth".into(),
            values: signal(n, 3, 1.0, 0.0),
        },
        Series {
            label: "estimate".into(),
            values: noisy_series(n, 4, 1.0),
        },
    ];
    let reference = YAxis::Reference {
        below: 0.15,
        above: 0.65,
    };
    let panels = [panel(series, true, reference, None)];
    let fast = render_panels_with(&time, &panels, 1200, 420, true).unwrap();
    let every = render_panels_with(&time, &panels, 1200, 420, false).unwrap();
    let black = every.chunks_exact(3).filter(|p| p == &[0, 0, 0]).count();
    let differ = differing_pixels(&fast, &every);
    // The 2-px reference is filled as one polygon along its path: the outline of the
    // decimated path may move by a pixel here and there (61 of ~23 000 black pixels when
    // this test was written), the 1-px estimate not at all.
    assert!(black > 5_000, "{black} black pixels");
    assert!(
        (differ as f64) < 0.01 * black as f64,
        "{differ} pixels differ ({black} black)"
    );
}
