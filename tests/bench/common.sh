# common.sh - what the side-by-side timing scripts share (sourced, not run):
# a private temporary directory removed on exit (with the timing driver
# stopped first), and the description of the machine a run was made on.
# Needs DIR, BIN and ROOT set; sets TMP and DRIVER.

bench_start() {  # bench_start NAME: make $TMP under $DIR, clean up on exit
    TMP=$(mktemp -d "$DIR/tsb-$1.XXXXXX")
    DRIVER=
    trap bench_cleanup EXIT
    trap 'exit 130' INT
    trap 'exit 143' TERM
}

bench_cleanup() {
    # Stop the timing driver (it kills the command it is running), then
    # remove every file this run made.
    if [ -n "$DRIVER" ]; then kill "$DRIVER" 2>/dev/null || true; wait "$DRIVER" 2>/dev/null || true; fi
    rm -rf "$TMP"
}

bench_machine() {  # the "== machine" block, common part
    echo "== machine"
    echo "date:      $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "cpu:       $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')"
    echo "nproc:     $(nproc)"
    echo "memory:    $(free -g | awk '/^Mem:/ {print $2 " GiB total, " $7 " GiB available"}')"
    echo "kernel:    $(uname -sr)"
    echo "disk:      $(df -T "$TMP" | awk 'NR==2 {print $2 " on " $1 " (" $7 ")"}')"
    echo "tsbrdf:    $("$BIN" --version 2>/dev/null | head -1 || echo '?') ($(grep -m1 '^CMAKE_BUILD_TYPE' "$ROOT/build/CMakeCache.txt" 2>/dev/null | sed 's/.*=//' || echo '?') build, $(grep -m1 '^CMAKE_C_COMPILER:' "$ROOT/build/CMakeCache.txt" 2>/dev/null | sed 's/.*=//' || echo '?'))"
    echo "load avg:  $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) at start"
    echo "OMP_NUM_THREADS: ${OMP_NUM_THREADS:-(unset)}"
}
