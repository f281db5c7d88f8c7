#!/usr/bin/env bash
# Installs what building, testing and serving the designer needs, and skips whatever is already
# present at the right version. Safe to run again and again (scripts/test.sh and scripts/run.sh
# start with it). Written for a Debian machine with a rustup toolchain, run as root.
#
#   wasm32-unknown-unknown   rustup target
#   rustfmt, clippy          rustup components (only if the toolchain lacks them)
#   wasm-bindgen-cli         the exact version of the `wasm-bindgen` crate (Cargo.lock)
#   trunk 0.21.14            with --locked (it does not compile without)
#   chromium, chromium-driver                     from apt
#   nodejs, npm, g++ (only if missing)            from apt (g++: libFuzzer, scripts/fuzz.sh)
#   binaryen 132 (wasm-opt)                       from the npm registry, into HUMP_TOOLS_DIR
#   axe-core 4.10.3 (the e2e accessibility audit) from the npm registry, into HUMP_TOOLS_DIR
#
# A fresh machine spends about 15 minutes here, almost all of it in `cargo install`.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

TRUNK_VERSION="0.21.14"
WASM_TARGET="wasm32-unknown-unknown"

# shellcheck source=scripts/tools.sh
source scripts/tools.sh

say() { printf 'setup: %s\n' "$*"; }

# The version of the `wasm-bindgen` crate this build uses: Cargo.lock's entry, which the
# `=x.y.z` pin in Cargo.toml fixes. The CLI must be exactly this version.
wasm_bindgen_crate_version() {
    local locked pinned
    locked="$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock 2>/dev/null || true)"
    pinned="$(sed -n 's/^wasm-bindgen = "=\([0-9.]*\)".*/\1/p' Cargo.toml | head -n 1)"
    if [[ -n "$locked" && -n "$pinned" && "$locked" != "$pinned" ]]; then
        say "Cargo.lock has wasm-bindgen $locked but Cargo.toml pins =$pinned; run cargo update -p wasm-bindgen" >&2
        exit 1
    fi
    if [[ -n "${locked:-$pinned}" ]]; then
        printf '%s\n' "${locked:-$pinned}"
    else
        say "cannot find the wasm-bindgen crate version in Cargo.lock or Cargo.toml" >&2
        exit 1
    fi
}

WASM_BINDGEN_VERSION="$(wasm_bindgen_crate_version)"

# Trunk.toml names the wasm-bindgen version too (Trunk --offline insists on it): keep them equal.
trunk_toml_bindgen="$(sed -n 's/^wasm_bindgen = "\([0-9.]*\)".*/\1/p' Trunk.toml 2>/dev/null | head -n 1)"
if [[ -n "$trunk_toml_bindgen" && "$trunk_toml_bindgen" != "$WASM_BINDGEN_VERSION" ]]; then
    say "Trunk.toml says wasm_bindgen = \"$trunk_toml_bindgen\" but the crate is $WASM_BINDGEN_VERSION" >&2
    exit 1
fi

# --- rustup: the wasm target and the lint/format components ---------------------------------
if rustup target list --installed | grep -qx "$WASM_TARGET"; then
    say "skip: rustup target $WASM_TARGET (installed)"
else
    say "install: rustup target $WASM_TARGET"
    rustup target add "$WASM_TARGET"
fi

for component in rustfmt clippy; do
    if rustup component list --installed | grep -q "^$component"; then
        say "skip: rustup component $component (installed)"
    else
        say "install: rustup component $component"
        rustup component add "$component"
    fi
done

# --- wasm-bindgen-cli (wasm-bindgen, wasm-bindgen-test-runner) ---------------------------------
# No --locked: one of its locked dependency versions is missing from the registry.
installed_bindgen="$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)"
if [[ "$installed_bindgen" == "$WASM_BINDGEN_VERSION" ]] && command -v wasm-bindgen-test-runner >/dev/null; then
    say "skip: wasm-bindgen-cli $WASM_BINDGEN_VERSION (installed)"
