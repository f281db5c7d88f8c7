//! The documented range of every physical input, in one place, chosen from what a road hump
//! and a road vehicle are (docs/reliability.md gives each range's reason at length). The
//! parsers and constructors of the core check against these, so the CLI, the page (links,
//! storage, JSON upload, pasted readings) and the core refuse the same values with the same
//! message, which names the field, the value and the range:
//!
//! ```
//! use hump::bounds::SPEED_KMH;
//! assert!(SPEED_KMH.check("speed", 30.0).is_ok());
//! let e = SPEED_KMH.check("speed", 0.0001).unwrap_err().to_string();
//! assert_eq!(e, "`speed` = 0.0001: must be between 1 and 200 km/h (slower than walking pace \
//! a crossing is quasi-static; faster, no road has humps)");
//! ```
//!
//! Besides refusing the absurd, the ranges keep every computation bounded: a crossing at
//! 1 km/h over a 50 m hump is at most a few hundred thousand steps of the general engine, and
//! [`MAX_SIMULATION_STEPS`] refuses, before it starts, any simulation the options would make
//! longer.

use crate::error::{Error, Result};

/// A closed range `[min, max]` of one kind of input, its unit and why it is that range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    /// Smallest accepted value.
    pub min: f64,
    /// Largest accepted value.
    pub max: f64,
    /// Unit of `min` and `max` ("m", "km/h", "" for counts).
    pub unit: &'static str,
    /// Why this is the range (the short form; docs/reliability.md has the long one).
    pub reason: &'static str,
}

impl Bound {
    /// `value` if it is finite and in `[min, max]`; otherwise an [`Error::InvalidParameter`]
    /// naming `field`, the value and the range.
    pub fn check(&self, field: &str, value: f64) -> Result<f64> {
        if value.is_finite() && value >= self.min && value <= self.max {
            Ok(value)
        } else {
            Err(Error::invalid(field, value, self.describe()))
        }
    }

    /// [`Bound::check`] for a count.
    pub fn check_count(&self, field: &str, n: usize) -> Result<usize> {
        self.check(field, n as f64).map(|_| n)
    }

    /// Whether `value` is accepted.
    pub fn contains(&self, value: f64) -> bool {
        value.is_finite() && value >= self.min && value <= self.max
    }

    /// "must be between 1 and 200 km/h (reason)".
    pub fn describe(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!(
            "must be between {} and {}{unit} ({})",
            self.min, self.max, self.reason
        )
    }
}

const fn bound(min: f64, max: f64, unit: &'static str, reason: &'static str) -> Bound {
    Bound {
        min,
        max,
        unit,
        reason,
    }
}

// --- speeds --------------------------------------------------------------------------------

/// Crossing speed, km/h.
pub const SPEED_KMH: Bound = bound(
    1.0,
    200.0,
    "km/h",
    "slower than walking pace a crossing is quasi-static; faster, no road has humps",
);

/// Step of a speed grid (`--speeds FROM:TO:STEP`, sweeps), km/h.
pub const SPEED_STEP_KMH: Bound = bound(
    0.01,
    199.0,
    "km/h",
    "finer than 0.01 km/h no figure changes; coarser than the speed range is one speed",
);

/// Speeds in one grid or list.
pub const SPEED_COUNT: Bound = bound(
    1.0,
    20_000.0,
    "",
    "the whole speed range at the finest step",
);

// --- hump geometry ---------------------------------------------------------------------------

/// Length L of a hump, m (a flat-top hump's 2 L_r + L_f, a sampled one's last x).
pub const HUMP_LENGTH_M: Bound = bound(
    0.05,
    50.0,
    "m",
    "from a rumble strip to a raised junction; longer is a hill, not a hump",
);

/// Height H of a hump shape given by its height, m.
pub const HUMP_HEIGHT_M: Bound = bound(
    0.0001,
    0.5,
    "m",
    "below 0.1 mm it is road texture; above 0.5 m no road vehicle crosses it",
);

