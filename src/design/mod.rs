//! The designer's whole state as one serde struct, [`Design`]: the profile, the two lanes'
//! vehicles, the settings of the views and of the optimize panel. It is what the page's link
//! (URL hash, [`link`]), its localStorage and its JSON export hold. Pure data and its checks,
//! compiled and tested natively (tests/design.rs); the page in `web` reads and shows it.
//!
//! ```
//! use hump::design::Design;
//! let d = Design::default();
//! let back = Design::from_hash(&d.to_hash()).unwrap().unwrap();
//! assert_eq!(back, d);
//! ```

use serde::{Deserialize, Serialize};

pub mod fields;
pub mod link;
pub mod optimize;
pub mod scheduler;
pub mod verdict;
pub mod workspace;

use crate::bounds;
use crate::chart::Figure;
use crate::model::{HalfCar, HalfTruck, Vehicle, VehiclePreset};
use crate::profile::envelope::Enveloping;
use crate::profile::{preset, Profile};
use crate::sim::unilateral::Contact;
pub use optimize::OptimizeSettings;
pub use verdict::VerdictSettings;

/// Tire enveloping applied to the road before it reaches the tires (docs/beyond.md 3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TireFilter {
    /// Point contact (the paper's model). The default.
    #[default]
    None,
    /// Moving average over the contact length (car 0.12 m, truck 0.22 m).
    MovingAverage,
    /// Rigid disc of the tire's loaded radius (car 0.30 m, truck 0.50 m).
    RigidDisc,
}

impl TireFilter {
    /// Every filter, in menu order.
    pub const ALL: [TireFilter; 3] = [
        TireFilter::None,
        TireFilter::MovingAverage,
        TireFilter::RigidDisc,
    ];

    /// Menu value.
    pub fn key(self) -> &'static str {
        match self {
            TireFilter::None => "none",
            TireFilter::MovingAverage => "moving_average",
            TireFilter::RigidDisc => "rigid_disc",
        }
    }

    /// The filter of a menu value.
    pub fn from_key(key: &str) -> Option<TireFilter> {
        TireFilter::ALL.into_iter().find(|f| f.key() == key)
    }

    /// The core's filter for a vehicle (its tire's size); None for point contact.
    pub fn for_vehicle(self, vehicle: &Vehicle) -> Option<Enveloping> {
        match self {
            TireFilter::None => None,
            TireFilter::MovingAverage => Some(Enveloping::moving_average_of(vehicle)),
            TireFilter::RigidDisc => Some(Enveloping::disc_of(vehicle)),
        }
    }
}

/// Current format version of [`Design`]: 2 since the vehicles are two lanes of any preset
/// (version 1, a car and a truck, still reads).
pub const VERSION: u32 = 2;

/// Prefix of the URL hash that carries a design.
pub const HASH_PREFIX: &str = "#d=";

/// localStorage key of the last design.
pub const STORAGE_KEY: &str = "hump-design";

/// Settings of the views (user units: km/h, g).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    /// Sweep from, km/h (default 5).
    pub speed_from_kmh: f64,
    /// Sweep to, km/h (default 120).
    pub speed_to_kmh: f64,
    /// Sweep step, km/h (default 1).
    pub speed_step_kmh: f64,
    /// Design (allowable) speed of the desired step, km/h (default 30).
    pub design_kmh: f64,
    /// Desired peak seat acceleration above the design speed, g (default 0.6).
    pub desired_g: f64,
    /// Speed of the watched crossing, km/h (default 30).
    pub crossing_kmh: f64,
    /// Figure of the sweep chart (JSON "seat", "pitch", "sws", "tire", "clearance", "mtvv").
    pub figure: Figure,
    /// Exaggeration of the displacements in the side view (default 5).
    pub exaggeration: f64,
    /// Show the standard sinusoidal hump as a reference (default true).
    pub show_standard: bool,
    /// Tire contact of the watched crossing: "linear" (the paper's bonded tires, default) or
    /// "unilateral" (wheels leave the road). The lift-off speeds stay the linear model's.
    pub contact: Contact,
    /// Tire enveloping of the road for the crossing and the sweeps (default "none").
    pub enveloping: TireFilter,
    /// Travel limits in the model (default false, the paper's model): the seat's stroke and
    /// each axle's travel end in the vehicle's stops, in the sweeps and the watched crossing.
    pub travel_limits: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            speed_from_kmh: 5.0,
            speed_to_kmh: 120.0,
            speed_step_kmh: 1.0,
            design_kmh: 30.0,
            desired_g: 0.6,
            crossing_kmh: 30.0,
            figure: Figure::SeatAcc,
            exaggeration: 5.0,
            show_standard: true,
            contact: Contact::Linear,
            enveloping: TireFilter::None,
            travel_limits: false,
        }
    }
}

