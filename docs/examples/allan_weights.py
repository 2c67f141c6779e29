#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""A batch analysis with the rimu module: read a recording, Allan curves of every board
(a PNG when matplotlib is installed), noise parameters, fusion weights and the predicted
fused noise.

  python3 allan_weights.py RECORDING [--skip S] [--png allan.png]

RECORDING is any input `rimu allan` reads (a .rimu file, a session directory, a CSV). With
the module from a build tree: PYTHONPATH=build/release/python python3 docs/examples/...
"""
import argparse
import math
import sys

import numpy as np

import rimu

AXES = "xyz"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("recording")
    ap.add_argument("--skip", type=float, default=0.0, help="drop the first S seconds (warm-up)")
    ap.add_argument("--png", default="allan.png", help="where to draw the curves (default allan.png)")
    ap.add_argument("--method", default="inverse-variance", help="paper, inverse-variance or equal")
    a = ap.parse_args()

    try:
        rec = rimu.read(a.recording)
    except rimu.Error as e:  # the same line `rimu decode` would print
        print(e, file=sys.stderr)
        return 1
    boards = rec["boards"]
    rate = rec["device_info"]["rate_hz"]
    keep = boards["t_s"] >= boards["t_s"][0] + a.skip
    print(f"{rec['path']}: {rec['stats']['frames']} frames at {rate:g} Hz, "
          f"{len(boards['ids'])} boards, {rec['stats']['crc_errors']} CRC errors")

    # Allan curves and noise parameters of every board's gyroscope axes.
    curves, channels = {}, []
    for k, board in enumerate(boards["ids"]):
        for sensor, key in (("gyr", "gyr_radps"), ("acc", "acc_mps2")):
            for j, axis in enumerate(AXES):
                x = boards[key][keep, k, j]
                name = f"{board}.{sensor}.{axis}"
                if sensor == "gyr":
                    curves[name] = rimu.allan(x, rate)
                p = rimu.noise_params(x, rate, sensor="gyro" if sensor == "gyr" else "accel")
                channels.append({"name": name, "rate_hz": rate, **p})

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot")
    else:
        fig, ax = plt.subplots(figsize=(8, 5))
        for name, c in curves.items():
            if name.endswith(".z"):
                ax.loglog(c["tau_s"], np.degrees(c["dev"]) * 3600, label=name)
                ax.fill_between(c["tau_s"], np.degrees(c["lo"]) * 3600, np.degrees(c["hi"]) * 3600,
                                alpha=0.2)
        ax.set_xlabel("tau [s]")
        ax.set_ylabel("OADEV [deg/h]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        fig.savefig(a.png, dpi=100)
        print(f"wrote {a.png}")

    # Weights from the parameters, and what fusing the boards gains.
    try:
        w = rimu.weights({"channels": channels}, a.method, accept_readout=True)
    except rimu.Error as e:  # e.g. a record too short for N: the line `rimu weights` prints
        print(e, file=sys.stderr)
        return 1
    if w["warning"]:
        print("warning:", w["warning"][:160], "...")
    per_deg_h = 180 / math.pi * 3600
    print(f"predicted fused gyro white noise N ({w['method']} weights), deg/sqrt(h):")
    for axis in AXES:
        fused = w["predicted"][w["method"]]["gyr"][axis]["N"]
        best = w["best_board"]["gyr"][axis]["N"]
        print(f"  body {axis}: fused {fused * per_deg_h / 60:.4f}   best board {best['board']} "
              f"{best['value'] * per_deg_h / 60:.4f}   sqrt(n) bound {best['sqrt_n_bound'] * per_deg_h / 60:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