/// A Fourier coefficient a_n, m, and a height h of a sampled or polynomial hump, m (signed:
/// shapes may dip below the road).
pub const HEIGHT_M: Bound = bound(
    -0.5,
    0.5,
    "m",
    "a road surface within half a metre of the road; beyond, no road vehicle crosses it",
);

/// Largest contribution |c_k| L^k of one polynomial term over the hump, m.
pub const POLYNOMIAL_TERM_M: Bound = bound(
    -100.0,
    100.0,
    "m",
    "terms of a fitted hump cancel, but not 200 times its height; beyond, the sum is noise",
);

/// Ramp length L_r of a flat-top hump, m.
pub const RAMP_LENGTH_M: Bound = bound(
    0.01,
    25.0,
    "m",
    "a ramp shorter than 1 cm is a step; longer than half the longest hump is no ramp",
);

/// Plateau length L_f of a flat-top hump, m.
pub const PLATEAU_LENGTH_M: Bound = bound(0.0, 50.0, "m", "within the longest hump");

/// Sine terms of a Fourier hump.
pub const FOURIER_TERMS: Bound = bound(
    1.0,
    200.0,
    "",
    "the 200th harmonic of the shortest hump is shorter than a tire's contact patch",
);

/// Degree of a polynomial hump (number of coefficients − 1) and of a polynomial fit.
pub const POLYNOMIAL_DEGREE: Bound = bound(
    0.0,
    12.0,
    "",
    "a measured hump needs about 6; beyond 12 a fit follows the gauge's noise",
);

/// Readings of pasted string-gauge readings.
pub const GAUGE_READINGS: Bound = bound(3.0, 20_000.0, "", "the longest hump read every 2.5 mm");

/// Characters of the page's readings box. 20 000 readings of a spreadsheet's widest lines
/// (`x;y` with ten digits each) are under 500 000 characters; a browser lays out a text box of
/// ten million characters for tens of seconds (2-core VM: over 30 s), so a larger paste or
/// drop is refused before it reaches the box.
pub const GAUGE_TEXT_CHARS: Bound = bound(
    0.0,
    1_000_000.0,
    "characters",
    "20 000 readings of the widest spreadsheet lines fit in half of it",
);

/// Characters of the page's calibration record box (a CSV pasted or uploaded): the same
/// limit as the readings box, for the same reason (a browser lays out ten million characters
/// for tens of seconds). A million characters hold about 20 000 lines of four columns, 20 s
/// at 1 kHz; a longer record is for `hump calibrate --measured`.
pub const RECORD_TEXT_CHARS: Bound = bound(
    0.0,
    1_000_000.0,
    "characters",
    "20 s at 1 kHz of four columns fits; resample a longer record or use `hump calibrate`",
);

/// Points of a sampled hump (measured points, or the effective road of tire enveloping,
/// whose grid has at most 400 000 intervals).
pub const SAMPLE_POINTS: Bound = bound(
    2.0,
    400_001.0,
    "",
    "the grid of an enveloped road; each point costs a few operations",
);

/// Distance between neighbouring points of a sampled hump, m.
pub const SAMPLE_SPACING_M: Bound = bound(
    1.0e-6,
    54.0,
    "m",
    "no gauge or grid resolves less than a micrometre; closer points make the slopes noise",
);

/// Length of a sampled hump, m: the longest hump plus the lead-in and lead-out of an
/// enveloped road (a tire's radius at most, each).
pub const SAMPLED_LENGTH_M: Bound = bound(
    0.05,
    54.0,
    "m",
    "the longest hump and a tire radius before and after it",
);

/// Spacing Δx of string-gauge readings, m.
pub const GAUGE_SPACING_M: Bound = bound(
    0.001,
    10.0,
    "m",
    "a gauge is read every few centimetres, at most every few metres along a long hump",
);

// --- measured crossings (`hump calibrate --measured`, the page's calibrate section) -----------

