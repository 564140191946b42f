//! Cost of the pieces of one internal step (development aid).
//! `cargo run --release -p plant --example costs`
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-joint indexing
use kinematics::{Workspace, aba, forward_kinematics, presets, specific_force};
use nalgebra::SVector;
use plant::{Plant, PlantConfig};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let chain = presets::table_one();
    let mut ws = Workspace::new(7);
    let q = SVector::<f64, 7>::from([0.1, 0.6, 0.2, -1.3, 0.3, 0.9, 0.1]);
    let qd = SVector::<f64, 7>::repeat(0.3);
    let tau = SVector::<f64, 7>::repeat(1.0);
    let n = 200_000;
    let t = Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        let mut qq = q;
        qq[0] += k as f64 * 1e-7;
        acc += aba(&chain, &mut ws, black_box(&qq), &qd, &tau, false)[3];
    }
    println!("aba: {:.3} us", t.elapsed().as_secs_f64() / n as f64 * 1e6);
    let mut bound = kinematics::ChainDynamics::new(chain.clone());
    let t = Instant::now();
    for k in 0..n {
        let mut qq = q;
        qq[0] += k as f64 * 1e-7;
        acc += bound.aba_link_motion(black_box(&qq), &qd, &tau, false)[3];
    }
    println!(
        "aba on the bound chain, link motion only (the plant's): {:.3} us",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let t = Instant::now();
    for k in 0..n {
        let mut qq = q;
        qq[0] += k as f64 * 1e-7;
        forward_kinematics(&chain, &mut ws, black_box(&qq), &qd, &tau);
        acc += ws.link(6).accel[0];
    }
    println!("fk: {:.3} us", t.elapsed().as_secs_f64() / n as f64 * 1e6);
    let poses = plant::default_true_poses();
    let t = Instant::now();
    for _ in 0..n {
        for (i, p) in poses.iter().enumerate() {
            acc += specific_force(&chain, black_box(&ws), i, p)[0];
        }
    }
    println!(
        "7 specific_force: {:.3} us",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let t = Instant::now();
    for _ in 0..n {
        for _ in 0..21 {
            let x: f64 = StandardNormal.sample(&mut rng);
            acc += x;
        }
    }
    println!(
        "21 normals: {:.3} us",
        t.elapsed().as_secs_f64() / n as f64 * 1e6
    );
    let mut p = Plant::new(PlantConfig::default()).unwrap();
    let t = Instant::now();
    for _ in 0..2000 {
        p.step(1e-3).unwrap();
    }
    println!(
        "plant internal step (all on): {:.3} us",
        t.elapsed().as_secs_f64() / 20000.0 * 1e6
    );
    let mut p = Plant::new(PlantConfig::default().ideal_sensors()).unwrap();
    let t = Instant::now();
    for _ in 0..2000 {
        p.step(1e-3).unwrap();
    }
    println!(
        "plant internal step (ideal sensors): {:.3} us",
        t.elapsed().as_secs_f64() / 20000.0 * 1e6
    );
    black_box(acc);
}
