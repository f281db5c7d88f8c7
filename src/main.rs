//! The `hump` command line: vehicle presets and their modes, speed sweeps, single crossings
//! and string-gauge fits. Native only: the wasm build (Trunk, `--no-default-features`) leaves
//! this bin out, and on wasm32 it compiles to an empty `main`.

#[cfg(not(target_arch = "wasm32"))]
mod cli;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}
