//! The verdict commands (issue 12): `hump check` (rules and comfort-limited speeds), `hump
//! delay` (time an emergency vehicle loses), `hump tolerance` (Monte Carlo of the built hump)
//! and `hump setout` (the setting-out sheet). The models are in `hump::verdict`.

use std::fmt::Write;

use clap::Args;
use hump::metrics::Evaluator;
use hump::verdict::comfort_speed::{ComfortMeasure, ComfortSpeedOptions};
use hump::verdict::rules::{self, RuleParams, RuleSet};
use hump::verdict::tolerance::{Spread, ToleranceOptions, ToleranceRun};
use hump::verdict::{assess, delay, geometry, setout};
use hump::{kmh_to_ms, ms_to_kmh};
use serde_json::json;

use super::table::Table;
use super::{input, CliError, CliResult, Context, ProfileArgs};

pub const CHECK_HELP: &str = "Rule sets (`--list-rules` prints every rule with its limit and \
source): uk, uk-table, uk-bus-hump, uk-bus-table, nl-30, nl-50, fr-round, fr-table, in, \
us-hump, us-table, id-bump, id-hump, id-table, dk. A country code selects all its sets (nl = \
nl-30,nl-50; fr; us; id), `uk` is the Regulations' set alone. `dk` checks the peak seat \
acceleration of the car preset at --dk-speed-kmh against --dk-limit-g: Denmark defines a bump \
by that acceleration, and its limits were not retrieved, so they are yours to give.

Comfort-limited speed: the highest speed at which the peak seat acceleration (or, with \
--comfort-measure mtvv, the ISO 2631-1 MTVV) stays within --comfort-limit [default 0.5 g, \
the Belgian road research centre's discomfort threshold; 1.25 m/s² for the MTVV]. It \
is the speed a driver who accepts no more discomfort picks, not a V85 from field data. \
Source standing of each rule: [F] found, [W] weak source, [?] not verified (docs/verdict.md).

Examples:
  hump check --profile standard --rules uk,nl
  hump check --profile round-top --vehicle car --vehicle fire-engine --rules fr --json
  hump check --profile standard --rules dk --dk-limit-g 0.7 --dk-speed-kmh 30
  hump check --list-rules";

pub const DELAY_HELP: &str = "Model: brake at the deceleration from the approach speed to the \
crossing speed (the vehicle's comfort-limited speed, or --crossing-kmh), hold it while the \
vehicle is on the hump (length + wheelbase), accelerate back. With --spacing and --count, \
humps closer than it takes to regain the approach speed are crossed without regaining it. \
Deceleration and acceleration default per vehicle class (docs/verdict.md gives the sources).

Examples:
  hump delay --vehicle fire-engine --profile standard --approach-kmh 50
  hump delay --vehicle fire-engine --profile standard --approach-kmh 50 --spacing 80 --count 5 --json
  hump delay --vehicle ambulance --profile round-top --approach-kmh 60 --crossing-kmh 25";

pub const TOLERANCE_HELP: &str = "Each sample is a built hump: crest height off by up to \
±--height-tol, length off by up to ±--length-tol (uniform), plus a smooth error along the hump \
of RMS --smooth-error (a measured hump gets its readings' own noise instead). Prints P5 / P50 / \
P95 of the lift-off and comfort-limited speeds and each rule's pass rate. The same seed gives \
the same result on any number of threads.

Examples:
  hump tolerance --profile standard --height-tol 0.01 --length-tol 0.1 --samples 500 --seed 1
  hump tolerance --profile case1 --vehicle car,truck --rules uk,nl --samples 200 --json";

pub const SETOUT_HELP: &str = "Heights in mm at every step from the leading edge, plus the \
trailing edge and the crest; chainage in m from the leading edge.

Examples:
  hump setout --profile standard
  hump setout --profile round-top --step 0.1 --csv > setout.csv";

/// The comfort options shared by check, delay and tolerance.
#[derive(Args, Debug)]
pub struct ComfortArgs {
    /// Comfort measure of the comfort-limited speed: peak seat acceleration or ISO 2631-1 MTVV.
    #[arg(long, value_name = "peak|mtvv", value_parser = ["peak", "mtvv"], default_value = "peak")]
    comfort_measure: String,
    /// Threshold of that measure: g for `peak` [default 0.5], m/s² for `mtvv` [default 1.25].
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    comfort_limit: Option<f64>,
}

impl ComfortArgs {
    fn options(&self) -> CliResult<ComfortSpeedOptions> {
        let measure = if self.comfort_measure == "mtvv" {
            ComfortMeasure::Mtvv
        } else {
            ComfortMeasure::PeakSeat
        };
        let mut o = ComfortSpeedOptions::for_measure(measure);
        if let Some(x) = self.comfort_limit {
            hump::error::positive("comfort limit", x).context("--comfort-limit")?;
            o.threshold_ms2 = match measure {
                ComfortMeasure::PeakSeat => x * hump::G,
                ComfortMeasure::Mtvv => x,
            };
        }
        Ok(o)
    }

    fn describe(&self, o: &ComfortSpeedOptions) -> String {
        match o.measure {
            ComfortMeasure::PeakSeat => format!(
                "peak seat acceleration ≤ {:.2} g",
                o.threshold_ms2 / hump::G
            ),
            ComfortMeasure::Mtvv => format!("MTVV ≤ {:.2} m/s²", o.threshold_ms2),
        }
    }
}

fn evaluators(list: &[String], default: &str) -> CliResult<Vec<(String, Evaluator)>> {
    let names: Vec<String> = if list.is_empty() {
        vec![default.to_string()]
    } else {
        list.iter()
            .flat_map(|s| s.split(','))
            .map(|s| s.trim().to_string())
            .collect()
    };
    names
        .iter()
        .map(|n| {
            if n.is_empty() {
                return Err(CliError::new("--vehicle: empty vehicle name"));
            }
            let v = input::vehicle(n)?;
            let e = Evaluator::new(&v.vehicle)
                .context(format!("--vehicle `{n}`"))?
                .named(v.label);
            Ok((n.clone(), e))
        })
        .collect()
}

fn kmh(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.1}"))
}

