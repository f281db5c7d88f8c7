# Sourced by every script (setup.sh, test.sh, run.sh, bench.sh): where the tools the build
# installs live, and the PATH that finds them. Cargo's binaries (wasm-bindgen, trunk) are in
# $CARGO_HOME/bin; binaryen's wasm-opt comes from the npm registry into HUMP_TOOLS_DIR, because
# Debian's binaryen 108 breaks wasm-bindgen's output (Trunk.toml).

# binaryen's release on the npm registry; Trunk.toml's `wasm_opt = "version_<N>"` must match.
BINARYEN_VERSION="132.0.0"
HUMP_TOOLS_DIR="${HUMP_TOOLS_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/hump-tools}"
BINARYEN_DIR="$HUMP_TOOLS_DIR/binaryen-$BINARYEN_VERSION"
# axe-core, the accessibility engine the end-to-end test runs in the page (tests/e2e/page/a11y.rs
# names the same version).
AXE_VERSION="4.10.3"
AXE_DIR="$HUMP_TOOLS_DIR/axe-core-$AXE_VERSION"
export HUMP_AXE_JS="${HUMP_AXE_JS:-$AXE_DIR/node_modules/axe-core/axe.min.js}"
export PATH="$BINARYEN_DIR/node_modules/.bin:${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
