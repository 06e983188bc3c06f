"""The contact check and the grasp warnings from Python (evaluate, evaluate_batch: the keywords
normal_tolerance_deg and distance_tolerance, Quality.warnings), and plan(ows_model='face')."""
import math

import numpy as np
import pytest

import graspq


def _box():
    """The 6 x 4 x 3 cm box, 12 triangles, outward."""
    v = np.array([(x, y, z) for x in (-0.03, 0.03) for y in (-0.02, 0.02) for z in (-0.015, 0.015)])
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    t = np.array([tri for a, b, c, d in quads for tri in ((a, b, c), (a, c, d))])
    return graspq.GraspedObject(graspq.Mesh(v, t))


POSITIONS = np.array([[0.03, 0.004, 0.001], [-0.03, -0.003, 0.002], [0.005, 0.02, -0.004], [-0.002, -0.02, 0.006]])
NORMALS = np.array([[1.0, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]])


@pytest.fixture(scope="module")
def box():
    return _box()


def test_inward_normal_raises_naming_the_angle(box):
    normals = NORMALS.copy()
    normals[0] = [-1, 0, 0]
    with pytest.raises(graspq.InputError, match=r"contact 0: .*180\.0 degrees"):
        box.evaluate(POSITIONS, normals)
    good = box.evaluate(POSITIONS, NORMALS)
    assert good.status == "ok" and good.warnings == []
    assert "warnings" not in good.to_dict()


def test_tilted_and_far_contacts_are_warned(box):
    normals = NORMALS.copy()
    normals[0] = [math.sqrt(0.5), math.sqrt(0.5), 0]
    tilted = box.evaluate(POSITIONS, normals)
    assert len(tilted.warnings) == 1 and "45.0 degrees" in tilted.warnings[0]
    assert tilted.to_dict()["warnings"] == tilted.warnings
    assert box.evaluate(POSITIONS, normals, normal_tolerance_deg=50).warnings == []

    positions = POSITIONS.copy()
    positions[1, 0] -= 0.1 * 2 * math.sqrt(0.03**2 + 0.02**2 + 0.015**2)
    far = box.evaluate(positions, NORMALS)
    assert len(far.warnings) == 1 and "contact 1: position is" in far.warnings[0]
    assert box.evaluate(positions, NORMALS, distance_tolerance=0.01).warnings == []
    with pytest.raises(graspq.InputError, match="normal tolerance"):
        box.evaluate(POSITIONS, NORMALS, normal_tolerance_deg=120)


def test_batch_dicts_warn_about_unknown_keys(box):
    contacts = [{"position": p.tolist(), "normal": n.tolist()} for p, n in zip(POSITIONS, NORMALS)]
    snapped = [dict(c) for c in contacts]
    snapped[2] = {"position": [0.005, 0.5, -0.004]}
    results = box.evaluate_batch([
        {"id": "typo", "fricton": 0.9, "contacts": contacts},
        {"id": "snap", "contacts": snapped},
        {"id": "plain", "contacts": contacts},
    ], threads=1)
    assert results[0].warnings == ['grasps[0]: unknown key "fricton" ignored (did you mean "friction"?)']
    assert results[0].friction == 0.5
    assert len(results[1].snapped) == 1
    assert "given without a normal, moved 0.48" in results[1].warnings[0]
    assert results[2].warnings == []


def test_plan_face_model_equals_evaluate(box):
    plan = box.plan(4, samples=40, top=3, threads=1, ows_model="face")
    assert len(plan) >= 1
    for record in plan.records():
        assert record["ows_model"] == "face"
        positions = [c["position"] for c in record["contacts"]]
        normals = [c["normal"] for c in record["contacts"]]
        face = box.evaluate(positions, normals, ows_model="face")
        assert face.qows == pytest.approx(record["qows"], rel=1e-12, abs=0)
        assert face.to_dict()["ows_model"] == "face"


def test_disturbance_surface_face_model_equals_evaluate(box):
    face = box.evaluate(POSITIONS, NORMALS, ows_model="face")
    vertex = box.evaluate(POSITIONS, NORMALS)
    assert abs(face.qows - vertex.qows) > 1e-6  # the test can tell the models apart
    surface = box.disturbance_surface(POSITIONS, NORMALS, directions=42, ows_model="face")
    assert surface.q_ows == pytest.approx(face.qows, rel=1e-12, abs=0)
    assert surface.to_dict()["ows_model"] == "face"
    assert box.disturbance_surface(POSITIONS, NORMALS, directions=42).q_ows == pytest.approx(vertex.qows, rel=1e-12)
