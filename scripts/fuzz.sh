#!/usr/bin/env bash
# Coverage-guided fuzzing of the core's parsers on the stable toolchain (libFuzzer through
# libfuzzer-sys; sanitizer-coverage instrumentation by rustc flags, no ASan: that needs nightly).
#
#   bash scripts/fuzz.sh --runs 1000000 [TARGET...]   long runs (niced; every target if none named)
#   bash scripts/fuzz.sh --smoke                      the CI run: short and deterministic
#   bash scripts/fuzz.sh --list                       the targets
#
# Each target (fuzz/fuzz_targets/TARGET.rs) calls hump::fuzzing::TARGET. A run reads
# fuzz/corpus/TARGET (the committed seeds) and fuzz/regressions/TARGET (every crash found so
# far, also replayed by `cargo test`, tests/fuzz_regressions.rs). Long runs keep what they find
# in target/fuzz/corpus/TARGET (not committed) and write crashes to
# target/fuzz/artifacts/TARGET/; copy a crash into fuzz/regressions/TARGET/ when it is fixed.
# The smoke run starts from an empty scratch directory with -seed=1 and a fixed -runs, so the
# same commit runs the same inputs on any machine. Every run uses fuzz/hump.dict (JSON tokens,
# the formats' keys, edge numbers). Figures go to target/fuzz/stats.tsv.
#
# Options: --runs N (default 1000000), --seed S (long runs; default 1), --max-len BYTES
# (default 4096), --jobs N (targets run side by side in long runs; default 1).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

SMOKE_RUNS=20000
runs=1000000
seed=1
max_len=4096
jobs=1
smoke=false
targets=()
all_targets=(gauge_text profile_json vehicle_json design_link saved_run optimizer_settings parse_then_evaluate measured_record)

while [[ $# -gt 0 ]]; do
    case "$1" in
        --smoke) smoke=true ;;
        --runs) runs="$2"; shift ;;
        --seed) seed="$2"; shift ;;
        --max-len) max_len="$2"; shift ;;
        --jobs) jobs="$2"; shift ;;
        --list) printf '%s\n' "${all_targets[@]}"; exit 0 ;;
        -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
        -*) printf 'fuzz: unknown option %s\n' "$1" >&2; exit 2 ;;
        *) targets+=("$1") ;;
    esac
    shift
done
[[ ${#targets[@]} -gt 0 ]] || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
    [[ -f "fuzz/fuzz_targets/$t.rs" ]] || { printf 'fuzz: no target %s (--list)\n' "$t" >&2; exit 2; }
done

say() { printf 'fuzz: %s\n' "$*"; }

host="$(rustc -vV | sed -n 's/^host: //p')"
target_dir="$PWD/target/fuzz"
# Instrumentation of the fuzzed code only: --target keeps these flags off build scripts and
# proc macros (which cannot link against libFuzzer's coverage callbacks).
export CARGO_TARGET_DIR="$target_dir"
export RUSTFLAGS="-Cpasses=sancov-module \
-Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
-Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares \
--cfg fuzzing -Cdebug-assertions -Coverflow-checks"

nice_cmd=()
$smoke || nice_cmd=(nice -n 19)

say "building ${targets[*]} ($host, release with sanitizer coverage)"
build_args=()
for t in "${targets[@]}"; do build_args+=(--bin "$t"); done
"${nice_cmd[@]}" cargo build --locked --release --manifest-path fuzz/Cargo.toml --target "$host" "${build_args[@]}"

stats="$target_dir/stats.tsv"
[[ -f "$stats" ]] || printf 'date\ttarget\tmode\truns\texecs\texec_per_s\tseconds\tstatus\n' >"$stats"

run_target() {
    local t="$1" bin="$target_dir/$host/release/$1"
    local work log n status=0 started elapsed
    mkdir -p "fuzz/corpus/$t" "fuzz/regressions/$t" "$target_dir/artifacts/$t" "$target_dir/logs"
    log="$target_dir/logs/$t.log"
    if $smoke; then
        work="$(mktemp -d)"
        n="$SMOKE_RUNS"
        s=1
    else
        work="$target_dir/corpus/$t"
        mkdir -p "$work"
        n="$runs"
        s="$seed"
    fi
    started="$(date +%s.%N)"
    "${nice_cmd[@]}" "$bin" -runs="$n" -seed="$s" -max_len="$max_len" -timeout=20 -rss_limit_mb=2048 \
        -print_final_stats=1 -dict=fuzz/hump.dict -artifact_prefix="$target_dir/artifacts/$t/" \
        "$work" "fuzz/corpus/$t" "fuzz/regressions/$t" >"$log" 2>&1 || status=$?
    elapsed="$(awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')"
    $smoke && rm -rf "$work"
    local execs rate
    execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)"
    # libFuzzer's own average is whole executions per whole second since its start (0 for a
    # run under a second); this is the run's, over the wall time the script measured.
    rate="$(awk -v n="${execs:-0}" -v t="$elapsed" 'BEGIN { if (t > 0) printf "%.0f", n / t; else print "?" }')"
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$t" "$($smoke && echo smoke || echo long)" \
        "$n" "${execs:-?}" "${rate:-?}" "$elapsed" "$status" >>"$stats"
    if [[ "$status" -ne 0 ]] && grep -q 'libFuzzer: run interrupted' "$log"; then
        say "$t: interrupted after ${execs:-?} executions (${rate:-?} exec/s); no crash"
        return 1
    fi
    if [[ "$status" -ne 0 ]]; then
        say "$t: FAILED (exit $status) after ${execs:-?} executions; the log is $log:"
        grep -E -A25 'panicked|ERROR: libFuzzer|SUMMARY|Test unit written' "$log" | head -n 60 >&2 || tail -n 40 "$log" >&2
        return 1
    fi
    say "$t: ok, ${execs:-?} executions, ${rate:-?} exec/s, ${elapsed} s"
}

failed=()
if $smoke || [[ "$jobs" -le 1 ]]; then
    for t in "${targets[@]}"; do
        run_target "$t" || failed+=("$t")
    done
else
    declare -A pids=()
    for t in "${targets[@]}"; do
        while [[ $(jobs -rp | wc -l) -ge "$jobs" ]]; do wait -n || true; done
        run_target "$t" &
        pids[$t]=$!
    done
    for t in "${!pids[@]}"; do wait "${pids[$t]}" || failed+=("$t"); done
fi

if [[ ${#failed[@]} -gt 0 ]]; then
    say "failed or interrupted: ${failed[*]} (crash inputs, if any, in $target_dir/artifacts/)"
    exit 1
fi
say "all ${#targets[@]} targets passed ($($smoke && echo "smoke, $SMOKE_RUNS runs each, seed 1" || echo "$runs runs each"))"
