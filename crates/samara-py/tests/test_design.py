"""samara.optimize and samara.fit: the command line's results, from Python."""

import json

import pandas as pd
import pytest

import samara
from conftest import run_cli


def test_optimize_matches_the_cli(cli, tmp_path):
    cfg = samara.Config("thesis-geometry")
    o = samara.optimize(cfg, {"geometry.rod.mass_fraction": (0.0, 0.5)})
    run_cli(cli, "optimize", "--preset", "thesis-geometry", "--bounds", "geometry.rod.mass_fraction=0:0.5",
            "--out", tmp_path / "o", "--no-plots")
    theirs = json.loads((tmp_path / "o" / "optimum.json").read_text())
    assert o["feasible"] and o["design"] == theirs["design"]
    assert o["objective_value"] == theirs["objective_value"]
    trace = pd.read_csv(tmp_path / "o" / "trace.csv")
    assert list(o["trace"].columns) == list(trace.columns) and len(o["trace"]) == len(trace)
    with pytest.raises(samara.ConfigError, match="unknown quantity"):
        samara.optimize(cfg, {"geometry.rod.dx": (0, 0.3)}, objective="speed")
    # The old keyword (issue 40, item 14): the same search, with a warning.
    with pytest.warns(DeprecationWarning, match="now bounds"):
        old = samara.optimize(cfg, vary={"geometry.rod.mass_fraction": (0.0, 0.5)})
    assert old["design"] == o["design"]


def test_fit_recovers_synthetic_measurements():
    truth = {"aero.sinusoidal.a": 1.7, "aero.sinusoidal.b": 1.8, "aero.sinusoidal.c": 1.45, "aero.cm": -0.015}
    eq = samara.steady(samara.Config().set("aero.polar", "sinusoidal").update(truth))
    data = {q: (eq[q], s) for q, s in [("w_d", 0.01), ("omega", 0.01), ("beta_deg", 0.1), ("theta_deg", 0.1)]}
    f = samara.fit(samara.Config().set("aero.polar", "sinusoidal"), list(truth), data=data)
    for k, v in zip(f["keys"], f["values"]):
        assert abs(v / truth[k] - 1) < 0.01, (k, v)
    assert f["stable"] and f["verification"]["outcome"] == "autorotating"
    with pytest.raises(samara.ConfigError, match="no such row"):
        samara.fit(samara.Config(), ["aero.cm"], measured="Quercus robur")
