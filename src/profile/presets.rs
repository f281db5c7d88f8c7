//! Profile presets (being written).
use super::Profile;
/// A named preset.
pub struct Preset { /// id
pub name: &'static str, /// profile
pub profile: Profile }
/// All presets.
pub fn presets() -> Vec<Preset> { Vec::new() }
/// One preset by name.
pub fn preset(name: &str) -> crate::Result<Profile> { Err(crate::Error::Parse{context: "preset".into(), message: name.into()}) }
