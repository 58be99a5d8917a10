"""Shared pieces of scripts/bench_peer and scripts/bench_simd: the machine's description, the
vdbake bake whose evaluate time both report, and medians. Not a command of its own."""

import os
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RECIPES = ROOT / "recipes" / "bench"

# vdbake's SIMD target names (VDBAKE_SIMD) and the /proc/cpuinfo flags each needs.
SIMD_FLAGS = {
    "SSE4": {"sse4_1", "sse4_2"},
    "AVX2": {"avx2", "fma", "bmi2"},
    "AVX3": {"avx512f", "avx512vl", "avx512dq", "avx512bw"},
}

EVALUATE_LINE = re.compile(r"time: ([0-9.]+) s bounding, ([0-9.]+) s evaluating leaves, ([0-9.]+) s assembling "
                           r"trees \(SIMD (\w+)\)")


def die(script, msg):
    print("%s: error: %s" % (script, msg), file=sys.stderr)
    sys.exit(2)


def cpu_model():
    """The CPU's name as lscpu prints it (/proc/cpuinfo's model name)."""
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name:"):
                return line.split(":", 1)[1].strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    return "unknown CPU"


def cpu_flags():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("flags"):
                return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return set()


def simd_levels():
    """vdbake's SIMD targets this CPU runs, narrowest first."""
    flags = cpu_flags()
    return [name for name, need in SIMD_FLAGS.items() if need <= flags]


def load_average():
    return os.getloadavg()[0]


def median(values):
    return statistics.median(values) if values else float("nan")


def describe_load(loads):
    return "%.1f-%.1f (median %.1f)" % (min(loads), max(loads), median(loads)) if loads else "n/a"


def vdbake_evaluate(vdbake, recipe, threads, simd, sets=()):
    """Bakes `recipe` once (no previews, no fsync, into a temporary directory) under
    VDBAKE_SIMD=simd and returns the seconds its summary reports for evaluating leaves: the
    compute, without bounding, tree assembly or the write."""
    env = dict(os.environ, VDBAKE_SIMD=simd)
    with tempfile.TemporaryDirectory(prefix="vdbake_bench_") as out:
        cmd = [str(vdbake), "bake", str(recipe), "--threads", str(threads), "--no-previews", "--no-fsync",
               "--force", "--out", out] + ["--set=" + s for s in sets]
        p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        raise RuntimeError("%s failed (exit %d): %s" % (" ".join(cmd), p.returncode, p.stderr.strip()[-400:]))
    m = EVALUATE_LINE.search(p.stdout)
    if not m:
        raise RuntimeError("no 'time: ... evaluating leaves' line in the output of " + " ".join(cmd))
    if m.group(4) != simd:
        raise RuntimeError("VDBAKE_SIMD=%s but the bake ran %s" % (simd, m.group(4)))
    return float(m.group(2))
