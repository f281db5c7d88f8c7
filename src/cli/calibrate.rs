//! `hump calibrate` (issue 13): fits chosen vehicle parameters to lift-off speeds, natural
//! frequencies and measured crossings. The model is in `hump::calibrate`.

use std::fmt::Write;

use clap::Args;
use hump::calibrate::{
    Algorithm, Calibration, CalibrationReport, CalibrationRun, CalibrationSettings, Record, Target,
    TargetKind,
};
use serde_json::{json, Value};

use super::table::Table;
use super::{input, CliError, CliResult, Context};

pub const CALIBRATE_HELP: &str = "Targets (combine any; each has a weight, default 1):
  --liftoff PROFILE:KMH[:WEIGHT]   a lift-off speed on a hump (repeatable)
  --modes F1,F2,...                the lowest undamped natural frequencies, Hz (--modes-weight W)
  --measured FILE.csv --profile P --speed KMH   a measured crossing (repeatable, in order;
                                   --measured-weight W once per record, or not at all)
A record holds `t_s` and one or more of seat_acc_ms2, body_acc_ms2, pitch_acc_rads2, as \
`hump simulate --csv` writes them. Its time origin is unknown: the fit finds when the front \
wheel reached the hump, among the offsets at which the whole crossing (hump length plus \
wheelbase) lies inside the record.

Misfit: Σ w·r², r dimensionless: (V_fit − V)/V for a lift-off speed, (f_fit − f)/f per \
frequency, the normalised RMS error for a record (mean over its channels). A lift-off speed \
beyond the top of --liftoff-speeds counts as that top.

Free parameters: keys of docs/MODEL.md section 6 (the model's; not travel limits or tire \
geometry). Default bounds: a factor of 3 either side of the start value; --bounds KEY:LO:HI \
overrides (SI units, must contain the start value and lie in the parameter's physical range). \
The search runs DE or the GA on the parameters (log-scaled when positive), then a Nelder-Mead \
polish; seeded, every core natively (--threads).

Identifiability: from the Jacobian at the optimum (relative parameters and record offsets, \
central differences of 1 %) and its SVD. A parameter is pinned down when a 10 % change, the \
others re-fitted, moves the residual norm by at least 0.01; the output names every parameter \
that is not, and the combinations the targets do not see.

Examples:
  hump calibrate --vehicle car --free k_sf,k_sr --modes 1.1,1.4
  hump calibrate --vehicle car --free k_tf,k_tr,c_sf --liftoff case1:58 --liftoff case3:83 --seed 2
  hump calibrate --vehicle car --free k_sf,c_sf --bounds c_sf:500:5000 \\
      --measured crossing.csv --profile standard --speed 30 --output my-car.json
  hump calibrate --vehicle truck --free k_sf,k_sr --liftoff case1:52:2 --modes 1.2 --json";

