# SPDX-License-Identifier: GPL-3.0-or-later
"""rimu.calibrate against `rimu calibrate` on the same recordings (simulated here with the CLI):
the calibration JSON and the C header are the CLI's files byte for byte, the dict is that JSON,
the report is what the CLI prints and the warnings its stderr; bad input raises rimu.Error with
the CLI's one-line message."""

import json
import math

import pytest

import rimu
from conftest import ticks_while

TURNTABLE_RATES = """# the turntable procedure of rimu simulate --profile turntable
wx_dps,wy_dps,wz_dps,duration_s
10,0,0,10
-10,0,0,10
50,0,0,10
-50,0,0,10
150,0,0,10
-150,0,0,10
0,10,0,10
0,-10,0,10
0,50,0,10
0,-50,0,10
0,150,0,10
0,-150,0,10
0,0,10,10
0,0,-10,10
0,0,50,10
0,0,-50,10
0,0,150,10
0,0,-150,10
"""

def mounting_json():
    """The reference cube with board 1 turned 10 mrad about body z from its +X face
    (core/model/Cube.h: R_bs of +X = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]])."""
    c, s = math.cos(0.01), math.sin(0.01)
    rz = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    px = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]
    r = [[sum(rz[i][k] * px[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    boards = [{"id": "b1", "face": "+X", "rotation": r}] + [
        {"id": f"b{i + 2}", "face": f} for i, f in enumerate(["-X", "+Y", "-Y", "+Z", "-Z"])]
    return json.dumps({"format": "rimu-mounting", "boards": boards})


@pytest.fixture(scope="module")
def inputs(tmp_path_factory, cli):
    d = tmp_path_factory.mktemp("cal")
    settled = d / "settled.json"  # no warm-up drift, as tests/core/calib/TestCalibrateCli.cpp
    settled.write_text('{"temperature":{"warmup":{"amplitude_degC":0}}}')
    runs = {
        "tumble": ["--config", settled, "--profile", "tumble", "--seed", 4],
        "tt": ["--config", settled, "--profile", "turntable", "--seed", 6],
        "warm": ["--duration", 120, "--seed", 2],  # the default warm-up: thermal
        "static": ["--config", settled, "--duration", 5],
    }
    out = {"dir": d}
    for name, args in runs.items():
        out[name] = d / f"{name}.rimu"
        rc, _, err = cli("simulate", *args, "--out", out[name])
        assert rc == 0, err
    damaged = bytearray(out["tumble"].read_bytes())  # 64 zero bytes in the middle: a CRC error
    damaged[len(damaged) // 2:len(damaged) // 2 + 64] = bytes(64)
    out["damaged"] = d / "damaged.rimu"
    out["damaged"].write_bytes(bytes(damaged))
    out["cal"] = d / "cal.json"  # accel + align of the tumble, the start of the later kinds
    rc, _, err = cli("calibrate", "accel,align", out["tumble"], "--out", out["cal"], "--latitude", 40.85)
    assert rc == 0, err
    out["rates"] = d / "rates.csv"
    out["rates"].write_text(TURNTABLE_RATES)
    out["mounting"] = d / "mounting.json"
    out["mounting"].write_text(mounting_json())
    return out


# (name, recording, CLI arguments after KIND INPUT, module keywords); paths are looked up in inputs.
CASES = [
    ("accel,align tumble", "accel,align", "tumble", [], {}),
    ("accel,align as a list, site", ["accel", "align"], "tumble", ["--latitude", -33.9, "--height", 120],
     dict(latitude=-33.9, height=120)),
    # each rest-detector option changes the poses found here (22 by default)
    ("accel,align rest_acc 1 mg: 16 poses", "accel,align", "tumble", ["--rest-acc", 1], dict(rest_acc=1)),
    ("accel,align rest_gyr 0.4", "accel,align", "tumble", ["--rest-gyr", 0.4], dict(rest_gyr=0.4)),
    ("gyro turntable min_pose 3.4 s: 8 rest poses of 19", "gyro", "tt", ["--turntable", "--min-pose", 3.4],
     dict(turntable=True, min_pose=3.4)),
    ("accel,align with a mounting file: b1 turned 10 mrad", "accel,align", "tumble", ["--mounting", "@mounting"],
     dict(mounting="@mounting")),
    ("gyro turntable", "gyro", "tt", ["--turntable", "--latitude", 30], dict(turntable=True, latitude=30)),
    ("gyro rates file on top of cal", "gyro", "tt", ["--rates", "@rates", "--in", "@cal"],
     dict(rates="@rates", in_="@cal")),
    ("gyro,latency turntable", "gyro,latency", "tt", ["--turntable", "--in", "@cal"],
     dict(turntable=True, in_="@cal")),
    ("latency", "latency", "tt", [], {}),
    ("mag against the AHRS", "mag", "tumble", ["--in", "@cal"], dict(in_="@cal")),
    ("align against board b1", "align", "tumble", ["--in", "@cal", "--reference", "b1"],
     dict(in_="@cal", reference="b1")),
    ("accel,align on a damaged recording: the decoder's warning", "accel,align", "damaged",
     ["--latitude", 40.85], dict(latitude=40.85)),
    ("thermal order 2", "thermal", "warm", ["--order", 2, "--latitude", 45], dict(order=2, latitude=45)),
    ("gyro bias without a reference", "gyro", "static", ["--reference", "none", "--min-pose", 1],
     dict(reference="none", min_pose=1)),
]


def resolve(inputs, v):
    return inputs[v[1:]] if isinstance(v, str) and v.startswith("@") else v


@pytest.mark.parametrize("name,kinds,rec,args,kwargs", CASES, ids=[c[0] for c in CASES])
def test_result_equals_cli(inputs, cli, name, kinds, rec, args, kwargs):
    d = inputs["dir"]
    out, header = d / "out.json", d / "out.h"
    args = [resolve(inputs, a) for a in args]
    kwargs = {k: resolve(inputs, v) for k, v in kwargs.items()}
    kind_arg = kinds if isinstance(kinds, str) else ",".join(kinds)
    rc, stdout, stderr = cli("calibrate", kind_arg, inputs[rec], "--out", out, "--header", header, *args)
    assert rc == 0, stderr
    want_json, want_header = out.read_bytes(), header.read_bytes()
    out.unlink()
    header.unlink()

    r = rimu.calibrate(kinds, inputs[rec], out=out, header=header, **kwargs)
    assert out.read_bytes() == want_json
    assert header.read_bytes() == want_header
    assert r["json"].encode() == want_json and r["c_header"].encode() == want_header
    assert r["calibration"] == json.loads(want_json)
    assert r["report"] == stdout
    assert r["warnings"] == stderr.splitlines()
    assert ("warning: %s: CRC error" % inputs[rec] in stderr) == (rec == "damaged")
    # The structured parts agree with the report.
    assert r["path"] == str(inputs[rec]) and r["format"] == "rimu"
    assert stdout.startswith("%s: %d frames at %.3f Hz, %d boards, STIM300; %d static poses\n" % (
        r["path"], r["frames"], r["rate_hz"], r["boards"], len(r["poses"])))
    for k, p in enumerate(r["poses"]):
        assert "  pose %2d  t %8.2f..%8.2f s  b1 up (sensor) [% .3f % .3f % .3f]\n" % (
            k + 1, p["t0_s"], p["t1_s"], *p["b1_up"]) in stdout
        assert p["first"] < p["last"]
    assert list(r["fits"]) == [k for k in ["accel", "gyro", "align", "mag", "latency", "thermal"]
                               if k in kind_arg.split(",")]
    assert "".join(r["fits"].values()) in stdout
    turntable = "turntable" in kwargs or "rates" in kwargs
    assert (r["plateaus"] is not None) == turntable
    if turntable:
        assert "\n%d constant-rate plateaus\n" % r["plateaus"] in stdout
    assert stdout.endswith("wrote %s (%d boards)\n" % (out, len(r["calibration"]["boards"])))


def test_without_files_and_to_stdout(inputs, cli, capsys):
    """Without out the result alone; out="-" writes the JSON to sys.stdout as --out - does."""
    rc, stdout, _ = cli("calibrate", "accel,align", inputs["tumble"], "--out", "-", "--latitude", 40.85)
    assert rc == 0
    r = rimu.calibrate("accel,align", inputs["tumble"], latitude=40.85)
    assert r["report"] + r["json"] == stdout and r["warnings"] == []
    capsys.readouterr()
    r = rimu.calibrate("accel,align", inputs["tumble"], out="-", latitude=40.85)
    assert capsys.readouterr().out == r["json"]
    assert r["report"] + r["json"] == stdout


def corrupt_files(d):
    bad_json = d / "bad.json"
    bad_json.write_text('{"format": "rimu-calibration", "version": 3, "boards": [{"id": 7}]}')
    bad_rates = d / "bad-rates.csv"
    bad_rates.write_text("wx_dps,wy_dps\n1,2\n")
    one_rate = d / "one-rate.csv"
    one_rate.write_text("wx_dps,wy_dps,wz_dps\n10,0,0\n")
    garbage = d / "garbage.rimu"
    garbage.write_bytes(bytes(range(256)) * 64)
    return bad_json, bad_rates, one_rate, garbage


# (CLI arguments: KIND INPUT [OPTIONS], module arguments), "@x" an input, "!x" a corrupt file.
BAD = [
    (["wobble", "@static"], dict(kinds="wobble")),
    (["accel,", "@static"], dict(kinds="accel,")),
    (["accel,spin", "@static"], dict(kinds=["accel", "spin"])),
    (["accel", "@static", "--latitude", 91], dict(latitude=91)),
    (["accel", "@static", "--height", 30000], dict(height=30000)),
    (["accel", "@static", "--order", 4], dict(order=4)),
    (["accel", "@static", "--order", 0], dict(order=0)),
    (["accel", "@static", "--rest-gyr", 0], dict(rest_gyr=0)),
    (["accel", "@static", "--rest-acc", 2000], dict(rest_acc=2000)),
    (["accel", "@static", "--min-pose", 0.05], dict(min_pose=0.05)),
    (["accel", "@static", "--format", "wav"], dict(format="wav")),
    (["accel", "@static", "--stim300-acc-range", 20], dict(stim300_acc_range_g=20)),
    (["accel", "@static", "--reference", "stm"], dict(reference="stm")),
    (["gyro", "@tt", "--turntable", "--rates", "@rates"], dict(kinds="gyro", turntable=True, rates="@rates")),
    (["accel", "@static", "--turntable"], dict(turntable=True)),
    (["gyro", "@tt", "--rates", "/nonexistent/rates.csv"], dict(kinds="gyro", rates="/nonexistent/rates.csv")),
    (["gyro", "@tt", "--rates", "!bad_rates"], dict(kinds="gyro", rates="!bad_rates")),
    (["gyro", "@tt", "--rates", "!one_rate"], dict(kinds="gyro", rates="!one_rate")),
    (["accel", "@static", "--in", "/nonexistent/cal.json"], dict(in_="/nonexistent/cal.json")),
    (["accel", "@static", "--in", "!bad_json"], dict(in_="!bad_json")),
    (["accel", "@static", "--in", "!garbage"], dict(in_="!garbage")),
    (["accel", "@static", "--mounting", "/nonexistent/m.json"], dict(mounting="/nonexistent/m.json")),
    (["accel", "@static", "--mounting", "!bad_json"], dict(mounting="!bad_json")),
    (["accel", "@static"], {}),  # one static pose, need at least 9
    (["gyro", "@static"], dict(kinds="gyro")),  # no rotations
    (["latency", "@static"], dict(kinds="latency")),
    (["thermal", "@static"], dict(kinds="thermal")),  # no temperature change
    (["gyro", "@tumble", "--turntable"], dict(kinds="gyro", turntable=True)),  # no plateaus
    (["align", "@tumble"], dict(kinds="align")),  # needs accel
    (["accel", "/nonexistent/x.rimu"], dict(path="/nonexistent/x.rimu")),
    (["accel", "!garbage"], dict(path="!garbage")),
    (["accel", "@static", "--csv-units", "gyr=furlong"], dict(csv_units="gyr=furlong")),
]


@pytest.mark.parametrize("args,kwargs", BAD, ids=[" ".join(map(str, a)) for a, _ in BAD])
def test_bad_input_raises_cli_message(inputs, cli, args, kwargs):
    d = inputs["dir"]
    names = ("bad_json", "bad_rates", "one_rate", "garbage")
    files = dict(zip(names, corrupt_files(d)))

    def res(v):
        if isinstance(v, str) and v[:1] == "!":
            return files[v[1:]]
        return resolve(inputs, v)

    out = d / "x.json"
    args = [res(a) for a in args]
    rc, _, err = cli("calibrate", *args, "--out", out)
    assert rc != 0
    kw = {k: res(v) for k, v in kwargs.items()}
    kinds = kw.pop("kinds", args[0])
    path = kw.pop("path", args[1])
    with pytest.raises(rimu.Error) as e:
        rimu.calibrate(kinds, path, out=out, **kw)
    assert str(e.value) == err.strip().splitlines()[-1]


def test_unwritable_outputs(inputs, cli):
    bad = "/nonexistent/dir/cal.json"
    for cli_args, kw in ((["--out", bad], dict(out=bad)),
                         (["--out", inputs["dir"] / "ok.json", "--header", bad],
                          dict(out=inputs["dir"] / "ok.json", header=bad))):
        rc, _, err = cli("calibrate", "gyro", inputs["static"], "--reference", "none", "--min-pose", 1, *cli_args)
        assert rc == 1
        with pytest.raises(rimu.Error) as e:
            rimu.calibrate("gyro", inputs["static"], reference="none", min_pose=1, **kw)
        assert str(e.value) == err.strip().splitlines()[-1]
        assert "cannot write " + bad in str(e.value)


def test_gil_released_during_computation(inputs):
    """A Python thread keeps running while rimu.calibrate decodes and fits in another."""

    def work():
        for _ in range(3):  # about 0.2 s each on an idle machine
            rimu.calibrate("accel,align", inputs["tumble"], latitude=40.85)

    # with the GIL held the whole run, this thread could not tick while it ran
    assert ticks_while(work) > 20
