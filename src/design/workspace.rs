//! What the user typed into the page's input sections that is not part of the design: the
//! string-gauge readings with their unit, y0 and spacing, and the calibrate section's record,
//! hump, speed, run settings and ticked parameters. A pasted record can be a megabyte, too
//! much for a link, so this is kept in the browser's localStorage only ([`WORKSPACE_KEY`]),
//! beside the design, and a reload brings it back as it was typed (valid or not: the checks
//! run when the user fits or runs).
//!
//! ```
//! use hump::design::workspace::Workspace;
//! let mut w = Workspace::default();
//! w.fields.insert("gauge-text".into(), "120\n118\n109".into());
//! w.ticked.push("k_sf".into());
//! assert_eq!(Workspace::from_json(&w.to_json()).unwrap(), w);
//! ```

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// localStorage key of the workspace.
pub const WORKSPACE_KEY: &str = "hump-workspace";

/// The version [`Workspace::to_json`] writes.
pub const WORKSPACE_VERSION: u32 = 1;

/// Characters a workspace's text may have: the largest record and readings the page's boxes
/// take ([`crate::bounds::RECORD_TEXT_CHARS`], [`crate::bounds::GAUGE_TEXT_CHARS`]) and room
/// for the other fields. A longer text in storage was not written by the page.
pub const WORKSPACE_CHARS: usize = 4_000_000;

/// The inputs, as typed.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Workspace {
    /// Format version ([`WORKSPACE_VERSION`]; a text without one is taken as this version).
    #[serde(default = "current_version")]
    pub version: u32,
    /// Each kept field's text by its name (the page's element ids).
    #[serde(default)]
    pub fields: BTreeMap<String, String>,
    /// The calibrate section's ticked free parameters (vehicle parameter keys).
    #[serde(default)]
    pub ticked: Vec<String>,
}

fn current_version() -> u32 {
    WORKSPACE_VERSION
}

impl Default for Workspace {
    /// Nothing kept, of the current version.
    fn default() -> Self {
        Workspace {
            version: WORKSPACE_VERSION,
            fields: BTreeMap::new(),
            ticked: Vec::new(),
        }
    }
}

impl Workspace {
    /// The JSON kept in storage (always of the current version).
    pub fn to_json(&self) -> String {
        let mut w = self.clone();
        w.version = WORKSPACE_VERSION;
        // A map of strings and a list of strings always serialise.
        serde_json::to_string(&w).unwrap_or_default()
    }

    /// The workspace of a stored text, or what is wrong with it.
    pub fn from_json(text: &str) -> Result<Workspace, String> {
        let chars = text.chars().count();
        if chars > WORKSPACE_CHARS {
            return Err(format!(
                "the kept inputs are {chars} characters, more than the {WORKSPACE_CHARS} the page writes"
            ));
        }
        let w: Workspace = serde_json::from_str(text)
            .map_err(|e| format!("the kept inputs are not valid: {e}"))?;
        if w.version > WORKSPACE_VERSION {
            return Err(format!(
                "the kept inputs are of version {}, newer than this page's {WORKSPACE_VERSION}",
                w.version
            ));
        }
        Ok(w)
    }

    /// The text of field `name`, if kept.
    pub fn field(&self, name: &str) -> Option<&str> {
        self.fields.get(name).map(String::as_str)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Workspace {
        let mut w = Workspace::default();
        w.fields
            .insert("gauge-text".into(), "120\n118,5\n\t109 mm".into());
        w.fields.insert("cal-speed".into(), "3O".into());
        w.fields
            .insert("cal-text".into(), "t_s,seat_acc_ms2\n0,0.1\n".into());
        w.ticked = vec!["k_sf".into(), "c_sf".into()];
        w
    }

    #[test]
    fn round_trips_as_typed_with_its_version() {
        let w = sample();
        let json = w.to_json();
        assert!(json.contains(r#""version":1"#), "{json}");
        let back = Workspace::from_json(&json).unwrap();
        assert_eq!(back, w);
        assert_eq!(back.field("cal-speed"), Some("3O"));
        assert_eq!(back.field("cal-seed"), None);
    }

    #[test]
    fn missing_parts_default_and_bad_texts_say_what_is_wrong() {
        assert_eq!(Workspace::from_json("{}").unwrap(), Workspace::default());
        let e = Workspace::from_json("{\"fields\": 3}").unwrap_err();
        assert!(e.starts_with("the kept inputs are not valid"), "{e}");
        let e = Workspace::from_json("not json").unwrap_err();
        assert!(e.contains("not valid"), "{e}");
        let e = Workspace::from_json(r#"{"version": 9}"#).unwrap_err();
        assert!(e.contains("version 9"), "{e}");
        let long = format!(
            r#"{{"fields": {{"x": "{}"}}}}"#,
            "a".repeat(WORKSPACE_CHARS)
        );
        let e = Workspace::from_json(&long).unwrap_err();
        assert!(e.contains("more than"), "{e}");
    }

    #[test]
    fn the_largest_boxes_fit() {
        let n = crate::bounds::RECORD_TEXT_CHARS.max as usize
            + crate::bounds::GAUGE_TEXT_CHARS.max as usize;
        assert!(n + 10_000 < WORKSPACE_CHARS, "{n}");
        let mut w = Workspace::default();
        w.fields.insert(
            "cal-text".into(),
            "1".repeat(crate::bounds::RECORD_TEXT_CHARS.max as usize),
        );
        assert!(Workspace::from_json(&w.to_json()).is_ok());
    }
}
