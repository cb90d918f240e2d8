"""The Python API against the command line it wraps: the same numbers to
the last digit, the same tables, the same errors."""

import json
import pickle
import threading
import time

import numpy as np
import pandas as pd
import pytest

import samara
from conftest import run_cli


def test_run_matches_the_cli_to_the_last_digit(cli, tmp_path):
    run_cli(cli, "run", "--out", tmp_path / "r", "--quiet", "--no-plots")
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    flight = samara.run(samara.Config("thesis"))
    assert flight.outcome == "autorotating" == summary["outcome"]
    for k in ("w_d", "omega", "lambda", "beta_deg", "theta_deg"):
        assert flight.steady[k] == summary["steady"][k], k
    # The thesis table 3.1 value the CLI compares with (w_d = 2.794).
    assert abs(flight.steady["w_d"] - 2.794) < 0.01

    csv = pd.read_csv(tmp_path / "r" / "timeseries.csv")
    ts = flight.timeseries
    assert list(ts.columns) == list(csv.columns)
    assert len(ts) == len(csv) == 6001
    pd.testing.assert_frame_equal(ts, csv, check_exact=True)

    span = pd.read_csv(tmp_path / "r" / "span.csv")
    pd.testing.assert_frame_equal(flight.span, span, check_exact=True)


def test_four_threads_at_once_give_the_single_thread_results():
    # Issue 41, item 4: the core releases the GIL while it flies, so these
    # four runs fly at once; no state is shared between them (the model is
    # immutable, the panic guard and the column cache are thread-safe),
    # and each gives the single-thread flight to the last bit.
    from concurrent.futures import ThreadPoolExecutor

    cfg = samara.Config("thesis")
    one = samara.run(cfg)
    with ThreadPoolExecutor(4) as pool:
        many = list(pool.map(lambda _: samara.run(cfg), range(4)))
    for f in many:
        assert f.steady == one.steady
        pd.testing.assert_frame_equal(f.timeseries, one.timeseries, check_exact=True)


def test_si_columns_follow_units(cli, tmp_path):
    cfg = samara.Config().set("units.chord_m", 0.02).set("integrator.t_end", 5.0)
    flight = samara.run(cfg)
    assert "w_d_m_s" in flight.timeseries.columns
    g, c = cfg.get("units.g"), 0.02
    ts = flight.timeseries
    np.testing.assert_allclose(ts["w_d_m_s"], ts["w_d"] * np.sqrt(g * c), rtol=1e-12)


def test_bad_keys_and_values_raise_config_error_naming_them():
    with pytest.raises(samara.ConfigError, match=r"^geometry\.rod\.nope: unknown key"):
        samara.Config().set("geometry.rod.nope", 1)
    assert issubclass(samara.ConfigError, ValueError)
    with pytest.raises(samara.ConfigError, match=r"geometry\.rod\.dx"):
        samara.Config().set("geometry.rod.dx", "far")
    with pytest.raises(samara.ConfigError, match=r"fluid\.density_ratio"):
        samara.Config().set("fluid.density_ratio", -3.0)
    with pytest.raises(samara.ConfigError, match="unknown preset"):
        samara.Config("maple")
    with pytest.raises(samara.ConfigError, match=r"colour: unknown key"):
        samara.Config(values={"colour": 3})
    with pytest.raises(samara.ConfigError, match="not valid TOML"):
        samara.Config(toml="[geometry\n")
    with pytest.raises(samara.ConfigError, match=r"^--grid|geometry\.nope"):
        samara.sweep(samara.Config(), {"geometry.nope": [1.0]})
    # A failed set leaves the config as it was.
    cfg = samara.Config().set("geometry.rod.dx", 0.1)
    with pytest.raises(samara.ConfigError):
        cfg.set("geometry.rod.dx", "x")
    assert cfg.get("geometry.rod.dx") == 0.1


