# SPDX-License-Identifier: GPL-3.0-or-later
"""rimu.allan and rimu.noise_params: NIST SP 1065's NBS14 sets, identical results to
`rimu allan` on the same samples, the GIL released while computing."""
import csv
import io
import json

import numpy as np
import pytest

import rimu
from conftest import ticks_while, white_gyro, write_column_csv

KINDS = {"ADEV": "adev", "OADEV": "oadev", "MDEV": "mdev", "OHDEV": "hdev"}


def expected_table(data_dir):
    """{set: {statistic: [values]}} from nbs14_expected_deviations.txt (10- and 1000-point)."""
    table, current = {}, None
    for line in (data_dir / "allan-reference/nbs14/nbs14_expected_deviations.txt").read_text().splitlines():
        if line.startswith("# ---- 10-point"):
            current = table.setdefault(10, {})
        elif line.startswith("# ---- 1000-point"):
            current = table.setdefault(1000, {})
        elif line and not line.startswith("#") and current is not None:
            words = line.split()
            values = []
            for w in words[1:]:
                try:
                    values.append(float(w))
                except ValueError:
                    break
            current[words[0]] = values
    return table


def nbs14_1000():
    n, out = 1234567890, []
    for _ in range(1000):
        out.append(n / 2147483647)
        n = 16807 * n % 2147483647
    return np.array(out)


def read_column(path):
    return np.array([float(line) for line in path.read_text().splitlines() if line and not line.startswith("#")])


@pytest.mark.parametrize("stat", sorted(KINDS))
def test_nbs14_10point(data_dir, stat):
    y = read_column(data_dir / "allan-reference/nbs14/nbs14_10point_frequency.txt")
    want = expected_table(data_dir)[10][stat]
    r = rimu.allan(y, 1.0, kind=KINDS[stat], taus=[1, 2], stable32_limit=False)
    np.testing.assert_array_equal(r["tau_s"], [1.0, 2.0])
    np.testing.assert_allclose(r["dev"], want, rtol=2e-7)
    # the same data as phase (SP 1065 Table 29's other column) give the same deviations
    x = read_column(data_dir / "allan-reference/nbs14/nbs14_10point_phase.txt")
    p = rimu.allan(x, 1.0, kind=KINDS[stat], taus=[1, 2], input_kind="integrated", stable32_limit=False)
    np.testing.assert_allclose(p["dev"], want, rtol=2e-6)


@pytest.mark.parametrize("stat", sorted(KINDS))
def test_nbs14_1000point(data_dir, stat):
    want = expected_table(data_dir)[1000][stat]
    r = rimu.allan(nbs14_1000(), 1.0, kind=KINDS[stat], taus="1,10,100")
    np.testing.assert_array_equal(r["m"], [1, 10, 100])
    np.testing.assert_allclose(r["dev"], want, rtol=2e-6)
    assert (r["lo"] < r["dev"]).all() and (r["dev"] < r["hi"]).all()
    assert (r["edf"] > 0).all()


def test_result_shape_and_noise_type():
    r = rimu.allan(white_gyro(200_000), 100.0)
    n = len(r["tau_s"])
    assert n > 10
    for key in ("dev", "lo", "hi", "edf", "n", "m", "alpha", "alpha_identified"):
        assert r[key].shape == (n,), key
    assert r["dev"].dtype == np.float64 and r["n"].dtype == np.uint64
    assert r["alpha_identified"].dtype == np.bool_
    np.testing.assert_allclose(r["tau_s"], r["m"] / 100.0)
    # white rate noise is white FM (alpha 0) where it can be identified
    assert (r["alpha"][r["alpha_identified"]][:8] == 0).all()
    assert r["noise"][0] == "white FM"
    assert (r["kind"], r["input_kind"], r["samples"], r["gaps"]) == ("oadev", "rate", 200_000, 0)
    # sigma / sqrt(tau / tau0) for white noise of sigma 1e-3 at tau0 = 0.01 s
    np.testing.assert_allclose(r["dev"][:6], 1e-3 / np.sqrt(r["m"][:6]), rtol=0.05)


def test_gaps_are_counted_not_joined():
    x = white_gyro(50_000)
    x[1000:1100] = np.nan
    r = rimu.allan(x, 100.0)
    assert r["gaps"] == 100
    assert r["n"][0] == 50_000 - 1 - 100 - 1  # every term touching a missing sample is left out


@pytest.mark.parametrize("kind", ["oadev", "hdev", "mdev"])
def test_threads_give_the_same_bits(kind):
    # threads=2 and more: the second thread builds its own phase, identifies the noise,
    # computes the bounds' quantiles and takes units of the largest factors' sums; None is
    # the default (two on a machine with two cores). Every array must be equal to the bit.
    x = white_gyro(600_000, seed=5)
    x += np.cumsum(np.random.default_rng(6).standard_normal(len(x))) * 3e-6
    x[200_000:200_050] = np.nan
    one = rimu.allan(x, 125.0, kind=kind, threads=1)
    for threads in (2, 3, 0, None):
        r = rimu.allan(x, 125.0, kind=kind, threads=threads)
        for key in ("tau_s", "dev", "lo", "hi", "edf", "n", "m", "alpha", "alpha_identified"):
            np.testing.assert_array_equal(r[key], one[key], err_msg="%s threads=%r" % (key, threads))
        assert r["noise"] == one["noise"]
    # integrated input (no second phase) too
    phase = np.concatenate(([0.0], np.cumsum(np.nan_to_num(x)))) / 125.0
    a = rimu.allan(phase, 125.0, kind=kind, input_kind="integrated", threads=1)
    b = rimu.allan(phase, 125.0, kind=kind, input_kind="integrated", threads=2)
    for key in ("dev", "lo", "hi", "edf", "alpha"):
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


