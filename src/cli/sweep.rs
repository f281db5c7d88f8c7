//! `hump sweep`: figures against speed, the lift-off speed (bisection to 0.05 km/h), the
//! bottoming speeds (the same bisection) and the critical speed.

use std::fmt::Write;

use clap::Args;
use hump::metrics::comfort::ComfortReport;
use hump::metrics::travel::{self, LinearTravel};
use hump::metrics::{Axle, CrossingReport, Evaluator, SpeedSweep};
use hump::model::TravelLimits;
use hump::sim::piecewise::{StopAt, StopReport, StopSide};
use hump::sim::unilateral::TireFlights;
use serde_json::json;

use super::physics::{self, ContactArg, ModelArgs, Road};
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
    #[command(flatten)]
    model: ModelArgs,
    /// ISO 2631-1 comfort figures per speed (a_w, MTVV, VDV): they need a full crossing per
    /// speed, which on a harmonic hump with bonded tires costs far more than the closed-form
    /// sweep; `off` skips them (the JSON comfort arrays are then null and the MTVV column shows –).
    #[arg(long, value_name = "on|off", value_parser = ["on", "off"], default_value = "on")]
    comfort: String,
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

/// One speed of the sweep.
struct Row {
    report: CrossingReport,
    /// None with `--comfort off`.
    comfort: Option<ComfortReport>,
    /// Front and rear flights (`--contact unilateral` only).
    flights: Option<[TireFlights; 2]>,
    /// What the stops did (`--travel-limits on` only).
    stops: Option<StopRow>,
}

/// The travel limits' figures of one speed.
struct StopRow {
    /// Peak stop force per travel (seat, front, rear), N; None where no stop is met.
    peak_n: [Option<f64>; 3],
    /// Time on the stops per travel, s.
    time_on_s: [f64; 3],
    /// The stops met ("rear bump" …).
    met: Vec<String>,
    /// Time the rider spends off the seat, s (None when the rider cannot leave it).
    off_seat_s: Option<f64>,
}

impl StopRow {
    fn of(st: &StopReport) -> StopRow {
        let mut met = Vec::new();
        for at in StopAt::ALL {
            for side in StopSide::ALL {
                if st.hits.iter().any(|h| h.at == at && h.side == side) {
                    met.push(format!("{} {}", at.name(), side.name()));
                }
            }
        }
        StopRow {
            peak_n: StopAt::ALL.map(|at| st.peak_force_n(at)),
            time_on_s: StopAt::ALL.map(|at| st.time_on_stop_s(at)),
            met,
            off_seat_s: st.rider_separation.then_some(st.separations.airborne_s),
        }
    }

    fn hits(&self) -> [bool; 3] {
        self.peak_n.map(|p| p.is_some())
    }
}

