# SPDX-License-Identifier: GPL-3.0-or-later
"""rimu.read: every stream of a recording as NumPy arrays, identical to `rimu decode`'s CSV
and counters; a session directory's link gaps and notes from its manifest."""
import csv
import json
import shutil

import numpy as np
import pytest

import rimu
from conftest import write_column_csv


def decode_csv(cli, path, tmp_path):
    out = tmp_path / "decoded.csv"
    rc, stdout, err = cli("decode", path, "--csv", out, "--stats")
    assert rc == 0, err
    with open(out) as f:
        rows = list(csv.DictReader(f))
    counters = dict(kv.split("=") for kv in stdout.splitlines()[-1].split())
    details = dict(kv.split("=") for kv in stdout.splitlines()[-2].split()[1:])
    return rows, {**counters, **details}


def column(rows, name):
    return np.array([float(r[name]) if r[name] != "" else np.nan for r in rows])


def test_boards_identical_to_cli_decode(cli, recording, tmp_path):
    rec = rimu.read(recording)
    rows, counters = decode_csv(cli, recording, tmp_path)
    assert rec["format"] == "rimu"
    b = rec["boards"]
    n = len(rows)
    assert n == 60 * 125 and b["t_s"].shape == (n,)
    assert b["ids"] == ["b1", "b2", "b3", "b4", "b5", "b6"]
    assert b["gyr_radps"].shape == (n, 6, 3) and b["temp_degC"].shape == (n, 6)
    np.testing.assert_array_equal(b["t_s"], column(rows, "t_s"))
    np.testing.assert_array_equal(b["seq"], column(rows, "seq"))
    for k, board in enumerate(b["ids"]):
        for sensor, key in (("gyr", "gyr_radps"), ("acc", "acc_mps2"), ("mag", "mag_uT")):
            for a, axis in enumerate("xyz"):
                np.testing.assert_array_equal(b[key][:, k, a], column(rows, f"{board}.{sensor}.{axis}"),
                                              err_msg=f"{board}.{sensor}.{axis}")
        np.testing.assert_array_equal(b["temp_degC"][:, k], column(rows, f"{board}.temp"))
    for name, value in counters.items():
        assert rec["stats"][name] == int(value), name
    assert rec["stats"]["frames"] == n


def test_references_and_device_info(recording):
    rec = rimu.read(recording)
    info = rec["device_info"]
    assert info["rate_hz"] == 125 and info["has_stim300"] and info["has_ahrs"]
    assert len(info["boards"]) == 6
    stim, ahrs = rec["stim300"], rec["ahrs"]
    assert stim["gyr_radps"].shape == (len(stim["t_s"]), 3) and len(stim["t_s"]) > 1000
    assert (np.diff(stim["t_s"]) > 0).all() and (np.diff(ahrs["t_s"]) > 0).all()
    # static: the STIM300 sees gravity, ~9.8 m/s^2
    assert np.linalg.norm(np.nanmean(stim["acc_mps2"], axis=0)) == pytest.approx(9.8, abs=0.1)
    assert np.isfinite(ahrs["heading_deg"]).all()
    assert rec["gaps"] == [] and rec["annotations"] == []


def test_generic_csv(tmp_path):
    path = tmp_path / "imu.csv"
    write_column_csv(path, [0.5, 0.25, -1.0])
    rec = rimu.read(path, rate=10)
    assert rec["format"] == "csv"
    np.testing.assert_array_equal(rec["imu"]["t_s"], [0, 0.1, 0.2])
    np.testing.assert_array_equal(rec["imu"]["gyr_radps"][:, 0], [0.5, 0.25, -1.0])
    assert np.isnan(rec["imu"]["acc_mps2"]).all()