#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// The start vehicle: a preset or a vehicle JSON file.
    #[arg(long, value_name = "PRESET|FILE")]
    vehicle: String,
    /// Parameters to fit, comma-separated keys (docs/MODEL.md section 6), e.g. k_sf,c_sf.
    #[arg(long, value_name = "K1,K2,...", required = true)]
    free: String,
    /// Bounds of one free parameter, SI (repeatable), e.g. c_sf:500:5000.
    #[arg(long, value_name = "KEY:LO:HI", allow_hyphen_values = true)]
    bounds: Vec<String>,
    /// A lift-off speed target: hump (preset or file), km/h, optional weight (repeatable).
    #[arg(long, value_name = "PROFILE:KMH[:W]")]
    liftoff: Vec<String>,
    /// Natural-frequency target: the lowest undamped frequencies, Hz, ascending.
    #[arg(long, value_name = "F1,F2,...")]
    modes: Option<String>,
    /// Weight of the --modes target.
    #[arg(
        long,
        value_name = "W",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    modes_weight: f64,
    /// A measured crossing, CSV (repeatable; each with its --profile and --speed, in order).
    #[arg(long, value_name = "FILE.csv")]
    measured: Vec<String>,
    /// The hump of each --measured record (a preset or a profile JSON file).
    #[arg(long, value_name = "NAME|FILE.json")]
    profile: Vec<String>,
    /// The speed of each --measured record, km/h.
    #[arg(long, value_name = "KMH", allow_negative_numbers = true)]
    speed: Vec<f64>,
    /// Weight of each --measured record (none: all 1).
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    measured_weight: Vec<f64>,
    /// Search algorithm.
    #[arg(long, value_parser = ["de", "ga"], default_value = "de")]
    algorithm: String,
    /// Population of the search.
    #[arg(long, value_name = "N", default_value_t = 20)]
    population: usize,
    /// Generations of the search.
    #[arg(long, value_name = "N", default_value_t = 40)]
    generations: usize,
    /// Nelder-Mead iterations of the polish (0: none).
    #[arg(long, value_name = "N", default_value_t = 150)]
    polish: usize,
    /// Seed of the search.
    #[arg(long, value_name = "S", default_value_t = 1)]
    seed: u64,
    /// Speed grid of the lift-off search FROM:TO:STEP, km/h.
    #[arg(long, value_name = "FROM:TO:STEP", default_value = "5:200:5")]
    liftoff_speeds: String,
    /// Threads evaluating a generation at once [default: every core].
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Write the calibrated vehicle JSON to this file (usable as --vehicle).
    #[arg(long, value_name = "FILE")]
    output: Option<String>,
    /// One JSON object: `vehicle`, `targets` (each `kind`, `measured`, `fitted`), `misfit`,
    /// `parameters`, `identifiability`, `warnings`.
    #[arg(long)]
    json: bool,
}

/// `PROFILE:KMH[:W]`: trailing numbers split off from the right, so a path may hold colons.
fn liftoff_target(arg: &str) -> CliResult<Target> {
    let bad = || {
        CliError::new(format!(
            "--liftoff `{arg}`: expected PROFILE:KMH or PROFILE:KMH:WEIGHT, e.g. case1:58"
        ))
    };
    let (rest, last) = arg.rsplit_once(':').ok_or_else(bad)?;
    let last: f64 = last.trim().parse().map_err(|_| bad())?;
    let (name, kmh, weight) = match rest.rsplit_once(':') {
        Some((name, k)) if k.trim().parse::<f64>().is_ok() => {
            (name, k.trim().parse::<f64>().map_err(|_| bad())?, last)
        }
        _ => (rest, last, 1.0),
    };
    if name.trim().is_empty() {
        return Err(bad());
    }
    let named = input::profile(&super::ProfileArgs {
        profile: Some(name.trim().to_string()),
        fourier: None,
        length: None,
    })
    .map_err(|e| CliError::new(format!("--liftoff `{arg}`: {e}")))?;
    Ok(Target {
        kind: TargetKind::Liftoff {
            profile_name: name.trim().to_string(),
            profile: named.profile,
            kmh,
        },
        weight,
    })
}

fn bounds_arg(arg: &str) -> CliResult<(String, (f64, f64))> {
    let parts: Vec<&str> = arg.split(':').map(str::trim).collect();
    let [key, lo, hi] = parts.as_slice() else {
        return Err(CliError::new(format!(
            "--bounds `{arg}`: expected KEY:LO:HI, e.g. c_sf:500:5000"
        )));
    };
    let num = |s: &str, what: &str| -> CliResult<f64> {
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                CliError::new(format!(
                    "--bounds `{arg}`: {what} `{s}` is not a finite number"
                ))
            })
    };
    Ok((key.to_string(), (num(lo, "LO")?, num(hi, "HI")?)))
}

