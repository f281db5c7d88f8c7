//! `hump fit`: string-gauge readings → heights h_i = y0 − y_i, then a least-squares polynomial
//! and a Fourier sine series through them.

use std::fmt::Write;

use clap::Args;
use hump::profile::fit::{self, Fit, DEFAULT_DEGREE, DEFAULT_TERMS};
use hump::profile::gauge::{self, LengthUnit};
use hump::profile::Profile;
use serde_json::json;

use super::table::Table;
use super::{input, CliError, CliResult, Context};

pub const FIT_HELP: &str = "Gauge file format: one reading per line or several per line, \
separated by commas, spaces, tabs or semicolons (on a line with `;` or a tab, a comma is a \
decimal comma). A line with exactly two numbers is `x y` (then every line must be). Lines \
starting with `#`, blank lines and a header line without numbers are skipped. Readings y_i are \
the distances from the string down to the road surface; heights are h_i = y0 − y_i.

Example file (readings in mm every 0.25 m):
  # hump A, string over the crown
  80 74 62 48 36 28 25 28 36 48 62 74 80

Examples:
  hump fit --gauge hump-a.txt --spacing 0.25
  hump fit --gauge hump-a.txt --spacing 0.25 --y0 0.080 --degree 4 --terms 3 --json
  hump fit --gauge xy-in-cm.txt --unit cm";

#[derive(Args, Debug)]
pub struct FitArgs {
    /// Text file of string-gauge readings (format below).
    #[arg(long, value_name = "FILE")]
    gauge: String,
    /// Unit of the readings and of the x column, if any.
    #[arg(long, value_name = "UNIT", value_parser = ["mm", "cm", "m"], default_value = "mm")]
    unit: String,
    /// Reading over the flat road, metres [default: mean of the first and last readings].
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    y0: Option<f64>,
    /// Distance between readings, metres (needed when the file has no x column).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    spacing: Option<f64>,
    /// Polynomial degree [default: 6, lowered to fit the number of readings].
    #[arg(long, value_name = "N")]
    degree: Option<usize>,
    /// Number of sine terms of the Fourier fit [default: 5, lowered to fit the readings].
    #[arg(long, value_name = "N")]
    terms: Option<usize>,
    /// One JSON object {readings, heights_m, polynomial, fourier}.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &FitArgs) -> CliResult<String> {
    let unit: LengthUnit = args.unit.parse().context("--unit")?;
    let text = input::read_text(&args.gauge, "gauge file")?;
    let what = format!("gauge file `{}`", args.gauge);
    if let Some(y0) = args.y0 {
        hump::error::finite("y0", y0).context("--y0")?;
    }
    let y0_in_unit = args.y0.map(|y| y / unit.factor());
    let readings = gauge::parse(&text, unit, y0_in_unit, args.spacing).map_err(|e| match e {
        // Line 0 means "not tied to a line": leave the line out of the message.
        hump::Error::Gauge { line: 0, reason } => CliError::new(format!("{what}: {reason}")),
        e => CliError::new(format!("{what}: {e}")),
    })?;
    let heights = readings.heights();
    let n = heights.len();
    let mut notes = Vec::new();
    // Defaults adapt to short files (a degree-d polynomial needs d + 1 points, N sine terms
    // N + 1); values the user gave are used as given and the library says if they cannot be.
    let degree = args.degree.unwrap_or_else(|| {
        let d = DEFAULT_DEGREE.min(n.saturating_sub(1));
        if d < DEFAULT_DEGREE {
            notes.push(format!("polynomial degree lowered to {d} ({n} readings)"));
        }
        d
    });
    let terms = args.terms.unwrap_or_else(|| {
        let t = DEFAULT_TERMS.min(n.saturating_sub(2)).max(1);
        if t < DEFAULT_TERMS {
            notes.push(format!("Fourier terms lowered to {t} ({n} readings)"));
        }
        t
    });
    let poly = fit::polynomial(&readings.x_m, &heights, degree)
        .context(format!("{what}: polynomial fit of degree {degree}"))?;
    let four = fit::fourier(&readings.x_m, &heights, terms)
        .context(format!("{what}: Fourier fit with {terms} terms"))?;
    if args.json {
        let v = json!({
            "readings": readings,
            "unit": unit.symbol(),
            "heights_m": heights,
            "polynomial": poly,
            "fourier": four,
            "notes": notes,
        });
        return Ok(format!("{v:#}\n"));
    }
    let mut out = String::new();
    writeln!(
        out,
        "Gauge file: {} ({n} readings, unit {unit}); y0 = {} {unit} ({})",
        args.gauge,
        fmt_g(readings.y0_m / unit.factor()),
        if args.y0.is_some() {
            "given"
        } else {
            "mean of the end readings"
        }
    )?;
    writeln!(out)?;
    let y_head = format!("y_i, {unit}");
    let mut t = Table::new(&[&["i", "x_i, m", y_head.as_str(), "h_i, mm"]], &[]);
    for (i, ((x, y), h)) in readings
        .x_m
        .iter()
        .zip(&readings.y_m)
        .zip(&heights)
        .enumerate()
    {
        t.row(vec![
            i.to_string(),
            format!("{x:.3}"),
            fmt_g(y / unit.factor()),
            format!("{:.1}", h * 1e3),
        ]);
    }
    out.push_str(&t.render());
    for note in &notes {
        writeln!(out, "note: {note}")?;
    }
    writeln!(out)?;
    if let Profile::Polynomial {
        coefficients,
        length_m,
    } = &poly.profile
    {
        writeln!(
            out,
            "Polynomial fit, degree {degree}: h(x) = Σ c_k x^k on [0, {length_m:.3}] m (x from the first reading)"
        )?;
        for (k, c) in coefficients.iter().enumerate() {
            let unit = match k {
                0 => "m".to_string(),
                1 => "(m/m)".to_string(),
                _ => format!("m^-{}", k - 1),
            };
            writeln!(out, "  c_{k} = {c:+.6e} {unit}")?;
        }
    }
    residuals(&mut out, &poly)?;
    writeln!(out)?;
    if let Profile::Fourier {
        coefficients_m,
        length_m,
    } = &four.profile
    {
        writeln!(
            out,
            "Fourier fit, {terms} term{}: h(x) = Σ a_n sin(nπx/L), L = {length_m:.3} m",
            if terms == 1 { "" } else { "s" }
        )?;
        for (i, a) in coefficients_m.iter().enumerate() {
            writeln!(out, "  a_{} = {:+.3} mm", i + 1, a * 1e3)?;
        }
    }
    residuals(&mut out, &four)?;
    writeln!(
        out,
        "\nAs a --profile file: {}",
        serde_json::to_string(&four.profile).unwrap_or_default()
    )?;
    Ok(out)
}

fn residuals(out: &mut String, f: &Fit) -> CliResult<()> {
    writeln!(
        out,
        "  residuals: RMS {:.2} mm, max {:.2} mm",
        f.rms_residual_m * 1e3,
        f.max_residual_m * 1e3
    )?;
    Ok(())
}

/// A reading in its own unit without float noise (0.08 m → "0.08", 80 mm → "80").
fn fmt_g(v: f64) -> String {
    hump::chart::plain_number(v)
}