def test_the_terms_declared_in_their_own_files_reach_python():
    # The optional terms register their switches from their own files
    # (issue 41); the extension module must carry every one of them.
    plus = samara.Config("samara-plus")
    for key in ["aero.nut_drag", "aero.rod_drag", "aero.spanwise_friction"]:
        assert plus.get(key) is True, key
        assert samara.Config().get(key) is False, key
    assert samara.Config().get("aero.nut_cd") == 0.5
    with pytest.raises(samara.ConfigError, match=r"^aero\.nut_cd = -1"):
        samara.Config().set("aero.nut_cd", -1.0)
    with pytest.raises(samara.ConfigError, match=r"^aero\.nut_dreg: unknown key"):
        samara.Config().set("aero.nut_dreg", True)


def test_config_sources_round_trip(tmp_path):
    cfg = samara.Config("thesis-geometry").set("geometry.rod.dx", 0.05).set("aero.polar", "sinusoidal")
    assert cfg.get("mass.inertia") == "geometry"
    assert samara.Config(toml=cfg.to_toml()) == cfg
    (tmp_path / "case.toml").write_text(cfg.to_toml())
    assert samara.Config(file=tmp_path / "case.toml") == cfg
    assert samara.Config(values=cfg.to_dict()) == cfg
    assert pickle.loads(pickle.dumps(cfg)) == cfg
    other = cfg.copy().set("geometry.rod.dx", 0.2)
    assert cfg.get("geometry.rod.dx") == 0.05 and other.get("geometry.rod.dx") == 0.2


def test_inertia_matches_the_cli(cli):
    ours = samara.inertia(samara.Config("thesis-geometry"))
    theirs = json.loads(run_cli(cli, "inertia", "--preset", "thesis-geometry", "--json"))
    assert ours == theirs


def test_steady_matches_the_cli(cli):
    ours = samara.steady(samara.Config())
    theirs = json.loads(run_cli(cli, "steady", "--json"))
    assert ours["found"] and theirs["found"]
    assert ours["w_d"] == theirs["w_d"] and ours["stable"] == theirs["stable"]
    ev = ours["eigenvalues"]
    assert ev.dtype == np.complex128
    np.testing.assert_array_equal(ev.real, [e[0] for e in theirs["eigenvalues"]])
    np.testing.assert_array_equal(ev.imag, [e[1] for e in theirs["eigenvalues"]])


def test_continuation_matches_the_cli(cli, tmp_path):
    cfg = samara.Config("thesis-geometry")
    df = samara.continuation(cfg, "geometry.rod.mass_fraction", 0.0, 0.3)
    run_cli(
        cli, "continue", "--preset", "thesis-geometry",
        "--param", "geometry.rod.mass_fraction=0:0.3", "--out", tmp_path / "c", "--no-plots", "--quiet",
    )
    branch = pd.read_csv(tmp_path / "c" / "branch.csv")
    pd.testing.assert_frame_equal(df, branch, check_exact=True)
    cont = json.loads((tmp_path / "c" / "continuation.json").read_text())
    assert df.attrs["summary"]["bifurcations"] == cont["bifurcations"]


def _results(path):
    return pd.read_csv(path).drop(columns=["wall_s"])


def test_sweep_equals_the_cli_results(cli, tmp_path):
    cfg = samara.Config("thesis-geometry")
    grid = {"geometry.rod.dx": np.linspace(0, 0.3, 4), "geometry.rod.mass_fraction": [0.1, 0.3]}
    df = samara.sweep(cfg, grid, steady=True)
    run_cli(
        cli, "sweep", "--preset", "thesis-geometry", "--grid", "geometry.rod.dx=0:0.3:4",
        "--list", "geometry.rod.mass_fraction=0.1,0.3", "--steady",
        "--out", tmp_path / "s", "--quiet", "--no-plots",
    )
    csv = _results(tmp_path / "s" / "results.csv")
    assert list(df.columns) == list(csv.columns) + ["wall_s"]
    pd.testing.assert_frame_equal(df.drop(columns=["wall_s"]), csv, check_exact=True)
    # Into a folder: the same rows, and the folder is a resumable sweep.
    df2 = samara.sweep(cfg, grid, steady=True, out=tmp_path / "py")
    pd.testing.assert_frame_equal(df2.drop(columns=["wall_s"]), csv, check_exact=True)
    pd.testing.assert_frame_equal(_results(tmp_path / "py" / "results.csv"), csv, check_exact=True)


