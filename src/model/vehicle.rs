//! The half car (5 DOF) and half truck (7 DOF) of MODEL.md 2.2–2.3, their presets with the
//! standing of every value (REFERENCE_DATA.md 1–2), and their JSON form (MODEL.md 6).

use serde::Serialize;
use serde_json::{Map, Value};

use super::assembly::{Body, Connection, Layout, Point, Tire};
use crate::error::{finite, non_negative, positive, Error, Result};

/// Physical range a parameter must lie in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Range {
    /// > 0 (masses, inertias, stiffnesses, lengths that must exist).
    Positive,
    /// ≥ 0 (dampings).
    NonNegative,
    /// Any finite value (signed offsets).
    Any,
}

/// Description of one vehicle parameter, for documentation and the page's editor.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParamInfo {
    /// JSON key (MODEL.md 6).
    pub key: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Preset value.
    pub default: f64,
    /// Source standing: `[V]` published, `[V-code]` in public code, `[E]` estimate (with its basis).
    pub standing: &'static str,
    /// Allowed range.
    pub range: Range,
}

fn check(key: &str, v: f64, range: Range) -> Result<f64> {
    match range {
        Range::Positive => positive(key, v),
        Range::NonNegative => non_negative(key, v),
        Range::Any => finite(key, v),
    }
}

fn read_object(text_or_value: &Value, kind: &str, keys: &[&str]) -> Result<Vec<f64>> {
    let obj: &Map<String, Value> = text_or_value.as_object().ok_or_else(|| Error::Parse {
        context: kind.to_string(),
        message: "expected a JSON object".into(),
    })?;
    for k in obj.keys() {
        if k != "kind" && !keys.contains(&k.as_str()) {
            return Err(Error::UnknownKey {
                key: k.clone(),
                context: kind.to_string(),
            });
        }
    }
    keys.iter()
        .map(|&k| {
            let v = obj.get(k).ok_or_else(|| Error::MissingKey {
                key: k.to_string(),
                context: kind.to_string(),
            })?;
            v.as_f64().ok_or_else(|| Error::Parse {
                context: format!("{kind}.{k}"),
                message: format!("expected a number, got {v}"),
            })
        })
        .collect()
}

