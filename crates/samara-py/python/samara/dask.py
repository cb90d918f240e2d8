"""Sweeps and ensembles on a Dask cluster.

The points are cut into chunks; each chunk is one task computed by the
compiled core on a worker (a ``LocalCluster``, or a
``dask_jobqueue.SLURMCluster`` on a cluster), and the rows come back in
point order, so the result is exactly the local call's::

    from dask.distributed import Client, LocalCluster
    import samara, samara.dask

    with Client(LocalCluster(n_workers=2, threads_per_worker=1)) as client:
        df = samara.dask.sweep(samara.Config("thesis"),
                               {"geometry.rod.dx": np.linspace(0, 0.3, 61)},
                               client=client)

Needs ``dask[distributed]`` (``pip install "samara[dask]"``).
"""

from __future__ import annotations

from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

from . import Config, _ensemble_spec, _frame, _grid_spec, _landings, _samara

__all__ = ["sweep", "disperse"]


def _chunk_rows(
    cfg: Config, kind: str, spec: Dict[str, Any], indices: List[int], jobs: Optional[int]
) -> List[List[str]]:
    return _samara.rows(cfg, kind, spec, indices, jobs)


def _client(client):
    if client is not None:
        return client
    from dask.distributed import get_client

    # The client of the current context (raises a clear ValueError if none).
    return get_client()


def _map(cfg, kind, spec, client, chunk, jobs):
    n, header = _samara.plan(cfg, kind, spec)
    client = _client(client)
    if chunk is None:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        # A few chunks per worker: balance without a task per point.
        chunk = max(1, -(-n // (4 * workers)))
    if int(chunk) < 1:
        raise ValueError(f"chunk = {chunk}: must be >= 1")
    chunk = int(chunk)
    parts = [list(range(i, min(i + chunk, n))) for i in range(0, n, chunk)]
    futures = client.map(
        _chunk_rows,
        [cfg] * len(parts),
        [kind] * len(parts),
        [spec] * len(parts),
        parts,
        [jobs] * len(parts),
        pure=False,
    )
    rows: List[List[str]] = []
    for part in client.gather(futures):
        rows.extend(part)
    return header, rows


def sweep(
    cfg: Config,
    grid: Mapping[str, Iterable[Any]],
    *,
    steady: bool = False,
    client=None,
    chunk: Optional[int] = None,
    jobs: Optional[int] = 1,
    accuracy: str = "fast",
):
    """:func:`samara.sweep` on the workers of a ``dask.distributed`` client
    (default: the current one). ``chunk`` points per task (default: about
    four tasks per worker); ``jobs`` threads per task (default 1: let Dask
    place one task per worker thread)."""
    spec = _grid_spec(grid, steady)
    header, rows = _map(cfg, "sweep", spec, client, chunk, jobs)
    return _frame(header, _samara.table(header, rows))


def disperse(
    cfg: Config,
    n: int = 1000,
    *,
    vary: Union[Mapping[str, str], Sequence[str], None] = None,
    particle: bool = False,
    seed: Optional[int] = None,
    beyond: Optional[float] = None,
    client=None,
    chunk: Optional[int] = None,
    jobs: Optional[int] = 1,
    accuracy: str = "fast",
):
    """:func:`samara.disperse` on the workers of a ``dask.distributed``
    client; the same landings and summary as the local call."""
    spec = _ensemble_spec(n, vary, particle, seed, beyond, accuracy)
    header, rows = _map(cfg, "disperse", spec, client, chunk, jobs)
    summary = _samara.dispersal_summary(cfg, spec, header, rows)
    return _landings(
        {"header": header, "columns": _samara.table(header, rows), "summary": summary}
    )
