#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ in build-fuzz/ (clang 14, ASan + UBSan) and runs
# each for SECONDS on a scratch copy of its seed corpus (docs/fuzzing.md).
#
#   scripts/fuzz.sh [-j JOBS] [SECONDS] [TARGET...]
#
#   SECONDS  time per target (default 60)
#   TARGET   names without the fuzz_ prefix (default: all); scripts/fuzz.sh --list
#   -j JOBS  targets run at once (default 1)
#
# Prints one line per target (executions, executions per second, seconds, crashes, and
# slow inputs: over 10 s each, kept but not failures) and exits 1 if any target found a
# crash, leak, timeout (FUZZ_TIMEOUT), out-of-memory or UB report; the
# inputs that did are in $FUZZ_OUT/crashes/<target>/ (reproduce one with
# build-fuzz/fuzz/fuzz_<target> FILE). Exit 2 for a usage or build error.
#
# Environment: FUZZ_BUILD_DIR (default build-fuzz), FUZZ_OUT (default out/fuzz: corpora,
# crashes, logs), FUZZ_RSS_MB (default 2048), FUZZ_TIMEOUT (seconds per input, default
# 20), FUZZ_NICE (niceness of the runs, default 0), FUZZ_SEED (libFuzzer's -seed: a
# positive number repeats the same mutations, as CI does; default 0, a new seed per run),
# LOOM_WERROR (ON: warnings are errors in
# the first configure of the fuzz build, as CI sets it).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

targets_all=(wif scene_xml scene_build patch thread sim2d sim3d sim2d_part capture circles obj ply
             curve hair exr png_jpeg pfm serve_settings)
build_dir="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
out="${FUZZ_OUT:-$root/out/fuzz}"
rss_mb="${FUZZ_RSS_MB:-2048}"
per_input="${FUZZ_TIMEOUT:-20}"
niceness="${FUZZ_NICE:-0}"
seed="${FUZZ_SEED:-0}"
[[ "$seed" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: FUZZ_SEED must be a number" >&2; exit 2; }

# usage [STATUS]: the header comment, on stdout for --help, else on stderr.
usage() {
    local text
    text="$(sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//')"
    if [[ "${1:-2}" == 0 ]]; then echo "$text"; else echo "$text" >&2; fi
    exit "${1:-2}"
}

# The dictionary of a target (text formats only).
dict_of() {
    case "$1" in
        wif) echo wif ;;
        scene_xml | scene_build) echo scene_xml ;;
        patch | thread | sim2d | sim3d | sim2d_part | capture | serve_settings) echo json ;;
        obj) echo obj ;;
        ply) echo ply ;;
    esac
}

