#!/bin/sh
# tests/fuzz/run.sh DIR SECONDS [TARGET...] - builds the libFuzzer targets
# with clang into DIR (a build directory of their own) and runs each for
# SECONDS on a copy of its seed corpus (tests/fuzz/corpus/NAME), then prints
# its statistics: executions, executions per second, coverage, peak memory.
# Fails if any target found a crash, a leak, a timeout (an input taking
# over 10 s) or an input needing over 2 GiB; the input that did it is kept
# in DIR/fuzz-work/TARGET/ (see tests/fuzz/README.md for what to do next).
# TARGET is merl_read, info or numbers; all three by default.
set -eu

usage() { echo "usage: tests/fuzz/run.sh DIR SECONDS [merl_read|info|numbers ...]" >&2; exit 2; }
[ $# -ge 2 ] || usage
dir=$1 seconds=$2
shift 2
case "$seconds" in ''|*[!0-9]*) usage ;; esac
[ $# -gt 0 ] || set -- merl_read info numbers
for t in "$@"; do
    case "$t" in merl_read|info|numbers) ;; *) usage ;; esac
done

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
say() { printf 'fuzz: %s\n' "$*" >&2; }

# clang and its runtime libraries (libFuzzer is in libclang-rt-14-dev).
"$root/setup.sh" deps clang libclang-rt-14-dev

cmake -S "$root" -B "$dir" -DCMAKE_C_COMPILER=clang -DTSB_FUZZ=ON \
    -DTSB_OPENMP=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
for t in "$@"; do
    cmake --build "$dir" --parallel 2 --target "fuzz_$t" >/dev/null
done

failed=""
for t in "$@"; do
    case "$t" in merl_read) seeds=merl ;; *) seeds=$t ;; esac
    work="$dir/fuzz-work/$t"
    rm -rf "$work"
    mkdir -p "$work/corpus" "$work/found" "$work/tmp"
    cp "$here/corpus/$seeds/"* "$work/corpus/"
    say "$t: ${seconds} s on $(ls "$work/corpus" | wc -l) seeds"
    status=0
    # The targets' own temporary files go to $work/tmp (TMPDIR).
    TMPDIR="$work/tmp" \
    ASAN_OPTIONS="halt_on_error=1:detect_leaks=1" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
        "$dir/tests/fuzz/fuzz_$t" -max_total_time="$seconds" \
        -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
        -artifact_prefix="$work/found/" "$work/corpus" \
        >"$work/log" 2>&1 || status=$?
    grep -E '^#[0-9]+[[:space:]]+DONE' "$work/log" | tail -1 || true
    grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' \
        "$work/log" | tr '\n' ' '
    echo
    if [ "$status" -ne 0 ] || [ -n "$(ls "$work/found")" ]; then
        say "$t: FAILED (status $status); the log's end, then what it found:"
        tail -40 "$work/log" >&2
        ls -l "$work/found" >&2
        failed="$failed $t"
    fi
done
if [ -n "$failed" ]; then
    say "found something in:$failed"
    exit 1
fi
say "no crash, leak or timeout in: $*"
