"""The bindings give exactly what `graspq eval` prints, record for record, on the same grasps."""
import json

import numpy as np
import pytest

import graspq
from conftest import ELLIPSOID, ELLIPSOID_GRASPS, without_time

METHODS = ["support", "pqh", "paper", "brute", "ellipsoid-qhull", "ellipsoid-partial"]


def test_methods_are_the_cli_methods():
    assert graspq.methods() == METHODS
    assert graspq.method_metrics("support") == ("q1", "qows", "qtws")
    assert graspq.method_metrics(graspq.Method.PAPER) == ("qows",)
    with pytest.raises(ValueError, match=r"unknown method 'nope' \(available: support, pqh"):
        graspq.method_metrics("nope")


@pytest.mark.parametrize("method", METHODS)
def test_example_grasps_equal_cli(method, ellipsoid, ellipsoid_grasps, cli_eval):
    expected = cli_eval(ELLIPSOID, ELLIPSOID_GRASPS, "--method", method)
    batch = [q.to_dict() for q in ellipsoid.evaluate_batch(ellipsoid_grasps, method=method)]
    single = [ellipsoid.evaluate(g, method=method).to_dict() for g in ellipsoid_grasps]
    assert len(expected) == len(ellipsoid_grasps) == 10
    assert without_time(batch) == without_time(expected)
    assert without_time(single) == without_time(expected)
    assert all(set(b) == set(e) for b, e in zip(batch, expected))  # same keys, time_us included


def test_grasps_from_numpy_arrays_equal_cli(ellipsoid, cli_eval):
    expected = cli_eval(ELLIPSOID, ELLIPSOID_GRASPS)
    for line, record in zip(ELLIPSOID_GRASPS.read_text().splitlines(), expected):
        grasp = json.loads(line)
        positions = np.array([c["position"] for c in grasp["contacts"]])
        normals = np.array([c["normal"] for c in grasp["contacts"]])
        q = ellipsoid.evaluate(positions, normals, friction=grasp.get("friction", 0.5),
                               cone_edges=grasp.get("cone_edges", 8), id=grasp["id"])
        assert without_time([q.to_dict()]) == without_time([record])
        assert q.force_closure == record["force_closure"] and q.q1 == record["q1"] and q.qows == record["qows"]
        assert q.status == record["status"] and q.facets_built == record["facets_built"]


@pytest.mark.parametrize("flags,kwargs", [
    (["--metric", "q1"], dict(metrics="q1")),
    (["--metric", "qows", "--method", "brute"], dict(metrics=["qows"], method="brute")),
    (["--torque-scale", "0.01"], dict(torque_scale=0.01)),
    (["--method", "brute", "--cone-convention", "unit-normal", "--friction", "0.8"],
     dict(method="brute", cone_convention="unit-normal", friction=0.8)),
    (["--cone-edges", "5"], dict(cone_edges=5)),
    (["--method", "ellipsoid-qhull", "--metric", "q1,qellipsoid"], dict(method="ellipsoid-qhull",
                                                                         metrics="q1,qellipsoid")),
])
def test_options_equal_cli_flags(flags, kwargs, ellipsoid, ellipsoid_grasps, cli_eval):
    expected = cli_eval(ELLIPSOID, ELLIPSOID_GRASPS, *flags)
    got = [q.to_dict() for q in ellipsoid.evaluate_batch(ellipsoid_grasps, **kwargs)]
    assert without_time(got) == without_time(expected)


def test_task_wrench_space_equals_cli(ellipsoid, ellipsoid_grasps, cli_eval, tmp_path):
    tws = np.array([[0, 0, -1, 0, 0, 0], [0.3, 0, -1, 0, 0.01, 0], [-0.3, 0.2, -1, 0.005, 0, 0]], float)
    path = tmp_path / "task.tws"
    path.write_text("# fx fy fz tx ty tz\n" + "\n".join(" ".join(repr(v) for v in row) for row in tws) + "\n")
    expected = cli_eval(ELLIPSOID, ELLIPSOID_GRASPS, "--tws", path)
    from_array = [q.to_dict() for q in ellipsoid.evaluate_batch(ellipsoid_grasps, task_wrenches=tws)]
    from_file = [q.to_dict() for q in ellipsoid.evaluate_batch(ellipsoid_grasps, task_wrenches=path)]
    assert "qtws" in expected[1] and expected[1]["qtws"] > 0
    assert without_time(from_array) == without_time(expected)
    assert without_time(from_file) == without_time(expected)
    np.testing.assert_array_equal(graspq.read_task_wrenches(path), tws)


def icosahedron_off(path):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t), (t, 0, -1),
         (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    path.write_text(f"OFF\n{len(v)} {len(f)} 0\n" + "".join(f"{x * 0.02} {y * 0.02} {z * 0.02}\n" for x, y, z in v)
                    + "".join(f"3 {a} {b} {c}\n" for a, b, c in f))
    return path


def test_paper_with_hull_vertices_equals_cli(tmp_path, cli_eval):
    """--ows-vertices hull (V(CH(OWS)) by qhull) on an icosahedron, whose CH(OWS) is small."""
    mesh = icosahedron_off(tmp_path / "icosahedron.off")
    obj = graspq.GraspedObject(mesh)
    grasps = obj.sample_grasps(40, contacts=4, seed=3)
    path = tmp_path / "sampled.grasps.jsonl"
    path.write_text("".join(g.to_json() + "\n" for g in grasps))
    for flags, kwargs in [(["--method", "paper", "--ows-vertices", "hull"], dict(method="paper", ows_vertices="hull")),
                          (["--method", "brute"], dict(method="brute"))]:
        expected = cli_eval(mesh, path, *flags)
        got = [q.to_dict() for q in obj.evaluate_batch(grasps, **kwargs)]
        assert without_time(got) == without_time(expected)
        assert any(r["force_closure"] for r in expected)


REFERENCES = ["elephant-fc", "elephant-n4", "bunny-mixed"]


@pytest.mark.parametrize("name", REFERENCES)
def test_reference_grasps_equal_cli_and_reference_values(name, data_dir, cli_eval):
    mesh = data_dir / "meshes" / (name.split("-")[0] + ".off")
    grasps_path = data_dir / "reference" / f"{name}.grasps.jsonl"
    reference = [json.loads(line) for line in (data_dir / "reference" / f"{name}.expected.jsonl").read_text().splitlines()
                 if line.strip()]
    obj = graspq.GraspedObject(mesh)
    grasps = graspq.read_grasps(grasps_path)
    got = obj.evaluate_batch(grasps, threads=2)
    assert without_time([q.to_dict() for q in got]) == without_time(cli_eval(mesh, grasps_path))
    assert [q.id for q in got] == [r["id"] for r in reference]
    for q, r in zip(got, reference):
        assert q.force_closure == r["force_closure"], q.id
        for metric in ("q1", "qows"):
            assert getattr(q, metric) == pytest.approx(r[metric], rel=1e-9, abs=1e-15), (q.id, metric)


def test_reference_grasps_every_exact_method_agrees(data_dir):
    obj = graspq.GraspedObject(data_dir / "meshes" / "elephant.off")
    grasps = graspq.read_grasps(data_dir / "reference" / "elephant-fc.grasps.jsonl")[:10]
    brute = obj.evaluate_batch(grasps, method="brute")
    for method, metric in [("support", "q1"), ("support", "qows"), ("pqh", "q1"), ("paper", "qows")]:
        for q, b in zip(obj.evaluate_batch(grasps, method=method), brute):
            assert getattr(q, metric) == pytest.approx(getattr(b, metric), rel=1e-9), (method, metric, q.id)
