"""Per-grasp work limits (max_points, max_facets, time_limit_ms) and parameter bounds: the same
statuses and messages as `graspq eval`."""
import numpy as np
import pytest

import graspq
from conftest import ELLIPSOID, ELLIPSOID_GRASPS, cli_error

FOUR = (np.array([[0.06, 0, 0], [-0.06, 0, 0], [0, 0.04, 0], [0, 0, 0.03]]),
        np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]))



@pytest.mark.parametrize("flags,kwargs", [
    (["--friction", "1e155"], dict(friction=1e155)),
    (["--cone-edges", "1000000"], dict(cone_edges=1000000)),
    (["--max-facets", "0"], dict(max_facets=0)),
    (["--max-points", "0"], dict(max_points=0)),
    (["--time-limit-ms", "-1"], dict(time_limit_ms=-1.0)),
])
def test_bounds_same_message_as_cli(flags, kwargs, cli, ellipsoid):
    expected = cli_error(cli, "eval", "--mesh", ELLIPSOID, "--grasps", ELLIPSOID_GRASPS, *flags)
    with pytest.raises(graspq.InputError) as error:
        ellipsoid.evaluate(*FOUR, **kwargs)
    assert str(error.value) == expected


@pytest.mark.parametrize("method", ["support", "pqh", "paper", "brute", "ellipsoid-qhull", "ellipsoid-partial"])
def test_limits_are_statuses(method, ellipsoid):
    free = ellipsoid.evaluate(*FOUR, method=method)
    assert free.status == "ok", free.message
    points = ellipsoid.evaluate(*FOUR, method=method, max_points=31)
    assert points.status == "limit_exceeded"
    assert "max_points = 31" in points.message and "--max-points" in points.message
    facets = ellipsoid.evaluate(*FOUR, method=method, max_facets=20)
    assert facets.status == "limit_exceeded", facets.message
    assert "max_facets = 20" in facets.message
    timed = ellipsoid.evaluate(*FOUR, method=method, time_limit_ms=1e-6)
    assert timed.status == "time_limit", timed.message
    batch = ellipsoid.evaluate_batch([FOUR, FOUR], method=method, max_facets=20)
    assert [q.status for q in batch] == ["limit_exceeded"] * 2
