//! String-gauge readings (paper section 3). A string is stretched over the hump with its ends
//! on the road; y_i is the distance from the string down to the surface at x_i = i·Δx, and the
//! height is h_i = y0 − y_i where y0 is the reading over the flat road.
//!
//! [`parse`] reads what people paste: one reading per line, or several per line separated by
//! commas, spaces, tabs or semicolons, with an optional x column, a header line and `#`
//! comments. Every problem is an [`Error::Gauge`] naming the 1-based line.
//!
//! ```
//! use hump::profile::gauge::{parse, LengthUnit};
//! let r = parse("# hump A\n80, 60, 40, 60, 80", LengthUnit::Mm, None, Some(0.5))?;
//! assert_eq!(r.x_m, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
//! assert!((r.heights()[2] - 0.04).abs() < 1e-12); // y0 = 80 mm from the end readings
//! # Ok::<(), hump::Error>(())
//! ```

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::Profile;
use crate::bounds;
use crate::error::{Error, Result};

/// Unit of pasted readings (and of their x column and of y0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LengthUnit {
    /// Millimetres.
    Mm,
    /// Centimetres.
    Cm,
    /// Metres.
    M,
}

impl LengthUnit {
    /// Metres per unit (0.001, 0.01, 1).
    pub fn factor(self) -> f64 {
        match self {
            LengthUnit::Mm => 0.001,
            LengthUnit::Cm => 0.01,
            LengthUnit::M => 1.0,
        }
    }

    /// The symbol: "mm", "cm" or "m".
    pub fn symbol(self) -> &'static str {
        match self {
            LengthUnit::Mm => "mm",
            LengthUnit::Cm => "cm",
            LengthUnit::M => "m",
        }
    }
}

impl fmt::Display for LengthUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

impl FromStr for LengthUnit {
    type Err = Error;

    /// "mm", "cm" or "m" (case and surrounding spaces ignored).
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "mm" => Ok(LengthUnit::Mm),
            "cm" => Ok(LengthUnit::Cm),
            "m" => Ok(LengthUnit::M),
            _ => Err(Error::Parse {
                context: "length unit".into(),
                message: format!("unknown unit `{s}`; expected mm, cm or m"),
            }),
        }
    }
}

/// String-gauge readings in SI units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaugeReadings {
    /// Positions x_i along the road, metres, strictly increasing (need not start at 0).
    pub x_m: Vec<f64>,
    /// Readings y_i: distance from the string down to the surface, metres.
    pub y_m: Vec<f64>,
    /// Reading over the flat road, metres.
    pub y0_m: f64,
}

impl GaugeReadings {
    /// Heights h_i = y0 − y_i, metres.
    pub fn heights(&self) -> Vec<f64> {
        self.y_m.iter().map(|y| self.y0_m - y).collect()
    }

    /// The readings as a [`Profile::Sampled`] (natural cubic spline through the points), with
    /// x shifted so that x_0 = 0; validated.
    pub fn to_profile(&self) -> Result<Profile> {
        crate::error::finite("y0_m", self.y0_m)?;
        let x0 = self.x_m.first().copied().unwrap_or(0.0);
        let profile = Profile::Sampled {
            x_m: self.x_m.iter().map(|x| x - x0).collect(),
            h_m: self.heights(),
        };
        profile.validate()?;
        Ok(profile)
    }
}

/// One data line: its 1-based number and its numbers (in the pasted unit).
struct DataLine {
    line: usize,
    values: Vec<f64>,
}

