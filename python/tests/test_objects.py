"""Meshes, properties, the OWS (built once, shared), wrench sets and the point-set metrics."""
import json
import math

import numpy as np
import pytest

import graspq
from conftest import ELLIPSOID
from test_errors import TRIPOD


def test_properties_equal_cli_info(ellipsoid, cli):
    info = json.loads(cli("info", "--mesh", ELLIPSOID).stdout)
    p = ellipsoid.properties
    assert ellipsoid.mesh.vertices.shape == (info["vertices"], 3)
    assert ellipsoid.mesh.triangles.shape == (info["triangles"], 3)
    assert p.closed == info["closed"] and p.area == info["area"] and p.volume == info["volume"]
    assert p.rho == info["rho"] == ellipsoid.rho
    assert list(p.center_of_mass) == info["center_of_mass"] == list(ellipsoid.center_of_mass)
    assert list(p.area_centroid) == info["area_centroid"]
    assert len(p.normal_vertices) == info["ows_vertices"]
    assert ellipsoid.ows_points().shape == (info["ows_points"], 6)


def test_open_mesh_warns_like_cli(data_dir, cli):
    mesh = data_dir / "meshes" / "mesh_with_border.off"
    expected = [line[len("graspq: warning: "):] for line in cli("info", "--mesh", mesh).stderr.splitlines()
                if line.startswith("graspq: warning: ")]
    with pytest.warns(graspq.MeshWarning) as caught:
        obj = graspq.GraspedObject(mesh)
    assert [str(w.message) for w in caught] == expected == obj.warnings
    assert not obj.properties.closed and obj.properties.center_is_area_centroid


def test_ows_is_built_once_and_shared(ellipsoid):
    a = ellipsoid.ows_points(friction=0.5, cone_edges=8)
    b = ellipsoid.object_wrench_space(friction=0.5, cone_edges=8).points
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]  # the same memory, no copy
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    other = ellipsoid.ows_points(friction=0.7, cone_edges=8)
    assert other.__array_interface__["data"][0] != a.__array_interface__["data"][0]
    assert a.shape == (len(ellipsoid.properties.normal_vertices) * 8, 6)


def test_ows_points_follow_design_md(ellipsoid):
    """OWS point (k, j) = [f ; (a - c) x f / rho], f the j-th edge of the cone at vertex a around -n_a."""
    ows = ellipsoid.ows_points(friction=0.5, cone_edges=8)
    p = ellipsoid.properties
    for k in (0, 17, len(p.normal_vertices) - 1):
        vertex = p.normal_vertices[k]
        a, n = ellipsoid.mesh.vertices[vertex], p.vertex_normals[vertex]
        edges = graspq.friction_cone_edges(n, friction=0.5, cone_edges=8)
        assert np.allclose(edges @ (-n), 1 / math.sqrt(1.25))  # unit edges at atan(0.5) from the axis -n
        expected = np.hstack([edges, np.cross(a - p.center_of_mass, edges) / p.rho])
        np.testing.assert_allclose(ows[8 * k:8 * k + 8], expected, rtol=0, atol=1e-15)


def test_support_index_is_exact(ellipsoid):
    ows = ellipsoid.object_wrench_space()
    ows.build_support_index()
    directions = np.random.default_rng(0).normal(size=(200, 6))
    # the index computes v . n as f . (a + b x r): equal up to rounding
    np.testing.assert_allclose(ows.support(directions), graspq.support_function(ows.points, directions),
                               rtol=1e-14, atol=0)


def test_point_set_metrics_equal_evaluate(ellipsoid):
    positions, normals = TRIPOD
    gws = graspq.grasp_wrench_points(positions, normals, ellipsoid.center_of_mass, torque_scale=ellipsoid.rho)
    assert gws.shape == (3 * 8, 6)
    ows = ellipsoid.ows_points()
    brute = ellipsoid.evaluate(positions, normals, method="brute")
    raw = graspq.brute_force_quality(gws, ows)
    assert (raw.q1, raw.qows, raw.full_hull_facets) == (brute.q1, brute.qows, brute.full_hull_facets)
    assert "friction" not in raw.to_dict() and raw.friction is None
    assert graspq.partial_hull_q1(gws).q1 == ellipsoid.evaluate(positions, normals, method="pqh").q1
    assert graspq.support_quality(gws, ows).qows == pytest.approx(brute.qows, rel=1e-12)
    assert graspq.paper_qows(gws, ows).qows == ellipsoid.evaluate(positions, normals, method="paper").qows
    hull = graspq.convex_hull(gws)
    assert hull.status == "ok" and len(hull) == brute.full_hull_facets and hull.offsets.min() == brute.q1
    ellipsoid_ = ellipsoid.object_wrench_space().enclosing_ellipsoid()
    assert ellipsoid_.valid and ellipsoid_.status == "converged"
    approximate = graspq.support_quality(gws, ellipsoid_).qellipsoid
    assert approximate == pytest.approx(ellipsoid.evaluate(positions, normals, method="ellipsoid-partial").qellipsoid,
                                        rel=1e-12)
    assert approximate <= brute.qows