pub fn run(args: &SweepArgs) -> CliResult<String> {
    let named_v = input::vehicle(&args.vehicle.vehicle)?;
    let named_p = input::profile(&args.profile)?;
    let speeds = input::speeds(&args.speeds)?;
    let (vehicle, profile) = (&named_v.vehicle, &named_p.profile);
    let eval = Evaluator::new(vehicle)?;
    let road = physics::road(&args.model, vehicle, profile)?;
    let contact = args.model.contact;
    let unilateral = contact == ContactArg::Unilateral;
    let limits = args.model.limits(vehicle);
    let with_comfort = args.comfort == "on";
    let mut rows = Vec::with_capacity(speeds.len());
    if contact == ContactArg::Linear && road.envelope.is_none() && limits.is_none() {
        // The paper's model: the evaluator's reports (closed form for harmonic humps), and a
        // full crossing per speed for the comfort figures.
        for r in eval.sweep(profile, &speeds)?.reports {
            let comfort = if with_comfort {
                Some(physics::comfort(&eval.crossing(profile, r.speed_kmh)?))
            } else {
                None
            };
            rows.push(Row {
                comfort,
                report: r,
                flights: None,
                stops: None,
            });
        }
    } else {
        for &kmh in &speeds {
            let run = physics::crossing(&eval, &road, contact, limits.as_ref(), kmh)?;
            rows.push(Row {
                report: CrossingReport {
                    speed_kmh: kmh,
                    ..eval.report_of(&run.crossing)
                },
                comfort: with_comfort.then(|| physics::comfort(&run.crossing)),
                flights: run.flights.map(|f| f.tires),
                stops: run.stops.as_ref().map(StopRow::of),
            });
        }
    }
    // The lift-off speed is the bonded model's (as the paper defines it), on the road the
    // vehicle sees.
    let liftoff = if unilateral {
        eval.liftoff_speed(&road.profile, &speeds, LIFTOFF_TOL_KMH)?
    } else {
        let sweep = SpeedSweep {
            speeds_kmh: speeds.clone(),
            reports: rows.iter().map(|r| r.report.clone()).collect(),
        };
        eval.liftoff_speed_from_sweep(&road.profile, &sweep, LIFTOFF_TOL_KMH)?
    };
    let first_flight = if unilateral {
        first_flight_kmh(&eval, &road, limits.as_ref(), &speeds, &rows)?
    } else {
        None
    };
    let bottoming = bottoming_kmh(
        &eval,
        &road,
        contact,
        limits.as_ref(),
        vehicle,
        &speeds,
        &rows,
    )?;
    let critical = eval.critical_speed_kmh(profile);
    let freqs = eval.model().modes()?.frequencies_hz;
    let sweep = SpeedSweep {
        speeds_kmh: speeds,
        reports: Vec::new(),
    };
    let rs: Vec<&CrossingReport> = rows.iter().map(|r| &r.report).collect();
    let note = match liftoff {
        Some(v) => format!(
            "A wheel lifts off from {v:.2} km/h: results at and above that speed are outside the \
             linear model (the tire would pull on the road), so they are not physical."
        ),
        None => "No wheel lifts off in this speed range. Results above a lift-off speed would be \
                 outside the linear model (the tire would pull on the road)."
            .to_string(),
    };
    let note = if unilateral {
        format!(
            "Unilateral tires: the figures are those of tires that push but cannot pull, so they \
             stay physical above the lift-off speed. The linear model's note: {note}"
        )
    } else {
        note
    };
    if args.json {
        let col =
            |f: &dyn Fn(&CrossingReport) -> f64| -> Vec<f64> { rs.iter().map(|r| f(r)).collect() };
        let ccol = |f: &dyn Fn(&ComfortReport) -> f64| -> Option<Vec<f64>> {
            rows.iter().map(|r| r.comfort.as_ref().map(f)).collect()
        };
        let mut v = json!({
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
            "a_w_ms2": ccol(&|c| c.a_w_ms2),
            "mtvv_ms2": ccol(&|c| c.mtvv_ms2),
            "vdv_ms175": ccol(&|c| c.vdv_ms175),
            "crest_factor": ccol(&|c| c.crest_factor),
            "contact": if unilateral { "unilateral" } else { "linear" },
            "envelope": road.envelope_json(),
            "lead_in_m": road.lead_in_m,
            "liftoff": rs.iter().map(|r| r.liftoff.clone()).collect::<Vec<_>>(),
            "liftoff_speed_kmh": liftoff,
            "liftoff_tolerance_kmh": LIFTOFF_TOL_KMH,
            "travel_limits": if limits.is_some() { "on" } else { "off" },
            "bottoming_speed_kmh": {
                "seat": bottoming[0],
                "front": bottoming[1],
                "rear": bottoming[2],
            },
            "bottoming_basis": if limits.is_some() { "stops" } else { "linear_travel" },
            "critical_speed_kmh": critical,
            "natural_frequencies_hz": freqs,
            "note": note,
        });
        if let (true, Some(obj)) = (unilateral, v.as_object_mut()) {
            let tire = |w: usize,
                        f: &dyn Fn(&TireFlights) -> serde_json::Value|
             -> Vec<serde_json::Value> {
                rows.iter()
                    .map(|r| {
                        r.flights
                            .as_ref()
                            .map_or(serde_json::Value::Null, |t| f(&t[w]))
                    })
                    .collect()
            };
            obj.insert(
                "airborne_s".into(),
                json!({"front": tire(0, &|t| json!(t.airborne_s)), "rear": tire(1, &|t| json!(t.airborne_s))}),
            );
            obj.insert(
                "max_landing_load_n".into(),
                json!({
                    "front": tire(0, &|t| json!(t.max_landing_load_n)),
                    "rear": tire(1, &|t| json!(t.max_landing_load_n)),
                }),
            );
            obj.insert("first_flight_speed_kmh".into(), json!(first_flight));
        }
        if let (true, Some(obj)) = (limits.is_some(), v.as_object_mut()) {
            let per = |f: &dyn Fn(&StopRow, usize) -> serde_json::Value| {
                let col = |j: usize| -> Vec<serde_json::Value> {
                    rows.iter()
                        .map(|r| {
                            r.stops
                                .as_ref()
                                .map_or(serde_json::Value::Null, |s| f(s, j))
                        })
                        .collect()
                };
                json!({"seat": col(0), "front": col(1), "rear": col(2)})
            };
            obj.insert("stop_peak_force_n".into(), per(&|s, j| json!(s.peak_n[j])));
            obj.insert("time_on_stop_s".into(), per(&|s, j| json!(s.time_on_s[j])));
            obj.insert(
                "stops_met".into(),
                json!(rows
                    .iter()
                    .map(|r| r.stops.as_ref().map_or(Vec::new(), |s| s.met.clone()))
                    .collect::<Vec<_>>()),
            );
            obj.insert(
                "rider_off_seat_s".into(),
                json!(rows
                    .iter()
                    .map(|r| r.stops.as_ref().and_then(|s| s.off_seat_s))
                    .collect::<Vec<_>>()),
            );
        }
        return Ok(format!("{v:#}\n"));
    }
    let mut out = String::new();
    writeln!(out, "Vehicle: {}", named_v.label)?;
    writeln!(out, "Profile: {}", named_p.label)?;
    if let Some(line) = road.describe() {
        writeln!(out, "{line}")?;
    }
    if unilateral {
        writeln!(out, "Contact: unilateral (tires push but cannot pull)")?;
    }
    if limits.is_some() {
        writeln!(
            out,
            "Travel limits: on (the seat's stroke and each axle's travel end in stops)"
        )?;
    }
    writeln!(out)?;
    let mut head: Vec<&str> = vec![
        "speed",
        "seat acc",
        "seat",
        "MTVV",
        "body acc",
        "pitch acc",
        "SWS f",
        "SWS r",
        "min load f",
        "min load r",
        "min gap",
    ];
    let mut units: Vec<&str> = vec![
        "km/h", "m/s²", "g", "m/s²", "m/s²", "rad/s²", "mm", "mm", "kN", "kN", "mm",
    ];
    if unilateral {
        head.extend(["flight f", "flight r", "landing f", "landing r"]);
        units.extend(["s", "s", "kN", "kN"]);
    }
    if limits.is_some() {
        head.extend(["stop seat", "stop f", "stop r", "off seat"]);
        units.extend(["kN", "kN", "kN", "s"]);
    }
    head.push("");
    units.push("");
    let mark_col = head.len() - 1;
    let mut t = Table::new(&[&head, &units], &[mark_col]);
    for row in &rows {
        let r = &row.report;
        let mut mark = Vec::new();
        match (&row.flights, &r.liftoff) {
            (Some(f), _) => {
                let flying: Vec<&str> = ["front", "rear"]
                    .into_iter()
                    .zip(f.iter())
                    .filter(|(_, t)| !t.flights.is_empty())
                    .map(|(n, _)| n)
                    .collect();
                if !flying.is_empty() {
                    mark.push(format!("<- flight ({})", flying.join(", ")));
                }
            }
            (None, Some(l)) => mark.push(format!("<- lift-off ({})", axle_name(l.axle))),
            (None, None) => {}
        }
        if let Some(st) = &row.stops {
            if !st.met.is_empty() {
                let text = format!("bottoming ({})", st.met.join(", "));
                mark.push(if mark.is_empty() {
                    format!("<- {text}")
                } else {
                    text
                });
            }
        }
        if r.underbody_contact {
            mark.push("underbody hits".to_string());
        }
        let mut cells = vec![
            format!("{}", r.speed_kmh),
            format!("{:.3}", r.peak_seat_acc_ms2),
            format!("{:.3}", r.peak_seat_acc_ms2 / hump::G),
            row.comfort
                .as_ref()
                .map_or("–".to_string(), |c| format!("{:.3}", c.mtvv_ms2)),
            format!("{:.3}", r.peak_body_acc_ms2),
            format!("{:.3}", r.peak_pitch_acc_rads2),
            format!("{:.1}", r.sws_m[0] * 1e3),
            format!("{:.1}", r.sws_m[1] * 1e3),
            kn(r.min_tire_load_n[0]),
            kn(r.min_tire_load_n[1]),
            format!("{:.1}", r.min_gap_m * 1e3),
        ];
        if let Some(f) = &row.flights {
            for tire in f {
                cells.push(format!("{:.4}", tire.airborne_s));
            }
            for tire in f {
                cells.push(
                    tire.max_landing_load_n
                        .map_or("–".to_string(), |n| format!("{:.2}", n / 1e3)),
                );
            }
        }
        if let Some(st) = &row.stops {
            for p in st.peak_n {
                cells.push(p.map_or("–".to_string(), |n| format!("{:.2}", n / 1e3)));
            }
            cells.push(
                st.off_seat_s
                    .map_or("–".to_string(), |s| format!("{:.4}", s)),
            );
        }
        cells.push(mark.join(", "));
        t.row(cells);
    }
    out.push_str(&t.render());
    writeln!(out)?;
    let at_first = rs.first().is_some_and(|r| r.liftoff.is_some());
    match liftoff {
        Some(v) if at_first && v <= hump::bounds::SPEED_KMH.min => write!(
            out,
            "Lift-off speed: ≤ {v} km/h (a wheel lifts off even at the slowest speed the model \
             takes)"
        )?,
        Some(v) if at_first => write!(
            out,
            "Lift-off speed: {v:.1} km/h (below the sweep's lowest speed, {} km/h: refined \
             down from it)",
            sweep.speeds_kmh.first().copied().unwrap_or(f64::NAN)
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
    if unilateral {
        let at_first = rows
            .first()
            .and_then(|r| r.flights.as_ref())
            .is_some_and(|f| f.iter().any(|t| !t.flights.is_empty()));
        match first_flight {
            Some(v) if at_first => writeln!(
                out,
                "First wheel flight (unilateral tires): ≤ {v} km/h (already at the lowest speed)"
            )?,
            Some(v) => writeln!(
                out,
                "First wheel flight (unilateral tires): {v:.1} km/h (the linear model's lift-off \
                 speed: {})",
                liftoff.map_or("none in this range".to_string(), |l| format!("{l:.1} km/h"))
            )?,
            None => writeln!(
                out,
                "First wheel flight (unilateral tires): none in this range"
            )?,
        }
    }
    bottoming_line(&mut out, &bottoming, &speeds_of(&rows), limits.is_some())?;
    writeln!(out, "{note}")?;
    Ok(out)
}

fn speeds_of(rows: &[Row]) -> Vec<f64> {
    rows.iter().map(|r| r.report.speed_kmh).collect()
}

/// "Bottoming speed (…): seat 14.8 km/h, front none, rear 13.6 km/h".
fn bottoming_line(
    out: &mut String,
    b: &[Option<f64>; 3],
    speeds: &[f64],
    on: bool,
) -> CliResult<()> {
    let lowest = speeds.first().copied().unwrap_or(f64::NAN);
    let cells: Vec<String> = StopAt::ALL
        .iter()
        .zip(b)
        .map(|(at, v)| match v {
            Some(v) if *v <= lowest => format!("{} ≤ {v} km/h", at.name()),
            Some(v) => format!("{} {v:.1} km/h", at.name()),
            None => format!("{} none", at.name()),
        })
        .collect();
    if on {
        writeln!(
            out,
            "Bottoming speed (the lowest speed at which a stop is met): {}",
            cells.join(", ")
        )?;
    } else {
        writeln!(
            out,
            "Bottoming speed (where the linear model's travel reaches the vehicle's stops; \
             --travel-limits on puts them in the model): {}",
            cells.join(", ")
        )?;
    }
    Ok(())
}

/// The bottoming speeds: with the stops in the model, the lowest speed at which the piecewise
/// runs of the rows meet a stop (bisected with more runs); without, where the linear model's
/// travel reaches the vehicle's limits (closed form or general engine), on the road the
/// vehicle sees.
fn bottoming_kmh(
    eval: &Evaluator,
    road: &Road,
    contact: ContactArg,
    limits: Option<&TravelLimits>,
    vehicle: &hump::model::Vehicle,
    speeds: &[f64],
    rows: &[Row],
) -> CliResult<[Option<f64>; 3]> {
    match limits {
        Some(limits) => {
            let hits: Vec<[bool; 3]> = rows
                .iter()
                .map(|r| r.stops.as_ref().map_or([false; 3], StopRow::hits))
                .collect();
            let opts = physics::piecewise_options(contact, Some(*limits));
            Ok(travel::bottoming_from_grid(
                speeds,
                &hits,
                LIFTOFF_TOL_KMH,
                |s| travel::hits_at(eval, &road.profile, s, &opts),
            )?)
        }
        None => {
            let lin = LinearTravel::new(eval, &vehicle.travel_limits())?;
            Ok(lin.bottoming_speed(&road.profile, speeds, LIFTOFF_TOL_KMH)?)
        }
    }
}

/// A load in kN with two decimals; a load that rounds to zero prints as 0.00, not −0.00 (the
/// unilateral engine records loads of ±1e-9 N at a switch).
fn kn(n: f64) -> String {
    let s = format!("{:.2}", n / 1e3);
    if s == "-0.00" {
        "0.00".into()
    } else {
        s
    }
}

/// The lowest speed at which the unilateral model (with the stops, when `limits` is Some)
/// shows a flight: the first grid speed with one, bisected against the grid speed below it to
/// [`LIFTOFF_TOL_KMH`].
fn first_flight_kmh(
    eval: &Evaluator,
    road: &Road,
    limits: Option<&TravelLimits>,
    speeds: &[f64],
    rows: &[Row],
) -> CliResult<Option<f64>> {
    let flies = |r: &Row| {
        r.flights
            .as_ref()
            .is_some_and(|f| f.iter().any(|t| !t.flights.is_empty()))
    };
    let Some(i) = rows.iter().position(flies) else {
        return Ok(None);
    };
    if i == 0 {
        return Ok(speeds.first().copied());
    }
    let (mut lo, mut hi) = (speeds[i - 1], speeds[i]);
    while hi - lo > LIFTOFF_TOL_KMH {
        let mid = 0.5 * (lo + hi);
        let run = physics::crossing(eval, road, ContactArg::Unilateral, limits, mid)?;
        if run.flights.as_ref().is_some_and(|f| f.any()) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(hi))
}
