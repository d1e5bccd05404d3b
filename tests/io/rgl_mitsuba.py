#!/usr/bin/env python3
"""rgl_mitsuba.py [--sizes] RGL_BAKE BUILD_DIR - RGL .bsdf files in Mitsuba 3.

For every preset and a sharp (c = 0.5) and a broad (c = 0.02) material
(`rgl_bake list`), bakes a .bsdf file at the default resolution, loads it
with Mitsuba's `measured` plugin and checks
  1. accuracy (variant scalar_rgb): bsdf.eval against the analytic f cos of
     rgl_bake eval at 10^5 random pairs with both directions more than 1
     degree above the horizon: median relative difference <= 1e-3, 99th
     percentile <= 2e-2 (channels pooled);
  2. sampling (variant llvm_ad_rgb, which needs libLLVM 19): mitsuba.chi2's
     ChiSquareTest of sample() against pdf() at psi = 10, 45 and 75 deg.
Mitsuba's conventions: eval(ctx, si, wo) returns f cos(theta) of wo, the
light side; si.wi is the viewer. rgl_bake eval takes (light, viewer).

With --sizes it checks nothing: it prints, as a Markdown table, the accuracy
of part 1 (the same pairs, median, p99 and max) against file size and bake
time for a few resolutions T x N and materials (docs/performance.md).

Mitsuba comes from PyPI into BUILD_DIR/venv (created once, then reused).
Exit status: 0 all passed, 1 a check failed, 77 (ctest's SKIP) when mitsuba
cannot be installed or imported, or when part 2 cannot run (no libLLVM 19)
after part 1 passed: a check that did not run never passes.
"""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from pyenv import ensure_venv, find_llvm19  # noqa: E402

SKIP = 77
N_PAIRS = 100000
PSI = (10.0, 45.0, 75.0)


def log(*a):
    print(*a, flush=True)


def materials(bake):
    return subprocess.check_output([bake, "list"], text=True).split()


def bake_all(bake, work):
    files = {}
    for m in materials(bake):
        path = os.path.join(work, m + ".bsdf")
        subprocess.check_call([bake, "bake", m, path])
        files[m] = path
    return files


def random_pairs(rng, n):
    """Unit vectors (viewer wi, light wo), each uniform over the solid angle
    of the hemisphere with more than 1 degree above the horizon."""
    import numpy as np
    zmin = np.sin(np.radians(1.0))

    def dirs():
        z = rng.uniform(zmin, 1.0, n)
        ph = rng.uniform(-np.pi, np.pi, n)
        r = np.sqrt(1.0 - z * z)
        return np.stack([r * np.cos(ph), r * np.sin(ph), z], axis=1)
    return dirs(), dirs()


def analytic(bake, m, wi, wo):
    import numpy as np
    pairs = np.ascontiguousarray(np.concatenate([wo, wi], axis=1), dtype="<f8")
    out = subprocess.run([bake, "eval", m], input=pairs.tobytes(),
                         stdout=subprocess.PIPE, check=True).stdout
    return np.frombuffer(out, dtype="<f8").reshape(-1, 3)


def eval_errors(bake, m, path, rng):
    """Mitsuba's bsdf.eval of the file at path against the analytic f cos
    (rgl_bake eval m) at N_PAIRS random pairs: (relative differences where
    the reference is > 1e-12 of its max, channels pooled; the worst pair and
    channel; whether every value is finite)."""
    import numpy as np
    import mitsuba as mi
    bsdf = mi.load_dict({"type": "measured", "filename": path})
    ctx = mi.BSDFContext()
    si = mi.SurfaceInteraction3f()
    wi, wo = random_pairs(rng, N_PAIRS)
    got = np.empty((N_PAIRS, 3))
    for k in range(N_PAIRS):
        si.wi = mi.Vector3f(wi[k])
        got[k] = np.array(bsdf.eval(ctx, si, mi.Vector3f(wo[k])))
    ref = analytic(bake, m, wi, wo)
    scale = np.max(ref)
    keep = ref > 1e-12 * scale
    rel = np.abs(got[keep] - ref[keep]) / ref[keep]
    # a transposed or mirrored table shows here: the worst pair
    worst = np.unravel_index(np.argmax(np.where(keep, np.abs(got - ref) /
                                                np.maximum(ref, 1e-300), 0)), ref.shape)
    return rel, worst, bool(np.all(np.isfinite(got)))


def check_eval(bake, files):
    import numpy as np
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    rng = np.random.default_rng(20260110)
    ok = True
    for m, path in files.items():
        t0 = time.time()
        rel, worst, finite = eval_errors(bake, m, path, rng)
        med, p99 = np.median(rel), np.percentile(rel, 99)
        good = med <= 1e-3 and p99 <= 2e-2 and finite
        ok &= good
        log("%-10s eval: median rel %.2e  p99 %.2e  max %.2e (pair %d ch %d)  "
            "%d values  %.1f s  %s" % (m, med, p99, rel.max(), worst[0], worst[1],
                                       rel.size, time.time() - t0,
                                       "ok" if good else "FAIL"))
    return ok