/// Samples of a measured crossing record.
pub const RECORD_SAMPLES: Bound = bound(
    8.0,
    200_000.0,
    "",
    "a minute at 1 kHz is 60 000; fewer than 8 do not describe a crossing",
);

/// Time span of a measured crossing record, s. A crossing takes seconds (a 50 m table at
/// 1 km/h, 3 minutes); the time offset is searched over the whole record, so an hour's log is
/// cut to the crossing first.
pub const RECORD_SPAN_S: Bound = bound(
    0.0,
    3600.0,
    "s",
    "a crossing lasts seconds to minutes; cut a longer log to the crossing",
);

/// A time of a measured record on the logger's clock, s: any clock, epoch seconds included
/// (1.7·10⁹ today), that still resolves a microsecond.
pub const RECORD_TIME_S: Bound = bound(
    -1.0e10,
    1.0e10,
    "s",
    "a logger's clock, epoch seconds included, resolving a microsecond",
);

/// A measured acceleration, m/s² (pitch: rad/s²). A seat or body over a hump sees a few g;
/// beyond 100 g the sensor clipped or the unit is not SI (milli-g counts, say).
pub const RECORD_ACC: Bound = bound(
    -1000.0,
    1000.0,
    "m/s² (pitch: rad/s²)",
    "about 100 g; beyond it the sensor clipped or the unit is not SI",
);

/// Most sample visits one record's time-offset search may take for one candidate vehicle
/// (offsets searched × samples the crossing covers × channels). A minute's record at 1 kHz,
/// three channels, a 3 s crossing is 1.4·10⁸ (about 0.1 s natively, so a whole calibration of
/// 950 candidates takes minutes); a longer record is refused before the search starts, asking
/// for it to be cut to the crossing.
pub const MAX_RECORD_SEARCH: f64 = 2.0e8;

// --- vehicles --------------------------------------------------------------------------------

/// A mass of a vehicle model (seat and rider, body, cab, axle), kg.
pub const MASS_KG: Bound = bound(
    1.0,
    100_000.0,
    "kg",
    "from a seat cushion to the heaviest laden road vehicle",
);

/// A pitch inertia, kg·m².
pub const INERTIA_KGM2: Bound = bound(0.01, 1.0e7, "kg·m²", "up to a 100 t body 30 m long");

/// A stiffness (seat, suspension, cab mount, tire, end stop), N/m.
pub const STIFFNESS_N_M: Bound = bound(
    100.0,
    1.0e9,
    "N/m",
    "from the softest air seat to a steel end stop",
);

/// A damping coefficient, N·s/m.
pub const DAMPING_NS_M: Bound = bound(0.0, 1.0e7, "N·s/m", "from none to a rigid stop's damping");

/// A positive dimension of a vehicle (CG to an axle or a cab mount), m.
pub const VEHICLE_LENGTH_M: Bound = bound(
    0.01,
    20.0,
    "m",
    "the longest rigid road vehicle is about 15 m",
);

/// A signed offset of a vehicle (seat or cab ahead of a CG), m.
pub const VEHICLE_OFFSET_M: Bound =
    bound(-20.0, 20.0, "m", "within the longest rigid road vehicle");

/// Travel from the static position to a stop (seat, axle), m.
pub const TRAVEL_M: Bound = bound(
    0.001,
    1.0,
    "m",
    "a stroke of a millimetre to an off-road suspension's metre",
);

/// Static underbody clearance h_gc, m.
pub const CLEARANCE_M: Bound = bound(0.01, 2.0, "m", "from a lowered car to an off-road truck");

/// Loaded tire radius, m.
pub const TIRE_RADIUS_M: Bound = bound(
    0.1,
    2.0,
    "m",
    "from a trailer's small wheel to a mining truck's",
);

/// Tire contact-patch length, m.
pub const CONTACT_LENGTH_M: Bound = bound(
    0.01,
    1.0,
    "m",
    "from a hard bicycle-like tire to a soft truck tire",
);

