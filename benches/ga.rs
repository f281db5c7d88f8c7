//! The paper-size GA run: NIND 30, MAXGEN 1000 (27,030 evaluations), 20 speeds, car and truck.
//! Prints the figures (no harness): `cargo bench --bench ga`. `HUMP_BENCH_MAXGEN=N` shortens it.

use std::time::Instant;

use hump::metrics::Evaluator;
use hump::model::Vehicle;
use hump::optim::ga::{Ga, GaSettings};
use hump::optim::objective::{HumpProblem, HumpSettings};
use hump::optim::{run, Problem, Solver};
use hump::profile::preset;

/// CPU seconds of this process (user + system) from /proc/self/stat, where there is one: the
/// machine is shared, so wall time alone overstates the cost.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let car = Evaluator::new(&Vehicle::preset("car")?)?;
    let truck = Evaluator::new(&Vehicle::preset("truck")?)?;
    let problem = HumpProblem::new(HumpSettings::default(), car.clone(), truck)?;

    // One seat_and_loads call.
    let hump = preset("standard")?;
    let n = 2000;
    let t = Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        acc += car.seat_and_loads(&hump, 5.0 + (i % 20) as f64 * 5.0)?.0;
    }
    let per_call = t.elapsed().as_secs_f64() / n as f64;
    println!(
        "seat_and_loads (car, standard hump): {:.2} µs per call (checksum {acc:.3})",
        per_call * 1e6
    );

    // One objective evaluation (40 calls).
    let x = [0.075, 0.0, 0.0, 0.0, 0.0, 4.0];
    let m = 200;
    let t = Instant::now();
    for _ in 0..m {
        problem.evaluate(&x)?;
    }
    let per_eval = t.elapsed().as_secs_f64() / m as f64;
    println!(
        "objective evaluation (20 speeds × 2 vehicles): {:.1} µs",
        per_eval * 1e6
    );

    let maxgen = std::env::var("HUMP_BENCH_MAXGEN")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let ga = Ga::new(GaSettings {
        maxgen,
        ..GaSettings::default()
    })?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut threads = vec![1];
    if cores > 1 {
        threads.push(cores);
    }
    let mut best_f = Vec::new();
    for &n in &threads {
        let problem = problem.clone().with_threads(n);
        let cpu0 = cpu_seconds();
        let t = Instant::now();
        let state = run(&ga, &problem, ga.init(&problem, 1)?, &mut [])?;
        let secs = t.elapsed().as_secs_f64();
        let cpu = cpu_seconds().zip(cpu0).map(|(b, a)| b - a);
        let best = ga.best(&state);
        best_f.push(best.objective);
        println!(
            "GA NIND 30, MAXGEN {maxgen}, {n} thread(s): {} evaluations in {secs:.2} s = {:.0} \
             evaluations/s; best f {:.5} m/s²",
            state.evaluations,
            state.evaluations as f64 / secs,
            best.objective
        );
        if let Some(c) = cpu {
            println!(
                "  CPU time {c:.2} s = {:.0} evaluations per CPU second (wall time includes \
                 waiting for a shared core)",
                state.evaluations as f64 / c
            );
        }
    }
    // Evaluations are pure: the run is the same on any number of threads.
    if best_f.windows(2).any(|w| w[0] != w[1]) {
        return Err(format!("runs on {threads:?} threads differ: {best_f:?}").into());
    }
    println!("(machine: {cores} logical cores)");
    Ok(())
}
