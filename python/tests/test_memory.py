# SPDX-License-Identifier: GPL-3.0-or-later
"""Reference counting and memory: 10 000 calls do not grow the process, the input's
reference count is unchanged, and errors leak nothing either."""
import gc
import resource
import sys

import numpy as np

import rimu
from conftest import white_gyro


def rss_kib():
    # Current resident set (ru_maxrss is the peak; /proc gives the current value).
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize() // 1024


def loop(fn, calls=10_000):
    for _ in range(200):  # warm-up: allocator pools, caches, first-use imports
        fn()
    gc.collect()
    before = rss_kib()
    for _ in range(calls):
        fn()
    gc.collect()
    return rss_kib() - before


def test_allan_loop_does_not_grow():
    x = white_gyro(2_000)
    refs = sys.getrefcount(x)
    grown = loop(lambda: rimu.allan(x, 100.0))
    assert sys.getrefcount(x) == refs
    # a leak of the result arrays alone would be 10 000 x ~1 KiB = ~10 MiB
    assert grown < 2048, f"RSS grew by {grown} KiB over 10 000 calls"


def test_noise_params_loop_does_not_grow():
    x = white_gyro(2_000)
    grown = loop(lambda: rimu.noise_params(x, 100.0), calls=10_000)
    assert grown < 2048, f"RSS grew by {grown} KiB over 10 000 calls"


def test_errors_do_not_leak():
    x = white_gyro(1_000)

    def bad():
        try:
            rimu.allan(x, 100.0, taus="weekly")
        except rimu.Error:
            pass

    refs = sys.getrefcount(x)
    grown = loop(bad)
    assert sys.getrefcount(x) == refs
    assert grown < 1024, f"RSS grew by {grown} KiB over 10 000 failing calls"


def test_read_loop_does_not_grow(tmp_path):
    path = tmp_path / "imu.csv"
    path.write_text("gyr_x\n" + "\n".join(str(v) for v in np.arange(500) * 1e-3) + "\n")
    grown = loop(lambda: rimu.read(path, rate=100))
    assert grown < 2048, f"RSS grew by {grown} KiB over 10 000 calls"


def test_calibrate_loop_does_not_grow(tmp_path):
    """A 5 s static recording (625 frames, about 2 ms a call), gyro bias without a reference:
    the whole run (decode, poses, fit, JSON, header, the result dict) 10 000 times."""
    path = tmp_path / "static5.rimu"
    rimu.simulate(path, duration=5, seed=3)
    path_refs = sys.getrefcount(path)
    grown = loop(lambda: rimu.calibrate("gyro", path, reference="none", min_pose=1, latitude=45))
    assert sys.getrefcount(path) == path_refs
    # a leak of the recording alone would be 10 000 x ~270 KiB; of the result dict ~10 000 x 10 KiB
    assert grown < 2048, f"RSS grew by {grown} KiB over 10 000 calls"


def test_calibrate_errors_do_not_leak(tmp_path):
    path = tmp_path / "static5.rimu"
    rimu.simulate(path, duration=5, seed=3)

    def bad():  # refused after decoding and detecting the poses: 1 pose, accel needs 9
        try:
            rimu.calibrate("accel", path, latitude=45)
        except rimu.Error:
            pass

    grown = loop(bad, calls=2_000)
    assert grown < 1024, f"RSS grew by {grown} KiB over 2 000 failing calls"


def test_read_loop_does_not_grow(long_recording):
    """rimu.read keeps freed arrays' memory for the next read (at most 1 GiB): reading the same
    10 MB recording again and again holds the process at one read's worth."""
    def once():
        rimu.read(long_recording)

    for _ in range(4):
        once()
    gc.collect()
    before = rss_kib()
    for _ in range(30):
        once()
    gc.collect()
    grown = rss_kib() - before
    assert grown < 16 * 1024, f"RSS grew by {grown} KiB over 30 reads"
