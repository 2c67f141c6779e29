# SPDX-License-Identifier: GPL-3.0-or-later
"""Bad input raises rimu.Error whose text is the line `rimu` prints on stderr for the same
mistake."""
import numpy as np
import pytest

import rimu
from conftest import white_gyro, write_column_csv


def cli_error(cli, *args):
    rc, _, err = cli(*args)
    assert rc != 0
    lines = [line for line in err.splitlines() if ": warning: " not in line]
    assert len(lines) == 1, err
    return lines[0]


def test_error_is_a_value_error():
    assert issubclass(rimu.Error, ValueError)


@pytest.fixture
def channel(tmp_path):
    x = white_gyro(20_000)
    path = tmp_path / "one.csv"
    write_column_csv(path, x)
    return x, path


ALLAN_CASES = [
    ({"taus": "weekly"}, ["--taus", "weekly"]),
    ({"taus": "log:0"}, ["--taus", "log:0"]),
    ({"taus": [1, -2]}, ["--taus", "1,-2"]),
    ({"taus": "1,,10"}, ["--taus", "1,,10"]),
    ({"kind": "tdev"}, ["--dev", "tdev"]),
    ({"input_kind": "phase"}, ["--input-kind", "phase"]),
    ({"confidence": 1.5}, ["--confidence", "1.5"]),
    ({"confidence": 1}, ["--confidence", "1"]),
    ({"confidence": 0}, ["--confidence", "0"]),
]


@pytest.mark.parametrize("kwargs,options", ALLAN_CASES)
def test_allan_messages_are_the_cli_messages(cli, channel, kwargs, options):
    x, path = channel
    want = cli_error(cli, "allan", path, "--rate", 100, *options)
    with pytest.raises(rimu.Error) as e:
        rimu.allan(x, 100.0, **kwargs)
    assert str(e.value) == want
    with pytest.raises(rimu.Error) as e:
        rimu.noise_params(x, 100.0, **kwargs)
    assert str(e.value) == want


def test_rate_out_of_range(cli, channel):
    x, path = channel
    want = cli_error(cli, "allan", path, "--rate", "-5")
    with pytest.raises(rimu.Error) as e:
        rimu.allan(x, -5)
    assert str(e.value) == want
    with pytest.raises(rimu.Error, match="rate must be the sample rate"):
        rimu.allan(x, 0.0)


def test_not_one_dimensional():
    with pytest.raises(rimu.Error, match="one-dimensional"):
        rimu.allan(np.zeros((10, 2)), 1.0)


READ_CASES = [
    (lambda d: d / "missing.rimu", {}),
    (lambda d: d / "empty.rimu", {}),
    (lambda d: d / "junk.bin", {}),
    (lambda d: d / "junk.bin", {"format": "stm"}),
    (lambda d: d / "junk.bin", {"format": "rimu"}),
    (lambda d: d, {}),  # a directory without a recording
    (lambda d: d / "bad-session", {}),
]


@pytest.mark.parametrize("where,kwargs", READ_CASES)
def test_read_messages_are_decode_messages(cli, tmp_path, where, kwargs):
    (tmp_path / "empty.rimu").write_bytes(b"")
    (tmp_path / "junk.bin").write_bytes(bytes(range(256)) * 64)
    (tmp_path / "bad-session").mkdir()
    (tmp_path / "bad-session" / "manifest.json").write_text('{"format": "rimu-session", "version": 2}')
    path = where(tmp_path)
    options = [x for k, v in kwargs.items() for x in ("--" + k, v)]
    want = cli_error(cli, "decode", path, *options)
    with pytest.raises(rimu.Error) as e:
        rimu.read(path, **kwargs)
    assert str(e.value) == want


def test_read_csv_options(cli, tmp_path):
    path = tmp_path / "imu.csv"
    write_column_csv(path, [1.0, 2.0])
    for kwargs, options in (({"csv_units": "gyr=furlong"}, ["--csv-units", "gyr=furlong"]),
                            ({"stim300_acc_range_g": 20}, ["--stim300-acc-range", "20"]),
                            ({"rate": -1}, ["--rate", "-1"])):
        want = cli_error(cli, "decode", path, *options)
        with pytest.raises(rimu.Error) as e:
            rimu.read(path, **kwargs)
        assert str(e.value) == want
