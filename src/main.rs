//! The `hump` command line (being written).
fn main() {}
