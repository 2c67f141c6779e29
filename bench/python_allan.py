#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Speed of the Python module against AllanTools' algorithm in NumPy, in one process.

rimu.allan (OADEV, octave taus, with its confidence intervals and per-tau noise
identification) against bench/allantools_numpy.py's oadev (deviations only) on the same
synthetic channel (bias + white noise + random walk at 125 Hz, 1.8 M samples by default: a
4-hour run), median (and best) of --runs; the same tau set (checked) and the two agree to
1e-9 (checked). rimu.allan runs with its default threads (None: two on a machine with two
cores or more) and with threads=1; --threads N replaces the default. With --recording FILE
it also times rimu.read of that recording (frames per second into arrays).

  PYTHONPATH=build/release/python /usr/bin/python3 bench/python_allan.py
  PYTHONPATH=build/release/python /usr/bin/python3 bench/python_allan.py --recording 1h.rimu

Needs the module (build target rimu_python) and python3-numpy.
"""
import argparse
import importlib.util
import pathlib
import sys
import time

import numpy as np

import rimu


def numpy_reference():
    path = pathlib.Path(__file__).resolve().parent / "allantools_numpy.py"
    spec = importlib.util.spec_from_file_location("allantools_numpy", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def best(fn, runs):
    """(median, all times, last result) of `runs` timed calls."""
    times, out = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), times, out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=1_800_000, help="samples (default 1.8 M)")
    ap.add_argument("--runs", type=int, default=5, help="timed runs of each (default 5)")
    ap.add_argument("--threads", type=int, default=None,
                    help="rimu.allan threads (default: the module's, None)")
    ap.add_argument("--recording", help="also time rimu.read of this recording")
    a = ap.parse_args()
    ref = numpy_reference()
    tau0 = 1.0 / 125
    rng = np.random.default_rng(1)
    y = 0.01 + 1.6e-3 * rng.standard_normal(a.samples) + np.cumsum(1e-7 * rng.standard_normal(a.samples))
    ms = ref.octave_factors(a.samples)

    t_np, runs_np, devs_np = best(lambda: ref.oadev(y, tau0, ms), a.runs)
    t_r, runs_r, r = best(lambda: rimu.allan(y, 125.0, threads=a.threads), a.runs)
    t_1, runs_1, r1 = best(lambda: rimu.allan(y, 125.0, threads=1), a.runs)
    if not all(np.array_equal(r[k], r1[k]) for k in ("dev", "lo", "hi", "edf", "alpha")):
        print("threads=%r and threads=1 differ" % a.threads)
        return 1
    if list(r["m"]) != ms:
        print("tau sets differ:", list(r["m"]), ms)
        return 1
    worst = float(np.max(np.abs(r["dev"] / np.array(devs_np) - 1)))
    print("numpy %s, rimu %s, %d samples, %d taus (m = 1 .. %d), max relative difference %.1e"
          % (np.__version__, rimu.__version__, a.samples, len(ms), ms[-1], worst))
    print("numpy oadev:  median %.4f s, runs %s" % (t_np, " ".join("%.4f" % t for t in runs_np)))
    print("rimu.allan:   median %.4f s, runs %s (with confidence intervals, threads=%r)"
          % (t_r, " ".join("%.4f" % t for t in runs_r), a.threads))
    print("speed-up (medians): %.1f x" % (t_np / t_r))
    print("rimu.allan:   median %.4f s, runs %s (threads=1)" % (t_1, " ".join("%.4f" % t for t in runs_1)))
    print("speed-up (medians), one thread: %.1f x" % (t_np / t_1))
    if a.recording:
        t_read, runs_read, rec = best(lambda: rimu.read(a.recording), a.runs)
        frames = rec["stats"]["frames"]
        print("rimu.read %s: %d frames, median %.3f s = %.2f M frames/s, runs %s"
              % (a.recording, frames, t_read, frames / t_read / 1e6, " ".join("%.3f" % t for t in runs_read)))
    return 0 if worst < 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main())
