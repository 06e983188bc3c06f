"""graspq.view: the page of graspq view from Python. The same page as the command line for the
same input, the data it embeds (mesh, grasps, results matched by id), lists of Grasp and Quality
objects, the Jupyter representation and errors."""
import base64
import html
import json
import re

import numpy as np
import pytest

import graspq
from conftest import ELLIPSOID, ELLIPSOID_GRASPS

pytestmark = pytest.mark.skipif(not graspq._graspq._viewer_available(),
                                reason="graspq was built without the viewer (GRASPQ_BUILD_VIEWER OFF: no npm)")


def page_data(page):
    match = re.search(r'<script type="application/json" id="graspq-data">(.*?)</script>', page, re.S)
    assert match, "no data block in the page"
    return json.loads(match.group(1))


def decode(text, dtype):
    return np.frombuffer(base64.b64decode(text), dtype=dtype)


def test_view_embeds_the_mesh_and_the_grasps(tmp_path):
    obj = graspq.GraspedObject(str(ELLIPSOID))
    out = tmp_path / "view.html"
    shown = graspq.view(obj, ELLIPSOID_GRASPS, path=out)
    assert shown.path == str(out)
    assert out.read_text(encoding="utf-8") == shown.html
    data = page_data(shown.html)
    vertices = decode(data["mesh"]["vertices"], np.float32).reshape(-1, 3)
    assert np.array_equal(vertices, obj.mesh.vertices.astype(np.float32))
    triangles = decode(data["mesh"]["triangles"], np.uint32).reshape(-1, 3)
    assert triangles.shape == obj.mesh.triangles.shape
    ids = [json.loads(line)["id"] for line in ELLIPSOID_GRASPS.read_text().splitlines() if line.strip()]
    assert [g["id"] for g in data["grasps"]] == ids
    assert all(g["result"] is None for g in data["grasps"])
    assert data["three"] == graspq._graspq._three_version() != ""


def test_view_takes_grasp_and_quality_objects(tmp_path):
    obj = graspq.GraspedObject(str(ELLIPSOID))
    grasps = graspq.read_grasps(str(ELLIPSOID_GRASPS))
    qualities = [obj.evaluate(g) for g in grasps]
    shown = graspq.view(obj, grasps, results=qualities)
    data = page_data(shown.html)
    assert len(data["grasps"]) == len(grasps)
    for g, q in zip(data["grasps"], qualities):
        assert g["id"] == q.to_dict()["id"]
        assert g["result"]["q1"] == q.q1
        assert g["result"]["qows"] == q.qows
    assert shown.warnings == []
    # dicts and a mesh path work too; results in another order are matched by id
    dicts = [g.to_dict() for g in grasps]
    reordered = [q.to_dict() for q in reversed(qualities)]
    again = page_data(graspq.view(str(ELLIPSOID), dicts, results=reordered).html)
    assert [g["result"]["q1"] for g in again["grasps"]] == [q.q1 for q in qualities]


def test_view_equals_the_command_line_page(tmp_path, cli):
    results = tmp_path / "results.jsonl"
    results.write_text(cli("eval", "--mesh", ELLIPSOID, "--grasps", ELLIPSOID_GRASPS).stdout)
    ply = tmp_path / "tripod.ply"
    cli("surface", "--mesh", ELLIPSOID, "--grasp", ELLIPSOID_GRASPS, "--id", "tripod", "--directions", "42", "--ply", ply)
    page = tmp_path / "cli.html"
    cli("view", "--mesh", ELLIPSOID, "--grasps", ELLIPSOID_GRASPS, "--results", results, "--surface", ply, "--out", page)
    mine = graspq.view(ELLIPSOID, ELLIPSOID_GRASPS, results=results, surface=ply)
    assert page_data(mine.html) == page_data(page.read_text(encoding="utf-8"))
    assert mine.html == page.read_text(encoding="utf-8")


def test_repr_html_is_an_escaped_iframe():
    shown = graspq.view(ELLIPSOID, ELLIPSOID_GRASPS)
    frame = shown._repr_html_()
    assert frame.startswith("<iframe ") and frame.endswith("</iframe>")
    srcdoc = re.search(r'srcdoc="([^"]*)"', frame).group(1)
    assert html.unescape(srcdoc) == shown.html
    assert "<script" not in srcdoc


