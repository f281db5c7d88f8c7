//! Times typical calibrations (issue 13): prints the figures, no harness, no assertions.
//! `cargo bench --bench calibrate`. The machine's load moves the figures: quote `uptime`.
//!
//! 1. A measured crossing: a synthetic record of the car with k_sf and c_sf changed (30 km/h
//!    over the standard hump, seat and body channels on a 2 ms grid, 0.5 s of rest before the
//!    hump), k_sf, c_sf fitted from the car preset with the time offset; default settings
//!    (DE, population 20, 40 generations, 150 polish iterations).
//! 2. Three lift-off speeds (the paper's car, Table 5) with four free parameters, default
//!    settings.

use std::time::Instant;

use hump::calibrate::{
    Calibration, CalibrationRun, CalibrationSettings, Record, Target, TargetKind,
};
use hump::metrics::Evaluator;
use hump::model::Vehicle;
use hump::profile::preset;

fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

fn time(name: &str, cal: &Calibration) -> Result<(), hump::Error> {
    let (t, c) = (Instant::now(), cpu_seconds());
    let mut run = CalibrationRun::start(cal, 1)?;
    while !run.finished() {
        run.step(cal)?;
    }
    let search = t.elapsed().as_secs_f64();
    let report = cal.report(&run.best_x(cal))?;
    let total = t.elapsed().as_secs_f64();
    let cpu = match (c, cpu_seconds()) {
        (Some(a), Some(b)) => format!("{:.2} s CPU", b - a),
        _ => "CPU time not available".into(),
    };
    println!(
        "{name}: {total:.2} s wall ({search:.2} s search and polish, {:.2} s report with the \
         Jacobian), {cpu}, {} steps, misfit {:.3e}",
        total - search,
        run.history.len(),
        report.misfit
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("threads: {threads}");
    let car = Vehicle::preset("car")?;

    // 1. A measured crossing.
    let truth = car.with("k_sf", 21_000.0)?.with("c_sf", 1_900.0)?;
    let hump = preset("standard")?;
    let c = Evaluator::new(&truth)?.crossing(&hump, 30.0)?;
    let (dt, lead) = (0.002, 0.5);
    let end = c.t[c.t.len() - 1];
    let mut csv = String::from("t_s,seat_acc_ms2,body_acc_ms2\n");
    let at = |p: usize, t: f64| -> f64 {
        if t < 0.0 {
            return 0.0;
        }
        let j = c.t.partition_point(|&x| x <= t).clamp(1, c.t.len() - 1);
        let w = ((t - c.t[j - 1]) / (c.t[j] - c.t[j - 1])).clamp(0.0, 1.0);
        let y = c.probe(p);
        y[j - 1] + w * (y[j] - y[j - 1])
    };
    for i in 0..((lead + end) / dt) as usize {
        let t = i as f64 * dt - lead;
        csv.push_str(&format!(
            "{},{},{}\n",
            t + lead + 3.0,
            at(hump::sim::probe::SEAT_ACC, t),
            at(hump::sim::probe::BODY_ACC, t)
        ));
    }
    let record = Record::from_csv(&csv, "synthetic")?;
    let cal = Calibration::new(
        car.clone(),
        &[("k_sf".into(), None), ("c_sf".into(), None)],
        vec![Target::new(TargetKind::Measured {
            name: "synthetic".into(),
            record,
            profile_name: "standard".into(),
            profile: hump.clone(),
            kmh: 30.0,
        })],
        CalibrationSettings::default(),
    )?
    .with_threads(threads);
    time("measured crossing, 2 parameters", &cal)?;

    // 2. Three lift-off speeds.
    let targets = [("case1", 58.0), ("case2", 51.0), ("case3", 83.0)]
        .iter()
        .map(|&(p, kmh)| {
            Ok(Target::new(TargetKind::Liftoff {
                profile_name: p.into(),
                profile: preset(p)?,
                kmh,
            }))
        })
        .collect::<Result<Vec<_>, hump::Error>>()?;
    let free: Vec<(String, Option<(f64, f64)>)> = ["m_b", "k_sr", "c_sr", "k_tr"]
        .iter()
        .map(|k| (k.to_string(), None))
        .collect();
    let cal = Calibration::new(car, &free, targets, CalibrationSettings::default())?
        .with_threads(threads);
    time("three lift-off speeds, 4 parameters", &cal)?;
    Ok(())
}
