//! The options that go past the paper's model (issue 5 and issue 10, docs/beyond.md), shared by
//! `simulate` and `sweep`: `--contact linear|unilateral`, `--envelope none|average|disc` with
//! `--contact-length` / `--tire-radius`, `--travel-limits on|off`, and the comfort figures of a
//! crossing.
//!
//! Every crossing is reported on the point-contact time axis: t = 0 is the front wheel at the
//! original hump's leading edge, whatever filter the road went through.

use clap::{Args, ValueEnum};
use hump::metrics::comfort::{self, ComfortReaction, ComfortReport};
use hump::metrics::Evaluator;
use hump::model::TravelLimits;
use hump::model::Vehicle;
use hump::profile::envelope::{self, Enveloping};
use hump::profile::Profile;
use hump::sim::piecewise::{self, PiecewiseOptions, StopReport};
use hump::sim::unilateral::{self, Contact, TireFlights};
use hump::sim::Crossing;
use serde_json::{json, Value};

use super::{CliError, CliResult, Context};

/// `--contact`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ContactArg {
    /// Tires bonded to the road, loads may go negative (the paper's model).
    Linear,
    /// Tires push but cannot pull: wheels fly and land again.
    Unilateral,
}

/// `--envelope`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum EnvelopeArg {
    /// Point contact (the paper's model).
    None,
    /// Moving average over the tire's contact length.
    Average,
    /// A rigid disc of the tire's radius rolling over the hump.
    Disc,
}

/// `--travel-limits`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TravelArg {
    /// Stops in the model.
    On,
    /// No stops (the paper's model).
    Off,
}

/// `--contact`, `--envelope`, `--contact-length`, `--tire-radius`, `--travel-limits`.
#[derive(Args, Debug)]
pub struct ModelArgs {
    /// Tire contact: `linear` (bonded, the paper's model) or `unilateral` (tires cannot pull:
    /// wheel flights and landing impact loads).
    #[arg(long, value_enum, value_name = "MODE", default_value_t = ContactArg::Linear)]
    pub contact: ContactArg,
    /// Tire enveloping of the road: `none` (point contact), `average` (moving average over the
    /// contact length) or `disc` (rigid disc of the tire radius).
    #[arg(long, value_enum, value_name = "FILTER", default_value_t = EnvelopeArg::None)]
    pub envelope: EnvelopeArg,
    /// Contact length of `--envelope average`, metres [default: the vehicle's `contact_length`: car 0.12, truck 0.22].
    #[arg(long, value_name = "M", allow_negative_numbers = true, value_parser = contact_length_m)]
    pub contact_length: Option<f64>,
    /// Radius of `--envelope disc`, metres [default: the vehicle's `tire_radius`: car 0.30, truck 0.50].
    #[arg(long, value_name = "M", allow_negative_numbers = true, value_parser = tire_radius_m)]
    pub tire_radius: Option<f64>,
    /// Travel limits: `off` (the paper's model: no stops) or `on` (the seat's stroke and each
    /// axle's suspension travel end in stiff, damped stops, from the vehicle's keys
    /// `seat_bump`, `seat_rebound`, `k_stop_seat`, `c_stop_seat` and their `front_`/`rear_`
    /// kin, in m, N/m and N·s/m; the rider rests on the seat and can leave it).
    #[arg(long, value_enum, value_name = "on|off", default_value_t = TravelArg::Off)]
    pub travel_limits: TravelArg,
}

impl ModelArgs {
    /// The travel limits of `vehicle` with `--travel-limits on`, None with `off`.
    pub fn limits(&self, vehicle: &Vehicle) -> Option<TravelLimits> {
        (self.travel_limits == TravelArg::On).then(|| vehicle.travel_limits())
    }
}

/// A length in metres within `bound` (`hump::bounds`).
fn length_m(s: &str, bound: &hump::bounds::Bound) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if bound.contains(v) => Ok(v),
        Ok(v) => Err(format!("{} m {}", hump::error::Shown(v), bound.describe())),
        Err(_) => Err("not a number (a length in metres)".into()),
    }
}