fn targets(args: &CalibrateArgs) -> CliResult<Vec<Target>> {
    let mut out = Vec::new();
    for a in &args.liftoff {
        out.push(liftoff_target(a)?);
    }
    if let Some(m) = &args.modes {
        let hz = input::number_list(m, "--modes")?;
        out.push(Target {
            kind: TargetKind::Modes { hz },
            weight: args.modes_weight,
        });
    }
    let n = args.measured.len();
    if args.profile.len() != n || args.speed.len() != n {
        return Err(CliError::new(format!(
            "--measured: {n} record(s) need as many --profile and --speed (got {} and {}), \
             given in the same order",
            args.profile.len(),
            args.speed.len()
        )));
    }
    if !(args.measured_weight.is_empty() || args.measured_weight.len() == n) {
        return Err(CliError::new(format!(
            "--measured-weight: give one per record ({n}) or none, got {}",
            args.measured_weight.len()
        )));
    }
    for i in 0..n {
        let file = &args.measured[i];
        let text = input::read_text(file, "measured record")?;
        let record = Record::from_csv(&text, &format!("--measured `{file}`"))?;
        let named = input::profile(&super::ProfileArgs {
            profile: Some(args.profile[i].clone()),
            fourier: None,
            length: None,
        })?;
        out.push(Target {
            kind: TargetKind::Measured {
                name: file.clone(),
                record,
                profile_name: args.profile[i].clone(),
                profile: named.profile,
                kmh: args.speed[i],
            },
            weight: args.measured_weight.get(i).copied().unwrap_or(1.0),
        });
    }
    if out.is_empty() {
        return Err(CliError::new(
            "no target: give --liftoff PROFILE:KMH, --modes F1,... or --measured FILE.csv \
             with --profile and --speed",
        ));
    }
    Ok(out)
}