/// Parses pasted string-gauge readings.
///
/// - `unit`: unit of the readings, of the x column and of `y0`.
/// - `y0`: the reading over the flat road, in `unit`. Default: the mean of the first and last
///   readings, since the string's ends rest on the road there.
/// - `spacing_m`: Δx in metres, needed (and > 0) when there is no x column; ignored otherwise.
///
/// Format: blank lines and lines starting with `#` are skipped, and so is a first line
/// without any number (a header). Numbers are separated by commas, spaces, tabs or
/// semicolons; on a line containing `;` or a tab a comma inside a number is a decimal comma
/// (`12,5;13,1`). A line with exactly two numbers is `x y`; if any line is, every line must be.
/// Otherwise all numbers are readings in order, at x_i = i·Δx. At least 3 readings, all
/// finite, x strictly increasing, at most [`bounds::GAUGE_READINGS`] readings; a spacing within
/// [`bounds::GAUGE_SPACING_M`]. The heights' range is checked by [`GaugeReadings::to_profile`].
pub fn parse(
    text: &str,
    unit: LengthUnit,
    y0: Option<f64>,
    spacing_m: Option<f64>,
) -> Result<GaugeReadings> {
    let lines = data_lines(text)?;
    let factor = unit.factor();
    let xy_line = lines.iter().find(|l| l.values.len() == 2).map(|l| l.line);
    let (x_m, y_m): (Vec<f64>, Vec<f64>) = if let Some(first_xy) = xy_line {
        let mut x = Vec::with_capacity(lines.len());
        let mut y = Vec::with_capacity(lines.len());
        for l in &lines {
            if l.values.len() != 2 {
                return Err(Error::Gauge {
                    line: l.line,
                    reason: format!(
                        "expected two numbers `x y`, found {} (line {first_xy} has exactly two \
                         numbers, so every line is read as x and y)",
                        l.values.len()
                    ),
                });
            }
            let xi = l.values[0] * factor;
            if let Some(&prev) = x.last() {
                if xi <= prev {
                    return Err(Error::Gauge {
                        line: l.line,
                        reason: format!(
                            "x = {} {unit} is not greater than the previous x = {} {unit}",
                            l.values[0],
                            prev / factor
                        ),
                    });
                }
            }
            x.push(xi);
            y.push(l.values[1] * factor);
        }
        (x, y)
    } else {
        let y: Vec<f64> = lines
            .iter()
            .flat_map(|l| l.values.iter().map(|v| v * factor))
            .collect();
        let dx = match spacing_m {
            Some(dx) if dx.is_finite() && dx > 0.0 => {
                if !bounds::GAUGE_SPACING_M.contains(dx) {
                    return Err(Error::Gauge {
                        line: 0,
                        reason: format!(
                            "spacing {} m {}",
                            crate::error::Shown(dx),
                            bounds::GAUGE_SPACING_M.describe()
                        ),
                    });
                }
                dx
            }
            other => {
                let got = other.map_or_else(|| "none given".to_owned(), |v| format!("got {v} m"));
                return Err(Error::Gauge {
                    line: 0,
                    reason: format!(
                        "spacing is needed: the readings have no x column, so give the \
                         distance between readings in metres (> 0; {got})"
                    ),
                });
            }
        };
        let x = (0..y.len()).map(|i| i as f64 * dx).collect();
        (x, y)
    };
    if y_m.len() > bounds::GAUGE_READINGS.max as usize {
        return Err(Error::Gauge {
            line: 0,
            reason: format!(
                "{} readings: the number of readings {}",
                y_m.len(),
                bounds::GAUGE_READINGS.describe()
            ),
        });
    }
    if y_m.len() < 3 {
        return Err(Error::Gauge {
            line: 0,
            reason: format!("need at least 3 readings, found {}", y_m.len()),
        });
    }
    if let Some(bad) = x_m.iter().position(|x| !x.is_finite()) {
        return Err(Error::Gauge {
            line: 0,
            reason: format!(
                "x of reading {} is not finite (spacing too large?)",
                bad + 1
            ),
        });
    }
    let y0_m = match y0 {
        Some(v) if v.is_finite() => v * factor,
        Some(v) => {
            return Err(Error::Gauge {
                line: 0,
                reason: format!("y0 = {v} is not a finite number"),
            })
        }
        None => (y_m[0] + y_m[y_m.len() - 1]) / 2.0,
    };
    Ok(GaugeReadings { x_m, y_m, y0_m })
}

