//! `hump sweep`: figures against speed, the lift-off speed (bisection to 0.05 km/h) and the
//! critical speed.

use std::fmt::Write;

use clap::Args;
use hump::metrics::{Axle, Evaluator};
use serde_json::json;

use super::table::Table;
use super::{input, CliResult, ProfileArgs, VehicleArg};

/// Tolerance of the lift-off speed bisection, km/h.
pub const LIFTOFF_TOL_KMH: f64 = 0.05;

#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    vehicle: VehicleArg,
    #[command(flatten)]
    profile: ProfileArgs,
    /// Speed grid FROM:TO:STEP in km/h, TO included when it falls on the grid (e.g. 5:60:5).
    #[arg(long, value_name = "FROM:TO:STEP")]
    speeds: String,
    /// One JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

pub fn axle_name(a: Axle) -> &'static str {
    match a {
        Axle::Front => "front",
        Axle::Rear => "rear",
    }
}

pub fn run(args: &SweepArgs) -> CliResult<String> {
    let named_v = input::vehicle(&args.vehicle.vehicle)?;
    let named_p = input::profile(&args.profile)?;
    let speeds = input::speeds(&args.speeds)?;
    let (vehicle, profile) = (&named_v.vehicle, &named_p.profile);
    let eval = Evaluator::new(vehicle)?;
    let sweep = eval.sweep(profile, &speeds)?;
    let liftoff = eval.liftoff_speed_from_sweep(profile, &sweep, LIFTOFF_TOL_KMH)?;
    let critical = eval.critical_speed_kmh(profile);
    let freqs = eval.model().modes()?.frequencies_hz;
    let rs = &sweep.reports;
    let note = match liftoff {
        Some(v) => format!(
            "A wheel lifts off from {v:.2} km/h: results at and above that speed are outside the \
             linear model (the tire would pull on the road), so they are not physical."
        ),
        None => "No wheel lifts off in this speed range. Results above a lift-off speed would be \
                 outside the linear model (the tire would pull on the road)."
            .to_string(),
    };
    if args.json {
        let col = |f: &dyn Fn(&hump::metrics::CrossingReport) -> f64| -> Vec<f64> {
            rs.iter().map(f).collect()
        };
        let v = json!({
            "vehicle": vehicle.to_value(),
            "profile": profile,
            "profile_description": profile.describe(),
            "speeds_kmh": sweep.speeds_kmh,
            "peak_seat_acc_ms2": col(&|r| r.peak_seat_acc_ms2),
            "peak_body_acc_ms2": col(&|r| r.peak_body_acc_ms2),
            "peak_pitch_acc_rads2": col(&|r| r.peak_pitch_acc_rads2),
            "sws_m": {"front": col(&|r| r.sws_m[0]), "rear": col(&|r| r.sws_m[1])},
            "min_tire_load_n": {
                "front": col(&|r| r.min_tire_load_n[0]),
                "rear": col(&|r| r.min_tire_load_n[1]),
            },
            "min_gap_m": col(&|r| r.min_gap_m),
            "liftoff": rs.iter().map(|r| r.liftoff.clone()).collect::<Vec<_>>(),
            "liftoff_speed_kmh": liftoff,
            "liftoff_tolerance_kmh": LIFTOFF_TOL_KMH,
            "critical_speed_kmh": critical,
            "natural_frequencies_hz": freqs,
            "note": note,
        });
        return Ok(format!("{v:#}\n"));
    }
    let mut out = String::new();
    writeln!(out, "Vehicle: {}", named_v.label)?;
    writeln!(out, "Profile: {}", named_p.label)?;
    writeln!(out)?;
    let mut t = Table::new(
        &[
            &[
                "speed",
                "seat acc",
                "seat",
                "body acc",
                "pitch acc",
                "SWS f",
                "SWS r",
                "min load f",
                "min load r",
                "min gap",
                "",
            ],
            &[
                "km/h", "m/s²", "g", "m/s²", "rad/s²", "mm", "mm", "kN", "kN", "mm", "",
            ],
        ],
        &[10],
    );
    for r in rs {
        let mut mark = Vec::new();
        if let Some(l) = &r.liftoff {
            mark.push(format!("<- lift-off ({})", axle_name(l.axle)));
        }
        if r.underbody_contact {
            mark.push("underbody hits".to_string());
        }
        t.row(vec![
            format!("{}", r.speed_kmh),
            format!("{:.3}", r.peak_seat_acc_ms2),
            format!("{:.3}", r.peak_seat_acc_ms2 / hump::G),
            format!("{:.3}", r.peak_body_acc_ms2),
            format!("{:.3}", r.peak_pitch_acc_rads2),
            format!("{:.1}", r.sws_m[0] * 1e3),
            format!("{:.1}", r.sws_m[1] * 1e3),
            format!("{:.2}", r.min_tire_load_n[0] / 1e3),
            format!("{:.2}", r.min_tire_load_n[1] / 1e3),
            format!("{:.1}", r.min_gap_m * 1e3),
            mark.join(", "),
        ]);
    }
    out.push_str(&t.render());
    writeln!(out)?;
    let at_first = rs.first().is_some_and(|r| r.liftoff.is_some());
    match liftoff {
        Some(v) if at_first => write!(
            out,
            "Lift-off speed: ≤ {v} km/h (a wheel lifts off already at the lowest speed)"
        )?,
        Some(v) => write!(out, "Lift-off speed: {v:.1} km/h")?,
        None => write!(
            out,
            "Lift-off speed: none between {} and {} km/h",
            sweep.speeds_kmh.first().copied().unwrap_or(f64::NAN),
            sweep.speeds_kmh.last().copied().unwrap_or(f64::NAN)
        )?,
    }
    writeln!(
        out,
        "; critical speed V_cr = ω₁L/π = {critical:.1} km/h (first mode {:.3} Hz)",
        freqs.first().copied().unwrap_or(f64::NAN)
    )?;
    writeln!(out, "{note}")?;
    Ok(out)
}