impl Settings {
    /// Checks every setting; the message names the setting.
    pub fn validate(&self) -> Result<(), String> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be a number > 0 (got {v})"))
            }
        };
        pos("sweep from (km/h)", self.speed_from_kmh)?;
        pos("sweep step (km/h)", self.speed_step_kmh)?;
        pos("crossing speed (km/h)", self.crossing_kmh)?;
        pos("design speed (km/h)", self.design_kmh)?;
        pos("exaggeration", self.exaggeration)?;
        let within = |name: &str, b: &bounds::Bound, v: f64| {
            b.check(name, v).map(|_| ()).map_err(|e| e.to_string())
        };
        within("sweep from (km/h)", &bounds::SPEED_KMH, self.speed_from_kmh)?;
        within("sweep to (km/h)", &bounds::SPEED_KMH, self.speed_to_kmh)?;
        within(
            "sweep step (km/h)",
            &bounds::SPEED_STEP_KMH,
            self.speed_step_kmh,
        )?;
        within(
            "crossing speed (km/h)",
            &bounds::SPEED_KMH,
            self.crossing_kmh,
        )?;
        within("design speed (km/h)", &bounds::SPEED_KMH, self.design_kmh)?;
        within("exaggeration", &bounds::EXAGGERATION, self.exaggeration)?;
        within(
            "desired acceleration (g)",
            &bounds::DESIRED_G,
            self.desired_g,
        )?;
        if self.speed_to_kmh < self.speed_from_kmh {
            return Err(format!(
                "sweep to must be between sweep from ({}) and {} km/h (got {})",
                self.speed_from_kmh,
                bounds::SPEED_KMH.max,
                self.speed_to_kmh
            ));
        }
        let n = (self.speed_to_kmh - self.speed_from_kmh) / self.speed_step_kmh;
        if n > 2000.0 {
            return Err(format!(
                "the sweep has {n:.0} speeds; at most 2000 (use a larger step)"
            ));
        }
        Ok(())
    }
}

/// One of the two vehicles the page compares: the preset it was picked as, and its values
/// (edited or not).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lane {
    /// Name of the preset the lane was picked as (`hump vehicle --list`).
    pub preset: String,
    /// The vehicle's values (MODEL.md 6 object).
    pub vehicle: Vehicle,
}

impl Lane {
    /// A lane holding the preset `name` unchanged.
    pub fn preset(name: &str) -> Result<Lane, String> {
        Ok(Lane {
            preset: name.to_string(),
            vehicle: Vehicle::preset(name).map_err(|e| e.to_string())?,
        })
    }

    /// The preset's entry (None if its name is unknown).
    pub fn preset_entry(&self) -> Option<VehiclePreset> {
        crate::model::presets::find(&self.preset).ok()
    }

    /// Whether the values differ from the preset's.
    pub fn edited(&self) -> bool {
        self.preset_entry()
            .is_none_or(|p| p.vehicle != self.vehicle)
    }

    /// "bus", or "bus (edited)".
    pub fn name(&self) -> String {
        if self.edited() {
            format!("{} (edited)", self.preset)
        } else {
            self.preset.clone()
        }
    }

    /// Who sits on the model's seat ("driver", "rear passenger", "patient").
    pub fn rider(&self) -> &'static str {
        self.preset_entry().map_or("rider", |p| p.rider)
    }

    /// The name with the rider when it is not the driver: "bus (rear passenger)".
    pub fn label(&self) -> String {
        match self.rider() {
            "driver" => self.name(),
            r => format!("{}, {r}", self.name()),
        }
    }
}

/// The two vehicles compared: the first (by default the car) and the second (by default the
/// truck). In JSON an array of two [`Lane`]s; a design stored before the lanes existed holds
/// `{"car": {...}, "truck": {...}}`, which reads as the car and `truck-estimate` (the truck of
/// that time) with the values it holds, unchanged.
#[derive(Clone, Debug, PartialEq)]
pub struct Vehicles(pub [Lane; 2]);

impl Default for Vehicles {
    fn default() -> Self {
        Vehicles([
            Lane {
                preset: "car".into(),
                vehicle: Vehicle::Car(HalfCar::default()),
            },
            Lane {
                preset: "truck".into(),
                vehicle: Vehicle::Truck(HalfTruck::default()),
            },
        ])
    }
}

impl Serialize for Vehicles {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(s)
    }
}

impl<'de> Deserialize<'de> for Vehicles {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Vehicles, D::Error> {
        use serde::de::Error as _;
        let value = serde_json::Value::deserialize(d)?;
        Vehicles::from_value(value).map_err(D::Error::custom)
    }
}