pub fn run(args: &CalibrateArgs) -> CliResult<String> {
    let named = input::vehicle(&args.vehicle)?;
    let mut free: Vec<(String, Option<(f64, f64)>)> = Vec::new();
    for k in args.free.split(',').map(str::trim) {
        if k.is_empty() {
            return Err(CliError::new(format!(
                "--free `{}`: an empty parameter name",
                args.free
            )));
        }
        free.push((k.to_string(), None));
    }
    for b in &args.bounds {
        let (key, lohi) = bounds_arg(b)?;
        let slot = free.iter_mut().find(|(k, _)| *k == key).ok_or_else(|| {
            CliError::new(format!(
                "--bounds `{b}`: `{key}` is not among the --free parameters ({})",
                args.free
            ))
        })?;
        slot.1 = Some(lohi);
    }
    let targets = targets(args)?;
    let settings = CalibrationSettings {
        algorithm: if args.algorithm == "ga" {
            Algorithm::Ga
        } else {
            Algorithm::De
        },
        population: args.population,
        generations: args.generations,
        polish_iterations: args.polish,
        liftoff_grid_kmh: input::speeds(&args.liftoff_speeds)
            .map_err(|e| CliError::new(e.to_string().replace("--speeds", "--liftoff-speeds")))?,
        ..CalibrationSettings::default()
    };
    let threads = match args.threads {
        Some(0) => return Err(CliError::new("--threads: must be at least 1")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let cal = Calibration::new(named.vehicle.clone(), &free, targets, settings)
        .context("calibrate")?
        .with_threads(threads);
    let clock = std::time::Instant::now();
    let mut run = CalibrationRun::start(&cal, args.seed)?;
    while !run.finished() {
        run.step(&cal)?;
    }
    let report = cal.report(&run.best_x(&cal))?;
    let seconds = clock.elapsed().as_secs_f64();
    if let Some(path) = &args.output {
        let text = serde_json::to_string_pretty(&report.vehicle.to_value())
            .map_err(|e| CliError::new(e.to_string()))?;
        std::fs::write(path, text + "\n")
            .map_err(|e| CliError::new(format!("--output `{path}`: cannot write: {e}")))?;
    }
    if args.json {
        let mut v = serde_json::to_value(&report).map_err(|e| CliError::new(e.to_string()))?;
        if let Some(o) = v.as_object_mut() {
            o.insert("start_vehicle".into(), json!(named.label));
            o.insert("seed".into(), json!(args.seed));
            o.insert("steps".into(), json!(run.history.len()));
        }
        return Ok(format!("{v:#}\n"));
    }
    text(&named.label, args, &report, seconds, threads)
}

fn show(v: &Value) -> String {
    match v {
        Value::Null => "no lift-off".into(),
        Value::Number(n) => format!("{:.2}", n.as_f64().unwrap_or(f64::NAN)),
        Value::Array(a) => a.iter().map(show).collect::<Vec<_>>().join(", "),
        Value::Object(o) => o
            .iter()
            .map(|(k, v)| format!("{k} {}", show(v)))
            .collect::<Vec<_>>()
            .join("; "),
        other => other.to_string(),
    }
}

fn text(
    label: &str,
    args: &CalibrateArgs,
    r: &CalibrationReport,
    seconds: f64,
    threads: usize,
) -> CliResult<String> {
    let mut out = String::new();
    writeln!(
        out,
        "Calibration of {label}: {} search, population {}, {} generations, {} polish \
         iterations, seed {} ({threads} thread(s), {seconds:.1} s)\n",
        args.algorithm.to_uppercase(),
        args.population,
        args.generations,
        args.polish,
        args.seed
    )?;
    writeln!(
        out,
        "Targets (lift-off km/h, frequencies Hz, peaks m/s² or rad/s²):"
    )?;
    let mut t = Table::new(
        &[&["kind", "target", "weight", "measured", "fitted"]],
        &[0, 1, 3, 4],
    );
    for tv in &r.targets {
        t.row(vec![
            tv["kind"].as_str().unwrap_or("").to_string(),
            tv["label"].as_str().unwrap_or("").to_string(),
            show(&tv["weight"]),
            show(&tv["measured"]),
            show(&tv["fitted"]),
        ]);
    }
    out.push_str(&t.render());
    writeln!(out, "\nMisfit: {:.4e}\n", r.misfit)?;
    let mut p = Table::new(
        &[&["parameter", "unit", "start", "bounds", "fitted", "pinned"]],
        &[0, 1, 5],
    );
    for f in &r.parameters {
        p.row(vec![
            f.free.key.clone(),
            f.free.unit.clone(),
            format!("{:.6}", f.free.start),
            format!("{:.6} .. {:.6}", f.free.lo, f.free.hi),
            format!(
                "{:.6}{}",
                f.fitted,
                if f.at_bound { " (at a bound)" } else { "" }
            ),
            if f.pinned {
                format!("yes ({:.3})", f.sensitivity_10pct)
            } else {
                format!("no ({:.3})", f.sensitivity_10pct)
            },
        ]);
    }
    out.push_str(&p.render());
    writeln!(
        out,
        "\n(pinned: residual change for a 10 % change, the others re-fitted; ≥ {} pins it)",
        hump::calibrate::PINNED_THRESHOLD
    )?;
    let id = &r.identifiability;
    writeln!(
        out,
        "\nIdentifiability: Jacobian {} × {}, singular values {}",
        id.jacobian_shape.0,
        id.jacobian_shape.1,
        id.singular_values
            .iter()
            .map(|s| format!("{s:.3e}"))
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    if id.statements.is_empty() {
        writeln!(out, "Every free parameter is pinned down by the targets.")?;
    }
    for s in &id.statements {
        writeln!(out, "- {s}")?;
    }
    if !r.warnings.is_empty() {
        writeln!(out, "\nWarnings:")?;
        for w in &r.warnings {
            writeln!(out, "- {w}")?;
        }
    }
    match &args.output {
        Some(path) => writeln!(out, "\nCalibrated vehicle written to {path}.")?,
        None => {
            writeln!(
                out,
                "\nCalibrated vehicle (save it and pass it as --vehicle):"
            )?;
            let text = serde_json::to_string_pretty(&r.vehicle.to_value())
                .map_err(|e| CliError::new(e.to_string()))?;
            writeln!(out, "{text}")?;
        }
    }
    Ok(out)
}
