"""Batch evaluation: input order, thread-count independence, GIL released, grasp overrides."""
import threading
import time

import numpy as np
import pytest

import graspq
from conftest import without_time


def records(results):
    return without_time([q.to_dict() for q in results])


@pytest.mark.parametrize("method", ["support", "brute", "paper", "ellipsoid-partial"])
def test_threads_1_and_2_give_equal_results(method, ellipsoid):
    grasps = ellipsoid.sample_grasps(60 if method == "brute" else 120, contacts=4, seed=11)
    one = ellipsoid.evaluate_batch(grasps, method=method, threads=1)
    two = ellipsoid.evaluate_batch(grasps, method=method, threads=2)
    default = ellipsoid.evaluate_batch(grasps, method=method)
    assert [q.id for q in one] == [g.id for g in grasps]
    assert records(one) == records(two) == records(default)
    assert sum(q.force_closure for q in one) > 5  # the comparison covers force-closure grasps


def test_threads_equal_on_reference_grasps(data_dir):
    obj = graspq.GraspedObject(data_dir / "meshes" / "bunny.off")
    grasps = graspq.read_grasps(data_dir / "reference" / "bunny-mixed.grasps.jsonl")
    assert records(obj.evaluate_batch(grasps, threads=1)) == records(obj.evaluate_batch(grasps, threads=2))


def test_batch_equals_one_by_one(ellipsoid, ellipsoid_grasps):
    batch = ellipsoid.evaluate_batch(ellipsoid_grasps, method="brute", threads=2)
    single = [ellipsoid.evaluate(g, method="brute") for g in ellipsoid_grasps]
    assert records(batch) == records(single)


def test_batch_accepts_pairs_dicts_and_grasps(ellipsoid, ellipsoid_grasps):
    g = ellipsoid_grasps[1]
    results = ellipsoid.evaluate_batch([g, (g.positions, g.normals), g.to_dict(), (g.positions.tolist(), g.normals)])
    assert [q.id for q in results] == ["tripod", "1", "tripod", "3"]
    assert len({(q.q1, q.qows, q.facets_built) for q in results}) == 1
    assert results[0].force_closure


def test_grasp_overrides_friction_and_cone_edges(ellipsoid, ellipsoid_grasps):
    g = ellipsoid_grasps[1]
    own = graspq.Grasp(g.positions, g.normals, id="own", friction=1.0, cone_edges=12)
    a, b = ellipsoid.evaluate_batch([own, g], friction=0.3, cone_edges=6)
    assert (a.friction, a.cone_edges, b.friction, b.cone_edges) == (1.0, 12, 0.3, 6)
    direct = ellipsoid.evaluate(g.positions, g.normals, friction=1.0, cone_edges=12)
    assert (a.q1, a.qows) == (direct.q1, direct.qows)
    assert a.qows > b.qows  # more friction, a better grasp


def test_batch_releases_the_gil(ellipsoid):
    """While a long batch runs on another thread, Python code keeps running on this one."""
    grasps = ellipsoid.sample_grasps(60, contacts=4, seed=5)
    started = threading.Event()

    def work():
        started.set()
        ellipsoid.evaluate_batch(grasps, method="brute", threads=1)

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    started.wait()
    ticks = 0
    while worker.is_alive():
        ticks += 1
        time.sleep(0.001)
    elapsed = time.perf_counter() - start
    assert elapsed > 0.05, "the batch was too short to tell"
    # with the GIL held for the whole batch this thread could not run at all until it ended
    assert ticks >= 10, (ticks, elapsed)


def test_empty_batch(ellipsoid):
    assert ellipsoid.evaluate_batch([]) == []
