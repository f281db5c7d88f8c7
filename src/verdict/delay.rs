//! Time lost by a vehicle (an emergency vehicle, typically) crossing humps, against driving
//! at the approach speed: brake at a constant deceleration d from the approach speed v0 to the
//! crossing speed vc, hold vc while the vehicle is on the hump (its length plus the
//! wheelbase), then accelerate at a constant a back towards v0. Between humps closer than
//! the distance needed to regain v0 and brake again, the vehicle peaks below v0.
//!
//! For one hump (or humps far apart) the loss is
//!
//! ```text
//! Δt = (v0 − vc)² / (2 v0) · (1/d + 1/a) + L_eff · (1/vc − 1/v0),  L_eff = L + wheelbase.
//! ```
//!
//! ```
//! use hump::verdict::delay::{delay, DelayInput};
//! let r = delay(&DelayInput {
//!     approach_ms: 50.0 / 3.6, crossing_ms: 20.0 / 3.6, decel_ms2: 2.0, accel_ms2: 1.0,
//!     effective_length_m: 8.0, spacing_m: None, count: 1,
//! })?;
//! assert!(r.delay_s > 3.0 && r.delay_s < 10.0);
//! # Ok::<(), hump::Error>(())
//! ```

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// What the delay model needs (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DelayInput {
    /// Approach speed v0, m/s (> 0).
    pub approach_ms: f64,
    /// Crossing speed vc, m/s (> 0; at or above v0 there is no slowing).
    pub crossing_ms: f64,
    /// Deceleration d, m/s² (> 0).
    pub decel_ms2: f64,
    /// Acceleration a, m/s² (> 0).
    pub accel_ms2: f64,
    /// Distance held at vc: hump length + wheelbase, m (> 0).
    pub effective_length_m: f64,
    /// Distance between the leading edges of successive humps, m (None: one hump, or humps
    /// far apart). Must exceed `effective_length_m`.
    pub spacing_m: Option<f64>,
    /// Number of humps (≥ 1).
    pub count: usize,
}

/// The delay.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DelayReport {
    /// Time lost at one isolated hump, s.
    pub delay_s: f64,
    /// Time lost over all `count` humps at the spacing, s.
    pub total_delay_s: f64,
    /// Highest speed reached between two humps, m/s (v0 when it is regained; None for one hump).
    pub peak_between_ms: Option<f64>,
    /// Whether v0 is regained between humps (true for one hump).
    pub regains_approach: bool,
    /// Distance the vehicle brakes over before the first hump, m.
    pub braking_m: f64,
    /// Distance it accelerates over after the last hump, m.
    pub accelerating_m: f64,
}

/// Checks the input; the error names the field.
pub fn validate(input: &DelayInput) -> Result<()> {
    use crate::error::positive;
    positive("approach speed", input.approach_ms)?;
    positive("crossing speed", input.crossing_ms)?;
    positive("deceleration", input.decel_ms2)?;
    positive("acceleration", input.accel_ms2)?;
    positive("effective length", input.effective_length_m)?;
    if input.count == 0 {
        return Err(Error::invalid("count", 0.0, "must be at least 1"));
    }
    if let Some(s) = input.spacing_m {
        positive("spacing", s)?;
        if s <= input.effective_length_m {
            return Err(Error::invalid(
                "spacing",
                s,
                format!(
                    "must exceed the hump length plus the wheelbase ({:.2} m): the vehicle \
                     would be on two humps at once",
                    input.effective_length_m
                ),
            ));
        }
    }
    Ok(())
}

/// The time lost at one hump and over `count` humps (see the module docs).
pub fn delay(input: &DelayInput) -> Result<DelayReport> {
    validate(input)?;
    let v0 = input.approach_ms;
    let vc = input.crossing_ms.min(v0);
    let (d, a, le) = (input.decel_ms2, input.accel_ms2, input.effective_length_m);
    let dv2 = v0 * v0 - vc * vc;
    let braking_m = dv2 / (2.0 * d);
    let accelerating_m = dv2 / (2.0 * a);
    let single = (v0 - vc).powi(2) / (2.0 * v0) * (1.0 / d + 1.0 / a) + le * (1.0 / vc - 1.0 / v0);
    let n = input.count as f64;
    // Time and distance: brake, n crossings, n − 1 gaps, accelerate.
    let mut time = (v0 - vc) / d + n * le / vc + (v0 - vc) / a;
    let mut dist = braking_m + n * le + accelerating_m;
    let mut peak_between_ms = None;
    let mut regains = true;
    if input.count > 1 {
        let gap = input.spacing_m.map_or(f64::INFINITY, |s| s - le);
        // Accelerate from vc at a, then brake at d back to vc within the gap.
        let need = accelerating_m + braking_m;
        let (t_gap, peak) = if gap >= need {
            let cruise = if gap.is_finite() { gap - need } else { 0.0 };
            ((v0 - vc) / a + (v0 - vc) / d + cruise / v0, v0)
        } else {
            regains = false;
            let vp = (vc * vc + 2.0 * gap * a * d / (a + d)).sqrt();
            ((vp - vc) / a + (vp - vc) / d, vp)
        };
        peak_between_ms = Some(peak);
        let gaps = n - 1.0;
        time += gaps * t_gap;
        dist += gaps * if gap.is_finite() { gap } else { need };
    }
    let total = time - dist / v0;
    Ok(DelayReport {
        delay_s: single,
        total_delay_s: total,
        peak_between_ms,
        regains_approach: regains,
        braking_m,
        accelerating_m,
    })
}

/// Default braking and acceleration of a vehicle class, m/s², with their sources.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ClassRates {
    /// Class name.
    pub class: &'static str,
    /// Deceleration, m/s².
    pub decel_ms2: f64,
    /// Acceleration, m/s².
    pub accel_ms2: f64,
    /// Where the numbers come from and their standing.
    pub source: &'static str,
}

