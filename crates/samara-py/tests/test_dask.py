"""samara.dask on a two-worker LocalCluster returns exactly the local result."""

import numpy as np
import pandas as pd
import pytest

import samara

from dask.distributed import Client, LocalCluster  # noqa: E402

import samara.dask  # noqa: E402


@pytest.fixture(scope="module")
def client():
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    with Client(cluster) as c:
        yield c
    cluster.close()


def test_dask_sweep_is_the_local_sweep(client):
    cfg = samara.Config("thesis-geometry")
    grid = {"geometry.rod.dx": np.linspace(0, 0.3, 7), "geometry.rod.mass_fraction": [0.1, 0.2, 0.3]}
    local = samara.sweep(cfg, grid, steady=True)
    remote = samara.dask.sweep(cfg, grid, steady=True, client=client, chunk=4)
    assert len(client.scheduler_info()["workers"]) == 2
    pd.testing.assert_frame_equal(
        remote.drop(columns=["wall_s"]), local.drop(columns=["wall_s"]), check_exact=True
    )


def test_dask_disperse_is_the_local_disperse(client):
    cfg = samara.Config().update(
        {"release.height": 30.0, "wind.model": "uniform", "wind.speed": 0.5, "wind.turbulence": "ou", "wind.sigma_u": 0.3, "wind.sigma_v": 0.3, "wind.sigma_w": 0.3}
    )
    local = samara.disperse(cfg, 24)
    remote = samara.dask.disperse(cfg, 24, client=client, chunk=5)
    pd.testing.assert_frame_equal(remote, local, check_exact=True)
    assert remote.attrs["summary"] == local.attrs["summary"]