else
    say "install: wasm-bindgen-cli $WASM_BINDGEN_VERSION (found: ${installed_bindgen:-none}; about 5 min)"
    cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force
fi

# --- trunk ------------------------------------------------------------------------------------
# --locked: without it a newer lightningcss/cssparser pair is picked and the build fails.
installed_trunk="$(trunk --version 2>/dev/null | awk '{ print $2 }' || true)"
if [[ "$installed_trunk" == "$TRUNK_VERSION" ]]; then
    say "skip: trunk $TRUNK_VERSION (installed)"
else
    say "install: trunk $TRUNK_VERSION (found: ${installed_trunk:-none}; about 7 min)"
    cargo install trunk --version "$TRUNK_VERSION" --locked --force
fi

# --- apt: headless browser, its WebDriver, and Node.js for binaryen ----------------------------
missing=()
packages=()
[[ -x /usr/bin/chromium ]] || { missing+=("/usr/bin/chromium"); packages+=(chromium); }
[[ -x /usr/bin/chromedriver ]] || { missing+=("/usr/bin/chromedriver"); packages+=(chromium-driver); }
command -v node >/dev/null || { missing+=("node"); packages+=(nodejs); }
command -v npm >/dev/null || { missing+=("npm"); packages+=(npm); }
# libfuzzer-sys compiles libFuzzer's C++ sources (scripts/fuzz.sh).
command -v c++ >/dev/null || { missing+=("c++"); packages+=(g++); }
if [[ ${#missing[@]} -eq 0 ]]; then
    say "skip: apt chromium chromium-driver g++ (present), node $(node --version), npm $(npm --version)"
else
    say "install: apt ${packages[*]} (missing: ${missing[*]})"
    sudo=()
    [[ "$(id -u)" -eq 0 ]] || sudo=(sudo)
    "${sudo[@]}" apt-get update
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y "${packages[@]}"
fi

# --- binaryen (wasm-opt) from the npm registry --------------------------------------------------
# Debian's binaryen 108 rewrites wasm-bindgen's externref table export and the page dies at
# start (Trunk.toml); 132 round-trips the module and takes 12 % off the gzipped wasm.
want_opt="wasm-opt version ${BINARYEN_VERSION%%.*}"
installed_opt="$("$BINARYEN_DIR/node_modules/.bin/wasm-opt" --version 2>/dev/null || true)"
if [[ "$installed_opt" == "$want_opt"* ]]; then
    say "skip: binaryen $BINARYEN_VERSION ($BINARYEN_DIR)"
else
    say "install: binaryen $BINARYEN_VERSION from the npm registry into $BINARYEN_DIR (found: ${installed_opt:-none})"
    mkdir -p "$BINARYEN_DIR"
    npm install --prefix "$BINARYEN_DIR" --no-audit --no-fund --no-save "binaryen@$BINARYEN_VERSION"
fi

# --- axe-core (the end-to-end accessibility audit) from the npm registry ---------------------------
installed_axe="$(node -e "process.stdout.write(require('$AXE_DIR/node_modules/axe-core/package.json').version)" 2>/dev/null || true)"
if [[ "$installed_axe" == "$AXE_VERSION" && -f "$HUMP_AXE_JS" ]]; then
    say "skip: axe-core $AXE_VERSION ($AXE_DIR)"
else
    say "install: axe-core $AXE_VERSION from the npm registry into $AXE_DIR (found: ${installed_axe:-none})"
    mkdir -p "$AXE_DIR"
    npm install --prefix "$AXE_DIR" --no-audit --no-fund --no-save "axe-core@$AXE_VERSION"
fi

say "ready: $(rustc --version), wasm-bindgen $WASM_BINDGEN_VERSION, trunk $TRUNK_VERSION, $(wasm-opt --version)"