# --sizes: accuracy against file size and bake time (docs/performance.md).
SIZES = ((32, 96), (32, 128), (64, 128), (64, 160), (64, 192), (96, 192))
SIZE_MATERIALS = ("paper-al", "sharp", "broad")


def sizes(bake, work, reps=5):
    """For each theta_i count T x grid N of SIZES and each material of
    SIZE_MATERIALS: the median wall time of `rgl_bake bake m path T N 0`
    (the whole process, reps runs), the file's bytes, and eval_errors
    with the same seed for every file. Prints a Markdown table."""
    import numpy as np
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    log("| material | T x N | bytes | bake (s) | median rel err | p99 rel err | max |")
    log("|---|---|---:|---:|---:|---:|---:|")
    for m in SIZE_MATERIALS:
        for t, n in SIZES:
            path = os.path.join(work, "%s-%dx%d.bsdf" % (m, t, n))
            times = []
            for _ in range(reps):
                t0 = time.perf_counter()
                subprocess.check_call([bake, "bake", m, path, str(t), str(n), "0"])
                times.append(time.perf_counter() - t0)
            rel, _, finite = eval_errors(bake, m, path,
                                         np.random.default_rng(20260110))
            log("| %s | %d x %d | %s | %.3f | %.2e | %.2e | %.2e%s |" %
                (m, t, n, format(os.path.getsize(path), ","), float(np.median(times)),
                 np.median(rel), np.percentile(rel, 99), rel.max(),
                 "" if finite else " (non-finite values)"))
            os.remove(path)
    return True


def chi2_child(files):
    """Runs in its own process: an LLVM that cannot compile aborts it."""
    import mitsuba as mi
    mi.set_variant("llvm_ad_rgb")
    from mitsuba.chi2 import BSDFAdapter, ChiSquareTest, SphericalDomain
    import numpy as np
    ok = True
    for m, path in files.items():
        for psi in PSI:
            t0 = time.time()
            s = np.radians(psi)
            sample, pdf = BSDFAdapter("measured", {"type": "measured", "filename": path},
                                      wi=mi.Vector3f(float(np.sin(s)), 0.0, float(np.cos(s))))
            test = ChiSquareTest(domain=SphericalDomain(), sample_func=sample,
                                 pdf_func=pdf, sample_dim=3, ires=16)
            good = bool(test.run())
            ok &= good
            log("%-10s chi2 psi %4.1f: p = %.3g  %.1f s  %s" %
                (m, psi, test.p_value, time.time() - t0, "ok" if good else "FAIL"))
            if not good:
                log(test.messages)
    return ok


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "--chi2":
        files = dict(a.split("=", 1) for a in sys.argv[2:])
        return 0 if chi2_child(files) else 1
    args = sys.argv[1:]
    mode = args.pop(0) if args and args[0] == "--sizes" else None
    if len(args) != 2:
        log("usage: rgl_mitsuba.py [--sizes] RGL_BAKE BUILD_DIR")
        return 2
    bake, build = os.path.abspath(args[0]), os.path.abspath(args[1])
    py = ensure_venv(build, ["mitsuba", "drjit", "numpy"],
                     lambda m: log("SKIPPED: " + m))
    if py is None:
        return SKIP
    if os.path.realpath(sys.prefix) != os.path.realpath(os.path.join(build, "venv")):
        return subprocess.call([py, os.path.abspath(__file__)] +
                               ([mode] if mode else []) + [bake, build])

    work = os.path.join(build, "rgl_mitsuba")
    os.makedirs(work, exist_ok=True)
    if mode == "--sizes":
        return 0 if sizes(bake, work) else 1
    t0 = time.time()
    files = bake_all(bake, work)
    log("baked %d files in %.1f s" % (len(files), time.time() - t0))
    ok = check_eval(bake, files)

    llvm = find_llvm19()
    if llvm is None:
        log("chi2 not run: llvm_ad_rgb needs libLLVM 19 (apt-get install libllvm19)")
        chi2 = None
    else:
        env = dict(os.environ, DRJIT_LIBLLVM_PATH=llvm)
        rc = subprocess.call([sys.executable, os.path.abspath(__file__), "--chi2"] +
                             ["%s=%s" % kv for kv in files.items()], env=env)
        chi2 = rc == 0
        if rc not in (0, 1):
            log("chi2 process died (status %d)" % rc)
    log("total %.1f s" % (time.time() - t0))
    if not ok or chi2 is False:
        return 1
    if chi2 is None:
        log("SKIPPED: the eval checks passed, the chi2 checks could not run")
        return SKIP
    return 0


if __name__ == "__main__":
    sys.exit(main())
