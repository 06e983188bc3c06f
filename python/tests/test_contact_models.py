"""Contact models and the peers' metrics from Python: the keywords of `graspq eval`'s flags
(contact_model=, torsional_friction=, wrench=, gravity= with mass=), the record keys, and the
values equal to the command line's."""
import json

import numpy as np
import pytest

import graspq

# Two fingers on opposite sides of examples/ellipsoid.off (semi-axes 0.06, 0.04, 0.03), along x.
PINCH = (np.array([[0.06, 0.0, 0.0], [-0.06, 0.0, 0.0]]), np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]))


def test_soft_pinch_is_force_closure_and_hard_is_not(ellipsoid):
    positions, normals = PINCH
    hard = ellipsoid.evaluate(positions, normals)
    soft = ellipsoid.evaluate(positions, normals, contact_model="soft", torsional_friction=0.005)
    assert not hard.force_closure
    assert soft.force_closure and soft.q1 > 0 and soft.qows > 0
    record = soft.to_dict()
    assert record["contact_model"] == "soft" and record["torsional_friction"] == 0.005
    assert "contact_model" not in hard.to_dict()
    assert soft.contact_model == "soft"


def test_bad_values_are_refused(ellipsoid):
    positions, normals = PINCH
    with pytest.raises(graspq.InputError, match="unknown contact model 'sticky'"):
        ellipsoid.evaluate(positions, normals, contact_model="sticky")
    with pytest.raises(graspq.InputError, match="torsional friction must be finite and >= 0"):
        ellipsoid.evaluate(positions, normals, contact_model="soft", torsional_friction=-1.0)
    with pytest.raises(graspq.InputError, match="metric resistance needs a wrench"):
        ellipsoid.evaluate(positions, normals, metrics="resistance")
    with pytest.raises(graspq.InputError, match="gravity= needs mass="):
        ellipsoid.evaluate(positions, normals, metrics="resistance", gravity=[0, 0, -9.81])


def test_peer_metrics_match_the_command_line(ellipsoid, cli, tmp_path):
    grasps = ellipsoid.sample_grasps(30, contacts=4, seed=5)
    keywords = dict(method="support", metrics="q1,msv,isotropy,resistance,volume", contact_model="soft",
                    torsional_friction=0.02, gravity=[0, 0, -9.81], mass=0.3)
    results = ellipsoid.evaluate_batch(grasps, **keywords)
    assert sum(q.force_closure for q in results) > 3
    for q in results:
        assert q.msv > 0 and 0 < q.isotropy <= 1 and q.volume >= 0
        assert (q.resistance > 0) == q.force_closure
    path = tmp_path / "g.jsonl"
    path.write_text("".join(json.dumps(g.to_dict()) + "\n" for g in grasps))
    run = cli("eval", "--mesh", str(graspq_mesh(ellipsoid)), "--grasps", str(path), "--metric",
              "q1,msv,isotropy,resistance,volume", "--contact-model", "soft", "--torsional-friction", "0.02",
              "--gravity", "0,0,-9.81", "--mass", "0.3")
    assert run.returncode == 0, run.stderr
    lines = [json.loads(line) for line in run.stdout.splitlines()]
    for q, line in zip(results, lines):
        for key in ("q1", "msv", "isotropy", "resistance", "volume"):
            assert getattr(q, key) == line[key]


def graspq_mesh(obj):
    return obj.source


# Two fingers through the axis of data/meshes/closed-cylinder.off (radius 0.03, axis z).
CYLINDER_PINCH = (np.array([[0.03, 0.0, 0.0], [-0.03, 0.0, 0.0]]), np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]))


@pytest.fixture(scope="module")
def closed_cylinder(data_dir):
    return graspq.GraspedObject(str(data_dir / "meshes" / "closed-cylinder.off"))


def test_soft_antipodal_pinch_of_the_closed_cylinder_is_force_closure(closed_cylinder, cli, tmp_path):
    positions, normals = CYLINDER_PINCH
    assert not closed_cylinder.evaluate(positions, normals).force_closure
    for method in ("support", "brute", "pqh"):
        soft = closed_cylinder.evaluate(positions, normals, method=method, contact_model="soft",
                                        torsional_friction=0.005)
        assert soft.force_closure and soft.status == "ok" and soft.q1 > 0, method
    # The same values as the command line's.
    soft = closed_cylinder.evaluate(positions, normals, contact_model="soft", torsional_friction=0.005)
    grasp = graspq.Grasp(positions, normals, id="pinch")
    path = tmp_path / "pinch.jsonl"
    path.write_text(grasp.to_json() + "\n")
    run = cli("eval", "--mesh", closed_cylinder.source, "--grasps", str(path), "--contact-model", "soft",
              "--torsional-friction", "0.005")
    line = json.loads(run.stdout)
    assert line["force_closure"] and line["q1"] == soft.q1 and line["qows"] == soft.qows


