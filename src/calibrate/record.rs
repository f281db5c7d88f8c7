//! A measured crossing: a time column and one or more acceleration channels, read from CSV in
//! the form `hump simulate --csv` writes (`t_s`, `seat_acc_ms2`, `body_acc_ms2`,
//! `pitch_acc_rads2`; other columns are ignored).

use serde::{Deserialize, Serialize};

use crate::bounds::{Bound, RECORD_ACC, RECORD_SAMPLES, RECORD_SPAN_S, RECORD_TIME_S};
use crate::error::{Error, Result, Shown};
use crate::sim::probe;

/// Fewest samples a record must have ([`RECORD_SAMPLES`]).
pub const MIN_SAMPLES: usize = RECORD_SAMPLES.min as usize;

/// Most samples a record may have ([`RECORD_SAMPLES`]; beyond that, resample).
pub const MAX_SAMPLES: usize = RECORD_SAMPLES.max as usize;

/// One acceleration channel of a record.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// Seat vertical acceleration, m/s² (`seat_acc_ms2`).
    Seat,
    /// Body (truck: cab) vertical acceleration, m/s² (`body_acc_ms2`).
    Body,
    /// Body (truck: cab) pitch acceleration, rad/s² (`pitch_acc_rads2`).
    Pitch,
}

impl Channel {
    /// Every channel, in column order.
    pub const ALL: [Channel; 3] = [Channel::Seat, Channel::Body, Channel::Pitch];

    /// The CSV column name.
    pub fn column(self) -> &'static str {
        match self {
            Channel::Seat => "seat_acc_ms2",
            Channel::Body => "body_acc_ms2",
            Channel::Pitch => "pitch_acc_rads2",
        }
    }

    /// The simulation probe this channel is compared with.
    pub fn probe(self) -> usize {
        match self {
            Channel::Seat => probe::SEAT_ACC,
            Channel::Body => probe::BODY_ACC,
            Channel::Pitch => probe::PITCH_ACC,
        }
    }
}

/// A measured crossing. The time origin is arbitrary (a logger's clock): the calibration
/// finds where in it the front wheel reached the hump.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// Sample times, s, strictly increasing.
    pub t_s: Vec<f64>,
    /// The channels present, each with one value per sample.
    pub channels: Vec<(Channel, Vec<f64>)>,
}