fn contact_length_m(s: &str) -> Result<f64, String> {
    length_m(s, &hump::bounds::CONTACT_LENGTH_M)
}

fn tire_radius_m(s: &str) -> Result<f64, String> {
    length_m(s, &hump::bounds::TIRE_RADIUS_M)
}

/// The road a vehicle sees: the profile as given or its enveloped version.
pub struct Road {
    /// The profile to simulate (a `Profile::Sampled` when enveloped).
    pub profile: Profile,
    /// The filter, if any.
    pub envelope: Option<Enveloping>,
    /// How far ahead of the hump the effective profile starts, m (0 without a filter).
    pub lead_in_m: f64,
}

impl Road {
    /// The filter as JSON (null for point contact).
    pub fn envelope_json(&self) -> Value {
        json!(self.envelope)
    }

    /// One line for the text output, or None for point contact.
    pub fn describe(&self) -> Option<String> {
        self.envelope.map(|e| {
            let what = match e {
                Enveloping::MovingAverage { length_m } => {
                    format!("moving average over a {length_m} m contact length")
                }
                Enveloping::RigidDisc { radius_m } => format!("rigid disc of radius {radius_m} m"),
            };
            format!(
                "Tire enveloping: {what} (the effective road starts {:.3} m ahead of the hump; \
                 times from the front wheel at the hump's leading edge)",
                self.lead_in_m
            )
        })
    }
}

/// The road `vehicle` sees, from the flags (the filter's size defaults to the vehicle's tire).
pub fn road(args: &ModelArgs, vehicle: &Vehicle, profile: &Profile) -> CliResult<Road> {
    let env = match args.envelope {
        EnvelopeArg::None => {
            if args.contact_length.is_some() || args.tire_radius.is_some() {
                return Err(CliError::new(
                    "--contact-length and --tire-radius need --envelope average or disc",
                ));
            }
            None
        }
        EnvelopeArg::Average => {
            if args.tire_radius.is_some() {
                return Err(CliError::new(
                    "--tire-radius applies to --envelope disc, not average (use --contact-length)",
                ));
            }
            Some(match args.contact_length {
                Some(length_m) => Enveloping::MovingAverage { length_m },
                None => Enveloping::moving_average_of(vehicle),
            })
        }
        EnvelopeArg::Disc => {
            if args.contact_length.is_some() {
                return Err(CliError::new(
                    "--contact-length applies to --envelope average, not disc (use --tire-radius)",
                ));
            }
            Some(match args.tire_radius {
                Some(radius_m) => Enveloping::RigidDisc { radius_m },
                None => Enveloping::disc_of(vehicle),
            })
        }
    };
    match env {
        None => Ok(Road {
            profile: profile.clone(),
            envelope: None,
            lead_in_m: 0.0,
        }),
        Some(e) => {
            let (profile, lead_in_m) = envelope::envelope(profile, &e).context("--envelope")?;
            Ok(Road {
                profile,
                envelope: Some(e),
                lead_in_m,
            })
        }
    }
}

/// Flights of a unilateral run.
pub struct Flights {
    /// Per sample, whether the front / rear wheel is airborne.
    pub airborne: [Vec<bool>; 2],
    /// Front and rear tire flights.
    pub tires: [TireFlights; 2],
}

impl Flights {
    pub fn any(&self) -> bool {
        self.tires.iter().any(|t| !t.flights.is_empty())
    }
}

/// One crossing with the chosen contact, on the point-contact time axis.
pub struct Run {
    pub crossing: Crossing,
    /// Some with `--contact unilateral`.
    pub flights: Option<Flights>,
    /// Some with `--travel-limits on`.
    pub stops: Option<StopReport>,
}

/// The piecewise engine's options for `contact` and `limits`.
pub fn piecewise_options(contact: ContactArg, limits: Option<TravelLimits>) -> PiecewiseOptions {
    PiecewiseOptions {
        contact: match contact {
            ContactArg::Linear => Contact::Linear,
            ContactArg::Unilateral => Contact::Unilateral,
        },
        travel_limits: limits,
        ..Default::default()
    }
}