# --- Arguments -------------------------------------------------------------------------
jobs=1
seconds=60
seconds_given=0
targets=()
while (($#)); do
    case "$1" in
        -h | --help) usage 0 ;;
        --list) printf '%s\n' "${targets_all[@]}"; exit 0 ;;
        -j) [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ ]] || usage; jobs="$2"; shift ;;
        -j*) [[ "${1#-j}" =~ ^[1-9][0-9]*$ ]] || usage; jobs="${1#-j}" ;;
        -*) echo "fuzz.sh: unknown option '$1'" >&2; usage ;;
        *)
            if [[ "$1" =~ ^[0-9]+$ ]] && ((${#targets[@]} == 0 && !seconds_given)); then
                ((10#$1 > 0)) || { echo "fuzz.sh: SECONDS must be positive" >&2; exit 2; }
                seconds=$((10#$1))
                seconds_given=1
            elif [[ " ${targets_all[*]} " == *" ${1#fuzz_} "* ]]; then
                targets+=("${1#fuzz_}")
            else
                echo "fuzz.sh: no target '$1' (scripts/fuzz.sh --list)" >&2
                exit 2
            fi
            ;;
    esac
    shift
done
((${#targets[@]})) || targets=("${targets_all[@]}")

# --- Build -----------------------------------------------------------------------------
command -v clang++-14 >/dev/null || {
    echo "fuzz.sh: clang++-14 is missing; run scripts/setup.sh --deps" >&2
    exit 2
}
if ! grep -qs '^LOOM_BUILD_FUZZ:BOOL=ON' "$build_dir/CMakeCache.txt"; then
    cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" \
        -DLOOM_BUILD_FUZZ=ON -DLOOM_BUILD_TESTS=OFF -DLOOM_BUILD_BENCH=OFF \
        -DLOOM_WERROR="${LOOM_WERROR:-OFF}" >/dev/null \
        || exit 2
fi
cmake --build "$build_dir" --target fuzzers --parallel "$(nproc)" || exit 2

# --- Runs ------------------------------------------------------------------------------
mkdir -p "$out/corpus" "$out/crashes" "$out/logs" "$out/results"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# findings DIR [slow]: how many inputs libFuzzer left in DIR that failed (crash-, leak-,
# timeout-, oom-), or with "slow" those it only reports as slow (slow-unit-: over 10 s,
# under the -timeout that makes one a finding).
findings() {
    if [[ "${2:-}" == slow ]]; then
        find "$1" -type f -name 'slow-unit-*' | wc -l
    else
        find "$1" -type f ! -name 'slow-unit-*' | wc -l
    fi
}

# run_one TARGET: fuzzes it for $seconds, leaves "execs exec/s seconds crashes slow rc"
# in $out/results/TARGET.
run_one() {
    local t="$1" corpus="$out/corpus/$1" crashes="$out/crashes/$1" log="$out/logs/$1.log"
    mkdir -p "$corpus" "$crashes"
    cp -n "$root/fuzz/corpus/$t"/* "$corpus/" 2>/dev/null || true
    local args=(-max_total_time="$seconds" -rss_limit_mb="$rss_mb" -timeout="$per_input"
                -seed="$seed" -print_final_stats=1 -artifact_prefix="$crashes/")
    local dict
    dict="$(dict_of "$t")"
    [[ -n "$dict" ]] && args+=(-dict="$root/fuzz/dict/$dict.dict")
    local before after slow_before slow_after start rc=0
    before=$(findings "$crashes")
    slow_before=$(findings "$crashes" slow)
    start=$(date +%s)
    timeout --signal=INT $((seconds + 4 * per_input + 120)) \
        nice -n "$niceness" "$build_dir/fuzz/fuzz_$t" "${args[@]}" "$corpus" \
        >"$log" 2>&1 || rc=$?
    after=$(findings "$crashes")
    slow_after=$(findings "$crashes" slow)
    local execs rate
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
    echo "${execs:-?} ${rate:-?} $(($(date +%s) - start)) $((after - before))" \
        "$((slow_after - slow_before)) $rc" >"$out/results/$t"
}

running=0
for t in "${targets[@]}"; do
    rm -f "$out/results/$t"
    run_one "$t" &
    running=$((running + 1))
    if ((running >= jobs)); then
        wait -n || true
        running=$((running - 1))
    fi
done
wait || true

# --- Report ----------------------------------------------------------------------------
printf '%-12s %12s %9s %8s %8s %5s\n' target executions exec/s seconds crashes slow
failed=0
for t in "${targets[@]}"; do
    read -r execs rate secs found slow rc <"$out/results/$t"
    status=""
    if ((rc != 0 || found > 0)); then
        failed=1
        status="  FAIL (exit $rc; $out/logs/$t.log)"
    fi
    printf '%-12s %12s %9s %8s %8s %5s%s\n' "$t" "$execs" "$rate" "$secs" "$found" "$slow" \
        "$status"
done
if ((failed)); then
    echo "fuzz.sh: findings; inputs in $out/crashes/<target>/, reproduce with" \
        "$build_dir/fuzz/fuzz_<target> FILE" >&2
    exit 1
fi
