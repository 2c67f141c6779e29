#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scores attitude estimates on BROAD trials with BROAD's own error metric.

BROAD: D. Laidig, M. Caruso, A. Cereatti, T. Seel, "BROAD - A Benchmark for Robust Inertial
Orientation Estimation", Data 6(7):72, 2021, doi:10.3390/data6070072 (data CC BY 4.0).

The metric (the paper's section 4 and its example code, re-implemented here):
  q_e = q_est (x) q_truth^-1 (both sensor -> ENU, [w x y z]), normalised;
  total       = 2 acos(min(|w_e|, 1))
  heading     = 2 atan(|z_e / w_e|)          (the rotation about the vertical of q_e)
  inclination = 2 acos(min(sqrt(w_e^2 + z_e^2), 1))
  RMSE of each over the samples with movement = 1, truth NaN skipped; groups are means of trials.

Two ways to use it:

  broad_score.py score TRUTH_DIR EST_DIR        # any estimator: EST_DIR/<trial>.csv with
                                                # t_s,qw,qx,qy,qz (sensor -> ENU), one row per
                                                # IMU sample (or any rows: interpolated at truth)
  broad_score.py run TRUTH_DIR [--rimu PATH] [--out DIR] [-- RIMU_ATTITUDE_OPTIONS...]
                                                # runs `rimu attitude --frame enu` on every
                                                # <trial>.imu.csv, then scores it

TRUTH_DIR holds <trial>.imu.csv and <trial>.truth.csv (tests/data/broad, or all trials
converted the same way). Prints a Markdown table per trial and per group (undisturbed /
disturbed from the trial's name, and all), and with --json FILE writes the figures.
Exit status: 0, or 1 with one line on stderr when a file is missing or malformed.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
except ImportError:  # pragma: no cover
    sys.exit("broad_score.py: needs NumPy (Debian: python3-numpy)")


class ScoreError(Exception):
    pass


def read_csv(path, need):
    """Reads a CSV with a header row; returns {column: float array} for the columns in need."""
    try:
        with open(path, "r", encoding="utf-8") as f:
            header = f.readline().strip().split(",")
    except OSError as e:
        raise ScoreError(f"{path}: cannot open: {e.strerror}")
    missing = [c for c in need if c not in header]
    if missing:
        raise ScoreError(f"{path}: no column {', '.join(missing)} (header: {','.join(header)})")
    cols = [header.index(c) for c in need]
    try:
        data = np.genfromtxt(path, delimiter=",", skip_header=1, usecols=cols,
                             dtype=float, invalid_raise=True)
    except ValueError as e:
        raise ScoreError(f"{path}: malformed row: {e}")
    data = np.atleast_2d(data)
    if data.shape[0] == 0:
        raise ScoreError(f"{path}: no rows")
    return {c: data[:, i] for i, c in enumerate(need)}


def interpolate_quat(t_est, q_est, t):
    """Normalised linear interpolation of est quaternions at times t (sign-continuous first)."""
    q = q_est.copy()
    for i in range(1, len(q)):
        if np.dot(q[i], q[i - 1]) < 0:
            q[i] = -q[i]
    out = np.stack([np.interp(t, t_est, q[:, k], left=np.nan, right=np.nan) for k in range(4)], 1)
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def errors(q_est, q_ref):
    """BROAD total, heading, inclination errors [rad] per sample."""
    q_est = q_est / np.linalg.norm(q_est, axis=1, keepdims=True)
    q_ref = q_ref / np.linalg.norm(q_ref, axis=1, keepdims=True)
    # q_e = q_est (x) conj(q_ref)
    w1, x1, y1, z1 = q_est.T
    w2, x2, y2, z2 = q_ref.T
    x2, y2, z2 = -x2, -y2, -z2
    w = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2
    z = w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2
    n = np.sqrt(w * w + (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2) ** 2
                + (w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2) ** 2 + z * z)
    w, z = w / n, z / n
    total = 2 * np.arccos(np.clip(np.abs(w), 0, 1))
    heading = 2 * np.arctan(np.abs(z / w))
    incl = 2 * np.arccos(np.clip(np.sqrt(w * w + z * z), 0, 1))
    return total, heading, incl


def score_trial(truth_path, est_path):
    with open(truth_path, "r", encoding="utf-8") as f:
        has_movement = "movement" in f.readline().strip().split(",")
    truth = read_csv(truth_path, ["t_s", "qw", "qx", "qy", "qz"] + (["movement"] if has_movement else []))
    if not has_movement:  # the simulator's truth: every sample after the first second
        truth["movement"] = (truth["t_s"] >= truth["t_s"][0] + 1.0).astype(float)
    est = read_csv(est_path, ["t_s", "qw", "qx", "qy", "qz"])
    q_ref = np.stack([truth[c] for c in ("qw", "qx", "qy", "qz")], 1)
    q_est = np.stack([est[c] for c in ("qw", "qx", "qy", "qz")], 1)
    t = truth["t_s"]
    if len(est["t_s"]) == len(t) and np.allclose(est["t_s"], t, atol=1e-6):
        q_at = q_est
    else:
        if np.any(np.diff(est["t_s"]) <= 0):
            raise ScoreError(f"{est_path}: t_s does not increase")
        q_at = interpolate_quat(est["t_s"], q_est, t)
    use = (truth["movement"] != 0) & np.all(np.isfinite(q_ref), 1) & np.all(np.isfinite(q_at), 1)
    if not np.any(use):
        raise ScoreError(f"{truth_path}: no movement samples with truth and estimate")
    e = errors(q_at[use], q_ref[use])
    rmse = [math.degrees(math.sqrt(float(np.mean(x * x)))) for x in e]
    return {"total_deg": rmse[0], "heading_deg": rmse[1], "inclination_deg": rmse[2],
            "samples": int(np.count_nonzero(use))}


def trials_in(truth_dir):
    names = sorted(f[:-len(".truth.csv")] for f in os.listdir(truth_dir) if f.endswith(".truth.csv"))
    if not names:
        raise ScoreError(f"{truth_dir}: no <trial>.truth.csv files")
    return names


def group_of(name):
    return "disturbed" if "_disturbed" in name or name.startswith("disturbed") else "undisturbed"


def report(results, out=sys.stdout):
    keys = ("total_deg", "heading_deg", "inclination_deg")
    print("| trial | total | heading | inclination |", file=out)
    print("|---|---|---|---|", file=out)
    for name, r in results.items():
        print(f"| {name} | {r['total_deg']:.3f}° | {r['heading_deg']:.3f}° | "
              f"{r['inclination_deg']:.3f}° |", file=out)
    groups = {}
    for name, r in results.items():
        groups.setdefault(group_of(name), []).append(r)
        groups.setdefault("all", []).append(r)
    summary = {}
    for g in ("undisturbed", "disturbed", "all"):
        if g not in groups:
            continue
        m = {k: float(np.mean([r[k] for r in groups[g]])) for k in keys}
        m["trials"] = len(groups[g])
        summary[g] = m
        print(f"| **mean, {g} ({m['trials']})** | **{m['total_deg']:.3f}°** | "
              f"{m['heading_deg']:.3f}° | {m['inclination_deg']:.3f}° |", file=out)
    return summary


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="mode", required=True)
    s = sub.add_parser("score", help="score EST_DIR/<trial>.csv against TRUTH_DIR")
    s.add_argument("truth_dir")
    s.add_argument("est_dir")
    s.add_argument("--json")
    r = sub.add_parser("run", help="run rimu attitude on every trial, then score")
    r.add_argument("truth_dir")
    r.add_argument("--rimu", default="rimu")
    r.add_argument("--out", help="keep the estimates here (default: a temporary directory)")
    r.add_argument("--json")
    r.epilog = "options after -- go to rimu attitude"
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    a = ap.parse_args(argv)
    a.options = extra
    try:
        names = trials_in(a.truth_dir)
        with tempfile.TemporaryDirectory() as tmp:
            est_dir = a.est_dir if a.mode == "score" else (a.out or tmp)
            if a.mode == "run":
                os.makedirs(est_dir, exist_ok=True)
                for n in names:
                    cmd = [a.rimu, "attitude", "--input", os.path.join(a.truth_dir, n + ".imu.csv"),
                           "--frame", "enu", "--output", os.path.join(est_dir, n + ".csv")] + a.options
                    p = subprocess.run(cmd, capture_output=True, text=True)
                    if p.returncode != 0:
                        raise ScoreError(f"{n}: rimu attitude failed: {p.stderr.strip()}")
            results = {n: score_trial(os.path.join(a.truth_dir, n + ".truth.csv"),
                                      os.path.join(est_dir, n + ".csv")) for n in names}
            summary = report(results)
        if a.json:
            with open(a.json, "w", encoding="utf-8") as f:
                json.dump({"trials": results, "groups": summary}, f, indent=1)
    except ScoreError as e:
        print(f"broad_score.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
