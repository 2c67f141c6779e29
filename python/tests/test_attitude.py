# SPDX-License-Identifier: GPL-3.0-or-later
"""rimu.attitude against `rimu attitude` on the same recordings: the estimates written with the
CLI's CSV formats are the CLI's CSV line for line, the summary is the CLI's, and bad options raise
rimu.Error with the CLI's one-line message."""

import numpy as np
import pytest

import rimu


@pytest.fixture(scope="module")
def inputs(tmp_path_factory, cli, recording):
    d = tmp_path_factory.mktemp("att")
    tumble = d / "tumble.rimu"
    rc, _, err = cli("simulate", "--profile", "tumble", "--duration", 40, "--seed", 7, "--out", tumble)
    assert rc == 0, err
    allan = d / "allan.json"
    rc, _, err = cli("allan", recording, "--channels", "b*.gyr.*,b*.acc.*", "--json", allan)
    assert rc == 0, err
    weights = d / "w.json"
    rc, _, err = cli("weights", allan, "--method", "inverse-variance", "--out", weights)
    assert rc == 0, err
    return {"tumble": tumble, "allan": allan, "weights": weights, "dir": d}


def csv_of(r):
    """The module's estimates in the CLI's CSV formats (AttitudeCommand.cpp)."""
    lines = ["t_s,qw,qx,qy,qz,heading,pitch,roll,bgx,bgy,bgz"]
    for i, t in enumerate(r["t_s"]):
        if not r["valid"][i]:
            lines.append("%.6f,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan" % t)
            continue
        q, b = r["q"][i], r["bias_radps"][i]
        lines.append("%.6f,%.9f,%.9f,%.9f,%.9f,%.6f,%.6f,%.6f,%.9e,%.9e,%.9e" % (
            t, q[0], q[1], q[2], q[3], r["heading_deg"][i], r["pitch_deg"][i], r["roll_deg"][i],
            b[0], b[1], b[2]))
    return "\n".join(lines) + "\n"


def summary_of(r):
    return ("samples=%d source=%s gravity_updates=%d gravity_rejected=%d mag_updates=%d "
            "mag_rejected=%d rest_updates=%d bias_dps=%.4f,%.4f,%.4f" % (
                r["samples"], r["source"], r["gravity_updates"], r["gravity_rejected"],
                r["mag_updates"], r["mag_rejected"], r["rest_updates"], *r["bias_dps"]))


CASES = [
    ("fused, Allan noise, latitude",
     lambda i: (["--weights", i["weights"], "--allan", i["allan"], "--latitude", 40.85],
                dict(weights=i["weights"], allan=i["allan"], latitude=40.85))),
    ("board b2, --noise, ENU, height, declination",
     lambda i: (["--source", "b2", "--noise", "0.3,10,30", "--frame", "enu", "--latitude", -33.9, "--height", 2500,
                 "--declination", 3.5, "--acc-noise", 0.4, "--mag-noise", 0.6, "--scale-noise", 0.01],
                dict(source="b2", noise=(0.3, 10, 30), frame="enu", latitude=-33.9, height=2500, declination=3.5,
                     acc_noise=0.4, mag_noise=0.6, scale_noise=0.01))),
    ("STIM300", lambda i: (["--source", "stim"], dict(source="stim"))),
    ("smoothed, in 20 s blocks, --set",
     lambda i: (["--source", "b1", "--smooth", "--smooth-window", 20, "--set", "mag_noise_rad_rthz=0.3",
                 "--set", "bias_motion_sigma_radps=0"],
                dict(source="b1", smooth=True, smooth_window=20,
                     set={"mag_noise_rad_rthz": 0.3, "bias_motion_sigma_radps": 0}))),
]


@pytest.mark.parametrize("name,case", CASES, ids=[c[0] for c in CASES])
def test_estimates_equal_cli(inputs, cli, name, case):
    args, kwargs = case(inputs)
    out = inputs["dir"] / "est.csv"
    rc, stdout, err = cli("attitude", "--input", inputs["tumble"], "--output", out, *args)
    assert rc == 0, err
    r = rimu.attitude(inputs["tumble"], **kwargs)
    want = out.read_text().splitlines()
    got = csv_of(r).splitlines()
    assert len(got) == len(want)
    # the first differing line, not pytest's diff of two 5000-line texts (quadratic)
    bad = next((k for k, (g, w) in enumerate(zip(got, want)) if g != w), None)
    assert bad is None, f"line {bad}: {got[bad]!r} != CLI {want[bad]!r}"
    noise_line, summary = stdout.splitlines()[:2]
    g = r["gyro_noise"]
    assert noise_line == ("gyro noise: ARW %.4g deg/sqrt(h), BI %.4g deg/h, RRW %.4g deg/h/sqrt(h) from %s"
                          % (g["arw_deg_rth"], g["bi_deg_h"], g["rrw_deg_h_rth"], g["from"]))
    assert summary == summary_of(r)
    assert r["q"].shape == (len(r["t_s"]), 4) and r["bias_radps"].shape == (len(r["t_s"]), 3)
    valid = r["valid"]
    assert valid.dtype == np.bool_ and valid.any()
    assert np.allclose(np.linalg.norm(r["q"][valid], axis=1), 1, atol=1e-9)


BAD = [
    (["--latitude", 95], dict(latitude=95)),
    (["--frame", "ecef"], dict(frame="ecef")),
    (["--noise", "1,2"], dict(noise="1,2")),
    (["--noise", "0,1,1"], dict(noise=(0, 1, 1))),
    (["--source", "fused"], dict(source="fused")),
    (["--source", "q7"], dict(source="q7")),
    (["--acc-noise", 5000], dict(acc_noise=5000)),
    (["--height", -20000], dict(height=-20000)),
    (["--weights", "/nonexistent/w.json"], dict(weights="/nonexistent/w.json")),
    (["--format", "wav"], dict(format="wav")),
    (["--set", "nope=1"], dict(set={"nope": 1})),
    (["--set", "mag_norm_tol=-1"], dict(set={"mag_norm_tol": -1})),
    (["--smooth-window", 60], dict(smooth_window=60)),
    (["--smooth", "--smooth-window", 0], dict(smooth=True, smooth_window=0)),
]


@pytest.mark.parametrize("args,kwargs", BAD, ids=[" ".join(map(str, a)) for a, _ in BAD])
def test_bad_input_raises_cli_message(inputs, cli, args, kwargs):
    rc, _, err = cli("attitude", "--input", inputs["tumble"], "--output", inputs["dir"] / "x.csv", *args)
    assert rc != 0
    with pytest.raises(rimu.Error) as e:
        rimu.attitude(inputs["tumble"], **kwargs)
    assert str(e.value) == err.strip().splitlines()[-1]


def test_noise_and_allan_together_and_missing_input(inputs, cli):
    rc, _, err = cli("attitude", "--input", inputs["tumble"], "--output", inputs["dir"] / "x.csv",
                     "--noise", "0.3,10,30", "--allan", inputs["allan"])
    assert rc != 0
    with pytest.raises(rimu.Error) as e:
        rimu.attitude(inputs["tumble"], noise="0.3,10,30", allan=inputs["allan"])
    assert str(e.value) == err.strip().splitlines()[-1]
    missing = inputs["dir"] / "none.rimu"
    rc, _, err = cli("attitude", "--input", missing, "--output", inputs["dir"] / "x.csv")
    with pytest.raises(rimu.Error) as e:
        rimu.attitude(missing)
    assert str(e.value) == err.strip().splitlines()[-1]