@pytest.mark.parametrize("threads,message", [
    (-1, "rimu allan: threads -1 is out of range (expected 0 = every core, or 1 to 1024)"),
    (10**30, "rimu allan: threads 1000000000000000000000000000000 is out of range"),
    (2.5, "rimu allan: threads must be None"),
    (True, "rimu allan: threads must be None"),
])
def test_bad_threads(threads, message):
    with pytest.raises(rimu.Error) as e:
        rimu.allan(white_gyro(1000), 100.0, threads=threads)
    assert str(e.value).startswith(message)


def cli_curves(cli, path, *options):
    rc, out, err = cli("allan", path, "--rate", 100, "--channels", "imu.gyr.x", "--csv", "-", *options)
    assert rc == 0, err
    rows = list(csv.DictReader(io.StringIO(out)))
    assert rows and all(r["channel"] == "imu.gyr.x" for r in rows)
    return rows


@pytest.mark.parametrize("kind,taus", [("oadev", "octave"), ("adev", "decade"), ("mdev", "log:5"),
                                       ("hdev", "all")])
def test_identical_to_cli(cli, tmp_path, kind, taus):
    x = white_gyro(4000 if taus == "all" else 30_000, seed=2)
    x += np.cumsum(np.random.default_rng(3).standard_normal(len(x))) * 2e-6  # a random walk too
    path = tmp_path / "one.csv"
    write_column_csv(path, x)
    rows = cli_curves(cli, path, "--dev", kind, "--taus", taus, "--confidence", 0.9)
    r = rimu.allan(x, 100.0, kind=kind, taus=taus, confidence=0.9)
    assert len(rows) == len(r["tau_s"])
    for key, col in (("tau_s", "tau"), ("dev", "dev"), ("lo", "dev_lo"), ("hi", "dev_hi"), ("edf", "edf")):
        np.testing.assert_array_equal(r[key], [float(row[col]) for row in rows], err_msg=key)
    np.testing.assert_array_equal(r["n"], [int(row["n"]) for row in rows])


def test_noise_params_identical_to_cli_json(cli, tmp_path):
    x = white_gyro(100_000, seed=4)
    path = tmp_path / "one.csv"
    write_column_csv(path, x)
    rc, out, err = cli("allan", path, "--rate", 100, "--channels", "imu.gyr.x", "--json", "-")
    assert rc == 0, err
    channel = json.loads(out)["channels"][0]
    got = rimu.noise_params(x, 100.0)
    assert set(got) == {"params", "readout", "not_determined", "fit", "motion"}
    for key in got:
        assert got[key] == channel[key], key
    assert got["params"]["N"]["unit"] == "deg/sqrt(h)"
    # white noise of 1e-3 rad/s at 100 Hz: N = 1e-4 rad/s/sqrt(Hz)
    assert got["params"]["N"]["value_si"] == pytest.approx(1e-4, rel=0.03)
    assert got["params"]["N"]["lo"] < got["params"]["N"]["value"] < got["params"]["N"]["hi"]
    assert "R" in got["not_determined"]  # no rate random walk in white noise


def test_accel_units():
    got = rimu.noise_params(white_gyro(50_000, sigma=2e-3), 100.0, sensor="accel")
    assert got["params"]["N"]["unit_si"] == "m/s^2/sqrt(Hz)"


def test_no_copy_of_contiguous_input_and_strided_input_works():
    x = white_gyro(100_000)
    strided = np.repeat(x, 2)[::2]  # the same values, not contiguous
    assert not strided.flags["C_CONTIGUOUS"]
    a, b = rimu.allan(x, 100.0), rimu.allan(strided, 100.0)
    np.testing.assert_array_equal(a["dev"], b["dev"])
    c = rimu.allan(x.astype(np.float32), 100.0)  # converted
    np.testing.assert_allclose(c["dev"], a["dev"], rtol=1e-5)


def test_gil_released_during_computation():
    """A Python thread keeps running while rimu.allan computes in another."""
    x = white_gyro(3_000_000)
    # with the GIL held the whole computation, this thread could not tick while it ran
    assert ticks_while(lambda: rimu.allan(x, 100.0, taus="log:50")) > 20


def stable32_table(path):
    rows = []
    for line in path.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            af, tau, n, alpha, lo, dev, hi = line.split()
            rows.append((int(af), float(tau), int(n), int(alpha), float(lo), float(dev), float(hi)))
    return rows


def test_stable32_pink_frequency_octave(data_dir):
    """Stable32 1.60's octave OADEV table with its 68.3 % bounds (tests/data/allan-reference)."""
    ref = data_dir / "allan-reference/pink_frequency"
    y = read_column(ref / "pink_frequency.txt")
    rows = stable32_table(ref / "s32_oadev_octave.txt")
    r = rimu.allan(y, 1.0)
    assert list(r["m"]) == [row[0] for row in rows]
    assert list(r["n"]) == [row[2] for row in rows]
    np.testing.assert_allclose(r["dev"], [row[5] for row in rows], rtol=1e-4)  # 5 printed digits
    # Stable32's noise type at every tau, and its bounds (within 4.5e-4, core/allan/Confidence.h)
    np.testing.assert_array_equal(r["alpha"], [row[3] for row in rows])
    np.testing.assert_allclose(r["lo"], [row[4] for row in rows], rtol=6e-4)
    np.testing.assert_allclose(r["hi"], [row[6] for row in rows], rtol=6e-4)