def test_session_directory_gaps_and_notes(recording, tmp_path):
    session = tmp_path / "session"
    session.mkdir()
    shutil.copy(recording, session / "stream.rimu")
    manifest = {
        "format": "rimu-session", "version": 1, "stream": "stream.rimu", "start_s": 1000.0,
        "complete": True, "bytes": recording.stat().st_size,
        "events": [{"t_s": 1010.5, "kind": "annotation", "text": "gear up", "device_t_s": 10.0}],
        "gaps": [{"start_s": 1020.0, "end_s": 1021.5, "reason": "link lost", "stream_offset": 4096}],
    }
    (session / "manifest.json").write_text(json.dumps(manifest))
    rec = rimu.read(session)
    assert rec["path"] == str(session / "stream.rimu")
    assert rec["gaps"] == [{"start_s": 1020.0, "end_s": 1021.5, "reason": "link lost",
                            "stream_offset": 4096}]
    assert rec["annotations"] == [{"t_s": 1010.5, "device_t_s": 10.0, "text": "gear up"}]
    assert rec["stats"]["frames"] == 60 * 125


def test_arrays_own_their_memory(recording):
    """The arrays outlive the call and the dict (their buffers belong to them)."""
    gyr = rimu.read(recording)["boards"]["gyr_radps"]
    expect = gyr.copy()
    for _ in range(3):
        rimu.read(recording)
    np.testing.assert_array_equal(gyr, expect)
    assert gyr.flags["C_CONTIGUOUS"]


def test_more_boards_later_widens_the_rows(cli, tmp_path):
    """A stream whose later frames carry more boards (two recordings joined): the earlier rows
    are re-laid at the new width with NaN, nothing of either part is lost."""
    rc, config, err = cli("simulate", "--print-config")
    assert rc == 0, err
    cfg = json.loads(config)
    cfg["boards"] = cfg["boards"][:3]
    (tmp_path / "three.json").write_text(json.dumps(cfg))
    three, six, both = tmp_path / "three.rimu", tmp_path / "six.rimu", tmp_path / "both.rimu"
    assert cli("simulate", "--config", tmp_path / "three.json", "--duration", 2, "--out", three)[0] == 0
    assert cli("simulate", "--duration", 2, "--seed", 2, "--out", six)[0] == 0
    both.write_bytes(three.read_bytes() + six.read_bytes())
    a, b, c = (rimu.read(p)["boards"] for p in (three, six, both))
    n = len(a["t_s"])
    assert a["gyr_radps"].shape == (n, 3, 3) and c["gyr_radps"].shape == (n + len(b["t_s"]), 6, 3)
    assert c["ids"] == b["ids"]
    for key in ("gyr_radps", "acc_mps2", "mag_uT", "temp_degC"):
        np.testing.assert_array_equal(c[key][:n, :3], a[key], err_msg=key)
        assert np.isnan(c[key][:n, 3:]).all(), key
        np.testing.assert_array_equal(c[key][n:], b[key], err_msg=key)
    np.testing.assert_array_equal(c["status"][:n, :3], a["status"])
    assert (c["status"][:n, 3:] == 0).all()


def test_device_fused_and_link_stats(cli, data_dir, tmp_path):
    """The emulated firmware's own fused IMU (FUSED) and FIFO counters (LINK_STATS): every
    packet as a row, linked to its sensor frame, and equal to the host's fusion of the same
    frames with the same table to float32 rounding (docs/firmware.md section 6)."""
    rec = data_dir / "firmware" / "qemu-flight-3s.rimu"
    r = rimu.read(rec)
    d, link, b = r["device_fused"], r["link_stats"], r["boards"]
    n = len(d["t_s"])
    assert n == len(b["t_s"]) == 382  # one FUSED per SENSOR_FRAME in this recording
    assert d["gyr_radps"].shape == (n, 3) and d["used"].shape == (n, 3, 3)
    assert np.array_equal(d["frame_seq"], b["seq"])
    assert np.all(np.diff(d["seq"].astype(np.int64)) > 0)
    assert len(link["t_s"]) == 4 and np.all(link["dropped_packets"] == 0)
    assert np.all(np.diff(link["sent_packets"].astype(np.int64)) > 0)

    weights, blob = tmp_path / "w.json", tmp_path / "w.bin"
    assert cli("weights", data_dir / "fusion" / "allan-cube.json", "--method", "inverse-variance",
               "--out", weights)[0] == 0
    assert cli("export", weights, "--format", "blob", "--out", blob)[0] == 0
    crc = int.from_bytes(blob.read_bytes()[-4:], "little")
    with_table = d["weights_crc"] == crc
    assert set(np.unique(d["weights_crc"])) == {0, crc}  # equal weights until the upload
    assert with_table.sum() > 200 and np.all(with_table[np.argmax(with_table):])

    host = rimu.fuse(rec, weights, lever_arm=False, fdi=False)["fused"]
    row = {int(s): i for i, s in enumerate(host["seq"])}
    compared = 0
    for i in np.nonzero(with_table)[0]:
        h = row[int(d["frame_seq"][i])]
        for sensor, board in (("gyr_radps", "gyr_radps"), ("acc_mps2", "acc_mps2"),
                              ("mag_uT", "mag_uT")):
            scale = np.nanmax(np.abs(b[board][i]))
            err = np.abs(d[sensor][i] - host[sensor][h])
            assert np.all(err <= np.ldexp(scale, -20)), (i, sensor, d[sensor][i], host[sensor][h])
        assert np.array_equal(d["used"][i], host["used"][h])
        compared += 1
    assert compared == with_table.sum()