/// Splits the text into numeric lines (header and comments dropped).
fn data_lines(text: &str) -> Result<Vec<DataLine>> {
    let mut out = Vec::new();
    let mut seen_content = false;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let trimmed = raw.trim_start_matches('\u{feff}').trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let first_content = !seen_content;
        seen_content = true;
        let decimal_comma = trimmed.contains(';') || trimmed.contains('\t');
        let tokens: Vec<&str> = if decimal_comma {
            trimmed
                .split(|c: char| c == ';' || c.is_whitespace())
                .filter(|t| !t.is_empty())
                .collect()
        } else {
            trimmed
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|t| !t.is_empty())
                .collect()
        };
        let parsed: Vec<Option<f64>> = tokens
            .iter()
            .map(|t| {
                let t = if decimal_comma {
                    t.replace(',', ".")
                } else {
                    (*t).to_owned()
                };
                t.parse::<f64>().ok()
            })
            .collect();
        if first_content && parsed.iter().all(Option::is_none) {
            continue; // header
        }
        let mut values = Vec::with_capacity(tokens.len());
        for (token, value) in tokens.iter().zip(&parsed) {
            match value {
                Some(v) if v.is_finite() => values.push(*v),
                Some(_) => {
                    return Err(Error::Gauge {
                        line,
                        reason: format!("`{token}` is not a finite number"),
                    })
                }
                None => {
                    return Err(Error::Gauge {
                        line,
                        reason: format!("`{token}` is not a number"),
                    })
                }
            }
        }
        if values.is_empty() {
            // Only separators, e.g. ";;" — nothing to read.
            continue;
        }
        out.push(DataLine { line, values });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gauge_line(result: Result<GaugeReadings>) -> usize {
        match result {
            Err(Error::Gauge { line, .. }) => line,
            other => panic!("expected a gauge error, got {other:?}"),
        }
    }

    #[test]
    fn one_reading_per_line_in_cm() {
        let r = parse("10\n8\n7\n8\n10\n", LengthUnit::Cm, None, Some(0.25)).unwrap();
        assert_eq!(r.x_m, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert!((r.y0_m - 0.10).abs() < 1e-15);
        let h = r.heights();
        assert!((h[2] - 0.03).abs() < 1e-15);
    }

    #[test]
    fn decimal_commas_with_semicolons_and_tabs() {
        let r = parse("12,5;13,1;12,5", LengthUnit::Mm, Some(12.5), Some(0.1)).unwrap();
        assert_eq!(r.y_m.len(), 3);
        assert!((r.y_m[1] - 0.0131).abs() < 1e-15);
        let r = parse("12,5\t13,1\t12,5", LengthUnit::Mm, None, Some(0.1)).unwrap();
        assert!((r.y_m[1] - 0.0131).abs() < 1e-15);
    }

    #[test]
    fn garbage_names_its_line_and_token() {
        let e = parse("12\nabc\n14", LengthUnit::Mm, None, Some(0.1));
        assert_eq!(gauge_line(e.clone()), 2);
        assert!(e.unwrap_err().to_string().contains("`abc`"));
        assert_eq!(
            gauge_line(parse("1\n2\n3 4x", LengthUnit::Mm, None, Some(0.1))),
            3
        );
        assert_eq!(
            gauge_line(parse("1\n2\ninf", LengthUnit::Mm, None, Some(0.1))),
            3
        );
    }

    #[test]
    fn spacing_is_required_without_x() {
        for spacing in [None, Some(0.0), Some(-1.0), Some(f64::NAN)] {
            let e = parse("1 2 3", LengthUnit::Mm, None, spacing);
            assert_eq!(gauge_line(e.clone()), 0);
            assert!(e.unwrap_err().to_string().contains("spacing is needed"));
        }
    }

    #[test]
    fn unit_from_str() {
        assert_eq!("mm".parse::<LengthUnit>().ok(), Some(LengthUnit::Mm));
        assert_eq!(" CM ".parse::<LengthUnit>().ok(), Some(LengthUnit::Cm));
        assert_eq!("m".parse::<LengthUnit>().ok(), Some(LengthUnit::M));
        assert!("ft".parse::<LengthUnit>().is_err());
    }
}