fn fmt_value(x: f64, unit: &str) -> String {
    match unit {
        "mm" => format!("{x:.1} mm"),
        "m" => format!("{x:.3} m"),
        "%" => format!("{x:.2} %"),
        "g" => format!("{x:.3} g"),
        _ => format!("{x} {unit}"),
    }
}

// ---------------------------------------------------------------- check

#[derive(Args, Debug)]
pub struct CheckArgs {
    #[command(flatten)]
    profile: ProfileArgs,
    /// Vehicles whose comfort-limited speeds to give (presets or files; repeat the flag or
    /// separate by commas) [default: car].
    #[arg(long, value_name = "PRESET|FILE")]
    vehicle: Vec<String>,
    /// Rule sets, comma-separated (e.g. uk,nl; see below).
    #[arg(long, value_name = "SET,...", required_unless_present = "list_rules")]
    rules: Option<String>,
    /// List every rule set and rule with its limit and source, and exit.
    #[arg(long, exclusive = true)]
    list_rules: bool,
    /// Denmark (`dk`): largest peak seat acceleration of the car at the signed speed, g.
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    dk_limit_g: Option<f64>,
    /// Denmark (`dk`): the signed speed, km/h.
    #[arg(long, value_name = "KMH", allow_negative_numbers = true)]
    dk_speed_kmh: Option<f64>,
    #[command(flatten)]
    comfort: ComfortArgs,
    /// One JSON object {profile, geometry, rules, comfort_speed_kmh, liftoff_speed_kmh, ...}.
    #[arg(long)]
    json: bool,
}

fn rule_params(limit: Option<f64>, speed: Option<f64>) -> RuleParams {
    RuleParams {
        dk_limit_g: limit,
        dk_speed_kmh: speed,
    }
}

fn select_sets(list: &str, params: &RuleParams) -> CliResult<Vec<RuleSet>> {
    rules::select(list, params).map_err(|e| {
        let msg = e.to_string();
        // Name the flags, not the library's parameter names.
        let msg = msg
            .trim_start_matches("rules: ")
            .replace("dk_limit_g", "--dk-limit-g")
            .replace("dk_speed_kmh", "--dk-speed-kmh");
        CliError::new(format!("--rules `{list}`: {msg}"))
    })
}

