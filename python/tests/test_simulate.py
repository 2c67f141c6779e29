# SPDX-License-Identifier: GPL-3.0-or-later
"""rimu.simulate: the bytes of `rimu simulate --out` for the same options (truth file too),
the stream as bytes, and the CLI's messages."""
import pytest

import rimu


@pytest.mark.parametrize("options,kwargs", [
    (["--duration", 5, "--seed", 7], {"duration": 5, "seed": 7}),
    (["--profile", "tumble", "--duration", 4, "--rate", 200, "--latitude", 45.5,
      "--fault", "b3.gyr.z:stuck@1", "--fault", "b1.acc:spike@2+0.5:3"],
     {"profile": "tumble", "duration": 4, "rate": 200, "latitude": 45.5,
      "faults": ["b3.gyr.z:stuck@1", "b1.acc:spike@2+0.5:3"]}),
])
def test_bytes_identical_to_cli(cli, tmp_path, options, kwargs):
    a, b = tmp_path / "cli.rimu", tmp_path / "py.rimu"
    ta, tb = tmp_path / "cli-truth.csv", tmp_path / "py-truth.csv"
    rc, _, err = cli("simulate", *options, "--out", a, "--truth", ta)
    assert rc == 0, err
    got = rimu.simulate(b, truth=tb, **kwargs)
    assert b.read_bytes() == a.read_bytes()
    assert tb.read_bytes() == ta.read_bytes()
    assert got["bytes"] == a.stat().st_size and got["path"] == str(b)
    assert got["duration_s"] == kwargs["duration"] and got["rate_hz"] == kwargs.get("rate", 125)
    # the stream in memory is the same bytes, and reads back
    assert rimu.simulate(**kwargs) == a.read_bytes()
    assert rimu.read(b)["stats"]["frames"] == kwargs["duration"] * kwargs.get("rate", 125)


@pytest.mark.parametrize("options,kwargs", [
    (["--profile", "spin"], {"profile": "spin"}),
    (["--duration", "0"], {"duration": 0}),
    (["--rate", "5000"], {"rate": 5000}),
    (["--latitude", "91"], {"latitude": 91}),
    (["--seed", "-1"], {"seed": -1}),
    (["--fault", "b9.gyr.z:stuck@1"], {"faults": ["b9.gyr.z:stuck@1"]}),
    (["--fault", "b1.gyr.z:melt@1"], {"faults": ["b1.gyr.z:melt@1"]}),
    (["--config", "/nonexistent/sim.json"], {"config": "/nonexistent/sim.json"}),
])
def test_messages_are_the_cli_messages(cli, tmp_path, options, kwargs):
    rc, _, err = cli("simulate", *options, "--out", tmp_path / "x.rimu")
    assert rc != 0
    with pytest.raises(rimu.Error) as e:
        rimu.simulate(tmp_path / "y.rimu", **kwargs)
    assert str(e.value) == err.strip()


def test_bad_config_value(cli, tmp_path):
    cfg = tmp_path / "sim.json"
    cfg.write_text('{"boards": "six"}')
    rc, _, err = cli("simulate", "--config", cfg, "--out", tmp_path / "x.rimu")
    assert rc != 0
    with pytest.raises(rimu.Error) as e:
        rimu.simulate(tmp_path / "y.rimu", config=cfg)
    assert str(e.value) == err.strip()
