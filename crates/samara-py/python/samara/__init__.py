"""samara: the autorotating descent of winged seeds (maple-type samaras).

A fast, exact simulator with a compiled Rust core. Everything is
non-dimensional (lengths in the maximum chord ``c``, velocities in
``sqrt(g c)``, times in ``sqrt(c/g)``) unless the configuration has a
``[units]`` table, which adds SI columns.

>>> import samara
>>> flight = samara.run(samara.Config("thesis"))
>>> flight.outcome
'autorotating'

Configurations take the same key paths, values and checks as the command
line's ``--preset``, ``--config`` and ``--set``; a bad input raises
:class:`ConfigError` (a ``ValueError``) whose message names the key path.
The GIL is released while samara computes, and Ctrl-C stops a long sweep
or ensemble between points.
"""

from __future__ import annotations

import numbers
import os
import warnings
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Union

from . import _samara
from ._samara import Config, ConfigError, SamaraError, __version__

__all__ = [
    "Config",
    "ConfigError",
    "SamaraError",
    "Flight",
    "inertia",
    "run",
    "steady",
    "continuation",
    "sweep",
    "disperse",
    "optimize",
    "fit",
    "__version__",
]


def _frame(header: Sequence[str], columns: Sequence[Any]):
    import pandas as pd

    return pd.DataFrame(dict(zip(header, columns)), columns=list(header))


class Flight:
    """One simulated descent: what ``samara run`` writes, in memory.

    Attributes
    ----------
    summary : dict
        The ``summary.json`` of the run.
    outcome : str
        ``autorotating``, ``not_autorotating`` or ``diverged``.
    reason : str or None
        Why the seed did not autorotate (or diverged).
    steady : dict or None
        The steady values over the last revolution (``w_d``, ``omega``,
        ``lambda``, ``beta_deg``, ``theta_deg``, ...), or None.
    landing : dict or None
        Where the seed landed, when the run has a release height.
    """

    def __init__(self, raw: Dict[str, Any]):
        self.summary: Dict[str, Any] = raw["summary"]
        self._ts_columns = raw["timeseries_columns"]
        self._ts = raw["timeseries"]
        self._span_columns = raw["span_columns"]
        self._span = raw["span"]
        self._timeseries = None
        self._span_frame = None

    @property
    def outcome(self) -> str:
        return self.summary["outcome"]

    @property
    def reason(self) -> Optional[str]:
        return self.summary.get("reason")

    @property
    def steady(self) -> Optional[Dict[str, Any]]:
        return self.summary.get("steady")

    @property
    def landing(self) -> Optional[Dict[str, Any]]:
        return self.summary.get("landing")

    @property
    def arrays(self) -> Dict[str, Any]:
        """The time series as NumPy arrays by column name (no pandas needed)."""
        return dict(zip(self._ts_columns, self._ts))

    @property
    def timeseries(self):
        """The time series as a pandas DataFrame: the columns and rows of
        ``timeseries.csv`` (a missing value is NaN)."""
        if self._timeseries is None:
            self._timeseries = _frame(self._ts_columns, self._ts)
        return self._timeseries

    @property
    def span(self):
        """The span loads at the end of the run (``span.csv``) as a DataFrame."""
        if self._span_frame is None:
            df = _frame(self._span_columns, self._span)
            df["j"] = df["j"].astype("int64")
            self._span_frame = df
        return self._span_frame

    def __repr__(self) -> str:
        st = self.steady
        tail = (
            f", w_d={st['w_d']:.4f}, omega={st['omega']:.4f}" if st else ""
        )
        return f"<samara.Flight {self.outcome}{tail}>"


def inertia(cfg: Config) -> Dict[str, Any]:
    """Mass properties: masses, CG, inertia tensors and principal axes
    (what ``samara inertia --json`` prints)."""
    return _samara.inertia(cfg)


def run(cfg: Optional[Config] = None) -> Flight:
    """Fly the case (default: the thesis seed) and return its :class:`Flight`."""
    return Flight(_samara.run(cfg if cfg is not None else Config()))


def steady(cfg: Optional[Config] = None, guess_time: float = 30.0) -> Dict[str, Any]:
    """Solve the steady autorotation directly (``samara steady --json``).

    Returns a dict with ``found``; when found, the steady quantities, the
    ``residual``, ``stable``, the ``modes`` and ``eigenvalues`` as a complex
    NumPy array (least damped first); else the ``reason``.
    """
    return _samara.steady(cfg if cfg is not None else Config(), guess_time)


def continuation(
    cfg: Config,
    key: str,
    start: float,
    stop: float,
    *,
    max_points: int = 2000,
    max_step: float = 0.05,
):
    """Follow the steady autorotation along ``key`` from ``start`` to
    ``stop`` (``samara continue --param KEY=START:STOP``).

    Returns the branch (the columns of ``branch.csv``) as a DataFrame; its
    ``attrs["summary"]`` holds ``continuation.json`` (bifurcations, stability
    intervals, end reason).
    """
    raw = _samara.continuation(cfg, key, start, stop, max_points, max_step)
    df = _frame(raw["header"], raw["columns"])
    df.attrs["summary"] = raw["summary"]
    return df


def _grid_spec(grid: Mapping[str, Iterable[Any]], steady: bool) -> Dict[str, Any]:
    return {"grid": {k: list(v) for k, v in grid.items()}, "steady": bool(steady)}


