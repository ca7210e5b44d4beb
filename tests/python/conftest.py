"""Fixtures of the Python module's tests: a small sampled inchworm space and its compressed file."""
import os

import numpy as np
import pytest

import cspz

TOOL = os.environ.get("CSPZ_TOOL", "cspz")


@pytest.fixture(scope="session")
def space():
    """The 3-joint inchworm, 13 samples a joint (15 degree steps): (field, forbidden, axes)."""
    return cspz.sample(robot="inchworm", dof=3, samples=13)


@pytest.fixture(scope="session")
def map_path(space, tmp_path_factory):
    """The space compressed at a normalised max error of 1e-3 with the lossless mask."""
    field, forbidden, axes = space
    path = str(tmp_path_factory.mktemp("map") / "map.cspz")
    cspz.compress(field, forbidden, axes, path, max_error=1e-3)
    return path


def voxel_angles(axes, index):
    """The angles (N, rank) of voxels `index` (N, rank), from the axes alone."""
    lo = np.array([a[0] for a in axes])
    hi = np.array([a[1] for a in axes])
    n = np.array([a[2] for a in axes])
    return lo + np.asarray(index) * (hi - lo) / (n - 1)


def random_angles(axes, count, seed):
    rng = np.random.default_rng(seed)
    lo = np.array([a[0] for a in axes])
    hi = np.array([a[1] for a in axes])
    return lo + rng.random((count, len(axes))) * (hi - lo)
