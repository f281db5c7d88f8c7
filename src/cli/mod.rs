//! Argument definitions (clap derive), dispatch, errors and output. Each subcommand lives in its
//! own module and returns the text it prints; `main` writes it or reports the error.
//!
//! Exit status: 0 on success, 2 on any bad argument or input file (clap's usage errors too),
//! 1 when the output cannot be written.

use std::fmt;
use std::io::Write;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

mod calibrate;
mod fit;
mod input;
mod optimize;
mod physics;
mod simulate;
mod sweep;
mod table;
mod vehicle;
mod verdict;

/// Everything the CLI reports as "bad input": the message already names what is wrong.
#[derive(Debug)]
pub struct CliError(String);

impl CliError {
    pub fn new(message: impl Into<String>) -> Self {
        CliError(message.into())
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<hump::Error> for CliError {
    fn from(e: hump::Error) -> Self {
        CliError(e.to_string())
    }
}

impl From<fmt::Error> for CliError {
    fn from(_: fmt::Error) -> Self {
        CliError("could not format the output".into())
    }
}

/// Adds what was being read to a library error: "vehicle file `v.json`: `k_sf` = -1: …".
pub trait Context<T> {
    fn context(self, what: impl fmt::Display) -> Result<T, CliError>;
}

impl<T> Context<T> for Result<T, hump::Error> {
    fn context(self, what: impl fmt::Display) -> Result<T, CliError> {
        self.map_err(|e| CliError(format!("{what}: {e}")))
    }
}

pub type CliResult<T> = Result<T, CliError>;

const ABOUT: &str = "Road hump designer: a half car (5 DOF) and a half truck (7 DOF) crossing \
                     road humps. Speeds in km/h, lengths in metres, accelerations in m/s² \
                     (and g = 9.80665 m/s²), loads in N.";

#[derive(Parser, Debug)]
#[command(name = "hump", version, about = ABOUT, after_help = MAIN_EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

const MAIN_EXAMPLES: &str = "Examples:
  hump vehicle car > car.json
  hump modes --vehicle car.json
  hump sweep --vehicle car --profile standard --speeds 5:60:5
  hump simulate --vehicle truck --fourier 0.0691,0.0031,0.0008,0.0023,-0.0002 --length 5.99 --speed 30
  hump fit --gauge hump-a.txt --spacing 0.25
  hump check --profile standard --vehicle car --vehicle fire-engine --rules uk,nl
  hump delay --vehicle fire-engine --profile standard --approach-kmh 50 --spacing 80 --count 5
  hump tolerance --profile standard --height-tol 0.01 --length-tol 0.1 --samples 500 --seed 1
  hump setout --profile standard --step 0.25 --csv
  hump calibrate --vehicle car --free k_sf,k_sr --liftoff case1:58 --modes 1.1";

#[derive(Subcommand, Debug)]
enum Command {
    /// Print a preset vehicle as JSON (the file format `--vehicle FILE` reads back), or list
    /// the presets.
    #[command(
        after_help = "SI values, keys as in docs/MODEL.md section 6; `kind` is the topology \
                            (car: 5-DOF half car with seat, truck: 7-DOF cab-over half truck). \
                            Sources of every value: docs/REFERENCE_DATA.md.\n\nExamples:\n  \
                            hump vehicle --list\n  hump vehicle car\n  hump vehicle fire-engine > fire-engine.json"
    )]
    Vehicle(vehicle::VehicleArgs),
    /// Natural frequencies (Hz) with each mode's dominant DOF, and static tire loads (N).
    #[command(after_help = "Examples:\n  hump modes --vehicle truck\n  \
                            hump modes --vehicle my-car.json --json")]
    Modes(vehicle::ModesArgs),
    /// Peak accelerations, suspension travel, tire loads and underbody gap against speed, with
    /// the lift-off, bottoming and critical speeds.
    #[command(
        after_help = "Bottoming speed (km/h, per travel: seat, front, rear; JSON \
                            `bottoming_speed_kmh`, null when not reached): with --travel-limits \
                            on, the lowest speed at which a stop is met in the model with the \
                            stops; with off (the default), where the linear model's travel first \
                            reaches the vehicle's stops (`seat_bump` … `rear_rebound`, m). Both \
                            bisected to 0.05 km/h, as the lift-off speed.\n\n\
                            Examples:\n  hump sweep --vehicle car --profile standard --speeds 5:60:5\n  \
                            hump sweep --vehicle truck --profile my-hump.json --speeds 10:100:10 --json\n  \
                            hump sweep --vehicle car --fourier 0.0981,0.0021,0.0026 --length 5.93 --speeds 5:100:5\n  \
                            hump sweep --vehicle car --profile short-bump --speeds 2:20:2 --contact unilateral --envelope average\n  \
                            hump sweep --vehicle truck --profile standard --speeds 5:60:5 --travel-limits on"
    )]
    Sweep(sweep::SweepArgs),
    /// One crossing at one speed: a summary, or the time histories as JSON or CSV.
    #[command(
        after_help = "Time t = 0 s is the front wheel at the hump's leading edge (also with \
                            --envelope: an enveloped run starts at t = -lead/V). The summary \
                            includes the ISO 2631-1 comfort figures (a_w, crest factor, MTVV, VDV). \
                            With --travel-limits on it lists each stop met (when, for how long, \
                            peak force in N, closing speed in m/s) and each time the rider lifts \
                            off the seat.\n\n\
                            Examples:\n  hump simulate --vehicle car --profile standard --speed 30\n  \
                            hump simulate --vehicle truck --profile case3 --speed 50 --csv > crossing.csv\n  \
                            hump simulate --vehicle car --profile short-bump --speed 40 --contact unilateral --envelope disc --tire-radius 0.3\n  \
                            hump simulate --vehicle truck --profile standard --speed 20 --travel-limits on"
    )]
    Simulate(simulate::SimulateArgs),
    /// Heights from string-gauge readings, with polynomial and Fourier (sine series) fits.
    #[command(after_help = fit::FIT_HELP)]
    Fit(fit::FitArgs),
    /// Optimize a Fourier hump (paper eq. 6) with the paper's GA or differential evolution.
    #[command(
        after_help = "Objective f in m/s². Lift-off speeds on 5..150 km/h.\n\n\
                            Examples:\n  hump optimize --weights 1,1,1,1 --seed 1\n  \
                            hump optimize --weights 3.5,3.5,1,1 --algorithm de --no-dip --json\n  \
                            hump optimize --weights 2,1,2,1 --seed 7 --stop-after 100 --save-state run.json\n  \
                            hump optimize --resume run.json"
    )]
    Optimize(optimize::OptimizeArgs),
    /// Check a design against national rule sets, with each vehicle's comfort-limited and
    /// lift-off speeds.
    #[command(after_help = verdict::CHECK_HELP)]
    Check(verdict::CheckArgs),
    /// Time a vehicle (an emergency vehicle, say) loses at one hump or a series of humps.
    #[command(after_help = verdict::DELAY_HELP)]
    Delay(verdict::DelayArgs),
    /// Construction tolerance: a seeded Monte Carlo run of built humps; the spread of the
    /// lift-off and comfort-limited speeds and each rule's pass rate.
    #[command(after_help = verdict::TOLERANCE_HELP)]
    Tolerance(verdict::ToleranceArgs),
    /// The setting-out sheet: heights in mm at a step along the hump, the edges and the crest.
    #[command(after_help = verdict::SETOUT_HELP)]
    Setout(verdict::SetoutArgs),
    /// GA against differential evolution over several seeds on the paper's three weight cases.
    #[command(after_help = "Example:\n  hump compare --output docs/optimizer-comparison.md")]
    Compare(optimize::CompareArgs),
    /// Fit chosen vehicle parameters, within bounds, to lift-off speeds, natural frequencies
    /// and measured crossings; the calibrated vehicle JSON and what the targets pin down.
    #[command(after_help = calibrate::CALIBRATE_HELP)]
    Calibrate(calibrate::CalibrateArgs),
    /// The paper's three cases with its GA settings, beside its Table 5 (markdown).
    #[command(after_help = "Example:\n  hump paper-check --output docs/paper-check.md")]
    PaperCheck(optimize::PaperCheckArgs),
}