def test_the_gil_is_released_while_a_sweep_computes():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        begin = time.perf_counter()
        samara.sweep(samara.Config(), {"geometry.rod.dx": np.linspace(0, 0.3, 40)}, jobs=1)
        end = time.perf_counter()
    finally:
        stop.set()
        t.join()
    during = [x for x in ticks if begin < x < end]
    # With the GIL held the thread could not tick at all during the sweep.
    assert end - begin > 0.05
    assert len(during) > 10, (len(during), end - begin)


@pytest.fixture
def python_sigint():
    # A process started in the background by a non-interactive shell
    # ignores SIGINT, and then interrupt_main() does nothing: give Python
    # its own Ctrl-C handler for the test, as an interactive session has.
    import signal

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_ctrl_c_stops_a_long_sweep_and_what_finished_resumes(tmp_path, python_sigint):
    import _thread

    cfg = samara.Config("thesis-geometry")
    n = 1000
    grid = {"geometry.rod.dx": np.linspace(0, 0.3, n)}
    results = tmp_path / "s" / "results.csv"
    sent = []

    # Ctrl-C once the sweep has written its first row: the sweep is then
    # surely running, however fast the machine (a fixed delay was not).
    def interrupt_after_the_first_row():
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            try:
                with open(results) as f:
                    if sum(1 for _ in f) >= 2:
                        break
            except FileNotFoundError:
                pass
            time.sleep(0.002)
        sent.append(time.perf_counter())
        _thread.interrupt_main()

    watcher = threading.Thread(target=interrupt_after_the_first_row, daemon=True)
    watcher.start()
    with pytest.raises(KeyboardInterrupt):
        samara.sweep(cfg, grid, jobs=1, out=tmp_path / "s")
    stopped = time.perf_counter() - sent[0]
    watcher.join()
    done = pd.read_csv(results)
    assert 0 < len(done) < n, len(done)
    print(f"stopped {stopped:.3f} s after Ctrl-C with {len(done)} of {n} points")
    # Resume: the same folder finishes the rest, and equals a fresh sweep.
    full = samara.sweep(cfg, grid, out=tmp_path / "s")
    assert len(full) == n
    fresh = samara.sweep(cfg, grid)
    pd.testing.assert_frame_equal(full.drop(columns=["wall_s"]), fresh.drop(columns=["wall_s"]), check_exact=True)


ENSEMBLE = [
    ("release.height", 40.0),
    ("wind.model", "log"),
    ("wind.u_star", 0.55),
    ("wind.turbulence", "ou"),
]


def _ensemble_cfg():
    # Together: wind.model = "log" needs wind.u_star > 0.
    return samara.Config().update(dict(ENSEMBLE))


def test_disperse_equals_the_cli(cli, tmp_path):
    df = samara.disperse(_ensemble_cfg(), 30, vary={"geometry.rod.dx": "uniform(0,0.1)"})
    sets = [a for k, v in ENSEMBLE for a in ("--set", f"{k}={v}")]
    run_cli(
        cli, "disperse", "--n", 30, "--vary", "geometry.rod.dx=uniform(0,0.1)", *sets,
        "--out", tmp_path / "d", "--quiet", "--no-plots",
    )
    landings = pd.read_csv(tmp_path / "d" / "landings.csv")
    pd.testing.assert_frame_equal(df, landings, check_exact=True)
    summary = json.loads((tmp_path / "d" / "dispersal.json").read_text())
    summary.pop("command")
    assert df.attrs["summary"] == summary
    with pytest.raises(samara.ConfigError, match=r"release\.height"):
        samara.disperse(samara.Config(), 10)