def test_q_ows_is_invariant_under_torque_scale_and_object_scale(ellipsoid, tmp_path):
    positions, normals = TRIPOD
    reference = ellipsoid.evaluate(positions, normals, method="brute")
    rescaled_torque = ellipsoid.evaluate(positions, normals, method="brute", torque_scale=0.37)
    assert rescaled_torque.qows == pytest.approx(reference.qows, rel=1e-12)
    assert rescaled_torque.q1 != pytest.approx(reference.q1, rel=1e-3)
    big = graspq.GraspedObject(graspq.Mesh(np.asarray(ellipsoid.mesh.vertices) * 10, ellipsoid.mesh.triangles))
    scaled = big.evaluate(positions * 10, normals, method="brute")
    assert scaled.qows == pytest.approx(reference.qows, rel=1e-10)
    assert scaled.q1 == pytest.approx(reference.q1, rel=1e-10)  # torques over rho: Q1 is scale-free too


def test_mesh_from_arrays_equals_file(ellipsoid):
    vertices, triangles = np.asarray(ellipsoid.mesh.vertices), np.asarray(ellipsoid.mesh.triangles)
    # the same triangles as a soup (every corner its own vertex, as STL stores them)
    soup = graspq.Mesh(vertices[triangles].reshape(-1, 3), np.arange(3 * len(triangles)).reshape(-1, 3))
    assert soup.vertices.shape == vertices.shape  # identical vertices joined exactly
    obj = graspq.GraspedObject(soup)
    assert obj.properties.volume == pytest.approx(ellipsoid.properties.volume, rel=1e-14)
    a, b = obj.evaluate(*TRIPOD), ellipsoid.evaluate(*TRIPOD)
    assert a.q1 == pytest.approx(b.q1, rel=1e-12) and a.qows == pytest.approx(b.qows, rel=1e-12)


def test_load_mesh(ellipsoid):
    loaded = graspq.load_mesh(ELLIPSOID)
    assert loaded.format == "off" and loaded.warnings == []
    np.testing.assert_array_equal(loaded.mesh.vertices, ellipsoid.mesh.vertices)
    assert graspq.mesh_properties(loaded.mesh).rho == ellipsoid.rho


def test_sampling_is_seeded_and_on_the_surface(ellipsoid):
    p1, n1, t1 = ellipsoid.sample_surface(500, seed=4)
    p2, n2, t2 = ellipsoid.sample_surface(500, seed=4)
    p3, _, _ = ellipsoid.sample_surface(500, seed=5)
    np.testing.assert_array_equal(p1, p2)
    assert not np.array_equal(p1, p3)
    np.testing.assert_allclose(np.linalg.norm(n1, axis=1), 1.0, rtol=1e-12)
    v, tri = np.asarray(ellipsoid.mesh.vertices), np.asarray(ellipsoid.properties.oriented_triangles)
    a, b, c = v[tri[t1, 0]], v[tri[t1, 1]], v[tri[t1, 2]]
    face_normals = np.cross(b - a, c - a)
    face_normals /= np.linalg.norm(face_normals, axis=1, keepdims=True)
    np.testing.assert_allclose(n1, face_normals, atol=1e-12)
    assert np.abs(np.einsum("ij,ij->i", p1 - a, n1)).max() < 1e-15  # in the triangle's plane
    assert np.all(np.einsum("ij,ij->i", n1, p1) > 0)  # outward on a convex object around the origin
    grasps = ellipsoid.sample_grasps(10, contacts=3, seed=2)
    assert [g.id for g in grasps] == [f"s{i}" for i in range(10)] and all(len(g) == 3 for g in grasps)


def test_grasp_round_trips_through_the_file_format(ellipsoid_grasps):
    for g in ellipsoid_grasps:
        again = graspq.Grasp.from_json(g.to_json())
        assert again.to_dict() == g.to_dict() == graspq.Grasp.from_dict(g.to_dict()).to_dict()
    assert ellipsoid_grasps[2].friction == 1.0 and ellipsoid_grasps[0].friction is None


def test_quality_fields_are_the_record_fields(ellipsoid):
    q = ellipsoid.evaluate(*TRIPOD, id="tripod")
    record = q.to_dict()
    assert list(record) == ["id", "force_closure", "q1", "qows", "method", "status", "time_us", "facets_built",
                            "full_hull_facets", "friction", "cone_edges"]
    for key, value in record.items():
        assert getattr(q, key) == value
    assert json.loads(q.to_json()) == record
    assert q.qellipsoid is None and q.qtws is None and q.message is None
    assert "Quality(id='tripod', force_closure=True" in repr(q)


def test_convenience_functions(ellipsoid):
    positions, normals = TRIPOD
    assert graspq.q1(ellipsoid, positions, normals) == ellipsoid.evaluate(positions, normals, metrics="q1").q1
    assert graspq.q_ows(ELLIPSOID, positions, normals) == ellipsoid.evaluate(positions, normals, metrics="qows").qows
    assert graspq.load_object(ELLIPSOID) is graspq.load_object(str(ELLIPSOID))  # read once, cached
    assert graspq.q1(ellipsoid, positions, normals, method="brute") == pytest.approx(graspq.q1(ellipsoid, positions, normals), rel=1e-12)
    assert graspq.q_ows(ellipsoid, positions[:2], normals[:2]) == 0.0  # two contacts: never force closure


def test_help_explains_the_calls():
    doc = graspq.q_ows.__doc__
    for word in ("Q_OWS", "positions, normals", "friction", "cone_edges", "method", "InputError"):
        assert word in doc
    evaluate_doc = graspq.GraspedObject.evaluate.__doc__
    for word in ("positions", "method", "metrics", "torque_scale", "cone_convention", "task_wrenches", "ellipsoid-qhull"):
        assert word in evaluate_doc
    assert "threads" in graspq.GraspedObject.evaluate_batch.__doc__
    assert graspq.__version__ == "0.1.0"