fn list_rules() -> String {
    let mut s = String::new();
    let params = rule_params(Some(f64::NAN), Some(f64::NAN));
    for set in rules::rule_sets(&params) {
        let _ = writeln!(s, "{}: {}", set.id, set.title);
        for r in &set.rules {
            let limit = if set.id == "dk" {
                "--dk-limit-g at --dk-speed-kmh".to_string()
            } else {
                let op = match r.bound {
                    rules::Bound::AtLeast => "≥",
                    rules::Bound::AtMost => "≤",
                };
                format!(
                    "{op} {}",
                    fmt_value(r.quantity.to_unit(r.limit_si), r.quantity.unit())
                )
            };
            let _ = writeln!(
                s,
                "  {:<13} {:<22} {} {}",
                r.id,
                limit,
                r.standing.tag(),
                r.text
            );
        }
        if let Some(first) = set.rules.first() {
            let _ = writeln!(s, "  source: {}", first.source);
        }
        for q in &set.site_questions {
            let _ = writeln!(s, "  site question: {q}");
        }
    }
    s
}

pub fn run_check(args: &CheckArgs) -> CliResult<String> {
    if args.list_rules {
        return Ok(list_rules());
    }
    let named = input::profile(&args.profile)?;
    let list = args.rules.as_deref().unwrap_or("uk");
    let params = rule_params(args.dk_limit_g, args.dk_speed_kmh);
    let sets = select_sets(list, &params)?;
    let comfort = args.comfort.options()?;
    let vehicles = evaluators(&args.vehicle, "car")?;
    let evals: Vec<Evaluator> = vehicles.iter().map(|(_, e)| e.clone()).collect();
    let a = assess::assess(&named.profile, &evals, &sets, &comfort)
        .context(format!("profile {}", named.label))?;
    let g = &a.geometry;
    if args.json {
        let mut cs = serde_json::Map::new();
        let mut lo = serde_json::Map::new();
        for ((name, _), s) in vehicles.iter().zip(&a.speeds) {
            cs.insert(name.clone(), json!(s.comfort_speed_kmh));
            lo.insert(name.clone(), json!(s.liftoff_speed_kmh));
        }
        let rules: Vec<serde_json::Value> = a
            .rules
            .iter()
            .map(|r| {
                json!({
                    "set": r.set, "id": r.id, "text": r.text, "value": r.value,
                    "limit": r.limit, "bound": r.bound, "unit": r.unit, "passed": r.passed,
                    "source": r.source, "standing": r.standing,
                })
            })
            .collect();
        let v = json!({
            "profile": named.profile,
            "profile_description": named.label,
            "geometry": g,
            "rules": rules,
            "all_passed": a.rules.iter().all(|r| r.passed),
            "site_questions": sets.iter().map(|s| json!({"set": s.id, "questions": s.site_questions})).collect::<Vec<_>>(),
            "comfort_speed_kmh": cs,
            "liftoff_speed_kmh": lo,
            "comfort": {
                "measure": comfort.measure,
                "threshold_ms2": comfort.threshold_ms2,
                "note": "the highest speed at which the measure stays within the threshold: the speed a driver who accepts no more discomfort picks, not a V85 from field data",
            },
        });
        return Ok(format!(
            "{}\n",
            serde_json::to_string_pretty(&v).map_err(|e| CliError::new(e.to_string()))?
        ));
    }
    let mut s = String::new();
    writeln!(s, "Profile: {}", named.label)?;
    writeln!(
        s,
        "Geometry: height {:.1} mm at {:.3} m, length {:.3} m, plateau {:.3} m (within 1 mm of the crest), shorter ramp {:.3} m, steepest gradient {:.2} % (1:{:.1}), lip {:.1} mm, dip {:.1} mm",
        g.height_m * 1000.0,
        g.crest_at_m,
        g.length_m,
        g.plateau_m,
        g.ramp_length_m,
        g.max_gradient * 100.0,
        if g.max_gradient > 0.0 { 1.0 / g.max_gradient } else { f64::INFINITY },
        g.lip_m * 1000.0,
        g.dip_m * 1000.0
    )?;
    writeln!(s)?;
    let mut t = Table::new(
        &[&["set", "rule", "value", "limit", "", "source"]],
        &[0, 1, 4, 5],
    );
    for r in &a.rules {
        let op = match r.bound {
            rules::Bound::AtLeast => "≥ ",
            rules::Bound::AtMost => "≤ ",
        };
        t.row(vec![
            r.set.clone(),
            r.id.clone(),
            fmt_value(r.value, &r.unit),
            format!("{op}{}", fmt_value(r.limit, &r.unit)),
            if r.passed {
                "pass".into()
            } else {
                "FAIL".into()
            },
            r.standing.tag().to_string(),
        ]);
    }
    s.push_str(&t.render());
    let mut asked: Vec<&String> = Vec::new();
    for set in &sets {
        let (n, p) = (
            set.rules.len(),
            a.rules
                .iter()
                .filter(|r| r.set == set.id && r.passed)
                .count(),
        );
        writeln!(s, "{}: {p} of {n} rules pass — {}", set.id, set.title)?;
        for q in &set.site_questions {
            if !asked.contains(&q) {
                writeln!(s, "  site question: {q}")?;
                asked.push(q);
            }
        }
    }
    writeln!(s)?;
    writeln!(
        s,
        "Comfort-limited speed ({}), and lift-off speed, km/h:",
        args.comfort.describe(&comfort)
    )?;
    for ((_, e), sp) in vehicles.iter().zip(&a.speeds) {
        let beyond = match (sp.comfort_speed_kmh, sp.liftoff_speed_kmh) {
            (Some(c), Some(l)) if c >= l => {
                "  (above the lift-off speed: outside the linear model)"
            }
            (None, Some(_)) => "  (the lift-off speed comes first)",
            _ => "",
        };
        writeln!(
            s,
            "  {:<28} comfort {:>6}   lift-off {:>6}{beyond}",
            e.name(),
            kmh(sp.comfort_speed_kmh),
            kmh(sp.liftoff_speed_kmh)
        )?;
    }
    writeln!(s, "(– : not reached up to 150 km/h.) The comfort-limited speed is what a driver who accepts no more discomfort picks; it is not a V85 from field data.")?;
    writeln!(
        s,
        "Sources: `hump check --list-rules`; [F] found, [W] weak source, [?] not verified."
    )?;
    Ok(s)
}

