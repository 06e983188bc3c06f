"""Parallel-jaw grasps from Python: Grasp.from_jaw, GraspedObject.close_jaws, evaluating jaw
grasps (soft contacts by default) with the values and statuses of `graspq eval`."""
import json
import math

import numpy as np
import pytest

import graspq

from conftest import DATA_DIR

CYLINDER = DATA_DIR / "meshes" / "closed-cylinder.off"  # r 0.03, h 0.12, 48 sides
# Through the middle of two opposite sides of the cylinder.
AXIS = [math.cos(math.pi / 48), math.sin(math.pi / 48), 0.0]


@pytest.fixture(scope="module")
def cylinder():
    return graspq.GraspedObject(CYLINDER)


def test_from_jaw_round_trips_through_the_grasp_file_form():
    grasp = graspq.Grasp.from_jaw([0, 0, 0.01], [2, 0, 0], 0.08, [0, 0, -1], id="j", friction=0.4)
    assert grasp.jaw == {"center": [0.0, 0.0, 0.01], "axis": [1.0, 0.0, 0.0], "width": 0.08, "approach": [0.0, 0.0, -1.0]}
    assert len(grasp) == 0 and "jaw of width 0.08" in repr(grasp)
    line = grasp.to_dict()
    assert "contacts" not in line and line["friction"] == 0.4
    back = graspq.Grasp.from_json(grasp.to_json())
    assert back.jaw == grasp.jaw
    assert graspq.Grasp.from_dict(line).jaw == grasp.jaw


@pytest.mark.parametrize("kwargs, message", [
    ({"axis": [0, 0, 0]}, "\"axis\" has zero length"),
    ({"approach": [1, 0, 0]}, "parallel to the \"axis\""),
    ({"width": 0.0}, "\"width\" must be in"),
    ({"width": float("nan")}, "\"width\" must be in"),
    ({"center": [0, 0]}, "center"),
])
def test_from_jaw_refuses_bad_fields(kwargs, message):
    arguments = {"center": [0, 0, 0], "axis": [1, 0, 0], "width": 0.08, "approach": [0, 0, 1], **kwargs}
    with pytest.raises(graspq.InputError, match=message):
        graspq.Grasp.from_jaw(**arguments)


def test_close_jaws_finds_antipodal_contacts_on_the_cylinder(cylinder):
    closure = cylinder.close_jaws(graspq.Grasp.from_jaw([0, 0, 0.005], AXIS, 0.08, [0, 0, 1]))
    assert closure.ok and closure.status == "ok" and closure.message is None
    assert closure.positions.shape == (2, 3) and closure.normals.shape == (2, 3)
    np.testing.assert_allclose(np.linalg.norm(closure.positions[:, :2], axis=1), 0.03 * math.cos(math.pi / 48), rtol=1e-12)
    np.testing.assert_allclose(closure.normals[0] + closure.normals[1], 0.0, atol=1e-12)
    assert closure.normals[0] @ np.array(AXIS) < 0 < closure.normals[1] @ np.array(AXIS)
    assert sum(closure.travel) == pytest.approx(0.08 - 2 * 0.03 * math.cos(math.pi / 48), rel=1e-9)
    narrow = cylinder.close_jaws(graspq.Grasp.from_jaw([0, 0, 0], [1, 0, 0], 0.05, [0, 0, 1]))
    assert narrow.status == "jaws_cannot_close" and "starts inside" in narrow.message
    assert narrow.positions.shape == (0, 3)
    assert cylinder.close_jaws(graspq.Grasp.from_jaw([0, 1, 0], [1, 0, 0], 0.05, [0, 0, 1])).status == "jaws_miss"
    with pytest.raises(graspq.InputError, match="not a jaw grasp"):
        cylinder.close_jaws(graspq.Grasp([[0.03, 0, 0]], [[1, 0, 0]]))


def test_a_jaw_pinch_is_soft_and_force_closure_unless_a_model_is_named(cylinder):
    grasp = graspq.Grasp.from_jaw([0, 0, 0], AXIS, 0.08, [0, 0, 1], id="pinch")
    soft = cylinder.evaluate(grasp)
    assert soft.contact_model == "soft" and soft.force_closure and soft.q1 > 0 and soft.qows > 0
    record = soft.to_dict()
    assert record["jaw"]["width"] == 0.08 and len(record["jaw_contacts"]) == 2
    # The contacts found, given as contacts: the same values.
    closure = cylinder.close_jaws(grasp)
    same = cylinder.evaluate(closure.positions, closure.normals, contact_model="soft")
    assert same.q1 == soft.q1 and same.qows == soft.qows
    assert cylinder.evaluate(grasp, contact_model="hard").status == "not_force_closure"
    hard_line = graspq.Grasp.from_jaw([0, 0, 0], AXIS, 0.08, [0, 0, 1], contact_model="hard")
    assert cylinder.evaluate(hard_line).status == "not_force_closure"


def test_statuses_of_jaws_that_do_not_close(cylinder):
    grasps = [graspq.Grasp.from_jaw([0, 0, 0], AXIS, 0.08, [0, 0, 1]),
              graspq.Grasp.from_jaw([0, 1, 0], [1, 0, 0], 0.08, [0, 0, 1]),
              graspq.Grasp.from_jaw([0, 0, 0], [1, 0, 0], 0.05, [0, 0, 1])]
    results = cylinder.evaluate_batch(grasps, threads=2)
    assert [q.status for q in results] == ["ok", "jaws_miss", "jaws_cannot_close"]
    assert graspq.Status(6).name == "jaws_miss" and graspq.Status.jaws_cannot_close == 7
    assert results[2].q1 == 0.0 and not results[2].force_closure


def test_jaw_values_equal_the_command_line(cylinder, cli_eval, tmp_path):
    grasp = graspq.Grasp.from_jaw([0, 0, 0.02], AXIS, 0.07, [0, 0, 1], id="pinch")
    path = tmp_path / "jaw.jsonl"
    path.write_text(grasp.to_json() + "\n")
    [record] = cli_eval(CYLINDER, path)
    quality = cylinder.evaluate(grasp)
    assert record["q1"] == quality.q1 and record["qows"] == quality.qows
    assert record["jaw_contacts"] == quality.to_dict()["jaw_contacts"]


def test_plan_jaw_grasps_evaluate_back_to_the_same_values(cylinder):
    result = cylinder.plan(2, samples=30, top=4, gripper="jaw", max_width=0.1, threads=2)
    assert len(result.ranking) == 4 and result.rejected_jaws >= 0
    for planned in result.ranking:
        grasp = planned.grasp
        assert grasp.jaw is not None and grasp.jaw["width"] <= 0.1 and len(grasp) == 0
        again = cylinder.evaluate(graspq.Grasp.from_json(grasp.to_json()))
        assert again.q1 == planned.quality.q1 and again.qows == planned.quality.qows
        assert again.contact_model == "soft"
    with pytest.raises(graspq.InputError, match="needs max_width"):
        cylinder.plan(2, samples=3, gripper="jaw")
