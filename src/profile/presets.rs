//! Named reference humps (REFERENCE_DATA.md section 3, MODEL.md section 5), each with its
//! source and standing: **[V]** seen in a public source, **[E]** an engineering estimate,
//! "paper" for the source paper's own data.

use serde::Serialize;

use super::{Profile, Ramp};
use crate::error::{Error, Result};

/// A named reference hump.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Preset {
    /// Identifier used on the command line and in URLs, e.g. `round-top`.
    pub name: &'static str,
    /// Human title, e.g. "UK round-top hump".
    pub title: &'static str,
    /// Where the dimensions come from, tagged `[V]` / `[E]` / paper.
    pub source: &'static str,
    /// The shape, SI units.
    pub profile: Profile,
}

/// A paper Table 5 hump. The paper gives a_n in cm; they are written here already in metres
/// (9.81 cm = 0.0981 m) so that the numbers print and round-trip through JSON as typed.
fn case(a_m: [f64; 5], length_m: f64) -> Profile {
    Profile::Fourier {
        coefficients_m: a_m.to_vec(),
        length_m,
    }
}

/// Every preset, in the order the user interface lists them.
///
/// ```
/// let names: Vec<_> = hump::profile::presets().iter().map(|p| p.name).collect();
/// assert_eq!(names[0], "standard");
/// ```
pub fn presets() -> Vec<Preset> {
    vec![
        Preset {
            name: "standard",
            title: "Standard sinusoidal hump (the paper's reference)",
            source: "paper, ref. [2]: H sin²(πx/L), L 3.7 m, H 75 mm (the paper prints \
                     \"7.5 mm\"; a 3.7 m hump of 7.5 mm would be imperceptible, so 75 mm is meant)",
            profile: Profile::Sinusoidal {
                length_m: 3.7,
                height_m: 0.075,
            },
        },
        Preset {
            name: "case1",
            title: "Optimized hump, Case I",
            source: "paper Table 5: a = [9.81, 0.21, 0.26, 0.09, 0.01] cm, L 5.93 m \
                     (lift-off 58 km/h car, 52 km/h truck)",
            profile: case([0.0981, 0.0021, 0.0026, 0.0009, 0.0001], 5.93),
        },
        Preset {
            name: "case2",
            title: "Optimized hump, Case II",
            source: "paper Table 5: a = [9.05, 0.62, 0.12, 0.33, 0.02] cm, L 5.97 m \
                     (lift-off 51 km/h car, 51 km/h truck)",
            profile: case([0.0905, 0.0062, 0.0012, 0.0033, 0.0002], 5.97),
        },
        Preset {
            name: "case3",
            title: "Optimized hump, Case III",
            source: "paper Table 5: a = [6.91, 0.31, 0.08, 0.23, -0.02] cm, L 5.99 m \
                     (lift-off 83 km/h car, 101 km/h truck)",
            profile: case([0.0691, 0.0031, 0.0008, 0.0023, -0.0002], 5.99),
        },
        Preset {
            name: "round-top",
            title: "UK round-top hump",
            source: "[V] TRL reports 186 and 377: circular arc, L 3.7 m, H 75-100 mm \
                     (75 mm taken)",
            profile: Profile::CircularArc {
                length_m: 3.7,
                height_m: 0.075,
            },
        },
        Preset {
            name: "watts",
            title: "Watts (ITE) hump",
            source: "[V] TRL LR597 and ITE guidance: circular arc, L 12 ft = 3.66 m, \
                     H 3-4 in (75-100 mm); 90 mm taken, within that range; crossed at 25-30 km/h",
            profile: Profile::CircularArc {
                length_m: 3.66,
                height_m: 0.09,
            },
        },
        Preset {
            name: "seminole",
            title: "Seminole County flat-top hump (22 ft)",
            source: "[V] ramps 1.83 m (halves of a Watts arc) + plateau 3.05 m, total 6.71 m, \
                     H 75-100 mm; 90 mm taken",
            profile: Profile::FlatTop {
                height_m: 0.09,
                ramp_length_m: 1.83,
                plateau_length_m: 3.05,
                ramp: Ramp::Arc,
            },
        },
        Preset {
            name: "speed-table",
            title: "UK speed table",
            source: "[V] Leicestershire design guide, TRL 186: linear ramps 1:13, plateau at \
                     least 7 m, H 75 mm; so L_r = 13 × 0.075 = 0.975 m and the plateau 7.0 m",
            profile: Profile::FlatTop {
                height_m: 0.075,
                ramp_length_m: 0.975,
                plateau_length_m: 7.0,
                ramp: Ramp::Linear,
            },
        },
        Preset {
            name: "short-bump",
            title: "Short speed bump",
            source: "[V] municipal codes: short arc about 0.3 m long, H 75-125 mm (75 mm taken); \
                     it gets gentler, not harsher, as speed grows",
            profile: Profile::CircularArc {
                length_m: 0.3,
                height_m: 0.075,
            },
        },
        Preset {
            name: "parabolic",
            title: "US parabolic hump",
            source: "[V] municipal codes: 4H x (L - x)/L², L 12 ft = 3.66 m, H 3.25-3.75 in; \
                     3.5 in ≈ 89 mm taken",
            profile: Profile::Parabolic {
                length_m: 3.66,
                height_m: 0.089,
            },
        },
    ]
}