// ---------------------------------------------------------------- delay

#[derive(Args, Debug)]
pub struct DelayArgs {
    /// The vehicle (a preset or a vehicle file).
    #[arg(long, value_name = "PRESET|FILE")]
    vehicle: String,
    #[command(flatten)]
    profile: ProfileArgs,
    /// Approach speed, km/h.
    #[arg(long, value_name = "KMH", allow_negative_numbers = true)]
    approach_kmh: f64,
    /// Crossing speed, km/h [default: the vehicle's comfort-limited speed, at most the approach
    /// speed].
    #[arg(long, value_name = "KMH", allow_negative_numbers = true)]
    crossing_kmh: Option<f64>,
    /// Distance between the leading edges of successive humps, m.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    spacing: Option<f64>,
    /// Number of humps (needs --spacing when more than 1).
    #[arg(long, value_name = "N", default_value_t = 1)]
    count: usize,
    /// Deceleration, m/s² [default: the vehicle class's].
    #[arg(long, value_name = "MS2", allow_negative_numbers = true)]
    decel: Option<f64>,
    /// Acceleration, m/s² [default: the vehicle class's].
    #[arg(long, value_name = "MS2", allow_negative_numbers = true)]
    accel: Option<f64>,
    #[command(flatten)]
    comfort: ComfortArgs,
    /// One JSON object {delay_s, total_delay_s, crossing_kmh, ...}.
    #[arg(long)]
    json: bool,
}