/// The per-class defaults. \[R\] recalled from a named source, \[E\] estimate, \[U\] unverified.
pub const CLASSES: [ClassRates; 5] = [
    ClassRates {
        class: "car",
        decel_ms2: 3.4,
        accel_ms2: 1.5,
        source: "decel: 3.4 m/s², AASHTO Green Book's deceleration for stopping sight distance \
                 (most drivers brake at least this hard; seen restated in course notes) [R]; \
                 accel: 1.5 m/s², a moderate car start [E]",
    },
    ClassRates {
        class: "van",
        decel_ms2: 3.0,
        accel_ms2: 1.2,
        source: "van and ambulance: decel below the car's 3.4 m/s² for a heavier, taller \
                 vehicle with a patient aboard [E]; accel 1.2 m/s² [E]",
    },
    ClassRates {
        class: "bus",
        decel_ms2: 1.5,
        accel_ms2: 1.0,
        source: "bus: 1.5 m/s² braking and 1.0 m/s² starting, about what standing passengers \
                 tolerate [E][U]",
    },
    ClassRates {
        class: "truck",
        decel_ms2: 2.5,
        accel_ms2: 0.5,
        source: "laden truck: decel 2.5 m/s² [E]; accel 0.5 m/s² [E][U]",
    },
    ClassRates {
        class: "fire-engine",
        decel_ms2: 3.0,
        accel_ms2: 0.62,
        source: "fire engine: accel 0.62 m/s² = 0 to 35 mph in 25 s, NFPA 1901's acceleration \
                 requirement as recalled [R][U] (the search found only its 35 mph top-speed \
                 and its 20 mph-in-35 ft braking test, 3.75 m/s² at the limit); decel 3.0 m/s², \
                 below that braking test [E]",
    },
];

/// The class of a vehicle preset name (a vehicle file: by its kind, car or truck).
pub fn class_of(preset_or_kind: &str) -> &'static ClassRates {
    let name = match preset_or_kind {
        "van" | "ambulance" => "van",
        "bus" | "bus-driver" => "bus",
        "truck" | "truck-estimate" | "paper-truck" => "truck",
        "fire-engine" => "fire-engine",
        _ => "car",
    };
    CLASSES
        .iter()
        .find(|c| c.class == name)
        .unwrap_or(&CLASSES[0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn base() -> DelayInput {
        DelayInput {
            approach_ms: 15.0,
            crossing_ms: 5.0,
            decel_ms2: 2.0,
            accel_ms2: 1.0,
            effective_length_m: 10.0,
            spacing_m: None,
            count: 1,
        }
    }

    #[test]
    fn one_hump_by_hand() {
        // Brake 15 → 5 at 2: 5 s over 50 m. Cross 10 m at 5: 2 s. Accelerate 5 → 15 at 1:
        // 10 s over 100 m. 17 s for 160 m, which take 160/15 = 10.667 s at 15 m/s.
        let r = delay(&base()).unwrap();
        assert_relative_eq!(r.delay_s, 17.0 - 160.0 / 15.0, epsilon = 1e-12);
        assert_relative_eq!(r.total_delay_s, r.delay_s, epsilon = 1e-12);
        assert_relative_eq!(r.braking_m, 50.0);
        assert_relative_eq!(r.accelerating_m, 100.0);
    }

    #[test]
    fn humps_far_apart_lose_the_single_delay_each() {
        let r = delay(&DelayInput {
            spacing_m: Some(500.0),
            count: 3,
            ..base()
        })
        .unwrap();
        assert!(r.regains_approach);
        assert_relative_eq!(r.total_delay_s, 3.0 * r.delay_s, epsilon = 1e-9);
    }

    #[test]
    fn close_humps_never_regain_the_approach_speed() {
        // Gap 60 − 10 = 50 m: accelerate at 1 and brake at 2 from 5 m/s: vp² = 25 + 2·50·2/3
        // = 91.667, vp = 9.574 m/s; gap time (vp − 5)(1 + 1/2) = 6.861 s.
        let r = delay(&DelayInput {
            spacing_m: Some(60.0),
            count: 2,
            ..base()
        })
        .unwrap();
        let vp = (25.0f64 + 200.0 / 3.0).sqrt();
        assert_relative_eq!(r.peak_between_ms.unwrap(), vp, epsilon = 1e-12);
        assert!(!r.regains_approach);
        // Brake 5 s, two crossings 4 s, gap, accelerate 10 s; distance 50 + 20 + 50 + 100.
        let t = 5.0 + 4.0 + 1.5 * (vp - 5.0) + 10.0;
        assert_relative_eq!(r.total_delay_s, t - 220.0 / 15.0, epsilon = 1e-12);
        assert!(r.total_delay_s < 2.0 * r.delay_s);
    }

    #[test]
    fn no_slowing_when_the_crossing_speed_is_the_approach_speed() {
        let r = delay(&DelayInput {
            crossing_ms: 20.0,
            ..base()
        })
        .unwrap();
        assert_relative_eq!(r.delay_s, 0.0, epsilon = 1e-12);
        assert_relative_eq!(r.total_delay_s, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn bad_input_is_named() {
        let e = delay(&DelayInput {
            spacing_m: Some(5.0),
            count: 2,
            ..base()
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("spacing"), "{e}");
        let e = delay(&DelayInput { count: 0, ..base() })
            .unwrap_err()
            .to_string();
        assert!(e.contains("count"), "{e}");
        assert!(delay(&DelayInput {
            decel_ms2: 0.0,
            ..base()
        })
        .is_err());
    }
}
