"""Planning, disturbance surfaces, rankings and contact snapping: the same as graspq plan,
surface, compare and eval print."""
import json
import os
import signal
import threading

import numpy as np
import pytest

import graspq
from conftest import ELLIPSOID, without_time
from test_plots import check_png
from graspq import plots


def test_plan_equals_cli(ellipsoid, cli):
    result = ellipsoid.plan(4, samples=300, top=6, seed=7, threads=2)
    out = cli("plan", "--mesh", ELLIPSOID, "--contacts", 4, "--samples", 300, "--top", 6, "--seed", 7).stdout
    expected = [json.loads(line) for line in out.splitlines()]
    assert len(result) == len(expected) == 6
    assert without_time(result.records()) == without_time(expected)
    assert result.candidates == 300 and result.evaluated == 300 and not result.stopped
    assert result.force_closure + result.not_force_closure + result.failed == result.evaluated
    assert [p.rank for p in result.ranking] == list(range(1, 7))
    values = [p.quality.qows for p in result.ranking]
    assert values == sorted(values, reverse=True) and all(p.quality.force_closure for p in result.ranking)


def test_plan_is_reproduced_by_evaluate_and_independent_of_threads(ellipsoid):
    one = ellipsoid.plan(3, samples=200, top=5, seed=2, threads=1, metric="q1")
    two = ellipsoid.plan(3, samples=200, top=5, seed=2, threads=2, metric="q1")
    assert without_time(one.records()) == without_time(two.records())
    for planned in one.ranking:
        again = ellipsoid.evaluate(planned.grasp)
        assert (again.q1, again.qows) == (planned.quality.q1, planned.quality.qows)
    antipodal = ellipsoid.plan(2, samples=50, top=3, sampler="antipodal", seed=1)
    assert antipodal.candidates == 50 and len(antipodal) == 0  # two point contacts are never force closure


def test_plan_bad_options_same_message_as_cli(ellipsoid, cli):
    result = cli("plan", "--mesh", ELLIPSOID, "--contacts", 4, "--sampler", "antipodal", check=False)
    assert result.returncode == 1
    with pytest.raises(graspq.InputError) as error:
        ellipsoid.plan(4, sampler="antipodal")
    assert "graspq: error: " + str(error.value) == result.stderr.strip().splitlines()[-1]


def test_plan_stops_on_ctrl_c_with_the_ranking_so_far(ellipsoid):
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        result = ellipsoid.plan(4, samples=300_000, top=5, seed=1)
    finally:
        timer.cancel()
    assert result.stopped and 0 < result.candidates < 300_000
    assert len(result) == 5 and all(p.quality.force_closure for p in result.ranking)


def test_surface_equals_cli(ellipsoid, ellipsoid_grasps, cli, tmp_path):
    grasp = ellipsoid_grasps[3]  # four-finger
    path = tmp_path / "grasp.json"
    path.write_text(grasp.to_json())
    ply = tmp_path / "surface.ply"
    expected = json.loads(cli("surface", "--mesh", ELLIPSOID, "--grasp", path, "--directions", 642, "--ply", ply).stdout)
    surface = ellipsoid.disturbance_surface(grasp, directions=642)
    got = surface.to_dict()
    for key in ("mesh", "ply", "time_ms"):
        got.pop(key), expected.pop(key)
    assert got == expected
    assert surface.force_closure and surface.volume == expected["volume"] > 0
    assert got["ows_edge_check"]["holds"] and got["ows_edge_check"]["q_ows_own_edges"] == pytest.approx(surface.qows, rel=1e-9)
    # the PLY holds the finite points, in direction order, and the complete triangles
    written = plots.read_ply(ply)
    finite = surface.admitted
    np.testing.assert_allclose(written.vertices, surface.points.data[finite], rtol=1e-15, atol=0)
    np.testing.assert_allclose(written.intensity, surface.intensity.data[finite], rtol=1e-15, atol=0)
    renumber = np.cumsum(finite) - 1
    np.testing.assert_array_equal(written.faces, renumber[surface.triangles])
    np.testing.assert_allclose(np.linalg.norm(surface.directions, axis=1), 1.0, rtol=1e-14)
    png = tmp_path / "surface.png"
    plots.plot_surface(surface, png)
    check_png(png, "surface")


def test_surface_of_a_grasp_without_force_closure(ellipsoid, ellipsoid_grasps):
    surface = ellipsoid.disturbance_surface(ellipsoid_grasps[6], directions=162)  # one-sided
    assert not surface.force_closure and surface.status == "not_force_closure" and surface.volume is None
    assert surface.points.shape == (0, 3)
    with pytest.raises(graspq.InputError, match="40962"):
        ellipsoid.disturbance_surface(ellipsoid_grasps[3], directions=100)