/// Where the deceleration and acceleration come from.
fn rates_source(args: &DelayArgs, class: &delay::ClassRates) -> String {
    match (args.decel, args.accel) {
        (Some(_), Some(_)) => "both given (--decel, --accel)".into(),
        (Some(_), None) => format!("--decel given; acceleration: {}", class.source),
        (None, Some(_)) => format!("--accel given; deceleration: {}", class.source),
        (None, None) => class.source.into(),
    }
}

pub fn run_delay(args: &DelayArgs) -> CliResult<String> {
    hump::error::positive("approach speed", args.approach_kmh).context("--approach-kmh")?;
    if args.count == 0 {
        return Err(CliError::new("--count 0: give at least 1 hump"));
    }
    if args.count > 1 && args.spacing.is_none() {
        return Err(CliError::new(format!(
            "--count {}: give --spacing M (the distance between the humps' leading edges)",
            args.count
        )));
    }
    if let Some(s) = args.spacing {
        hump::error::positive("spacing", s).context("--spacing")?;
    }
    if let Some(v) = args.crossing_kmh {
        hump::error::positive("crossing speed", v).context("--crossing-kmh")?;
    }
    for (flag, v) in [("--decel", args.decel), ("--accel", args.accel)] {
        if let Some(v) = v {
            hump::error::positive(&flag[2..], v).context(flag)?;
        }
    }
    let named_p = input::profile(&args.profile)?;
    let named_v = input::vehicle(&args.vehicle)?;
    let class_key = if hump::model::presets::find(&args.vehicle).is_ok() {
        args.vehicle.as_str()
    } else if named_v.vehicle.kind() == "truck" {
        "truck"
    } else {
        "car"
    };
    let class = delay::class_of(class_key);
    let eval = Evaluator::new(&named_v.vehicle)
        .context(format!("--vehicle `{}`", args.vehicle))?
        .named(named_v.label.clone());
    let comfort = args.comfort.options()?;
    let (crossing_kmh, basis) = match args.crossing_kmh {
        Some(v) => (v.min(args.approach_kmh), "user"),
        None => {
            match hump::verdict::comfort_speed::comfort_speed(&eval, &named_p.profile, &comfort)
                .context(format!("profile {}", named_p.label))?
            {
                Some(v) if v < args.approach_kmh => (v, "comfort"),
                _ => (
                    args.approach_kmh,
                    "approach (within the comfort limit at the approach speed)",
                ),
            }
        }
    };
    let wheelbase = eval.state_space().wheelbase;
    let length = named_p.profile.length();
    let input = delay::DelayInput {
        approach_ms: kmh_to_ms(args.approach_kmh),
        crossing_ms: kmh_to_ms(crossing_kmh),
        decel_ms2: args.decel.unwrap_or(class.decel_ms2),
        accel_ms2: args.accel.unwrap_or(class.accel_ms2),
        effective_length_m: length + wheelbase,
        spacing_m: args.spacing,
        count: args.count,
    };
    let r = delay::delay(&input)
        .map_err(|e| CliError::new(format!("{}", e).replace("`spacing`", "--spacing")))?;
    if args.json {
        let v = json!({
            "vehicle": named_v.label,
            "profile_description": named_p.label,
            "approach_kmh": args.approach_kmh,
            "crossing_kmh": crossing_kmh,
            "crossing_basis": basis,
            "decel_ms2": input.decel_ms2,
            "accel_ms2": input.accel_ms2,
            "class": class.class,
            "rates_source": rates_source(args, class),
            "effective_length_m": input.effective_length_m,
            "wheelbase_m": wheelbase,
            "spacing_m": args.spacing,
            "count": args.count,
            "delay_s": r.delay_s,
            "total_delay_s": r.total_delay_s,
            "regains_approach": r.regains_approach,
            "peak_between_kmh": r.peak_between_ms.map(ms_to_kmh),
            "braking_m": r.braking_m,
            "accelerating_m": r.accelerating_m,
        });
        return Ok(format!(
            "{}\n",
            serde_json::to_string_pretty(&v).map_err(|e| CliError::new(e.to_string()))?
        ));
    }
    let mut s = String::new();
    writeln!(s, "Vehicle: {} (class {})", named_v.label, class.class)?;
    writeln!(s, "Profile: {}", named_p.label)?;
    writeln!(
        s,
        "Approach {:.1} km/h, crossing {:.1} km/h ({basis}); brake {:.2} m/s², accelerate {:.2} m/s²; on the hump for {:.2} m (length {:.2} m + wheelbase {:.2} m)",
        args.approach_kmh, crossing_kmh, input.decel_ms2, input.accel_ms2, input.effective_length_m, length, wheelbase
    )?;
    writeln!(
        s,
        "Delay per hump: {:.2} s (braking over {:.1} m, accelerating over {:.1} m)",
        r.delay_s, r.braking_m, r.accelerating_m
    )?;
    if args.count > 1 {
        writeln!(
            s,
            "{} humps every {:.1} m: {:.2} s in all ({}; peak {:.1} km/h between humps)",
            args.count,
            args.spacing.unwrap_or(f64::NAN),
            r.total_delay_s,
            if r.regains_approach {
                "the approach speed is regained between humps"
            } else {
                "too close to regain the approach speed"
            },
            r.peak_between_ms.map_or(f64::NAN, ms_to_kmh)
        )?;
    }
    writeln!(s, "Rates: {}", rates_source(args, class))?;
    Ok(s)
}