fn check_kmh(kmh: f64) -> CliResult<()> {
    // The Evaluator checks the speed; the piecewise engine only asks for v > 0.
    if !(kmh.is_finite() && kmh > 0.0 && kmh <= 400.0) {
        return Err(CliError::new(format!(
            "speed {kmh} km/h: must be between 0 and 400 km/h"
        )));
    }
    Ok(())
}

/// Simulates one crossing of `road` at `kmh`: the general engine, the unilateral one, or with
/// travel limits the piecewise engine with the stops (and the tires as `contact` says).
pub fn crossing(
    eval: &Evaluator,
    road: &Road,
    contact: ContactArg,
    limits: Option<&TravelLimits>,
    kmh: f64,
) -> CliResult<Run> {
    let mut run = match (contact, limits) {
        (ContactArg::Linear, None) => Run {
            crossing: eval.crossing(&road.profile, kmh)?,
            flights: None,
            stops: None,
        },
        (ContactArg::Unilateral, None) => {
            check_kmh(kmh)?;
            let u = unilateral::simulate_unilateral(
                eval.model(),
                &road.profile,
                kmh / 3.6,
                &eval.options().sim,
            )?;
            let mut tires = u.tires;
            // An empty sum is −0.0: print 0.
            tires.iter_mut().for_each(|t| t.airborne_s += 0.0);
            Run {
                crossing: u.crossing,
                flights: Some(Flights {
                    airborne: u.airborne,
                    tires,
                }),
                stops: None,
            }
        }
        (_, Some(limits)) => {
            check_kmh(kmh)?;
            let u = piecewise::simulate_piecewise(
                eval.model(),
                &road.profile,
                kmh / 3.6,
                &eval.options().sim,
                &piecewise_options(contact, Some(*limits)),
            )
            .context("--travel-limits on")?;
            let mut tires = u.tires;
            tires.iter_mut().for_each(|t| t.airborne_s += 0.0);
            let mut stops = u.stops;
            if let Some(s) = &mut stops {
                s.separations.airborne_s += 0.0;
            }
            Run {
                crossing: u.crossing,
                flights: (contact == ContactArg::Unilateral).then_some(Flights {
                    airborne: u.airborne,
                    tires,
                }),
                stops,
            }
        }
    };
    if road.lead_in_m > 0.0 {
        let dt = envelope::lead_time_s(road.lead_in_m, run.crossing.speed_ms);
        let c = &mut run.crossing;
        c.t.iter_mut().for_each(|t| *t -= dt);
        c.front_exit_s -= dt;
        c.rear_entry_s -= dt;
        c.rear_exit_s -= dt;
        let shift = |fl: &mut unilateral::Flight| {
            fl.start_s -= dt;
            fl.end_s = fl.end_s.map(|t| t - dt);
            fl.landing_load_at_s = fl.landing_load_at_s.map(|t| t - dt);
        };
        if let Some(f) = &mut run.flights {
            for tire in &mut f.tires {
                tire.flights.iter_mut().for_each(shift);
            }
        }
        if let Some(s) = &mut run.stops {
            for h in &mut s.hits {
                h.start_s -= dt;
                h.end_s = h.end_s.map(|t| t - dt);
                h.peak_at_s -= dt;
            }
            s.separations.flights.iter_mut().for_each(shift);
        }
    }
    Ok(run)
}

/// "fairly uncomfortable / uncomfortable".
pub fn reactions_text(r: &[ComfortReaction]) -> String {
    if r.is_empty() {
        return "–".into();
    }
    r.iter().map(|r| r.label()).collect::<Vec<_>>().join(" / ")
}

/// The comfort figures of the seat acceleration (ISO 2631-1, Wk, default options), with the
/// MTVV time put on the crossing's time axis (the core reports it from the first sample).
pub fn comfort(c: &Crossing) -> ComfortReport {
    let mut r = comfort::comfort(c);
    r.mtvv_at_s += c.t.first().copied().unwrap_or(0.0);
    r
}
