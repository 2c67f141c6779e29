# SPDX-License-Identifier: GPL-3.0-or-later
"""rimu.fuse: the fused samples and fault events of `rimu fuse --csv --events` on the same
recording and weights, and the CLI's messages."""
import csv

import numpy as np
import pytest

import rimu


@pytest.fixture(scope="module")
def setup(tmp_path_factory, cli):
    d = tmp_path_factory.mktemp("fuse")
    static, allan, weights = d / "static.rimu", d / "allan.json", d / "w.json"
    assert cli("simulate", "--duration", 120, "--seed", 5, "--out", static)[0] == 0
    assert cli("allan", static, "--json", allan)[0] == 0
    rc, _, err = cli("weights", allan, "--method", "inverse-variance", "--out", weights)
    assert rc == 0, err
    faulty = d / "faulty.rimu"
    rc, _, err = cli("simulate", "--duration", 60, "--seed", 6, "--fault", "b3.gyr.z:stuck@20",
                     "--fault", "b5.acc.x:stuck@30", "--out", faulty)
    assert rc == 0, err
    return d, faulty, weights


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("options,kwargs", [([], {}), (["--no-lever-arm", "--restore", 2],
                                                        {"lever_arm": False, "restore": 2})])
def test_identical_to_cli(cli, setup, options, kwargs):
    d, faulty, weights = setup
    fused_csv, events_csv = d / "fused.csv", d / "events.csv"
    rc, out, err = cli("fuse", faulty, "--weights", weights, "--csv", fused_csv, "--events", events_csv,
                       *options)
    assert rc == 0, err
    got = rimu.fuse(faulty, weights, **kwargs)
    rows = read_csv(fused_csv)
    f = got["fused"]
    assert got["samples"] == len(rows) == 60 * 125
    np.testing.assert_array_equal(f["t_s"], [float(r["t_s"]) for r in rows])
    for sensor, key in (("gyr", "gyr_radps"), ("acc", "acc_mps2"), ("mag", "mag_uT")):
        for a, axis in enumerate("xyz"):
            np.testing.assert_array_equal(f[key][:, a], [float(r[f"fused.{sensor}.{axis}"]) for r in rows])
    events = read_csv(events_csv)
    ev = got["events"]
    assert len(events) == len(ev["t_s"]) >= 2  # both faults isolated
    for i, e in enumerate(events):
        assert "%.6f" % ev["t_s"][i] == e["t_s"]
        assert (ev["board"][i], ev["sensor"][i], "xyz"[ev["axis"][i]], ev["event"][i], ev["reason"][i]) == \
               (e["board"], e["sensor"], e["axis"], e["event"], e["reason"])
    assert {"b3", "b5"} <= set(ev["board"])
    # an isolated board no longer takes part in that sensor's axis after its event
    i = ev["board"].index("b3")
    sensor = ["gyr", "acc", "mag"].index(ev["sensor"][i])
    after = f["t_s"] >= ev["t_s"][i] - 1e-9
    bit = 1 << 2  # b3
    assert (f["used"][~after][-10:, sensor, ev["axis"][i]] & bit).all()
    assert not (f["used"][after][:, sensor, ev["axis"][i]] & bit).any()
    assert out.strip().endswith(f"isolations={sum(1 for e in events if e['event'] == 'isolated')}")


def test_messages_are_the_cli_messages(cli, setup, tmp_path):
    d, faulty, weights = setup
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    imu = tmp_path / "imu.csv"
    imu.write_text("gyr_x\n0.1\n0.2\n")
    cases = [
        (["--false-alarm", "0.9"], {"false_alarm": 0.9}, faulty, weights),
        (["--restore", "-1"], {"restore": -1}, faulty, weights),
        (["--format", "wav"], {"format": "wav"}, faulty, weights),
        ([], {}, faulty, bad),
        ([], {}, tmp_path / "missing.rimu", weights),
        (["--mounting", str(bad)], {"mounting": bad}, faulty, weights),
        (["--rate", "10"], {"rate": 10}, imu, weights),
    ]
    for options, kwargs, path, w in cases:
        rc, _, err = cli("fuse", path, "--weights", w, *options)
        assert rc != 0, options
        lines = [line for line in err.splitlines() if ": warning: " not in line]
        with pytest.raises(rimu.Error) as e:
            rimu.fuse(path, w, **kwargs)
        assert str(e.value) == lines[-1], options