/// The range of the vehicle parameter `key` of SI unit `unit` (the units of
/// [`crate::model::ParamInfo`]); `signed` for the offsets that may be negative.
pub fn vehicle_parameter(key: &str, unit: &str, signed: bool) -> &'static Bound {
    match unit {
        "kg" => &MASS_KG,
        "kg·m²" => &INERTIA_KGM2,
        "N/m" => &STIFFNESS_N_M,
        "N·s/m" => &DAMPING_NS_M,
        _ if key.ends_with("_bump") || key.ends_with("_rebound") => &TRAVEL_M,
        _ if key == "h_gc" => &CLEARANCE_M,
        _ if key == "tire_radius" => &TIRE_RADIUS_M,
        _ if key == "contact_length" => &CONTACT_LENGTH_M,
        _ if signed => &VEHICLE_OFFSET_M,
        _ => &VEHICLE_LENGTH_M,
    }
}

// --- the optimizer ---------------------------------------------------------------------------

/// Population of the optimizers (the GA's NIND, DE's NP).
pub const POPULATION: Bound = bound(
    2.0,
    1000.0,
    "",
    "the paper uses 30; a thousand is a day's run on one core",
);

/// Generation limit of a run (and the generations a saved run may have done).
pub const GENERATIONS: Bound = bound(
    0.0,
    100_000.0,
    "",
    "the paper's runs take 1000; a hundred thousand is weeks on the page",
);

/// A weight q_i of eq. 6.
pub const WEIGHT: Bound = bound(
    0.0,
    1.0e6,
    "",
    "relative weights; a ratio beyond a million ignores a term",
);

/// An acceleration setting (the desired seat acceleration below and above the design
/// speed), m/s².
pub const ACCELERATION_MS2: Bound = bound(
    -100.0,
    100.0,
    "m/s²",
    "about 10 g: no ride over a hump is desired harsher",
);

// --- the page's views ------------------------------------------------------------------------

/// The desired peak seat acceleration above the design speed (the page's setting), g.
pub const DESIRED_G: Bound = bound(
    0.0,
    10.0,
    "g",
    "no ride over a hump is desired harsher than 10 g",
);

/// Exaggeration of the displacements in the side view.
pub const EXAGGERATION: Bound = bound(0.1, 1000.0, "", "a drawing scale, not physics");

/// Designs pinned as references in a design (the page keeps 4).
pub const PINNED_DESIGNS: Bound = bound(0.0, 16.0, "", "each is drawn on every chart");

// --- computation -----------------------------------------------------------------------------

/// Largest time step of the general engine, s.
pub const MAX_STEP_S: Bound = bound(
    1.0e-5,
    0.01,
    "s",
    "finer than 10 µs changes nothing; coarser than 10 ms misses the wheel hop",
);

/// Steps while one wheel crosses the hump.
pub const STEPS_PER_HUMP: Bound = bound(10.0, 100_000.0, "", "a crossing's resolution");

/// Settling time after the rear wheel leaves, s, and the longest simulated time, s.
pub const SIMULATED_TIME_S: Bound = bound(
    0.01,
    600.0,
    "s",
    "the slowest crossing of the longest hump lasts about 4 minutes",
);

/// Most steps one simulation may take (the general or the piecewise engine); a simulation
/// whose options and speed would take more is refused before it starts. A crossing at 1 km/h
/// over a 50 m hump with the default options takes about 130 000.
pub const MAX_SIMULATION_STEPS: usize = 2_000_000;

/// A speed in m/s within [`SPEED_KMH`] (a relative 1e-9 of slack for the km/h → m/s rounding).
pub fn check_speed_ms(field: &str, v_ms: f64) -> Result<f64> {
    let kmh = crate::ms_to_kmh(v_ms);
    let slack = 1e-9 * SPEED_KMH.max;
    if kmh.is_finite() && kmh >= SPEED_KMH.min - slack && kmh <= SPEED_KMH.max + slack {
        Ok(v_ms)
    } else {
        Err(Error::invalid(field, kmh, SPEED_KMH.describe()))
    }
}