/// The profile of the preset called `name` (see [`presets`]); an unknown name is an
/// [`Error::Parse`] that lists the valid names.
///
/// ```
/// let p = hump::profile::preset("round-top")?;
/// assert!((p.length() - 3.7).abs() < 1e-12);
/// assert!(hump::profile::preset("nope").is_err());
/// # Ok::<(), hump::Error>(())
/// ```
pub fn preset(name: &str) -> Result<Profile> {
    let all = presets();
    let wanted = name.trim();
    if let Some(found) = all.iter().find(|p| p.name == wanted) {
        return Ok(found.profile.clone());
    }
    let valid: Vec<&str> = all.iter().map(|p| p.name).collect();
    Err(Error::Parse {
        context: "hump preset".into(),
        message: format!("unknown preset `{name}`; valid names: {}", valid.join(", ")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid_and_names_are_unique() {
        let all = presets();
        assert_eq!(all.len(), 10);
        for p in &all {
            p.profile
                .validate()
                .unwrap_or_else(|e| panic!("{}: {e}", p.name));
            assert_eq!(preset(p.name).ok().as_ref(), Some(&p.profile));
            assert!(!p.source.is_empty() && !p.title.is_empty());
        }
        let mut names: Vec<_> = all.iter().map(|p| p.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), all.len());
    }

    #[test]
    fn case_coefficients_are_in_metres() {
        let Ok(Profile::Fourier {
            coefficients_m,
            length_m,
        }) = preset("case3")
        else {
            panic!("case3 is a Fourier profile");
        };
        assert_eq!(length_m, 5.99);
        let table5_cm = [6.91, 0.31, 0.08, 0.23, -0.02];
        for (a_m, a_cm) in coefficients_m.iter().zip(table5_cm) {
            assert!((a_m - a_cm / 100.0).abs() < 1e-15);
        }
    }

    #[test]
    fn unknown_name_lists_the_valid_ones() {
        let Err(Error::Parse { message, .. }) = preset("bogus") else {
            panic!("expected a parse error");
        };
        assert!(message.contains("bogus"));
        assert!(message.contains("speed-table") && message.contains("standard"));
    }

    #[test]
    fn speed_table_ramp_is_one_in_thirteen() {
        let p = preset("speed-table").unwrap_or_else(|e| panic!("{e}"));
        assert!((p.stats().max_slope - 1.0 / 13.0).abs() < 1e-12);
        assert!((p.length() - 8.95).abs() < 1e-12);
    }
}
