"""pyenv.py - what the Python scripts of the tests share: the virtual
environment under the build tree with packages from PyPI, and Debian's
libLLVM 19 for Dr.Jit's LLVM backend. Imported by tests/io/rgl_mitsuba.py
and tests/bench/drjit_batch.py (which put this folder on sys.path)."""
import glob
import os
import subprocess
import sys


def ensure_venv(build, packages, log):
    """The python of BUILD/venv with `packages` (PyPI names, which are also
    the names they import by) installed, creating the environment or
    adding to it once; None (with a line through `log` saying why) when
    that fails."""
    venv = os.path.join(build, "venv")
    py = os.path.join(venv, "bin", "python")
    probe = [py, "-c", "import " + ", ".join(packages)]
    if os.path.exists(py) and subprocess.call(probe, stderr=subprocess.DEVNULL) == 0:
        return py
    log("creating %s and installing %s from PyPI" % (venv, " ".join(packages)))
    try:
        subprocess.check_call([sys.executable, "-m", "venv", venv])
        subprocess.check_call([py, "-m", "pip", "install", "-q"] + list(packages),
                              timeout=900)
    except (subprocess.CalledProcessError, subprocess.TimeoutExpired, OSError) as e:
        log("cannot install %s into %s: %s" % (" ".join(packages), venv, e))
        return None
    if subprocess.call(probe) != 0:
        log("%s installed but cannot be imported" % " ".join(packages))
        return None
    return py


def find_llvm19():
    """The path of Debian's (or another usual place's) libLLVM 19, or None."""
    pats = ["/usr/lib/x86_64-linux-gnu/libLLVM.so.19*", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so*",
            "/usr/lib/llvm-19/lib/libLLVM*.so*", "/usr/lib64/libLLVM*19*.so*",
            "/usr/local/lib/libLLVM*19*.so*"]
    for p in pats:
        hits = sorted(glob.glob(p))
        if hits:
            return hits[0]
    return None
