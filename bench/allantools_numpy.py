#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Speed reference for bench_allan: AllanTools' cumulative-sum OADEV algorithm in NumPy.

Written for RIMU (not AllanTools code). It follows the algorithm AllanTools 2024.06
uses for oadev(data_type="freq") (the research note allan-variance.md sec. 1.4):
  phase: subtract the mean of the rate data, cumulative sum times tau0, prepend 0;
  per averaging factor m: d = x[2m:] - 2 x[m:-m] + x[:-2m] (NumPy slices, temporaries
  of length N), sigma^2 = sum(d^2) / (2 n (m tau0)^2), n = N + 1 - 2m.
Same octave tau set as bench_allan (m = 1, 2, 4, ... <= N/4, Stable32's stop ratio),
same kind of synthetic data (bias + white noise + random walk, 125 Hz).

  /usr/bin/python3 bench/allantools_numpy.py                # 21.6 M samples, 3 runs
  /usr/bin/python3 bench/allantools_numpy.py --samples 2160000
  /usr/bin/python3 bench/allantools_numpy.py --selftest     # NBS14 1000-point values

Needs python3-numpy (Debian package).
"""
import argparse
import sys
import time

import numpy as np


def frequency_to_phase(y, tau0):
    x = np.empty(len(y) + 1)
    x[0] = 0.0
    np.cumsum((y - np.mean(y)) * tau0, out=x[1:])
    return x


def octave_factors(samples):
    ms = []
    m = 1
    while m <= samples // 4:
        ms.append(m)
        m *= 2
    return ms


def oadev(y, tau0, ms):
    x = frequency_to_phase(y, tau0)
    devs = []
    for m in ms:
        d = x[2 * m:] - 2 * x[m:-m] + x[:-2 * m]
        n = len(d)
        devs.append(np.sqrt(np.sum(d * d) / (2.0 * n)) / (m * tau0))
    return devs


def selftest():
    # NIST SP 1065 sec. 12.4 (Table 31): the 1000-point NBS14 set, OADEV at tau = 1, 10, 100 s.
    n = 1234567890
    y = np.empty(1000)
    for i in range(1000):
        y[i] = n / 2147483647.0
        n = (16807 * n) % 2147483647
    got = oadev(y, 1.0, [1, 10, 100])
    want = [2.922319e-01, 9.159953e-02, 3.241343e-02]
    ok = all(abs(g / w - 1) < 2e-7 for g, w in zip(got, want))
    print("selftest NBS14 1000-point OADEV:", ["%.7g" % g for g in got], "OK" if ok else "FAIL")
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=21600000, help="samples per channel (default 21.6 M)")
    ap.add_argument("--runs", type=int, default=3, help="timed runs (default 3)")
    ap.add_argument("--selftest", action="store_true", help="check the NBS14 values and exit")
    a = ap.parse_args()
    if a.selftest:
        return selftest()
    tau0 = 1.0 / 125
    rng = np.random.default_rng(1)
    white = rng.standard_normal(a.samples)
    y = 0.01 + 1.6e-3 * white + np.cumsum(1e-7 * rng.standard_normal(a.samples))
    ms = octave_factors(a.samples)
    times = []
    for _ in range(a.runs):
        t0 = time.perf_counter()
        devs = oadev(y, tau0, ms)
        times.append(time.perf_counter() - t0)
    print("numpy %s, %d samples, %d taus (m = 1 .. %d)" % (np.__version__, a.samples, len(ms), ms[-1]))
    print("oadev per channel: best %.3f s, runs %s" % (min(times), " ".join("%.3f" % t for t in times)))
    print("oadev(tau = %.3f s) = %.6e" % (tau0, devs[0]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
