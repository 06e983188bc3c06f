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