def test_a_grasp_carries_its_contact_model_like_a_grasp_line(closed_cylinder):
    positions, normals = CYLINDER_PINCH
    grasp = graspq.Grasp(positions, normals, id="pinch", contact_model="soft", torsional_friction=0.005)
    assert grasp.contact_model == "soft" and grasp.torsional_friction == 0.005
    assert grasp.contact_models == [None, None]
    by_grasp = closed_cylinder.evaluate(grasp)  # default keywords: hard; the grasp's own model applies
    by_keyword = closed_cylinder.evaluate(positions, normals, contact_model="soft", torsional_friction=0.005)
    assert by_grasp.force_closure and by_grasp.q1 == by_keyword.q1 and by_grasp.qows == by_keyword.qows
    # The grasp-file form and back.
    d = grasp.to_dict()
    assert d["contact_model"] == "soft" and d["torsional_friction"] == 0.005
    again = graspq.Grasp.from_dict(d)
    assert again.contact_model == "soft" and again.torsional_friction == 0.005
    assert closed_cylinder.evaluate(again).q1 == by_grasp.q1
    # Per contact, as a contact's own "contact_model"; the enum names are accepted.
    mixed = graspq.Grasp(positions, normals, contact_models=[graspq.ContactModel.SOFT, "soft"], torsional_friction=0.005)
    assert mixed.contact_models == ["soft", "soft"] and mixed.contact_model is None
    assert [c.get("contact_model") for c in mixed.to_dict()["contacts"]] == ["soft", "soft"]
    assert closed_cylinder.evaluate(mixed).q1 == by_grasp.q1
    assert graspq.Grasp.from_json(mixed.to_json()).contact_models == ["soft", "soft"]
    # A frictionless grasp may have friction 0.
    assert graspq.Grasp(positions, normals, friction=0.0, contact_model="frictionless").friction == 0.0
    with pytest.raises(graspq.InputError, match="unknown contact model 'sticky'"):
        graspq.Grasp(positions, normals, contact_model="sticky")
    with pytest.raises(graspq.InputError, match="contact_models has 1 entries for 2 contacts"):
        graspq.Grasp(positions, normals, contact_models=["soft"])
    with pytest.raises(graspq.InputError, match="torsional_friction\" must be finite and >= 0"):
        graspq.Grasp(positions, normals, torsional_friction=-1.0)
    with pytest.raises(graspq.InputError, match="\"friction\" must be finite and > 0"):
        graspq.Grasp(positions, normals, friction=0.0, contact_model="soft")


def test_plan_and_surfaces_take_the_contact_model(closed_cylinder):
    keywords = dict(samples=40, top=3, seed=1, threads=1, sampler="antipodal", metric="q1")
    assert len(closed_cylinder.plan(2, **keywords).ranking) == 0
    soft = closed_cylinder.plan(2, contact_model="soft", torsional_friction=0.005, **keywords)
    assert len(soft.ranking) == 3
    for planned in soft.ranking:
        record = planned.to_dict()
        assert record["contact_model"] == "soft" and planned.grasp.contact_model == "soft"
        assert planned.grasp.torsional_friction == 0.005
        assert closed_cylinder.evaluate(planned.grasp).q1 == record["q1"]
    positions, normals = CYLINDER_PINCH
    assert not closed_cylinder.disturbance_surface(positions, normals, directions=162).force_closure
    surface = closed_cylinder.disturbance_surface(positions, normals, directions=162, contact_model="soft",
                                                  torsional_friction=0.005)
    assert surface.force_closure
    q = closed_cylinder.evaluate(positions, normals, contact_model="soft", torsional_friction=0.005)
    assert surface.qows == pytest.approx(q.qows, rel=1e-9)
    assert closed_cylinder.limiting_disturbance(positions, normals) is None
    limit = closed_cylinder.limiting_disturbance(positions, normals, contact_model="soft", torsional_friction=0.005)
    assert limit is not None and limit["intensity"] == pytest.approx(q.qows, rel=1e-9)


def test_without_torsional_friction_gamma_is_one_percent_of_rho(closed_cylinder, cli, tmp_path):
    """Not given, gamma is 1% of the object's rho (any mesh unit gives the same qualities); given,
    it is a length in the mesh's unit. Python resolves it as the command line does."""
    positions, normals = CYLINDER_PINCH
    gamma = 0.01 * closed_cylinder.properties.rho
    soft = closed_cylinder.evaluate(positions, normals, contact_model="soft")
    assert soft.force_closure and soft.to_dict()["torsional_friction"] == gamma
    given = closed_cylinder.evaluate(positions, normals, contact_model="soft", torsional_friction=gamma)
    assert given.q1 == soft.q1 and given.qows == soft.qows
    path = tmp_path / "pinch.jsonl"
    path.write_text(graspq.Grasp(positions, normals, id="pinch").to_json() + "\n")
    line = json.loads(cli("eval", "--mesh", closed_cylinder.source, "--grasps", str(path), "--contact-model",
                          "soft").stdout)
    assert line["torsional_friction"] == gamma and line["q1"] == soft.q1 and line["qows"] == soft.qows
    # Planned grasps carry it, so that they evaluate back to the same values.
    plan = closed_cylinder.plan(2, samples=40, top=2, seed=1, threads=1, sampler="antipodal", metric="q1",
                                contact_model="soft")
    assert len(plan.ranking) == 2
    for planned in plan.ranking:
        assert planned.grasp.torsional_friction == gamma and planned.to_dict()["torsional_friction"] == gamma
    # The same grasp on the mesh in millimetres: the same qualities by default.
    mesh = graspq.load_mesh(closed_cylinder.source).mesh
    millimetres = graspq.GraspedObject(graspq.Mesh(np.asarray(mesh.vertices) * 1000.0, np.asarray(mesh.triangles)))
    in_mm = millimetres.evaluate(positions * 1000.0, normals, contact_model="soft")
    assert in_mm.q1 == pytest.approx(soft.q1, rel=1e-9) and in_mm.qows == pytest.approx(soft.qows, rel=1e-9)
    assert in_mm.to_dict()["torsional_friction"] == pytest.approx(1000.0 * gamma, rel=1e-12)
