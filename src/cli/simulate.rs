//! `hump simulate`: one crossing at one speed.

use std::fmt::Write;

use clap::Args;
use hump::metrics::Evaluator;
use hump::sim::probe;
use serde_json::json;

use super::sweep::axle_name;
use super::{input, CliError, CliResult, ProfileArgs, VehicleArg};

#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    vehicle: VehicleArg,
    #[command(flatten)]
    profile: ProfileArgs,
    /// Speed, km/h (0 < KMH ≤ 400).
    #[arg(long, value_name = "KMH", allow_negative_numbers = true)]
    speed: f64,
    /// One JSON object: the time histories and the report.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// A header row and one row per time sample.
    #[arg(long)]
    csv: bool,
}

const CSV_HEADER: &str = "t_s,road_front_m,road_rear_m,seat_acc_ms2,body_acc_ms2,\
                          pitch_acc_rads2,sws_front_m,sws_rear_m,tire_load_front_n,\
                          tire_load_rear_n,gap_m";

pub fn run(args: &SimulateArgs) -> CliResult<String> {
    let named_v = input::vehicle(&args.vehicle.vehicle)?;
    let named_p = input::profile(&args.profile)?;
    let (vehicle, profile) = (&named_v.vehicle, &named_p.profile);
    let kmh = args.speed;
    let eval = Evaluator::new(vehicle)?;
    let report = eval.report(profile, kmh)?;
    let note = if report.liftoff.is_some() {
        "A wheel lifts off during this crossing: the linear model is outside its range (the tire \
         would pull on the road), so the results after lift-off are not physical."
    } else {
        "Both wheels stay on the road."
    };
    if !(args.json || args.csv) {
        return summary(&named_v.label, &named_p.label, &report, note);
    }
    let c = eval.crossing(profile, kmh)?;
    let p = |i: usize| -> CliResult<&[f64]> {
        c.probes
            .get(i)
            .map(Vec::as_slice)
            .ok_or_else(|| CliError::new(format!("the simulation lacks probe {i}")))
    };
    let cols: [&[f64]; 11] = [
        &c.t,
        &c.road[0],
        &c.road[1],
        p(probe::SEAT_ACC)?,
        p(probe::BODY_ACC)?,
        p(probe::PITCH_ACC)?,
        p(probe::SWS_FRONT)?,
        p(probe::SWS_REAR)?,
        p(probe::LOAD_FRONT)?,
        p(probe::LOAD_REAR)?,
        &c.gap,
    ];
    if args.csv {
        let mut out = String::with_capacity(c.t.len() * 160);
        writeln!(out, "{CSV_HEADER}")?;
        for i in 0..c.t.len() {
            for (j, col) in cols.iter().enumerate() {
                if j > 0 {
                    out.push(',');
                }
                write!(out, "{:?}", col.get(i).copied().unwrap_or(f64::NAN))?;
            }
            out.push('\n');
        }
        return Ok(out);
    }
    let v = json!({
        "vehicle": vehicle.to_value(),
        "profile": profile,
        "profile_description": profile.describe(),
        "speed_kmh": kmh,
        "front_exit_s": c.front_exit_s,
        "rear_entry_s": c.rear_entry_s,
        "rear_exit_s": c.rear_exit_s,
        "t_s": cols[0],
        "road_m": {"front": cols[1], "rear": cols[2]},
        "seat_acc_ms2": cols[3],
        "body_acc_ms2": cols[4],
        "pitch_acc_rads2": cols[5],
        "sws_m": {"front": cols[6], "rear": cols[7]},
        "tire_load_n": {"front": cols[8], "rear": cols[9]},
        "gap_m": cols[10],
        "gap_at_m": c.gap_at,
        "report": report,
        "note": note,
    });
    Ok(format!("{v:#}\n"))
}

fn summary(
    vehicle: &str,
    profile: &str,
    r: &hump::metrics::CrossingReport,
    note: &str,
) -> CliResult<String> {
    let mut out = String::new();
    writeln!(out, "Vehicle: {vehicle}")?;
    writeln!(out, "Profile: {profile}")?;
    writeln!(out, "Speed:   {} km/h", r.speed_kmh)?;
    writeln!(out)?;
    let acc = r.peak_seat_acc_ms2;
    writeln!(
        out,
        "Peak seat acceleration      {acc:8.3} m/s²  ({:.3} g)",
        acc / hump::G
    )?;
    writeln!(
        out,
        "Peak body acceleration      {:8.3} m/s²",
        r.peak_body_acc_ms2
    )?;
    writeln!(
        out,
        "Peak pitch acceleration     {:8.3} rad/s²",
        r.peak_pitch_acc_rads2
    )?;
    writeln!(
        out,
        "Suspension travel (SWS)     {:8.1} mm front, {:.1} mm rear",
        r.sws_m[0] * 1e3,
        r.sws_m[1] * 1e3
    )?;
    writeln!(
        out,
        "Minimum tire load           {:8.0} N front, {:.0} N rear",
        r.min_tire_load_n[0], r.min_tire_load_n[1]
    )?;
    match &r.liftoff {
        Some(l) => writeln!(
            out,
            "Lift-off                    {} wheel at t = {:.3} s, {:.2} m from the hump's leading edge",
            axle_name(l.axle),
            l.t_s,
            l.x_m
        )?,
        None => writeln!(out, "Lift-off                    none")?,
    }
    writeln!(
        out,
        "Minimum underbody gap       {:8.1} mm at t = {:.3} s, ξ = {:+.2} m from the chassis CG{}",
        r.min_gap_m * 1e3,
        r.min_gap_at.0,
        r.min_gap_at.1,
        if r.underbody_contact {
            " (the underbody hits the hump)"
        } else {
            ""
        }
    )?;
    writeln!(out, "\n{note}")?;
    Ok(out)
}