def sweep(
    cfg: Config,
    grid: Mapping[str, Iterable[Any]],
    *,
    steady: bool = False,
    jobs: Optional[int] = None,
    out: Union[str, os.PathLike, None] = None,
):
    """Sweep configuration keys over a full grid, in parallel
    (``samara sweep``): one row per point, the columns of ``results.csv``.

    ``grid`` maps key paths to values, e.g.
    ``{"geometry.rod.dx": np.linspace(0, 0.3, 21)}``; the first key varies
    slowest. ``steady=True`` adds the equilibrium columns ``eq_*``.
    ``jobs`` threads (default: all cores). With ``out``, the sweep is also
    written to that folder and resumes what an interrupted run left there.
    """
    raw = _samara.execute(cfg, "sweep", _grid_spec(grid, steady), jobs, out)
    return _frame(raw["header"], raw["columns"])


def _ensemble_spec(
    n: int,
    vary: Union[Mapping[str, str], Sequence[str], None],
    particle: bool,
    seed: Optional[int],
    beyond: Optional[float],
    accuracy: str = "fast",
) -> Dict[str, Any]:
    # A count, never a float silently truncated (1.5 flights is a mistake).
    if isinstance(n, bool) or not isinstance(n, numbers.Integral):
        raise TypeError(f"n = {n!r}: the number of flights must be a whole number (an int)")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, numbers.Integral)):
        raise TypeError(f"seed = {seed!r}: must be a whole number (an int)")
    return {
        "n": int(n),
        "vary": dict(vary) if isinstance(vary, Mapping) else list(vary or []),
        "particle": bool(particle),
        "seed": seed,
        "beyond": beyond,
        "accuracy": accuracy,
    }


def _landings(raw: Dict[str, Any]):
    df = _frame(raw["header"], raw["columns"])
    df = df.drop(columns=["wall_s"])
    df.attrs["summary"] = raw["summary"]
    return df


def disperse(
    cfg: Config,
    n: int = 1000,
    *,
    vary: Union[Mapping[str, str], Sequence[str], None] = None,
    particle: bool = False,
    seed: Optional[int] = None,
    beyond: Optional[float] = None,
    jobs: Optional[int] = None,
    out: Union[str, os.PathLike, None] = None,
    accuracy: str = "fast",
):
    """Fly an ensemble of ``n`` seeds from ``release.height`` through the
    configured wind (``samara disperse``).

    ``vary`` draws keys per flight: ``{"geometry.rod.dx": "normal(0.1,0.02)"}``
    (``normal(mean,sd)``, ``uniform(a,b)``, ``lognormal(mu,sigma)``).
    Returns the landings (the columns of ``landings.csv``) as a DataFrame;
    ``attrs["summary"]`` holds ``dispersal.json`` (quantiles, fitted kernels).
    ``accuracy="fast"`` (default) flies RK4 at ``dt = 0.25`` (at least 7
    steps a revolution of the steady spin; after 16 revolutions up to 0.3,
    at least 6) on 8 strips of the Gauss rule
    wherever the case keeps the default integrator and strips (a measured
    seed keeps its strips);
    ``"reference"`` flies the case's own (``samara disperse --accuracy``).
    """
    spec = _ensemble_spec(n, vary, particle, seed, beyond, accuracy)
    return _landings(_samara.execute(cfg, "disperse", spec, jobs, out))



def optimize(
    cfg: Config,
    bounds: Optional[Mapping[str, Sequence[float]]] = None,
    *,
    objective: str = "w_d",
    constraints: Sequence[str] = (),
    margin: float = 1e-3,
    scan: int = 0,
    max_iters: int = 200,
    vary: Optional[Mapping[str, Sequence[float]]] = None,
) -> Dict[str, Any]:
    """Find the design with the best objective whose steady autorotation
    is stable with ``margin`` (``samara optimize``).

    ``bounds`` maps keys to ``(lo, hi)`` (``vary=``, its old name, still
    works with a ``DeprecationWarning``: ``vary`` draws per flight in
    :func:`disperse`); ``objective`` is a quantity
    (``w_d``, ``omega``, ``lambda``, ``beta_deg``, ``theta_deg``,
    ``r_gyration``, ``flight_time``), minimised, or maximised with a
    leading ``-``; ``constraints`` are bounds such as ``"beta_deg<30"``.
    Returns ``optimum.json`` as a dict, with ``"trace"``: every evaluation
    as a DataFrame (``trace.csv``).
    """
    if vary is not None:
        warnings.warn(
            "samara.optimize(vary=...) is now bounds=... (vary draws a key per flight in "
            "samara.disperse)",
            DeprecationWarning,
            stacklevel=2,
        )
        if bounds is None:
            bounds = vary
    if bounds is None:
        raise TypeError("optimize() needs bounds: a mapping of keys to (lo, hi)")
    raw = _samara.optimize(
        cfg,
        [(k, float(b[0]), float(b[1])) for k, b in bounds.items()],
        objective,
        list(constraints),
        float(margin),
        int(scan),
        int(max_iters),
    )
    out = dict(raw["optimum"])
    out["trace"] = _frame(raw["header"], raw["columns"])
    return out


def fit(
    cfg: Config,
    free: Sequence[str],
    *,
    measured: Optional[str] = None,
    data: Optional[Mapping[str, Sequence[float]]] = None,
) -> Dict[str, Any]:
    """Fit the ``free`` keys so that the equilibrium matches measured
    steady values (``samara fit``), by weighted least squares.

    ``measured`` names a row of the measured table (``"Acer saccharum"``);
    ``data`` maps quantities to ``(value, sigma)``, e.g.
    ``{"w_d": (2.3, 0.1), "omega": (6.7, 0.3)}``. Returns ``fit.json`` as a
    dict: fitted ``values``, ``std_errors``, ``correlations``, ``residuals``,
    ``stable`` and the ``verification`` by a flight from rest.
    """
    rows = None if data is None else [(q, float(v[0]), float(v[1])) for q, v in data.items()]
    return _samara.fit(cfg, list(free), measured, rows)
