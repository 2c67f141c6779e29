# SPDX-License-Identifier: GPL-3.0-or-later
"""Shared fixtures of the module's tests: the rimu command line of the same build tree
(RIMU_CLI, set by ctest), the reference data (RIMU_TEST_DATA) and a simulated recording."""
import os
import pathlib
import subprocess
import threading
import time

import numpy as np
import pytest

import rimu  # noqa: F401  (fails the collection early when the module is not on PYTHONPATH)


def _env_path(name):
    value = os.environ.get(name)
    if not value:
        pytest.fail(f"{name} is not set (run the tests through ctest -L python)")
    return pathlib.Path(value)


@pytest.fixture(scope="session")
def cli():
    """Runs the rimu command line; returns (exit code, stdout, stderr)."""
    exe = _env_path("RIMU_CLI")
    # In a sanitizer tree ctest preloads the shared ASan runtime for python3;
    # the command line has its own (static) one and must not get both.
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}

    def run(*args):
        p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, timeout=600,
                           env=env)
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def data_dir():
    return _env_path("RIMU_TEST_DATA")


@pytest.fixture(scope="session")
def recording(tmp_path_factory, cli):
    """A 60 s static recording of the simulated cube (six boards, STIM300, AHRS)."""
    path = tmp_path_factory.mktemp("sim") / "static60.rimu"
    rc, _, err = cli("simulate", "--duration", 60, "--seed", 5, "--out", path)
    assert rc == 0, err
    return path


@pytest.fixture(scope="session")
def long_recording(tmp_path_factory, cli):
    """330 s of the cube (~10 MB): long enough for rimu.read's two-thread decode (8 MiB)."""
    path = tmp_path_factory.mktemp("long") / "long.rimu"
    rc, _, err = cli("simulate", "--duration", 330, "--seed", 5, "--out", path)
    assert rc == 0, err
    assert path.stat().st_size > 8 << 20
    return path


def write_column_csv(path, x, header="gyr_x"):
    """One channel as a generic CSV without a time column, every double exact (repr)."""
    with open(path, "w") as f:
        f.write(header + "\n")
        f.write("\n".join(repr(float(v)) for v in x))
        f.write("\n")


def white_gyro(n, sigma=1e-3, bias=0.01, seed=1):
    rng = np.random.default_rng(seed)
    return bias + sigma * rng.standard_normal(n)


def ticks_while(work):
    """Runs work() in another thread and counts how often this one gets to run meanwhile (every
    1 ms at most): a handful when work holds the GIL throughout, hundreds when it releases it."""
    ticks, done = [], threading.Event()

    def run():
        work()
        done.set()

    t = threading.Thread(target=run)
    t.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        done.wait(0.001)
    t.join()
    return len(ticks)