// ---------------------------------------------------------------- tolerance

#[derive(Args, Debug)]
pub struct ToleranceArgs {
    #[command(flatten)]
    profile: ProfileArgs,
    /// Vehicles (presets or files; repeat or comma-separate) [default: car].
    #[arg(long, value_name = "PRESET|FILE")]
    vehicle: Vec<String>,
    /// Crest height tolerance ±, m.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.01,
        allow_negative_numbers = true
    )]
    height_tol: f64,
    /// Length tolerance ±, m.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.1,
        allow_negative_numbers = true
    )]
    length_tol: f64,
    /// RMS of the smooth error along the hump, m (a measured hump uses its readings' noise).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.003,
        allow_negative_numbers = true
    )]
    smooth_error: f64,
    /// Number of built humps.
    #[arg(long, value_name = "N", default_value_t = 500)]
    samples: usize,
    /// Seed.
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,
    /// Rule sets whose pass rates to give.
    #[arg(long, value_name = "SET,...", default_value = "uk")]
    rules: String,
    /// Threads [default: every core]. The result does not depend on it.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    #[command(flatten)]
    comfort: ComfortArgs,
    /// One JSON object {liftoff_kmh, comfort_kmh, pass_rate, ...}.
    #[arg(long)]
    json: bool,
}

