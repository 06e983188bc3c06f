"""The array batch: GraspedObject.evaluate_batch(positions, normals, ...) -> BatchQuality."""
import json

import numpy as np
import pytest

import graspq
from conftest import without_time

def sampled(obj, count, contacts=4, seed=3):
    grasps = obj.sample_grasps(count, contacts=contacts, seed=seed)
    positions = np.stack([g.positions for g in grasps])
    normals = np.stack([g.normals for g in grasps])
    return positions, normals


def assert_batch_equals_single(batch, singles):
    assert len(batch) == len(singles)
    for field in ("q1", "qows", "force_closure", "facets_built", "full_hull_facets", "friction", "cone_edges"):
        expected = np.array([getattr(q, field) for q in singles])
        np.testing.assert_array_equal(getattr(batch, field), expected, err_msg=field)
    assert [graspq.Status(code).name for code in batch.status] == [q.status for q in singles]
    assert batch.id == [q.id for q in singles]
    assert batch.method == [q.method for q in singles]
    assert batch.message == [q.message for q in singles]
    assert without_time(batch.to_dicts()) == without_time([q.to_dict() for q in singles])


def test_b_by_n_by_3_batch_equals_per_grasp_evaluation(ellipsoid):
    positions, normals = sampled(ellipsoid, 40)
    batch = ellipsoid.evaluate_batch(positions, normals, threads=2)
    assert isinstance(batch, graspq.BatchQuality)
    singles = [ellipsoid.evaluate(p, n, id=str(i)) for i, (p, n) in enumerate(zip(positions, normals))]
    assert_batch_equals_single(batch, singles)
    assert batch.q1.dtype == np.float64 and batch.q1.shape == (40,)
    assert batch.force_closure.dtype == np.bool_ and batch.status.dtype == np.int8
    assert batch.time_us.dtype == np.float64 and np.all(batch.time_us > 0)
    assert 0 < batch.force_closure.sum() < 40  # both kinds are compared
    assert set(batch.status) == {graspq.Status.ok, graspq.Status.not_force_closure}
    assert batch.qellipsoid is None and batch.qtws is None  # not selected
    # indexing and iteration give the Quality objects
    assert batch[0].to_dict() == batch.to_dicts()[0] and batch[-1].id == "39"
    assert [q.id for q in batch] == batch.id
    with pytest.raises(IndexError):
        batch[40]


def test_records_are_the_cli_records(ellipsoid, cli_eval, tmp_path):
    positions, normals = sampled(ellipsoid, 12, seed=5)
    path = tmp_path / "g.jsonl"
    path.write_text("".join(graspq.Grasp(p, n, id=str(i)).to_json() + "\n"
                            for i, (p, n) in enumerate(zip(positions, normals))))
    expected = cli_eval(ellipsoid.source, path, "--method", "brute")
    batch = ellipsoid.evaluate_batch(positions, normals, method="brute")
    assert without_time([json.loads(line) for line in batch.to_records()]) == without_time(expected)
    assert without_time(batch.to_dicts()) == without_time(expected)


def test_ragged_lists(ellipsoid):
    positions, normals = sampled(ellipsoid, 6)
    sizes = [2, 3, 4, 3, 4, 1]
    p = [positions[i, :k] for i, k in enumerate(sizes)]
    n = [normals[i, :k].tolist() for i, k in enumerate(sizes)]  # nested lists work too
    batch = ellipsoid.evaluate_batch(p, n, method="brute", ids=[f"g{i}" for i in range(6)])
    singles = [ellipsoid.evaluate(p[i], np.array(n[i]), method="brute", id=f"g{i}") for i in range(6)]
    assert_batch_equals_single(batch, singles)
    assert not batch.force_closure[0] and not batch.force_closure[5]  # 2 and 1 contacts


def test_per_grasp_friction_and_cone_edges(ellipsoid):
    positions, normals = sampled(ellipsoid, 8, seed=7)
    friction = np.linspace(0.2, 0.9, 8)
    edges = np.array([3, 4, 5, 6, 8, 8, 12, 16])
    batch = ellipsoid.evaluate_batch(positions, normals, friction=friction, cone_edges=edges)
    np.testing.assert_array_equal(batch.friction, friction)
    np.testing.assert_array_equal(batch.cone_edges, edges)
    singles = [ellipsoid.evaluate(p, n, friction=f, cone_edges=int(d), id=str(i))
               for i, (p, n, f, d) in enumerate(zip(positions, normals, friction, edges))]
    assert_batch_equals_single(batch, singles)
    # one number is the same for every grasp
    scalar = ellipsoid.evaluate_batch(positions, normals, friction=0.3, cone_edges=6)
    assert set(scalar.friction) == {0.3} and set(scalar.cone_edges) == {6}