def test_symmetric_grasp_gives_a_symmetric_surface(ellipsoid):
    """Contacts symmetric under the mirror z -> -z on an object with that symmetry: I(u) = I(mirrored u)."""
    p = np.array([[0.06, 0, 0], [-0.06, 0, 0], [0, 0.04, 0], [0, -0.04, 0]])
    surface = ellipsoid.disturbance_surface(p, p / np.linalg.norm(p, axis=1, keepdims=True) * [1, 1, 1],
                                            directions=642)
    assert surface.force_closure
    directions = surface.directions
    mirrored = directions * [1, 1, -1]
    index = {tuple(np.round(d, 12)): i for i, d in enumerate(directions)}
    partner = np.array([index[tuple(np.round(d, 12))] for d in mirrored])
    both = surface.admitted & surface.admitted[partner]
    assert both.mean() > 0.5
    np.testing.assert_allclose(surface.intensity[both], surface.intensity[partner][both], rtol=1e-9)


def test_kendall_tau_and_discordant_pairs_equal_cli_compare(ellipsoid, cli):
    report = json.loads(cli("compare", "--mesh", ELLIPSOID, "--sample", 150, "--seed", 4, "--top-pairs", 3).stdout)
    grasps = ellipsoid.sample_grasps(150, contacts=4, seed=4)  # compare samples like sample_grasps
    results = [q for q in ellipsoid.evaluate_batch(grasps) if q.status == "ok"]
    q1, qows = [q.q1 for q in results], [q.qows for q in results]
    tau = graspq.kendall_tau(q1, qows)
    assert report["force_closure"] == len(results) == tau["n"]
    assert tau["tau_b"] == report["kendall_tau_b"]
    assert (tau["concordant"], tau["discordant"], tau["ties_x"]) == (report["concordant"], report["discordant"],
                                                                      report["ties_q1"])
    pairs = graspq.most_discordant_pairs(q1, qows, 3)
    ranks = graspq.descending_ranks(q1)
    for pair, expected in zip(pairs, report["top_pairs"]):
        a, b = results[pair["preferred_by_x"]], results[pair["preferred_by_y"]]
        assert (a.id, b.id) == (expected["preferred_by_q1"]["id"], expected["preferred_by_qows"]["id"])
        assert pair["discordance"] == expected["discordance"]
        assert ranks[pair["preferred_by_x"]] == expected["preferred_by_q1"]["rank_q1"]
        grasp = grasps[int(a.id[1:])]
        assert ellipsoid.limiting_disturbance(grasp) == expected["preferred_by_q1"]["limiting_disturbance"] | {
            "intensity": expected["preferred_by_q1"]["largest_disturbance"]}
    assert graspq.kendall_tau([1.0], [2.0])["tau_b"] is None


def test_contacts_without_normals_are_snapped_like_cli(ellipsoid, ellipsoid_grasps, cli, tmp_path):
    lines = []
    for g in ellipsoid_grasps[1:6]:
        d = g.to_dict()
        for k, contact in enumerate(d["contacts"]):
            contact["position"] = [1.02 * x for x in contact["position"]]  # a little off the surface
            if k % 2 == 0:
                del contact["normal"]
        lines.append(json.dumps(d))
    path = tmp_path / "unsnapped.grasps.jsonl"
    path.write_text("\n".join(lines) + "\n")
    expected = [json.loads(line) for line in cli("eval", "--mesh", ELLIPSOID, "--grasps", path).stdout.splitlines()]
    grasps = graspq.read_grasps(path)
    assert grasps[0].contacts_without_normal == [0, 2]
    got = [q.to_dict() for q in ellipsoid.evaluate_batch(grasps, threads=2)]
    assert without_time(got) == without_time(expected)
    assert [s["contact"] for s in got[0]["snapped"]] == [0, 2] and all(s["distance"] > 0 for s in got[0]["snapped"])
    # positions alone (normals=None): every contact snapped, as closest_points does it
    g = ellipsoid_grasps[1]
    q = ellipsoid.evaluate(g.positions * 1.02)
    positions, normals, distances, _ = ellipsoid.closest_points(g.positions * 1.02)
    assert [s["position"] for s in q.snapped] == positions.tolist()
    assert [s["normal"] for s in q.snapped] == normals.tolist()
    assert q.qows == ellipsoid.evaluate(positions, normals).qows
    hits, _, along, _ = ellipsoid.ray_hits([0, 0, 0], [1, 0, 0])  # through a vertex: each of its triangles
    assert len(hits) >= 1
    np.testing.assert_allclose(hits, np.tile([0.06, 0, 0], (len(hits), 1)), atol=1e-12)
    np.testing.assert_allclose(along, 0.06, rtol=1e-12)
    hits, _, _, _ = ellipsoid.ray_hits([-0.1, 0.003, 0.002], [1, 0, 0])  # in and out again
    assert len(hits) == 2 and hits[0, 0] < 0 < hits[1, 0]
    assert ellipsoid.closest_points(hits)[2].max() < 1e-15
