//! The setting-out sheet a contractor builds from: heights at a chosen step along the hump
//! (default 0.25 m), plus both edges and the crest, in mm, with the chainage (m from the
//! leading edge).
//!
//! ```
//! use hump::{profile::preset, verdict::{geometry::measure, setout::{setout, Point}}};
//! let hump = preset("standard")?;
//! let rows = setout(&hump, &measure(&hump)?, 0.25)?;
//! assert_eq!(rows.first().map(|r| r.point), Some(Point::Edge));
//! assert!(rows.iter().any(|r| r.point == Point::Crest && (r.height_mm - 75.0).abs() < 1e-6));
//! # Ok::<(), hump::Error>(())
//! ```

use serde::{Deserialize, Serialize};

use super::geometry::Geometry;
use crate::error::{Error, Result};
use crate::profile::Profile;

/// Default step, m.
pub const DEFAULT_STEP_M: f64 = 0.25;

/// Most rows a sheet may have.
pub const MAX_ROWS: usize = 10_000;

/// What a row marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Point {
    /// The leading or trailing edge.
    Edge,
    /// The highest point.
    Crest,
    /// A point on the step.
    Step,
}

impl Point {
    /// "edge", "crest" or "step".
    pub fn name(self) -> &'static str {
        match self {
            Point::Edge => "edge",
            Point::Crest => "crest",
            Point::Step => "step",
        }
    }
}

/// One row of the sheet.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetoutRow {
    /// Chainage, m from the leading edge.
    pub chainage_m: f64,
    /// Height above the road, mm.
    pub height_mm: f64,
    /// What the row marks.
    pub point: Point,
}

/// The sheet: rows at 0, step, 2·step, … below L, then L, with the crest inserted in order
/// (a step point within 1 mm of the crest becomes the crest row). `geometry` is `profile`'s
/// ([`super::geometry::measure`]), measured once by the caller for the rules and the sheet alike.
pub fn setout(profile: &Profile, geometry: &Geometry, step_m: f64) -> Result<Vec<SetoutRow>> {
    crate::error::positive("step", step_m)?;
    let g = geometry;
    let l = g.length_m;
    if l / step_m > MAX_ROWS as f64 {
        return Err(Error::invalid(
            "step",
            step_m,
            format!("gives more than {MAX_ROWS} rows on a {l:.2} m hump"),
        ));
    }
    let s = profile.sampler();
    let row = |x: f64, point| SetoutRow {
        chainage_m: x,
        height_mm: s.height(x) * 1000.0,
        point,
    };
    let mut rows = vec![row(0.0, Point::Edge)];
    let mut k = 1;
    while (k as f64) * step_m < l - 1e-6 {
        rows.push(row(k as f64 * step_m, Point::Step));
        k += 1;
    }
    rows.push(row(l, Point::Edge));
    let crest = g.crest_at_m;
    match rows
        .iter_mut()
        .find(|r| r.point == Point::Step && (r.chainage_m - crest).abs() < 1e-3)
    {
        Some(r) => *r = row(crest, Point::Crest),
        None => {
            let at = rows.partition_point(|r| r.chainage_m < crest);
            rows.insert(at, row(crest, Point::Crest));
        }
    }
    Ok(rows)
}

/// The sheet as CSV: `chainage_m,height_mm,point`.
pub fn to_csv(rows: &[SetoutRow]) -> String {
    let mut s = String::from("chainage_m,height_mm,point\n");
    for r in rows {
        s.push_str(&format!(
            "{:.3},{:.1},{}\n",
            r.chainage_m,
            r.height_mm,
            r.point.name()
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verdict::geometry;
    use approx::assert_relative_eq;

    #[test]
    fn standard_hump_sheet() {
        let p = Profile::Sinusoidal {
            length_m: 3.7,
            height_m: 0.075,
        };
        let rows = setout(&p, &geometry::measure(&p).unwrap(), 0.25).unwrap();
        // 0, 0.25 … 3.5 (15 points), the edge at 3.7, the crest at 1.85 inserted: 17 rows.
        assert_eq!(rows.len(), 17);
        assert_eq!(rows[0].point, Point::Edge);
        assert_eq!(rows[16].point, Point::Edge);
        assert_relative_eq!(rows[16].chainage_m, 3.7);
        let crest = rows.iter().find(|r| r.point == Point::Crest).unwrap();
        assert_relative_eq!(crest.chainage_m, 1.85, epsilon = 1e-6);
        assert_relative_eq!(crest.height_mm, 75.0, epsilon = 1e-6);
        // 0.5 m: 75 sin²(π·0.5/3.7) mm.
        let r = rows
            .iter()
            .find(|r| (r.chainage_m - 0.5).abs() < 1e-12)
            .unwrap();
        let want = 75.0 * (std::f64::consts::PI * 0.5 / 3.7).sin().powi(2);
        assert_relative_eq!(r.height_mm, want, epsilon = 1e-9);
        assert!(rows.windows(2).all(|w| w[1].chainage_m > w[0].chainage_m));
        let csv = to_csv(&rows);
        assert!(
            csv.starts_with("chainage_m,height_mm,point\n0.000,0.0,edge\n"),
            "{csv}"
        );
        assert!(csv.contains("1.850,75.0,crest"), "{csv}");
    }

    #[test]
    fn a_step_on_the_crest_becomes_the_crest() {
        let p = Profile::Sinusoidal {
            length_m: 4.0,
            height_m: 0.1,
        };
        let rows = setout(&p, &geometry::measure(&p).unwrap(), 0.5).unwrap();
        assert_eq!(rows.len(), 9);
        assert_eq!(rows[4].point, Point::Crest);
    }

    #[test]
    fn bad_steps_are_named() {
        let p = Profile::Sinusoidal {
            length_m: 4.0,
            height_m: 0.1,
        };
        assert!(setout(&p, &geometry::measure(&p).unwrap(), 0.0)
            .unwrap_err()
            .to_string()
            .contains("step"));
        assert!(setout(&p, &geometry::measure(&p).unwrap(), 1e-6)
            .unwrap_err()
            .to_string()
            .contains("rows"));
    }
}
