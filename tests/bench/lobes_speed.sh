#!/usr/bin/env bash
# lobes_speed.sh - how long `tsbrdf lobes` takes for 90 psi slices of
# 256 x 256 RGBA FLOAT, side by side in one run with the evaluation alone
# (no file) and with dd writing the same number of bytes.
#
#   tests/bench/lobes_speed.sh [--rounds R] [--dir DIR] [--bin PATH]
#                              [--engine PATH] [--size N] [--count K]
#
#   --rounds R    timed rounds (default 7), after one untimed warm-up round
#   --dir DIR     where the files are written (default ${TMPDIR:-/tmp})
#   --bin PATH    the tsbrdf program (default build/tsbrdf)
#   --engine PATH the evaluation timer (default build/tests/lobes_engine,
#                 tests/bench/lobes_engine.c)
#   --size N      pixels per side (default 256)
#   --count K     psi slices, psi = 0, 90/K, ... (default 90: 0, 1, ..., 89)
#
# Each round runs, interleaved so that drifts of the machine hit all alike:
#   dd if=/dev/zero of=F bs=1M count=BYTES iflag=count_bytes  (BYTES = the
#                 size of the --compression none file)
#   tsbrdf lobes --psi LIST --size N --compression C --threads T -o F
#                 for C in none, zip, piz and T in 1, 2
#   lobes_engine --threads-list 1,2: in-process times of the evaluation of
#                 the same pixels, by the model's tsb_eval() on each pixel's
#                 directions ("engine") and by the writer's own row
#                 evaluator ("rows"), without any file
# Each command is one whole process timed with time.perf_counter() around
# subprocess.run(); every output file is removed before its command. The
# medians are printed, then the ratios the issue sets:
#   speed-up     lobes none --threads 1 / --threads 2            (>= 1.7)
#   cost         lobes none --threads 2 / (engine on 2 threads + dd) (<= 1.5)
# and the evaluations per second per core. This is a measurement: it
# asserts nothing about speed and no test runs it. It exits nonzero only if
# a command fails or the files of 1 and 2 threads differ.
set -euo pipefail

ROUNDS=7
DIR=${TMPDIR:-/tmp}
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
BIN=$ROOT/build/tsbrdf
ENGINE=$ROOT/build/tests/lobes_engine
SIZE=256
COUNT=90

while [ $# -gt 0 ]; do
    case $1 in
    --rounds) ROUNDS=$2; shift 2 ;;
    --dir) DIR=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    --engine) ENGINE=$2; shift 2 ;;
    --size) SIZE=$2; shift 2 ;;
    --count) COUNT=$2; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 0 ;;
    *) echo "lobes_speed.sh: unknown option '$1'" >&2; exit 2 ;;
    esac
done
for v in "$ROUNDS" "$SIZE" "$COUNT"; do
    case $v in
    ''|*[!0-9]*|0) echo "lobes_speed.sh: --rounds, --size and --count need positive integers" >&2; exit 2 ;;
    esac
done
[ -x "$BIN" ] || { echo "lobes_speed.sh: no program at $BIN (build first)" >&2; exit 2; }
[ -x "$ENGINE" ] || { echo "lobes_speed.sh: no evaluation timer at $ENGINE (build first)" >&2; exit 2; }

. "$HERE/common.sh"
bench_start lobes-speed

bench_machine
echo "rounds:    $ROUNDS timed (+1 warm-up), interleaved; $COUNT slices of $SIZE x $SIZE; files in $TMP"
echo

python3 - "$ROUNDS" "$TMP" "$BIN" "$ENGINE" "$SIZE" "$COUNT" <<'PY' &
import os, signal, statistics, subprocess, sys, time

signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
rounds, tmp, tsbrdf, engine = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
size, count = int(sys.argv[5]), int(sys.argv[6])
# The same psi as lobes_engine: 90 k / count, printed exactly.
psi = ",".join("%.17g" % (90.0 * k / count) for k in range(count))

def lobes(comp, threads):
    out = os.path.join(tmp, "%s_t%d.exr" % (comp, threads))
    return ("%s t%d" % (comp, threads), out,
            [tsbrdf, "lobes", "--psi", psi, "--size", str(size), "--compression", comp,
             "--threads", str(threads), "-o", out])

def run(argv, out=None):
    if out and os.path.exists(out):
        os.unlink(out)
    t = time.perf_counter()
    r = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    dt = time.perf_counter() - t
    if r.returncode != 0:
        sys.stderr.write(r.stderr.decode(errors="replace"))
        sys.exit("lobes_speed.sh: failed (exit %d): %s" % (r.returncode, " ".join(argv[:4]) + " ..."))
    return dt, r.stdout.decode()

# The size of the uncompressed file fixes what dd writes.
name, none_out, argv = lobes("none", 2)
run(argv, none_out)
nbytes = os.path.getsize(none_out)
zeros = os.path.join(tmp, "zeros")
cmds = [("dd", zeros, ["dd", "if=/dev/zero", "of=" + zeros, "bs=1M", "count=%d" % nbytes,
                       "iflag=count_bytes", "status=none"])]
for comp in ("none", "zip", "piz"):
    for t in (1, 2):
        cmds.append(lobes(comp, t))
wall = {c[0]: [] for c in cmds}
inproc = {}  # (kind, threads) -> [seconds]
evals = valid = 0

def cpu_jiffies():
    # Busy jiffies of the whole machine (/proc/stat line "cpu").
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    return sum(v[:8]) - v[3] - (v[4] if len(v) > 4 else 0)

