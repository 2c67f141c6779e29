# SPDX-License-Identifier: GPL-3.0-or-later
"""rimu.weights: the weight table `rimu weights --out` writes for the same Allan JSON, the
predicted fused noise, and the CLI's refusals and messages."""
import json

import numpy as np
import pytest

import rimu


@pytest.fixture(scope="module")
def allan_json(tmp_path_factory, cli):
    d = tmp_path_factory.mktemp("weights")
    rec, out = d / "static.rimu", d / "allan.json"
    assert cli("simulate", "--duration", 120, "--seed", 5, "--out", rec)[0] == 0
    rc, _, err = cli("allan", rec, "--json", out)
    assert rc == 0, err
    return out


@pytest.fixture(scope="module")
def marked_allan_json(allan_json, tmp_path_factory):
    """The static document with b1.gyr.x's N marked inconsistent, as the fit marks a term whose
    model leaves the data's band (docs/allan-json.md)."""
    doc = json.loads(allan_json.read_text())
    (channel,) = [c for c in doc["channels"] if c["name"] == "b1.gyr.x"]
    channel["params"]["N"]["inconsistent"] = True
    channel["params"]["N"]["note"] = "marked by the test"
    out = tmp_path_factory.mktemp("marked") / "allan.json"
    out.write_text(json.dumps(doc))
    return out


def without_time(table):
    return {k: v for k, v in table.items() if k != "created_utc"}


@pytest.mark.parametrize("method", ["inverse-variance", "equal"])
def test_table_identical_to_cli(cli, allan_json, tmp_path, method):
    out = tmp_path / "w.json"
    rc, _, err = cli("weights", allan_json, "--method", method, "--batch", "B7", "--exclude", "b2",
                     "--out", out)
    assert rc == 0, err
    got = rimu.weights(allan_json, method, batch="B7", exclude=["b2"])
    assert without_time(got["table"]) == without_time(json.loads(out.read_text()))
    assert got["method"] == method and got["excluded"] == ["b2"]
    assert got["boards"] == ["b1", "b2", "b3", "b4", "b5", "b6"]
    assert got["warning"] == ""


def test_predicted_inverse_variance_noise(allan_json):
    got = rimu.weights(allan_json, "inverse-variance")
    table = got["table"]
    predicted = got["predicted"]["inverse-variance"]["gyr"]["x"]["N"]
    # N_fused = (sum N_i^-2)^-1/2 over the boards' body-x gyro N (docs/fusion.md)
    n = np.array([axes[0]["N"] for axes in table["sensors"]["gyr"]["noise"]])
    assert n.shape == (6,)
    assert predicted == pytest.approx(np.sum(n ** -2) ** -0.5, rel=1e-12)
    best = got["best_board"]["gyr"]["x"]["N"]
    assert best["board"] in got["boards"]
    # fusing six boards beats the best one and cannot beat the sqrt(n) bound
    assert best["sqrt_n_bound"] * (1 - 1e-12) <= predicted < best["value"]
    eq = got["predicted"]["equal"]["gyr"]["x"]["N"]
    assert predicted <= eq


def test_refuses_inconsistent_parameters_like_the_cli(cli, marked_allan_json):
    rc, _, err = cli("weights", marked_allan_json, "--method", "inverse-variance")
    assert rc != 0
    want = [line for line in err.splitlines() if line.startswith("rimu weights: refused:")]
    assert len(want) == 1 and "b1.gyr.x N (fit: marked by the test)" in want[0]
    with pytest.raises(rimu.Error) as e:
        rimu.weights(marked_allan_json, "inverse-variance")
    assert str(e.value) == want[0]
    # equal weights rest on no parameter: not refused
    assert rimu.weights(marked_allan_json, "equal")["warning"] == ""
    # accept_readout: the CLI's warning, and the table of --accept-readout --out
    out = marked_allan_json.parent / "w.json"
    rc, _, err = cli("weights", marked_allan_json, "--method", "inverse-variance", "--accept-readout",
                     "--out", out)
    assert rc == 0, err
    got = rimu.weights(marked_allan_json, "inverse-variance", accept_readout=True)
    assert err.splitlines() == ["rimu weights: warning: " + got["warning"]]
    assert without_time(got["table"]) == without_time(json.loads(out.read_text()))


@pytest.mark.parametrize("args,kwargs", [
    (["--method", "best"], {"method": "best"}),
    (["--method", "equal", "--exclude", "b9"], {"method": "equal", "exclude": ["b9"]}),
    (["--method", "equal", "--exclude", "b1,b2,b3,b4,b5,b6"],
     {"method": "equal", "exclude": ["b1", "b2", "b3", "b4", "b5", "b6"]}),
    (["--method", "equal", "--mounting", "/nonexistent/m.json"],
     {"method": "equal", "mounting": "/nonexistent/m.json"}),
])
def test_messages_are_the_cli_messages(cli, allan_json, args, kwargs):
    rc, _, err = cli("weights", allan_json, *args)
    assert rc != 0
    with pytest.raises(rimu.Error) as e:
        rimu.weights(allan_json, **kwargs)
    assert str(e.value) == err.strip()


def test_missing_and_bad_file(cli, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"channels": 3}')
    for path in (tmp_path / "missing.json", bad):
        rc, _, err = cli("weights", path, "--method", "equal")
        assert rc != 0
        with pytest.raises(rimu.Error) as e:
            rimu.weights(path, "equal")
        assert str(e.value) == err.strip()