def test_view_warns_about_unmatched_results(tmp_path):
    grasps = graspq.read_grasps(str(ELLIPSOID_GRASPS))[:2]
    with pytest.warns(UserWarning, match="1 grasp\\(s\\) have no result record"):
        shown = graspq.view(ELLIPSOID, grasps, results=[{"id": grasps[0].id, "q1": 0.1}])
    assert len(shown.warnings) == 1


def test_view_takes_the_contact_model_as_the_command_line(tmp_path, cli):
    page = tmp_path / "cli.html"
    cli("view", "--mesh", ELLIPSOID, "--grasps", ELLIPSOID_GRASPS, "--contact-model", "soft",
        "--torsional-friction", "0.004", "--out", page)
    mine = graspq.view(ELLIPSOID, ELLIPSOID_GRASPS, contact_model="soft", torsional_friction=0.004)
    assert mine.html == page.read_text(encoding="utf-8")
    data = page_data(mine.html)
    assert data["grasps"] and all(g["contact_model"] == "soft" for g in data["grasps"])
    assert all(c["contact_model"] == "soft" for g in data["grasps"] for c in g["contacts"])
    frictionless = page_data(graspq.view(ELLIPSOID, ELLIPSOID_GRASPS, contact_model=graspq.ContactModel.FRICTIONLESS,
                                         friction=0.0).html)
    assert all(g["contact_model"] == "frictionless" for g in frictionless["grasps"])
    # None: hard point contacts, soft jaws (what evaluate() gives them); a grasp's own model wins.
    grasps = [graspq.Grasp([[0.06, 0, 0], [-0.06, 0, 0], [0, 0.04, 0]], [[1, 0, 0], [-1, 0, 0], [0, 1, 0]], id="point"),
              graspq.Grasp.from_jaw([0, 0, 0], [1, 0, 0], 0.2, [0, 0, 1], id="jaw"),
              graspq.Grasp([[0.06, 0, 0], [-0.06, 0, 0]], [[1, 0, 0], [-1, 0, 0]], id="own", contact_model="frictionless")]
    models = {g["id"]: g["contact_model"] for g in page_data(graspq.view(ELLIPSOID, grasps, friction=0.5).html)["grasps"]}
    assert models == {"point": "hard", "jaw": "soft", "own": "frictionless"}
    models = {g["id"]: g["contact_model"]
              for g in page_data(graspq.view(ELLIPSOID, grasps, contact_model="hard").html)["grasps"]}
    assert models == {"point": "hard", "jaw": "hard", "own": "frictionless"}
    # The checks of Grasp() and graspq view.
    with pytest.raises(graspq.InputError, match="unknown contact model 'sticky'"):
        graspq.view(ELLIPSOID, ELLIPSOID_GRASPS, contact_model="sticky")
    with pytest.raises(graspq.InputError, match="torsional"):
        graspq.view(ELLIPSOID, ELLIPSOID_GRASPS, contact_model="soft", torsional_friction=-1.0)
    with pytest.raises(graspq.InputError, match="friction"):
        graspq.view(ELLIPSOID, ELLIPSOID_GRASPS, contact_model="hard", friction=0.0)


def test_view_errors():
    with pytest.raises(graspq.InputError, match="missing.off"):
        graspq.view("missing.off", ELLIPSOID_GRASPS)
    with pytest.raises(graspq.InputError, match="a grasp is a graspq.Grasp, a dict or a JSON string"):
        graspq.view(ELLIPSOID, [42])
    with pytest.raises(graspq.InputError, match="grasp 0"):
        graspq.view(ELLIPSOID, [{"contacts": "nope"}])
    with pytest.raises(graspq.InputError, match="missing.ply: cannot open"):
        graspq.view(ELLIPSOID, ELLIPSOID_GRASPS, surface="missing.ply")
    with pytest.raises(graspq.InputError, match="no-results.jsonl: cannot open results file"):
        graspq.view(ELLIPSOID, ELLIPSOID_GRASPS, results="no-results.jsonl")