import resource
hz = os.sysconf("SC_CLK_TCK")
busy0 = cpu_jiffies()
ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
t_start = time.perf_counter()

for rnd in range(rounds + 1):
    for name, out, argv in cmds:
        dt, _ = run(argv, out)
        if rnd:
            wall[name].append(dt)
    _, text = run([engine, "--size", str(size), "--count", str(count),
                   "--threads-list", "1,2", "--repeat", "1"])
    for line in text.splitlines():
        kind, threads, secs, ev, va = line.split()
        evals, valid = int(ev), int(va)
        if rnd:
            inproc.setdefault((kind, int(threads)), []).append(float(secs))

run_s = time.perf_counter() - t_start
ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
ours = (ru1.ru_utime + ru1.ru_stime) - (ru0.ru_utime + ru0.ru_stime)
others = max(0.0, (cpu_jiffies() - busy0) / hz - ours)
med = {k: statistics.median(v) for k, v in wall.items()}
mi = {k: statistics.median(v) for k, v in inproc.items()}
ms = lambda s: "%.1f ms" % (s * 1e3)
sizes = {c: os.path.getsize(os.path.join(tmp, "%s_t1.exr" % c)) for c in ("none", "zip", "piz")}

print("== medians over %d rounds: wall time of each command as one whole process" % rounds)
print("%-8s median %9s  min %9s  max %9s   dd ... bs=1M count=%d iflag=count_bytes"
      % ("dd", ms(med["dd"]), ms(min(wall["dd"])), ms(max(wall["dd"])), nbytes))
for name, out, argv in cmds[1:]:
    comp = name.split()[0]
    print("%-8s median %9s  min %9s  max %9s   tsbrdf lobes --psi <%d values> --size %d --compression %s --threads %s  (%d bytes)"
          % (name, ms(med[name]), ms(min(wall[name])), ms(max(wall[name])), count, size, comp,
             name.split("t")[-1], sizes[comp]))
print("run: %.1f s; CPU used by this benchmark's commands %.1f s, by other processes %.1f s"
      " (%.0f%% of the %d cores: above a few %% every figure, the 2-thread ones most, is unreliable)"
      % (run_s, ours, others, 100.0 * others / (run_s * os.cpu_count()), os.cpu_count()))
print()
print("== in-process evaluation of the same %d x %d x %d pixels, no file (lobes_engine)" % (count, size, size))
print("pixels inside the disk (pairs evaluated): %d; with w_o above the horizon: %d" % (evals, valid))
for (kind, t) in sorted(mi):
    print("%-6s %d thread%s  median %9s   %6.1f M evaluations/s per core"
          % (kind, t, " " if t == 1 else "s", ms(mi[(kind, t)]), evals / mi[(kind, t)] / t / 1e6))
print()
print("== whole runs as evaluations per second per core (pairs evaluated / wall / threads)")
for name, out, argv in cmds[1:]:
    t = int(name.split("t")[-1])
    print("%-8s %6.1f M/s per core" % (name, evals / med[name] / t / 1e6))
print()

e2, r2, dd = mi[("engine", 2)], mi[("rows", 2)], med["dd"]
print("== ratios (of medians)")
rows = [
    ("speed-up none: --threads 1 / --threads 2  [req. >= 1.7]", med["none t1"] / med["none t2"], ">=", 1.7),
    ("speed-up zip:  --threads 1 / --threads 2", med["zip t1"] / med["zip t2"], None, None),
    ("speed-up piz:  --threads 1 / --threads 2", med["piz t1"] / med["piz t2"], None, None),
    ("none t2 / (engine 2 threads + dd)  [req. <= 1.5]", med["none t2"] / (e2 + dd), "<=", 1.5),
    ("none t2 / (rows 2 threads + dd)  [stricter: the writer's own evaluator]",
     med["none t2"] / (r2 + dd), "<=", 1.5),
    ("zip t2 / (engine 2 threads + dd)", med["zip t2"] / (e2 + dd), None, None),
    ("piz t2 / (engine 2 threads + dd)", med["piz t2"] / (e2 + dd), None, None),
    ("engine / rows, 2 threads (tsb_eval per pixel vs the writer's pairs)", e2 / r2, None, None),
]
for label, v, op, lim in rows:
    verdict = ""
    if op:
        ok = v >= lim if op == ">=" else v <= lim
        verdict = "%s %g %s" % (op, lim, "holds" if ok else "does NOT hold")
    print("%-74s %6.2f   %s" % (label, v, verdict))
print()
print("== markdown")
print("| command (90 x 256 x 256 RGBA FLOAT unless said) | median | note |")
print("|---|---:|---|")
print("| `dd ... count=%d iflag=count_bytes` (the none file's bytes) | %s | |" % (nbytes, ms(dd)))
for name, out, argv in cmds[1:]:
    comp, t = name.split()
    print("| `tsbrdf lobes --compression %s --threads %s` | %s | %d bytes |" % (comp, t[1:], ms(med[name]), sizes[comp]))
for (kind, t) in sorted(mi):
    print("| evaluation only, %s, %d thread%s | %s | %.1f M evals/s per core |"
          % ("tsb_eval()" if kind == "engine" else "writer's rows", t, "" if t == 1 else "s",
             ms(mi[(kind, t)]), evals / mi[(kind, t)] / t / 1e6))
PY
DRIVER=$!
wait "$DRIVER"
DRIVER=

echo "load avg at end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "== determinism: --threads 1 vs --threads 2"
for c in none zip piz; do
    cmp -s "$TMP/${c}_t1.exr" "$TMP/${c}_t2.exr" && echo "$c: identical bytes" || { echo "$c: files differ"; exit 1; }
done
