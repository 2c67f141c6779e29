# SPDX-License-Identifier: GPL-3.0-or-later
"""docs/examples/allan_weights.py runs on a recording, and its chain (rimu.read ->
rimu.noise_params -> rimu.weights) gives the weights of the CLI's chain (rimu allan --json ->
rimu weights) on the same recording."""
import json
import os
import pathlib
import re
import subprocess
import sys

import pytest

import rimu

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "docs/examples/allan_weights.py"


@pytest.fixture(scope="module")
def static(tmp_path_factory, cli):
    path = tmp_path_factory.mktemp("example") / "static.rimu"
    assert cli("simulate", "--duration", 120, "--seed", 11, "--out", path)[0] == 0
    return path


def test_example_runs(static, tmp_path):
    png = tmp_path / "allan.png"
    p = subprocess.run([sys.executable, str(EXAMPLE), str(static), "--png", str(png)],
                       capture_output=True, text=True, timeout=300, env=os.environ)
    assert p.returncode == 0, p.stderr
    lines = [line for line in p.stdout.splitlines() if line.strip().startswith("body ")]
    assert len(lines) == 3
    for line in lines:
        fused, best, bound = map(float, re.findall(r"(?:fused|b\d|bound) (\d+\.\d+)", line))
        assert bound <= fused < best  # six boards beat the best one, never the sqrt(n) bound
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "matplotlib is not installed" in p.stdout
    else:
        data = png.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        # the IHDR chunk: 8 x 5 inches at 100 dpi, and a picture, not an empty canvas
        assert int.from_bytes(data[16:20], "big") == 800 and int.from_bytes(data[20:24], "big") == 500
        assert len(data) > 20000
        assert f"wrote {png}" in p.stdout


def test_example_says_why_when_weights_are_refused(cli, tmp_path):
    short = tmp_path / "one.rimu"
    assert cli("simulate", "--duration", 1, "--out", short)[0] == 0
    p = subprocess.run([sys.executable, str(EXAMPLE), str(short), "--png", str(tmp_path / "a.png")],
                       capture_output=True, text=True, timeout=300, env=os.environ)
    assert p.returncode == 1
    assert p.stderr.startswith("rimu weights: inverse-variance weights need N of every board")
    assert "Traceback" not in p.stderr


def test_example_chain_gives_the_cli_weights(cli, static, tmp_path):
    allan, out = tmp_path / "allan.json", tmp_path / "w.json"
    assert cli("allan", static, "--json", allan)[0] == 0
    rc, _, err = cli("weights", allan, "--method", "inverse-variance", "--accept-readout", "--out", out)
    assert rc == 0, err
    rec = rimu.read(static)
    b, rate = rec["boards"], rec["device_info"]["rate_hz"]
    channels = []
    for k, board in enumerate(b["ids"]):
        for sensor, key, kind in (("gyr", "gyr_radps", "gyro"), ("acc", "acc_mps2", "accel")):
            for j, axis in enumerate("xyz"):
                p = rimu.noise_params(b[key][:, k, j], rate, sensor=kind, t0_s=float(b["t_s"][0]))
                channels.append({"name": f"{board}.{sensor}.{axis}", "rate_hz": rate, **p})
    got = rimu.weights({"channels": channels}, "inverse-variance", accept_readout=True)
    want = json.loads(out.read_text())
    for sensor in ("gyr", "acc"):  # bit for bit
        assert got["table"]["sensors"][sensor] == want["sensors"][sensor], sensor
    # the magnetometer falls back to equal weights in both (its reasons name the source)
    assert got["table"]["sensors"]["mag"]["weights"] == want["sensors"]["mag"]["weights"]
