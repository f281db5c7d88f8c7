//! The ids of the page's elements (index.html) that more than one place names: one constant
//! each, so that a renamed element is a compile error, not a silent miss.

/// The profile chart (canvas).
pub const PROFILE_CHART: &str = "profile-chart";
/// The sweep chart (canvas).
pub const SWEEP_CHART: &str = "sweep-chart";
/// The crossing's side view (canvas).
pub const ANIMATION: &str = "animation";
/// The crossing's time histories (canvas).
pub const HISTORY_CHART: &str = "history-chart";
/// The comfort table's box.
pub const COMFORT: &str = "comfort";
/// The page's message line (errors and notes).
pub const MESSAGE: &str = "message";
/// The profile preset picker.
pub const PRESET: &str = "preset";
/// The length slider (`-num`: its number box).
pub const LENGTH: &str = "length";
/// The optimize panel's section.
pub const OPTIMIZE: &str = "optimize";
/// The verdict panel's section.
pub const VERDICT: &str = "verdict";

/// The calibrate section's lane picker.
pub const CAL_LANE: &str = "cal-lane";
/// The calibrate section's record box (CSV text).
pub const CAL_TEXT: &str = "cal-text";
/// The calibrate section's record upload.
pub const CAL_FILE: &str = "cal-file";
/// The calibrate section's hump picker.
pub const CAL_HUMP: &str = "cal-hump";
/// The calibrate section's speed, km/h.
pub const CAL_SPEED: &str = "cal-speed";
/// The calibrate section's free-parameter checkboxes' box (each `cal-free-KEY`).
pub const CAL_FREE: &str = "cal-free";
/// The calibrate section's generations.
pub const CAL_GENERATIONS: &str = "cal-generations";
/// The calibrate section's population.
pub const CAL_POPULATION: &str = "cal-population";
/// The calibrate section's polish iterations.
pub const CAL_POLISH: &str = "cal-polish";
/// The calibrate section's seed.
pub const CAL_SEED: &str = "cal-seed";
/// The calibrate section's Run button.
pub const CAL_RUN: &str = "cal-run";
/// The calibrate section's Stop button.
pub const CAL_STOP: &str = "cal-stop";
/// The calibrate section's progress bar.
pub const CAL_PROGRESS: &str = "cal-progress";
/// The calibrate section's status line.
pub const CAL_STATUS: &str = "cal-status";
/// The calibrate section's overlay chart (canvas).
pub const CAL_CHART: &str = "cal-chart";
/// The calibrate section's result (table, misfits, notes, the use button).
pub const CAL_RESULT: &str = "cal-result";
/// The calibrate section's parameter table body.
pub const CAL_PARAMS_BODY: &str = "cal-params-body";
/// The calibrate section's misfit line.
pub const CAL_MISFIT: &str = "cal-misfit";
/// The calibrate section's identifiability notes (a list).
pub const CAL_NOTES: &str = "cal-notes";
/// The calibrate section's "Use this vehicle" button.
pub const CAL_USE: &str = "cal-use";

/// The input fields that are not part of the design but are kept across reloads
/// (`design::workspace`): the string-gauge readings and their unit, y0 and spacing, and the
/// calibrate section's lane, record, hump, speed and run settings, each with the name a
/// message gives it. The lane comes before the fields that depend on it.
pub const WORKSPACE_FIELDS: [(&str, &str); 12] = [
    ("gauge-text", "the readings"),
    ("gauge-unit", "the readings' unit"),
    ("gauge-y0", "the readings' y0"),
    ("gauge-spacing", "the readings' spacing"),
    (CAL_LANE, "the calibrated lane"),
    (CAL_TEXT, "the record"),
    (CAL_HUMP, "the hump crossed"),
    (CAL_SPEED, "the record's speed"),
    (CAL_GENERATIONS, "the generations"),
    (CAL_POPULATION, "the population"),
    (CAL_POLISH, "the polish iterations"),
    (CAL_SEED, "the seed"),
];

/// The sections whose inputs and changes save the workspace.
pub const WORKSPACE_SECTIONS: [&str; 2] = ["gauge", "calibrate"];
