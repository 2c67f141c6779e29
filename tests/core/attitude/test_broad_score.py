#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""bench/broad_score.py, the evaluation anyone can run (issue 21 item 3):
  - its BROAD metric agrees with rimu compare's (an independent implementation in
    core/attitude/AttitudeCompare) on a real trial, online and smoothed;
  - a known error is measured exactly: the truth turned 2 deg about the vertical
    scores 2 deg total and heading and 0 inclination, tilted 1.5 deg scores 1.5
    deg inclination and 0 heading;
  - any estimator's table works, at other time stamps too (interpolated);
  - a missing column or file is one line on stderr and exit 1.
usage: test_broad_score.py RIMU SOURCE_DIR"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

rimu, src = sys.argv[1], sys.argv[2]
score = [sys.executable, os.path.join(src, "bench", "broad_score.py")]
data = os.path.join(src, "tests", "data", "broad")
trial = "02_undisturbed_slow_rotation_B"
failures = []


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def qmul(a, b):
    w1, x1, y1, z1 = a.T
    w2, x2, y2, z2 = b.T
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], 1)


with tempfile.TemporaryDirectory() as tmp:
    truth_dir = os.path.join(tmp, "truth")
    os.makedirs(truth_dir)
    for ext in (".imu.csv", ".truth.csv"):
        shutil.copy(os.path.join(data, trial + ext), truth_dir)
    truth_csv = os.path.join(truth_dir, trial + ".truth.csv")

    # 1. Against rimu compare, online and smoothed.
    for label, extra in (("online", []), ("smoothed", ["--smooth"])):
        out = os.path.join(tmp, label)
        p = run(score + ["run", truth_dir, "--rimu", rimu, "--out", out,
                         "--json", os.path.join(tmp, label + ".json")] + (["--"] + extra if extra else []))
        check(p.returncode == 0, f"{label}: broad_score.py run exits 0 ({p.stderr.strip()})")
        mine = json.load(open(os.path.join(tmp, label + ".json")))["trials"][trial]
        c = run([rimu, "compare", os.path.join(out, trial + ".csv"), truth_csv])
        m = re.search(r"total RMSE ([0-9.]+) deg, heading RMSE ([0-9.]+) deg, inclination RMSE ([0-9.]+)", c.stdout)
        check(m is not None, f"{label}: rimu compare prints the BROAD errors")
        if m:
            ref = [float(x) for x in m.groups()]
            got = [mine["total_deg"], mine["heading_deg"], mine["inclination_deg"]]
            check(all(abs(a - b) < 0.0015 for a, b in zip(got, ref)),
                  f"{label}: {got} equal rimu compare's {ref} to its 3 decimals")
        check(f"| {trial} |" in p.stdout and "mean, undisturbed (1)" in p.stdout,
              f"{label}: the table has the trial and the group")

    # 2. Known errors: the truth itself, turned.
    t = np.genfromtxt(truth_csv, delimiter=",", skip_header=1)
    q = t[:, 1:5]
    for name, axis, angle, expect in (("heading", (0, 0, 1), 2.0, (2.0, 2.0, 0.0)),
                                      ("tilt", (1, 0, 0), 1.5, (1.5, 0.0, 1.5))):
        h = math.radians(angle) / 2
        r = np.array([[math.cos(h)] + [math.sin(h) * a for a in axis]])
        est = qmul(np.repeat(r, len(q), 0), q)  # turned in the earth frame (ENU)
        est_dir = os.path.join(tmp, "known_" + name)
        os.makedirs(est_dir)
        # Every other row only: the rows between are interpolated.
        rows = np.column_stack([t[:, 0], est])[::2]
        np.savetxt(os.path.join(est_dir, trial + ".csv"), rows, delimiter=",",
                   header="t_s,qw,qx,qy,qz", comments="", fmt="%.9f")
        j = os.path.join(tmp, name + ".json")
        p = run(score + ["score", truth_dir, est_dir, "--json", j])
        check(p.returncode == 0, f"known {name} error: exit 0 ({p.stderr.strip()})")
        if p.returncode == 0:
            r = json.load(open(j))["trials"][trial]
            got = (r["total_deg"], r["heading_deg"], r["inclination_deg"])
            check(all(abs(a - b) < 0.02 for a, b in zip(got, expect)),
                  f"known {name} error {expect} measured {tuple(round(x, 4) for x in got)}")

    # 3. Bad input: one line, exit 1.
    bad_dir = os.path.join(tmp, "bad")
    os.makedirs(bad_dir)
    with open(os.path.join(bad_dir, trial + ".csv"), "w") as f:
        f.write("t_s,qx,qy,qz\n0,0,0,0\n")
    p = run(score + ["score", truth_dir, bad_dir])
    lines = p.stderr.strip().splitlines()
    check(p.returncode == 1 and len(lines) == 1 and "no column qw" in lines[0] and trial in lines[0],
          f"missing column: exit {p.returncode}, {lines}")
    p = run(score + ["score", truth_dir, os.path.join(tmp, "nowhere")])
    lines = p.stderr.strip().splitlines()
    check(p.returncode == 1 and len(lines) == 1 and "cannot open" in lines[0],
          f"missing estimate: exit {p.returncode}, {lines}")

sys.exit(1 if failures else 0)