pub fn run_tolerance(args: &ToleranceArgs) -> CliResult<String> {
    let named = input::profile(&args.profile)?;
    let sets = select_sets(&args.rules, &RuleParams::default())?;
    let vehicles = evaluators(&args.vehicle, "car")?;
    let evals: Vec<Evaluator> = vehicles.iter().map(|(_, e)| e.clone()).collect();
    let opts = ToleranceOptions {
        height_tol_m: args.height_tol,
        length_tol_m: args.length_tol,
        smooth_error_m: args.smooth_error,
        samples: args.samples,
        seed: args.seed,
        comfort: ComfortSpeedOptions {
            tol_kmh: 0.1,
            ..args.comfort.options()?
        },
        ..ToleranceOptions::default()
    };
    let flag = |e: hump::Error| {
        let m = e.to_string();
        let m = m
            .replace("`height tolerance`", "--height-tol")
            .replace("`length tolerance`", "--length-tol")
            .replace("`smooth error`", "--smooth-error")
            .replace("`samples`", "--samples");
        CliError::new(m)
    };
    let run = ToleranceRun::new(&named.profile, &evals, &sets, opts).map_err(flag)?;
    let threads = match args.threads {
        Some(0) => return Err(CliError::new("--threads 0: give at least 1")),
        Some(t) => t,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let r = run.run(threads).map_err(flag)?;
    if args.json {
        let spread = |s: &Spread| json!({"p5": s.p5, "p50": s.p50, "p95": s.p95});
        let mut lo = serde_json::Map::new();
        let mut cs = serde_json::Map::new();
        for (k, (name, _)) in vehicles.iter().enumerate() {
            lo.insert(name.clone(), spread(&r.liftoff_kmh[k]));
            cs.insert(name.clone(), spread(&r.comfort_kmh[k]));
        }
        let v = json!({
            "profile_description": named.label,
            "samples": r.samples,
            "seed": r.seed,
            "height_tol_m": args.height_tol,
            "length_tol_m": args.length_tol,
            "smooth_error_m": if r.readings_noise_m.is_some() { None } else { Some(args.smooth_error) },
            "readings_noise_m": r.readings_noise_m,
            "built_height_m": {"p5": r.height_m[0], "p50": r.height_m[1], "p95": r.height_m[2]},
            "liftoff_kmh": lo,
            "comfort_kmh": cs,
            "pass_rate": r.pass_rate.iter().map(|(id, p)| json!({"rule": id, "rate": p})).collect::<Vec<_>>(),
        });
        return Ok(format!(
            "{}\n",
            serde_json::to_string_pretty(&v).map_err(|e| CliError::new(e.to_string()))?
        ));
    }
    let mut s = String::new();
    writeln!(s, "Profile: {}", named.label)?;
    let error = match r.readings_noise_m {
        Some(n) => format!("the readings' noise {:.1} mm", n * 1000.0),
        None => format!("a smooth error of RMS {:.1} mm", args.smooth_error * 1000.0),
    };
    writeln!(
        s,
        "{} built humps (seed {}): height ±{:.1} mm, length ±{:.3} m, {error}",
        r.samples,
        r.seed,
        args.height_tol * 1000.0,
        args.length_tol
    )?;
    writeln!(
        s,
        "Built crest height P5 / P50 / P95: {:.1} / {:.1} / {:.1} mm",
        r.height_m[0] * 1000.0,
        r.height_m[1] * 1000.0,
        r.height_m[2] * 1000.0
    )?;
    writeln!(s)?;
    let mut t = Table::new(&[&["vehicle", "speed, km/h", "P5", "P50", "P95"]], &[0, 1]);
    for (k, (_, e)) in vehicles.iter().enumerate() {
        for (what, sp) in [
            ("lift-off", &r.liftoff_kmh[k]),
            ("comfort-limited", &r.comfort_kmh[k]),
        ] {
            t.row(vec![
                e.name().to_string(),
                what.into(),
                kmh(sp.p5),
                kmh(sp.p50),
                kmh(sp.p95),
            ]);
        }
    }
    s.push_str(&t.render());
    writeln!(s, "(– : not reached up to 150 km/h.)")?;
    writeln!(s)?;
    let mut t = Table::new(&[&["rule", "pass rate"]], &[0]);
    for (id, p) in &r.pass_rate {
        t.row(vec![id.clone(), format!("{:.1} %", p * 100.0)]);
    }
    s.push_str(&t.render());
    Ok(s)
}

// ---------------------------------------------------------------- setout

#[derive(Args, Debug)]
pub struct SetoutArgs {
    #[command(flatten)]
    profile: ProfileArgs,
    /// Step along the hump, m.
    #[arg(long, value_name = "M", default_value_t = setout::DEFAULT_STEP_M, allow_negative_numbers = true)]
    step: f64,
    /// CSV (chainage_m,height_mm,point) instead of the table.
    #[arg(long)]
    csv: bool,
}

pub fn run_setout(args: &SetoutArgs) -> CliResult<String> {
    let named = input::profile(&args.profile)?;
    let g = geometry::measure(&named.profile)
        .map_err(|e| CliError::new(format!("{}: {e}", named.label)))?;
    let rows = setout::setout(&named.profile, &g, args.step)
        .map_err(|e| CliError::new(format!("--step {}: {e}", args.step)))?;
    if args.csv {
        return Ok(setout::to_csv(&rows));
    }
    let mut s = String::new();
    writeln!(s, "Setting-out sheet: {}", named.label)?;
    let mut t = Table::new(&[&["chainage, m", "height, mm", ""]], &[2]);
    for r in &rows {
        t.row(vec![
            format!("{:.3}", r.chainage_m),
            format!("{:.1}", r.height_mm),
            r.point.name().into(),
        ]);
    }
    s.push_str(&t.render());
    Ok(s)
}