impl Record {
    /// Reads CSV text with a header row. The header must have `t_s` and at least one of
    /// `seat_acc_ms2`, `body_acc_ms2`, `pitch_acc_rads2`; every value in those columns must
    /// be a finite number, the times strictly increasing and within [`RECORD_TIME_S`], their
    /// span within [`RECORD_SPAN_S`], and the accelerations within [`RECORD_ACC`]. `context`
    /// names the file in errors.
    pub fn from_csv(text: &str, context: &str) -> Result<Record> {
        let parse_err = |message: String| Error::Parse {
            context: context.to_string(),
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| parse_err("the file is empty (expected a header row)".into()))?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let t_col = names.iter().position(|&n| n == "t_s").ok_or_else(|| {
            parse_err(format!(
                "no time column: the header must name `t_s` (seconds); it has {}",
                names.join(", ")
            ))
        })?;
        let cols: Vec<(Channel, usize)> = Channel::ALL
            .iter()
            .filter_map(|&c| names.iter().position(|&n| n == c.column()).map(|i| (c, i)))
            .collect();
        if cols.is_empty() {
            return Err(parse_err(format!(
                "no acceleration column: the header must name at least one of seat_acc_ms2, \
                 body_acc_ms2, pitch_acc_rads2; it has {}",
                names.join(", ")
            )));
        }
        let mut t_s = Vec::new();
        let mut values: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
        for (i, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let cell = |j: usize, name: &str, range: &Bound| -> Result<f64> {
                let c = cells.get(j).ok_or_else(|| {
                    parse_err(format!("line {}: no value in column `{name}`", i + 1))
                })?;
                let v = c
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        parse_err(format!(
                            "line {}: `{name}` = `{c}` is not a finite number",
                            i + 1
                        ))
                    })?;
                if !range.contains(v) {
                    return Err(parse_err(format!(
                        "line {}: `{name}` = {}: {}",
                        i + 1,
                        Shown(v),
                        range.describe()
                    )));
                }
                Ok(v)
            };
            let t = cell(t_col, "t_s", &RECORD_TIME_S)?;
            if let Some(&last) = t_s.last() {
                if t <= last {
                    return Err(parse_err(format!(
                        "line {}: t_s = {} does not increase (previous {})",
                        i + 1,
                        Shown(t),
                        Shown(last)
                    )));
                }
            }
            if let Some(&first) = t_s.first() {
                if !RECORD_SPAN_S.contains(t - first) {
                    return Err(parse_err(format!(
                        "line {}: t_s = {} is {} s after the first sample ({}); the record's \
                         span {}",
                        i + 1,
                        Shown(t),
                        Shown(t - first),
                        Shown(first),
                        RECORD_SPAN_S.describe()
                    )));
                }
            }
            t_s.push(t);
            for (k, &(c, j)) in cols.iter().enumerate() {
                values[k].push(cell(j, c.column(), &RECORD_ACC)?);
            }
            if t_s.len() > MAX_SAMPLES {
                return Err(parse_err(format!(
                    "more than {MAX_SAMPLES} samples; resample the record"
                )));
            }
        }
        if t_s.len() < MIN_SAMPLES {
            return Err(parse_err(format!(
                "{} samples; a record needs at least {MIN_SAMPLES}",
                t_s.len()
            )));
        }
        Ok(Record {
            t_s,
            channels: cols.iter().map(|&(c, _)| c).zip(values).collect(),
        })
    }

    /// Recorded time span, s.
    pub fn duration_s(&self) -> f64 {
        match (self.t_s.first(), self.t_s.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// The median sample interval, s.
    pub fn median_step_s(&self) -> f64 {
        let mut d: Vec<f64> = self.t_s.windows(2).map(|w| w[1] - w[0]).collect();
        if d.is_empty() {
            return 0.0;
        }
        d.sort_by(f64::total_cmp);
        d[d.len() / 2]
    }

    /// Checks the channels' lengths and that no channel is all zeros.
    pub fn validate(&self, context: &str) -> Result<()> {
        for (c, v) in &self.channels {
            if v.len() != self.t_s.len() {
                return Err(Error::Parse {
                    context: context.to_string(),
                    message: format!(
                        "column {} has {} values for {} times",
                        c.column(),
                        v.len(),
                        self.t_s.len()
                    ),
                });
            }
            if v.iter().all(|x| *x == 0.0) {
                return Err(Error::Parse {
                    context: context.to_string(),
                    message: format!("column {} is zero throughout", c.column()),
                });
            }
        }
        Ok(())
    }
}

/// Linear interpolation of (`t`, `y`) at the increasing times `at`, 0 outside `t`'s span
/// (before the hump the vehicle is at rest; after the run it has settled).
pub(crate) fn sample_at(t: &[f64], y: &[f64], at: impl Iterator<Item = f64>, out: &mut Vec<f64>) {
    out.clear();
    let mut j = 0;
    let n = t.len().min(y.len());
    for x in at {
        if n == 0 || x < t[0] || x > t[n - 1] {
            out.push(0.0);
            continue;
        }
        out.push(interpolate(t, y, x, &mut j));
    }
}

/// (`t`, `y`) at `x` inside `t`'s span, linearly; `j` is where the previous, smaller `x` was
/// found (start at 0), so increasing `x`s cost one pass over `t`.
pub(crate) fn interpolate(t: &[f64], y: &[f64], x: f64, j: &mut usize) -> f64 {
    let n = t.len().min(y.len());
    if n == 0 {
        return 0.0;
    }
    while *j + 1 < n && t[*j + 1] < x {
        *j += 1;
    }
    if *j + 1 >= n {
        return y[n - 1];
    }
    let (t0, t1) = (t[*j], t[*j + 1]);
    let w = if t1 > t0 { (x - t0) / (t1 - t0) } else { 0.0 };
    y[*j] + w * (y[*j + 1] - y[*j])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_simulate_csv_columns_and_ignores_others() {
        let text = "t_s,road_front_m,seat_acc_ms2,pitch_acc_rads2\n0,0,0.1,0.2\n0.1,0,0.3,0.4\n\
                    0.2,0,1,1\n0.3,0,1,1\n0.4,0,1,1\n0.5,0,1,1\n0.6,0,1,1\n0.7,0,1,1\n";
        let r = Record::from_csv(text, "r.csv").unwrap();
        assert_eq!(r.t_s.len(), 8);
        assert_eq!(r.channels.len(), 2);
        assert_eq!(r.channels[0].0, Channel::Seat);
        assert_eq!(r.channels[1].1[1], 0.4);
        assert!((r.duration_s() - 0.7).abs() < 1e-12);
    }

    #[test]
    fn refuses_a_record_without_time_or_channels() {
        let e = Record::from_csv("time,seat_acc_ms2\n0,1\n", "r.csv").unwrap_err();
        assert!(e.to_string().contains("no time column"), "{e}");
        let e = Record::from_csv("t_s,x\n0,1\n", "r.csv").unwrap_err();
        assert!(e.to_string().contains("no acceleration column"), "{e}");
        let e = Record::from_csv("t_s,seat_acc_ms2\n0,1\n0,2\n", "r.csv").unwrap_err();
        assert!(e.to_string().contains("does not increase"), "{e}");
        let e = Record::from_csv("t_s,seat_acc_ms2\n0,1\n1,abc\n", "r.csv").unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
    }

    #[test]
    fn refuses_times_and_accelerations_outside_their_ranges() {
        let rows = |t0: f64, dt: f64, a: f64| {
            let mut s = String::from("t_s,seat_acc_ms2\n");
            for i in 0..10 {
                s += &format!(
                    "{},{}\n",
                    t0 + dt * f64::from(i),
                    if i == 5 { a } else { 1.0 }
                );
            }
            s
        };
        // A logger's epoch clock is fine.
        assert!(Record::from_csv(&rows(1.7e9, 0.01, 3.0), "r.csv").is_ok());
        let e = Record::from_csv(&rows(1e300, 1e290, 3.0), "r.csv").unwrap_err();
        assert!(
            e.to_string().contains("`t_s` = 1e300: must be between"),
            "{e}"
        );
        let e = Record::from_csv(&rows(0.0, 500.0, 3.0), "r.csv").unwrap_err();
        assert!(
            e.to_string()
                .contains("line 10: t_s = 4000 is 4000 s after"),
            "{e}"
        );
        let e = Record::from_csv(&rows(0.0, 0.01, 9.81e3), "r.csv").unwrap_err();
        assert!(
            e.to_string()
                .contains("line 7: `seat_acc_ms2` = 9810: must be between -1000"),
            "{e}"
        );
    }

    #[test]
    fn interpolation_is_zero_outside_and_linear_inside() {
        let mut out = Vec::new();
        sample_at(
            &[0.0, 1.0, 2.0],
            &[0.0, 2.0, 4.0],
            [-1.0, 0.5, 1.5, 3.0].into_iter(),
            &mut out,
        );
        assert_eq!(out, vec![0.0, 1.0, 3.0, 0.0]);
    }
}