impl Vehicles {
    fn from_value(value: serde_json::Value) -> Result<Vehicles, String> {
        let lane = |v: serde_json::Value, which: &str| -> Result<Lane, String> {
            serde_json::from_value(v).map_err(|e| format!("vehicles, {which}: {e}"))
        };
        match value {
            serde_json::Value::Array(items) => {
                let n = items.len();
                let [a, b]: [serde_json::Value; 2] = items
                    .try_into()
                    .map_err(|_| format!("vehicles: expected two lanes, got {n}"))?;
                Ok(Vehicles([lane(a, "first")?, lane(b, "second")?]))
            }
            serde_json::Value::Object(mut m) => {
                if let Some(k) = m.keys().find(|k| *k != "car" && *k != "truck") {
                    return Err(format!("vehicles: unknown key `{k}`"));
                }
                let mut take = |key: &str, preset: &str| -> Result<Lane, String> {
                    let v = m
                        .remove(key)
                        .ok_or_else(|| format!("vehicles: missing `{key}`"))?;
                    let vehicle =
                        Vehicle::from_value(&v).map_err(|e| format!("vehicles.{key}: {e}"))?;
                    Ok(Lane {
                        preset: preset.into(),
                        vehicle,
                    })
                };
                Ok(Vehicles([
                    take("car", "car")?,
                    take("truck", "truck-estimate")?,
                ]))
            }
            other => Err(format!(
                "vehicles: expected an array of two lanes, got {other}"
            )),
        }
    }
}

/// A whole design: what a link or a saved file reproduces.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Format version ([`VERSION`]).
    pub version: u32,
    /// The hump being designed (SI units, see `Profile`).
    pub profile: Profile,
    /// The vehicles.
    pub vehicles: Vehicles,
    /// View settings.
    #[serde(default)]
    pub settings: Settings,
    /// Designs pinned as references on the charts.
    #[serde(default)]
    pub pinned: Vec<Profile>,
    /// The optimize panel's settings (a design stored before they were kept gets the
    /// defaults).
    #[serde(default)]
    pub optimize: OptimizeSettings,
    /// The verdict panel's settings (rule sets, comfort threshold, delay; a design stored
    /// before the panel existed gets the defaults).
    #[serde(default)]
    pub verdict: VerdictSettings,
}

impl Default for Design {
    /// The paper's Case III hump with the preset car and truck.
    fn default() -> Self {
        Design {
            version: VERSION,
            profile: preset("case3").unwrap_or(Profile::Fourier {
                coefficients_m: vec![0.0691, 0.0031, 0.0008, 0.0023, -0.0002],
                length_m: 5.99,
            }),
            vehicles: Vehicles::default(),
            settings: Settings::default(),
            pinned: Vec::new(),
            optimize: OptimizeSettings::default(),
            verdict: VerdictSettings::default(),
        }
    }
}

impl Design {
    /// Checks everything a design read from outside could get wrong.
    pub fn validate(&self) -> Result<(), String> {
        if !(1..=VERSION).contains(&self.version) {
            return Err(format!(
                "design format version {} is not supported (this page reads 1 to {VERSION})",
                self.version
            ));
        }
        self.profile
            .validate()
            .map_err(|e| format!("profile: {e}"))?;
        for (lane, which) in self.vehicles.0.iter().zip(["first", "second"]) {
            if lane.preset_entry().is_none() {
                return Err(format!(
                    "vehicles, {which}: unknown preset `{}` (presets: {})",
                    lane.preset,
                    crate::model::preset_names().join(", ")
                ));
            }
        }
        bounds::PINNED_DESIGNS
            .check_count("pinned designs", self.pinned.len())
            .map_err(|e| e.to_string())?;
        for (i, p) in self.pinned.iter().enumerate() {
            p.validate()
                .map_err(|e| format!("pinned design {}: {e}", i + 1))?;
        }
        self.optimize
            .validate()
            .map_err(|e| format!("optimize panel: {e}"))?;
        self.verdict
            .validate()
            .map_err(|e| format!("verdict panel: {e}"))?;
        self.settings.validate()
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Reads and validates a design from JSON (a version 1 design comes back as version 2).
    pub fn from_json(text: &str) -> Result<Design, String> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let mut d: Design = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            if path.is_empty() || path == "." {
                format!("design JSON: {inner}")
            } else {
                format!("design JSON: {path}: {inner}")
            }
        })?;
        d.validate()?;
        d.version = VERSION;
        Ok(d)
    }

    /// The URL hash that carries this design: `#d=` + base64url(JSON) ([`link`]).
    pub fn to_hash(&self) -> String {
        Design::hash_of_json(&self.to_compact_json())
    }

    /// The design as compact JSON: what the link encodes and the page's storage keeps.
    pub fn to_compact_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// The URL hash of a design's compact JSON ([`Design::to_compact_json`]): what
    /// [`Design::to_hash`] gives, for a caller that has the JSON already (the page saves both).
    pub fn hash_of_json(json: &str) -> String {
        format!("{HASH_PREFIX}{}", link::encode(json.as_bytes()))
    }

    /// Reads a design from a URL hash made by [`Design::to_hash`] (or by an earlier version of
    /// the page). `Ok(None)` when the hash carries no design.
    pub fn from_hash(hash: &str) -> Result<Option<Design>, String> {
        let Some(code) = hash.strip_prefix(HASH_PREFIX) else {
            return Ok(None);
        };
        let bytes = link::decode(code).map_err(|e| format!("link: {e}"))?;
        let text = String::from_utf8(bytes).map_err(|_| "link: not UTF-8 text".to_string())?;
        Design::from_json(&text)
            .map(Some)
            .map_err(|e| format!("link: {e}"))
    }
}
