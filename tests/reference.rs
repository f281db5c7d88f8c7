//! Peak seat acceleration and tire loads of both engines against an independent
//! high-accuracy integrator (adaptive Dormand–Prince at tolerance 1e-10, tests/common), on
//! every preset hump for the car and the truck at 5–120 km/h (MODEL.md 3: 0.5 %).

mod common;

use hump::metrics::{speed_grid, Evaluator};
use hump::model::Vehicle;
use hump::profile::presets;
use hump::sim::probe;

/// MODEL.md 3 asks for 0.5 %; both engines are held to this tighter bound so that a
/// regression shows long before the contract is at risk (measured: ≤ 0.02 %).
const SEAT_TOL: f64 = 0.001;

fn check_vehicle(name: &str, speeds: &[f64]) {
    let ev = Evaluator::new(&Vehicle::preset(name).unwrap()).unwrap();
    let mut worst = (0.0f64, String::new());
    for p in presets() {
        for &s in speeds {
            let run = ev.crossing(&p.profile, s).unwrap();
            // The peaks come while the wheels cross and just after: integrate to 1.5 s past the
            // rear wheel's exit (the engines' own runs go on until the response has died down).
            let t_end = run.t.last().unwrap().min(run.rear_exit_s + 1.5);
            let r = common::reference(ev.model(), &p.profile, s / 3.6, t_end, 1e-10, 5e-4);
            let general = run.extremes().abs_max[probe::SEAT_ACC];
            let report = ev.report(&p.profile, s).unwrap();
            let seat_only = ev.peak_seat(&p.profile, s).unwrap();
            for (engine, got) in [
                ("general", general),
                ("report", report.peak_seat_acc_ms2),
                ("seat-only", seat_only),
            ] {
                let err = (got / r.peak_seat_acc - 1.0).abs();
                if err > worst.0 {
                    worst = (err, format!("{engine} {} at {s} km/h", p.name));
                }
                assert!(
                    err < SEAT_TOL,
                    "{name} {} {s} km/h {engine}: {got} vs reference {} ({:.4} %)",
                    p.name,
                    r.peak_seat_acc,
                    100.0 * err
                );
            }
            // Smallest total tire load: within 1 % of the static load.
            for i in 0..2 {
                let w = ev.model().static_loads_n[i];
                let e = (report.min_tire_load_n[i] - r.min_load[i]).abs() / w;
                assert!(
                    e < 0.01,
                    "{name} {} {s} km/h tire {i}: {} vs {}",
                    p.name,
                    report.min_tire_load_n[i],
                    r.min_load[i]
                );
            }
        }
    }
    println!(
        "{name}: worst seat-acceleration error {:.4} % ({})",
        100.0 * worst.0,
        worst.1
    );
}

#[test]
fn car_matches_reference_on_every_preset() {
    check_vehicle("car", &speed_grid(5.0, 120.0, 5.0).unwrap());
}

#[test]
fn truck_matches_reference_on_every_preset() {
    check_vehicle("truck", &speed_grid(5.0, 120.0, 5.0).unwrap());
}