/// `--vehicle V`.
#[derive(Args, Debug)]
pub struct VehicleArg {
    /// A preset (`hump vehicle --list`: car, truck, bus, …) or a path to a vehicle JSON file
    /// (as printed by `hump vehicle NAME`).
    #[arg(long, value_name = "PRESET|FILE")]
    pub vehicle: String,
}

/// `--profile NAME|FILE.json` or `--fourier A1,...,AN --length L`.
#[derive(Args, Debug)]
pub struct ProfileArgs {
    /// A preset hump name or a profile JSON file (see the list below).
    #[arg(
        long,
        value_name = "NAME|FILE.json",
        required_unless_present = "fourier",
        conflicts_with_all = ["fourier", "length"],
        long_help = input::profile_help(),
    )]
    pub profile: Option<String>,
    /// Fourier hump h(x) = Σ a_n sin(nπx/L): coefficients a_1..a_N in metres, comma-separated.
    #[arg(
        long,
        value_name = "A1,A2,...",
        requires = "length",
        allow_hyphen_values = true
    )]
    pub fourier: Option<String>,
    /// Length L of the `--fourier` hump, metres.
    #[arg(
        long,
        value_name = "L",
        requires = "fourier",
        allow_negative_numbers = true
    )]
    pub length: Option<f64>,
}

fn run(cli: Cli) -> CliResult<String> {
    match cli.command {
        Command::Vehicle(a) => vehicle::run_vehicle(&a),
        Command::Modes(a) => vehicle::run_modes(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Simulate(a) => simulate::run(&a),
        Command::Fit(a) => fit::run(&a),
        Command::Optimize(a) => optimize::run_optimize(&a),
        Command::Check(a) => verdict::run_check(&a),
        Command::Delay(a) => verdict::run_delay(&a),
        Command::Tolerance(a) => verdict::run_tolerance(&a),
        Command::Setout(a) => verdict::run_setout(&a),
        Command::Compare(a) => optimize::run_compare(&a),
        Command::PaperCheck(a) => optimize::run_paper_check(&a),
        Command::Calibrate(a) => calibrate::run(&a),
    }
}

/// Parses the arguments (clap exits 2 on a usage error, 0 for `--help`), runs the subcommand
/// and writes its output.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let text = match run(cli) {
        Ok(text) => text,
        Err(e) => {
            eprintln!("hump: error: {e}");
            return ExitCode::from(2);
        }
    };
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        // `hump simulate --csv | head`: the reader has what it wanted.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("hump: error: cannot write the output: {e}");
            ExitCode::from(1)
        }
    }
}
