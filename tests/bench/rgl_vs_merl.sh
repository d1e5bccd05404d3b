#!/usr/bin/env bash
# rgl_vs_merl.sh - the default RGL .bsdf bake beside the default MERL bake,
# each a whole `tsbrdf bake` process (fork, exec, bake, write, exit).
#
#   tests/bench/rgl_vs_merl.sh [ROUNDS [TSBRDF [DIR]]]
#
# ROUNDS (default 11) interleaved rounds, each `tsbrdf bake -o F.bsdf` then
# `tsbrdf bake -o F.binary` (default material paper-al, default threads),
# after one untimed round; wall time from `date +%s.%N` around each
# command; the output file is removed before it, outside the timing.
# Prints the medians, min and max, and the ratio. DIR defaults to
# ${TMPDIR:-/tmp}. A measurement: it asserts nothing about speed.
set -euo pipefail
rounds=${1:-11}
bin=${2:-build/tsbrdf}
dir=$(mktemp -d "${3:-${TMPDIR:-/tmp}}/rgl_vs_merl.XXXXXX")
trap 'rm -rf "$dir"' EXIT

run() { # run FILE: prints the seconds of one bake into FILE
    rm -f "$1"
    local t0 t1
    t0=$(date +%s.%N)
    "$bin" bake -o "$1"
    t1=$(date +%s.%N)
    echo "$t1 - $t0" | bc -l
}

run "$dir/x.bsdf" >/dev/null
run "$dir/x.binary" >/dev/null
rgl=() merl=()
for _ in $(seq "$rounds"); do
    rgl+=("$(run "$dir/x.bsdf")")
    merl+=("$(run "$dir/x.binary")")
done
stats() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {
    m = NR % 2 ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2
    printf "%.1f ms (min %.1f, max %.1f)", 1000*m, 1000*v[1], 1000*v[NR] }'; }
med() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {
    print NR % 2 ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2 }'; }
echo "rounds $rounds, $(nproc) cores, load:$(uptime | sed 's/.*load average://')"
printf 'tsbrdf bake -o F.bsdf    %s, %s bytes\n' "$(stats "${rgl[@]}")" \
    "$(stat -c %s "$dir/x.bsdf")"
printf 'tsbrdf bake -o F.binary  %s, %s bytes\n' "$(stats "${merl[@]}")" \
    "$(stat -c %s "$dir/x.binary")"
printf 'ratio .bsdf / .binary: %.2f\n' "$(echo "$(med "${rgl[@]}") / $(med "${merl[@]}")" | bc -l)"