macro_rules! vehicle {
    ($(#[$doc:meta])* $name:ident, $kind:literal, $( $field:ident : $unit:literal, $range:ident, $default:expr, $desc:literal, $standing:literal ;)+ ) => {
        $(#[$doc])*
        #[derive(Clone, Debug, PartialEq, Serialize)]
        pub struct $name {
            $(
                #[doc = concat!($desc, ", ", $unit, " (preset ", stringify!($default), "; `", $standing, "`)")]
                pub $field: f64,
            )+
        }

        impl Default for $name {
            fn default() -> Self {
                Self { $($field: $default,)+ }
            }
        }

        impl $name {
            /// JSON keys in MODEL.md 6 order.
            pub const KEYS: &'static [&'static str] = &[$(stringify!($field)),+];

            /// Every parameter with unit, preset value, standing and range.
            pub fn parameters() -> Vec<ParamInfo> {
                vec![$(ParamInfo {
                    key: stringify!($field),
                    unit: $unit,
                    description: $desc,
                    default: $default,
                    standing: $standing,
                    range: Range::$range,
                }),+]
            }

            /// Checks every value against its physical range; the error names the key.
            pub fn validate(&self) -> Result<()> {
                $( check(stringify!($field), self.$field, Range::$range)?; )+
                self.validate_geometry()
            }

            /// Reads the MODEL.md 6 object (with or without `"kind"`); unknown, missing or
            /// non-numeric keys and out-of-range values are errors naming the key.
            pub fn from_value(value: &Value) -> Result<Self> {
                if let Some(k) = value.get("kind") {
                    if k.as_str() != Some($kind) {
                        return Err(Error::Parse {
                            context: $kind.into(),
                            message: format!("`kind` must be \"{}\", got {k}", $kind),
                        });
                    }
                }
                let v = read_object(value, $kind, Self::KEYS)?;
                let mut it = v.into_iter();
                let out = Self { $($field: it.next().unwrap_or(f64::NAN),)+ };
                out.validate()?;
                Ok(out)
            }

            /// The MODEL.md 6 object, with `"kind"`.
            pub fn to_value(&self) -> Value {
                let mut m = Map::new();
                m.insert("kind".into(), Value::from($kind));
                $( m.insert(stringify!($field).into(), Value::from(self.$field)); )+
                Value::Object(m)
            }

            /// Sets one parameter by key (the page's editor); validates the result.
            pub fn with(&self, key: &str, value: f64) -> Result<Self> {
                let mut out = self.clone();
                match key {
                    $( stringify!($field) => out.$field = value, )+
                    _ => return Err(Error::UnknownKey { key: key.into(), context: $kind.into() }),
                }
                out.validate()?;
                Ok(out)
            }
        }
    };
}

vehicle! {
    /// Half car with seat, 5 DOF: q = [z_s, z_b, θ_b, z_wf, z_wr] (MODEL.md 2.2).
    /// Preset values: REFERENCE_DATA.md section 1.
    HalfCar, "car",
    m_s: "kg", Positive, 80.0, "seat + driver mass", "[E] driver ~75 kg plus seat share";
    k_d: "N/m", Positive, 50_500.0, "seat stiffness", "[E] seat mode ≈ 4 Hz (foam seat resonance ≈ 4 Hz [V], Zhang et al.)";
    c_d: "N·s/m", NonNegative, 1000.0, "seat damping", "[E] ζ ≈ 0.25";
    b3: "m", Any, 0.3, "seat position ahead of the body CG", "[E]";
    m_b: "kg", Positive, 690.0, "body (sprung) mass", "[V-code] half-car benchmark of the active-suspension literature";
    i_b: "kg·m²", Positive, 1222.0, "body pitch inertia", "[V-code] same benchmark";
    b1: "m", Positive, 1.3, "CG to front axle", "[V-code] same benchmark";
    b2: "m", Positive, 1.5, "CG to rear axle", "[V-code] same benchmark";
    k_sf: "N/m", Positive, 17_000.0, "front suspension stiffness", "[V-code] same benchmark (a variant has 18 000)";
    c_sf: "N·s/m", NonNegative, 1500.0, "front suspension damping", "[V-code] same benchmark (a variant has 1000)";
    k_sr: "N/m", Positive, 22_000.0, "rear suspension stiffness", "[V-code] same benchmark";
    c_sr: "N·s/m", NonNegative, 1500.0, "rear suspension damping", "[V-code] same benchmark";
    m_wf: "kg", Positive, 40.0, "front wheel (unsprung) mass", "[V-code] same benchmark";
    m_wr: "kg", Positive, 45.0, "rear wheel (unsprung) mass", "[V-code] same benchmark";
    k_tf: "N/m", Positive, 200_000.0, "front tire stiffness", "[V-code] same benchmark";
    c_tf: "N·s/m", NonNegative, 0.0, "front tire damping", "not given by the source (0)";
    k_tr: "N/m", Positive, 200_000.0, "rear tire stiffness", "[V-code] same benchmark";
    c_tr: "N·s/m", NonNegative, 0.0, "rear tire damping", "not given by the source (0)";
    h_gc: "m", Positive, 0.15, "static underbody clearance", "[E] typical 0.13–0.16 m";
}

vehicle! {
    /// Cab-over two-axle half truck with cab and seat, 7 DOF:
    /// q = [z_s, z_c, θ_c, z_b, θ_b, z_wf, z_wr] (MODEL.md 2.3). Preset values:
    /// REFERENCE_DATA.md section 2 (built from target frequencies; mostly estimates).
    HalfTruck, "truck",
    m_s: "kg", Positive, 100.0, "seat + driver mass", "[E] air seat";
    k_d: "N/m", Positive, 15_800.0, "seat stiffness", "[E] seat ≈ 2 Hz";
    c_d: "N·s/m", NonNegative, 750.0, "seat damping", "[E] ζ ≈ 0.3";
    s: "m", Any, 0.4, "seat position ahead of the cab CG", "[E]";
    m_c: "kg", Positive, 1000.0, "cab mass", "[E] 2.2 m × 2 m box";
    i_c: "kg·m²", Positive, 750.0, "cab pitch inertia", "[E] 2.2 m × 2 m box";
    k_cf: "N/m", Positive, 80_000.0, "front cab mount stiffness", "[E] cab ≈ 2 Hz";
    c_cf: "N·s/m", NonNegative, 3000.0, "front cab mount damping", "[E] ζ ≈ 0.24";
    k_cr: "N/m", Positive, 80_000.0, "rear cab mount stiffness", "[E] cab ≈ 2 Hz";
    c_cr: "N·s/m", NonNegative, 3000.0, "rear cab mount damping", "[E] ζ ≈ 0.24";
    c1: "m", Positive, 0.8, "cab CG to front mount", "[E]";
    c2: "m", Positive, 0.8, "cab CG to rear mount", "[E]";
    e: "m", Any, 2.7, "cab CG ahead of the body CG", "[E] cab-over, just ahead of the front axle";
    m_b: "kg", Positive, 9500.0, "body mass (frame + engine + payload)", "[E] GVW ≈ 12 t";
    i_b: "kg·m²", Positive, 40_000.0, "body pitch inertia", "[E]";
    b1: "m", Positive, 2.6, "body CG to front axle", "[E]";
    b2: "m", Positive, 1.6, "body CG to rear axle", "[E] wheelbase 4.2 m";
    k_sf: "N/m", Positive, 600_000.0, "front suspension stiffness", "[E] ≈ 1.8 Hz";
    c_sf: "N·s/m", NonNegative, 20_000.0, "front suspension damping", "[E] ζ ≈ 0.2";
    k_sr: "N/m", Positive, 750_000.0, "rear suspension stiffness", "[E] ≈ 1.8 Hz";
    c_sr: "N·s/m", NonNegative, 25_000.0, "rear suspension damping", "[E] ζ ≈ 0.2";
    m_wf: "kg", Positive, 550.0, "front axle mass", "[V] D. Cantero, VBI-2D example input";
    m_wr: "kg", Positive, 800.0, "rear axle mass", "[V] same source";
    k_tf: "N/m", Positive, 1.75e6, "front tire stiffness (axle)", "[V] same source";
    c_tf: "N·s/m", NonNegative, 5000.0, "front tire damping (axle)", "[V] same source";
    k_tr: "N/m", Positive, 3.5e6, "rear tire stiffness (dual-tire axle)", "[V] same source, mapped to a dual-tire axle [E]";
    c_tr: "N·s/m", NonNegative, 10_000.0, "rear tire damping (axle)", "[V] same source";
    h_gc: "m", Positive, 0.25, "static underbody clearance", "[E]";
}

impl HalfCar {
    fn validate_geometry(&self) -> Result<()> {
        Ok(())
    }

    /// Bodies seat, body, front wheel, rear wheel; MODEL.md 2.2 connections.
    pub fn layout(&self) -> Layout {
        let (seat, body, wf, wr) = (0, 1, 2, 3);
        let p = |b, x| Point { body: b, offset: x };
        Layout {
            bodies: vec![
                Body {
                    name: "seat".into(),
                    mass: self.m_s,
                    inertia: None,
                },
                Body {
                    name: "body".into(),
                    mass: self.m_b,
                    inertia: Some(self.i_b),
                },
                Body {
                    name: "front wheel".into(),
                    mass: self.m_wf,
                    inertia: None,
                },
                Body {
                    name: "rear wheel".into(),
                    mass: self.m_wr,
                    inertia: None,
                },
            ],
            connections: vec![
                Connection {
                    name: "seat".into(),
                    a: p(seat, 0.0),
                    b: p(body, self.b3),
                    stiffness: self.k_d,
                    damping: self.c_d,
                },
                Connection {
                    name: "front suspension".into(),
                    a: p(body, self.b1),
                    b: p(wf, 0.0),
                    stiffness: self.k_sf,
                    damping: self.c_sf,
                },
                Connection {
                    name: "rear suspension".into(),
                    a: p(body, -self.b2),
                    b: p(wr, 0.0),
                    stiffness: self.k_sr,
                    damping: self.c_sr,
                },
            ],
            tires: vec![
                Tire {
                    name: "front tire".into(),
                    wheel: wf,
                    lag: 0.0,
                    stiffness: self.k_tf,
                    damping: self.c_tf,
                },
                Tire {
                    name: "rear tire".into(),
                    wheel: wr,
                    lag: self.b1 + self.b2,
                    stiffness: self.k_tr,
                    damping: self.c_tr,
                },
            ],
        }
    }
}

impl HalfTruck {
    fn validate_geometry(&self) -> Result<()> {
        Ok(())
    }

    /// Bodies seat, cab, body, front axle, rear axle; MODEL.md 2.3 connections.
    pub fn layout(&self) -> Layout {
        let (seat, cab, body, wf, wr) = (0, 1, 2, 3, 4);
        let p = |b, x| Point { body: b, offset: x };
        Layout {
            bodies: vec![
                Body {
                    name: "seat".into(),
                    mass: self.m_s,
                    inertia: None,
                },
                Body {
                    name: "cab".into(),
                    mass: self.m_c,
                    inertia: Some(self.i_c),
                },
                Body {
                    name: "body".into(),
                    mass: self.m_b,
                    inertia: Some(self.i_b),
                },
                Body {
                    name: "front axle".into(),
                    mass: self.m_wf,
                    inertia: None,
                },
                Body {
                    name: "rear axle".into(),
                    mass: self.m_wr,
                    inertia: None,
                },
            ],
            connections: vec![
                Connection {
                    name: "seat".into(),
                    a: p(seat, 0.0),
                    b: p(cab, self.s),
                    stiffness: self.k_d,
                    damping: self.c_d,
                },
                Connection {
                    name: "front cab mount".into(),
                    a: p(cab, self.c1),
                    b: p(body, self.e + self.c1),
                    stiffness: self.k_cf,
                    damping: self.c_cf,
                },
                Connection {
                    name: "rear cab mount".into(),
                    a: p(cab, -self.c2),
                    b: p(body, self.e - self.c2),
                    stiffness: self.k_cr,
                    damping: self.c_cr,
                },
                Connection {
                    name: "front suspension".into(),
                    a: p(body, self.b1),
                    b: p(wf, 0.0),
                    stiffness: self.k_sf,
                    damping: self.c_sf,
                },
                Connection {
                    name: "rear suspension".into(),
                    a: p(body, -self.b2),
                    b: p(wr, 0.0),
                    stiffness: self.k_sr,
                    damping: self.c_sr,
                },
            ],
            tires: vec![
                Tire {
                    name: "front tire".into(),
                    wheel: wf,
                    lag: 0.0,
                    stiffness: self.k_tf,
                    damping: self.c_tf,
                },
                Tire {
                    name: "rear tire".into(),
                    wheel: wr,
                    lag: self.b1 + self.b2,
                    stiffness: self.k_tr,
                    damping: self.c_tr,
                },
            ],
        }
    }
}