def test_disperse_accuracy_is_the_cli_default_and_reference_flies_the_case(cli, tmp_path):
    # The CLI's default is `--accuracy fast`, and so is Python's; reference
    # flies the case's own step and strips and lands within the budget.
    fast = samara.disperse(_ensemble_cfg(), 12)
    ref = samara.disperse(_ensemble_cfg(), 12, accuracy="reference")
    assert fast.attrs["summary"]["accuracy"] == "fast"
    assert 'integrator.method="rk4"' in fast.attrs["summary"]["accuracy_sets"]
    assert ref.attrs["summary"]["accuracy"] == "reference"
    assert ref.attrs["summary"]["accuracy_sets"] == []
    rel = ((fast["distance"] - ref["distance"]).abs() / ref["distance"]).median()
    assert rel < 1e-3, rel
    with pytest.raises(samara.ConfigError, match="--accuracy"):
        samara.disperse(_ensemble_cfg(), 3, accuracy="quick")


def test_a_measured_seed_flies_from_python_as_from_the_cli(cli, tmp_path):
    """The README's measured seed (docs/MODEL.md §13): `samara seed` writes
    seed.toml; Python reads it and gets the CLI's numbers, SI included."""
    import pathlib

    seeds = pathlib.Path(__file__).resolve().parents[3] / "examples" / "seeds"
    out = tmp_path / "seed"
    run_cli(
        cli, "seed", "--outline", str(seeds / "sycamore-a.csv"), "--mass-mg", "232",
        "--nut-length-mm", "10", "--nut-width-mm", "7", "--nut-thickness-mm", "4.5",
        "--nut-mass-mg", "140", "--vein-diameter-mm", "0.8", "--vein-share", "0.7",
        "--no-plots", "--out", str(out),
    )
    cfg = samara.Config(file=str(out / "seed.toml"))
    assert cfg.get("units.chord_m") == pytest.approx(0.01539, abs=1e-5)
    ours = samara.inertia(cfg)
    theirs = json.loads(run_cli(cli, "inertia", "--json", "--config", str(out / "seed.toml")))
    assert ours == theirs and ours["si"]["mass_mg"] == pytest.approx(232.0)
    st = samara.steady(cfg)
    cli_st = json.loads(run_cli(cli, "steady", "--json", "--config", str(out / "seed.toml")))
    assert st["w_d"] == cli_st["w_d"]
    assert st["groups"]["descent_factor"] == cli_st["groups"]["descent_factor"]
    # A sweep over a measured quantity.
    cfg.set("measured.nut_mass_mg", 150.0)
    assert samara.inertia(cfg)["si"]["nut_mass_mg"] == pytest.approx(150.0)


def test_disperse_refuses_a_fractional_count_and_a_seed_past_2_63_without_hanging():
    # Issue 24 items 10 and 20: a float count is a type error, not one
    # truncated flight; a seed past 2^63 is refused by the planner (it used
    # to panic in a worker and hang the interpreter).
    cfg = samara.Config().set("release.height", 20)
    with pytest.raises(TypeError, match="whole number"):
        samara.disperse(cfg, 1.5)
    started = time.monotonic()
    with pytest.raises(samara.ConfigError, match="2\\^63"):
        samara.disperse(cfg, 3, seed=2**63)
    assert time.monotonic() - started < 30


def test_a_rotor_flies_from_python_as_from_the_cli(cli):
    """Two coned thesis wings (docs/MODEL.md §14): the same mass properties
    and equilibrium as the command line, spinning about the nut's axis."""
    sets = ["rotor.wings=2", "rotor.dihedral_deg=15"]
    cfg = samara.Config("thesis-geometry").set("rotor.wings", 2).set("rotor.dihedral_deg", 15.0)
    args = ["--preset", "thesis-geometry"] + [a for s in sets for a in ("--set", s)]
    assert samara.inertia(cfg) == json.loads(run_cli(cli, "inertia", *args, "--json"))
    ours = samara.steady(cfg)
    theirs = json.loads(run_cli(cli, "steady", *args, "--json"))
    assert ours["found"] and ours["w_d"] == theirs["w_d"]
    assert abs(ours["beta_deg"] - 15.0) < 1e-7 and abs(ours["theta_deg"]) < 1e-7
    with pytest.raises(samara.ConfigError, match="rotor.wings = 3"):
        samara.run(samara.Config("thesis-geometry").set("rotor.wings", 3))
