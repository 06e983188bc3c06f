"""The L-infinity GWS from Python: keyword gws= of evaluate and evaluate_batch (graspq.GwsNorm), the
"gws" record key, support against brute (enumeration and qhull), the values equal to the command
line's, and l1 <= linf <= n l1."""
import json

import numpy as np
import pytest

import graspq


def test_support_agrees_with_brute_and_contains_l1(ellipsoid):
    keywords = dict(cone_edges=3, friction=1.0, metrics="q1,qows")  # brute's full hull of the sums grows fast with d
    candidates = ellipsoid.sample_grasps(200, contacts=3, seed=9)
    screened = ellipsoid.evaluate_batch(candidates, **keywords)  # l1: force closure does not depend on the norm
    closed = [g for g, q in zip(candidates, screened) if q.force_closure]
    grasps = closed[:6] + [g for g, q in zip(candidates, screened) if not q.force_closure][:2]
    fast = ellipsoid.evaluate_batch(grasps, gws="linf", **keywords)
    brute = ellipsoid.evaluate_batch(grasps, gws=graspq.GwsNorm.LINF, method="brute", **keywords)
    l1 = ellipsoid.evaluate_batch(grasps, **keywords)
    closure = 0
    for f, b, a in zip(fast, brute, l1):
        assert f.force_closure == b.force_closure == a.force_closure
        assert f.to_dict()["gws"] == "linf" and "gws" not in a.to_dict()
        if not f.force_closure:
            continue
        closure += 1
        for key in ("q1", "qows"):
            assert getattr(f, key) == pytest.approx(getattr(b, key), rel=1e-9)
            assert getattr(a, key) * (1 - 1e-9) <= getattr(f, key) <= 3 * getattr(a, key) * (1 + 1e-9)
    assert closure == min(6, len(closed)) and closure >= 3


def test_arrays_and_the_command_line_agree(ellipsoid, cli, tmp_path):
    grasps = ellipsoid.sample_grasps(6, contacts=4, seed=3)
    positions = np.stack([g.positions for g in grasps])
    normals = np.stack([g.normals for g in grasps])
    batch = ellipsoid.evaluate_batch(positions, normals, gws="linf", cone_edges=4)
    path = tmp_path / "g.jsonl"
    path.write_text("".join(json.dumps(g.to_dict()) + "\n" for g in grasps))
    run = cli("eval", "--mesh", ellipsoid.source, "--grasps", str(path), "--gws", "linf", "-d", "4")
    lines = [json.loads(line) for line in run.stdout.splitlines()]
    assert [line["gws"] for line in lines] == ["linf"] * 6
    for i, line in enumerate(lines):
        assert batch.q1[i] == line["q1"] and batch.qows[i] == line["qows"]
        one = ellipsoid.evaluate(grasps[i], gws="linf", cone_edges=4)
        assert one.q1 == line["q1"]


def test_bad_values_are_refused(ellipsoid):
    grasp = ellipsoid.sample_grasps(1, contacts=3, seed=1)[0]
    with pytest.raises(graspq.InputError, match=r"unknown GWS norm 'l2' \(available: l1, linf\)"):
        ellipsoid.evaluate(grasp, gws="l2")
    with pytest.raises(graspq.InputError, match="methods support and brute"):
        ellipsoid.evaluate(grasp, gws="linf", method="pqh")
    big = ellipsoid.sample_grasps(1, contacts=6, seed=1)[0]
    with pytest.raises(graspq.InputError, match="531441 points.*limit of 200000"):
        ellipsoid.evaluate(big, gws="linf", method="brute", metrics="q1")
    assert [n.value for n in graspq.GwsNorm] == ["l1", "linf"]


def test_plan_surface_and_limiting_disturbance_take_gws(ellipsoid, cli, tmp_path):
    # plan: the ranking is of the linf values, the records say so, and they equal `graspq plan --gws linf`'s.
    keywords = dict(samples=150, top=4, seed=3, cone_edges=3, threads=1)
    linf = ellipsoid.plan(3, gws="linf", **keywords)
    l1 = ellipsoid.plan(3, **keywords)
    assert len(linf) == len(l1) == 4
    records = linf.records()
    assert all(r["gws"] == "linf" for r in records) and all("gws" not in r for r in l1.records())
    run = cli("plan", "--mesh", ellipsoid.source, "-n", "3", "-d", "3", "--samples", "150", "--top", "4", "--seed", "3",
              "-j", "1", "--gws", "linf")
    lines = [json.loads(line) for line in run.stdout.splitlines()]
    assert [(r["id"], r["q1"], r["qows"]) for r in lines] == [(r["id"], r["q1"], r["qows"]) for r in records]
    for planned in linf.ranking:
        again = ellipsoid.evaluate(planned.grasp, gws="linf", cone_edges=3, metrics="q1,qows")
        assert (again.q1, again.qows) == (planned.quality.q1, planned.quality.qows)
        smaller = ellipsoid.evaluate(planned.grasp, cone_edges=3, metrics="q1,qows")
        assert smaller.qows < planned.quality.qows <= 3 * smaller.qows * (1 + 1e-9)
    # disturbance_surface and limiting_disturbance: of the hull of the enumerated sums.
    grasp = linf.ranking[0].grasp
    surface = ellipsoid.disturbance_surface(grasp, directions=162, cone_edges=3, gws="linf")
    plain = ellipsoid.disturbance_surface(grasp, directions=162, cone_edges=3)
    summary = surface.to_dict()
    assert summary["gws"] == "linf" and "gws" not in plain.to_dict()
    assert surface.qows == linf.ranking[0].quality.qows
    assert summary["ows_edge_check"]["holds"]
    assert summary["ows_edge_check"]["q_ows_own_edges"] == pytest.approx(surface.qows, rel=1e-9)
    assert surface.volume > plain.volume * (1 + 1e-6)
    limit = ellipsoid.limiting_disturbance(grasp, cone_edges=3, gws="linf")
    assert limit.intensity == pytest.approx(surface.qows, rel=1e-9)
    assert ellipsoid.limiting_disturbance(grasp, cone_edges=3).intensity == pytest.approx(plain.qows, rel=1e-9)
    for call in (lambda: ellipsoid.plan(3, samples=5, gws="l2"),
                 lambda: ellipsoid.disturbance_surface(grasp, gws="l2"),
                 lambda: ellipsoid.limiting_disturbance(grasp, gws="l2")):
        with pytest.raises(graspq.InputError, match=r"unknown GWS norm 'l2'"):
            call()