def _same(a, b, where):
    assert a.keys() == b.keys(), where
    for k in a:
        if isinstance(a[k], np.ndarray):
            assert a[k].dtype == b[k].dtype and a[k].shape == b[k].shape, f"{where}.{k}"
            np.testing.assert_array_equal(a[k], b[k], err_msg=f"{where}.{k}")
        else:
            assert a[k] == b[k], f"{where}.{k}"


def test_two_thread_decode_identical_to_one(cli, long_recording, tmp_path):
    """A recording past 8 MiB is decoded in two halves on two threads: every stream, counter
    and event is what one thread gives, and the boards are `rimu decode`'s."""
    one = rimu.read(long_recording, threads=1)
    two = rimu.read(long_recording, threads=2)
    auto = rimu.read(long_recording)
    assert set(one) == set(two) == set(auto)
    assert (one["decode_threads"], two["decode_threads"]) == (1, 2)
    for stream in ("boards", "stim300", "ahrs", "stats"):
        _same(one[stream], two[stream], stream)
        _same(one[stream], auto[stream], stream)
    for key in ("device_info", "events", "gaps", "annotations"):
        assert one[key] == two[key], key
    n = len(two["boards"]["t_s"])
    assert n == 330 * 125
    # the seam (mid-file) leaves no hole or overlap in any stream
    assert (np.diff(two["boards"]["seq"].astype(np.int64)) > 0).all()
    assert (np.diff(two["stim300"]["t_s"]) > 0).all() and (np.diff(two["ahrs"]["t_s"]) > 0).all()
    rows, counters = decode_csv(cli, long_recording, tmp_path)
    assert len(rows) == n
    np.testing.assert_array_equal(two["boards"]["gyr_radps"][:, 5, 2], column(rows, "b6.gyr.z"))
    np.testing.assert_array_equal(two["boards"]["temp_degC"][:, 0], column(rows, "b1.temp"))
    for name, value in counters.items():
        assert two["stats"][name] == int(value), name


def test_two_thread_decode_of_a_damaged_recording(cli, long_recording, tmp_path):
    """Damage at the seam and a truncated end: two threads still give one thread's result."""
    b = bytearray(long_recording.read_bytes())
    mid = len(b) // 2
    b[mid - 500:mid + 800] = bytes((i * 37 + 11) % 256 for i in range(1300))
    path = tmp_path / "damaged.rimu"
    path.write_bytes(bytes(b[:-25]))
    one, two = rimu.read(path, threads=1), rimu.read(path, threads=2)
    for stream in ("boards", "stim300", "ahrs", "stats"):
        _same(one[stream], two[stream], stream)
    assert two["stats"]["crc_errors"] + two["stats"]["skipped_bytes"] > 0


def test_threads_out_of_range(recording):
    with pytest.raises(rimu.Error, match="threads -1 is out of range"):
        rimu.read(recording, threads=-1)