def test_snapping_none_and_nan_rows(ellipsoid):
    positions, normals = sampled(ellipsoid, 3, seed=9)
    off = positions * 1.01  # off the surface: snapped back
    snapped_all = ellipsoid.evaluate_batch(off)
    assert snapped_all.to_dicts()[0]["snapped"] and len(snapped_all.to_dicts()[0]["snapped"]) == 4
    with_nan = normals.copy()
    with_nan[:, 1] = np.nan
    batch = ellipsoid.evaluate_batch(off, with_nan)
    for record in batch.to_dicts():
        assert [s["contact"] for s in record["snapped"]] == [1]
    single = ellipsoid.evaluate(graspq.Grasp.from_dict(
        {"id": "0", "contacts": [{"position": off[0, k].tolist(), **({} if k == 1 else {"normal": with_nan[0, k].tolist()})}
                                 for k in range(4)]}))
    assert without_time([single.to_dict()]) == without_time(batch.to_dicts()[:1])


def test_keywords_pass_through(ellipsoid):
    positions, normals = sampled(ellipsoid, 5)
    batch = ellipsoid.evaluate_batch(positions, normals, method=graspq.Method.BRUTE, metrics=["q1"],
                                     cone_convention="unit-normal", torque_scale=0.05)
    singles = [ellipsoid.evaluate(p, n, method="brute", metrics="q1", cone_convention="unit-normal",
                                  torque_scale=0.05, id=str(i)) for i, (p, n) in enumerate(zip(positions, normals))]
    assert_batch_equals_single(batch, singles)
    assert batch.qows is None


def test_empty_batch(ellipsoid):
    assert ellipsoid.evaluate_batch([]) == []  # an empty list is the object form's
    batch = ellipsoid.evaluate_batch(np.zeros((0, 4, 3)), np.zeros((0, 4, 3)))
    assert len(batch) == 0 and batch.q1.shape == (0,) and batch.to_dicts() == []
    with pytest.raises(graspq.InputError, match="unknown method"):
        ellipsoid.evaluate_batch(np.zeros((0, 4, 3)), method="nope")


@pytest.mark.parametrize("positions, normals, friction, match", [
    (np.zeros((4, 3)), None, 0.5, r"positions must be a B x n x 3 array .* got shape \(4, 3\)"),
    (np.zeros((2, 4, 2)), None, 0.5, r"positions must be a B x n x 3 array .* got shape \(2, 4, 2\)"),
    ([np.zeros((4, 3)), np.zeros((4, 2))], None, 0.5, r"positions\[1\] must be an n x 3 array, got shape \(4, 2\)"),
    (np.zeros((2, 4, 3)), np.zeros((2, 3, 3)), 0.5, r"normals\[0\] has shape \(3, 3\), positions\[0\] has shape \(4, 3\)"),
    (np.zeros((2, 4, 3)), np.zeros((3, 4, 3)), 0.5, r"normals must hold one array per grasp: 3 for 2"),
    (np.zeros((2, 4, 3)), None, [0.5, 0.5, 0.5], r"friction must be a number or an array of length B = 2"),
    ([["a", "b", "c"]], None, 0.5, r"positions\[0\] must be an n x 3 array of numbers"),
])
def test_bad_shapes_are_clear_value_errors(ellipsoid, positions, normals, friction, match):
    with pytest.raises(ValueError, match=match):
        ellipsoid.evaluate_batch(positions, normals, friction=friction)


def test_bad_values_name_the_grasp(ellipsoid):
    positions, normals = sampled(ellipsoid, 3)
    normals[2, 1] = 0.0
    with pytest.raises(graspq.InputError, match=r"grasp 2: contact 1"):
        ellipsoid.evaluate_batch(positions, normals)
    with pytest.raises(graspq.InputError, match=r"cone_edges must hold integers"):
        ellipsoid.evaluate_batch(positions, friction=0.5, cone_edges=[3.5, 4, 4])
    with pytest.raises(graspq.InputError, match=r"grasp 1: \"friction\" must be finite and > 0"):
        ellipsoid.evaluate_batch(positions, friction=[0.5, -1.0, 0.5])


def test_object_form_still_returns_qualities(ellipsoid, ellipsoid_grasps):
    old = ellipsoid.evaluate_batch(ellipsoid_grasps)
    assert isinstance(old, list) and all(isinstance(q, graspq.Quality) for q in old)
    batch = graspq.BatchQuality(old)
    assert batch.id == [g.id for g in ellipsoid_grasps]
    assert without_time(batch.to_dicts()) == without_time([q.to_dict() for q in old])
