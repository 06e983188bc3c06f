"""Names (enums equal to the C++ name tables, one spelling of each status), result classes and the
NaN-free disturbance surface."""
import warnings

import numpy as np
import pytest

import graspq
from graspq import names


def test_enums_are_the_cpp_name_tables():
    tables = graspq._graspq._name_tables()
    assert set(tables) == set(names.TABLES)
    for kind, enum in names.TABLES.items():
        if enum is graspq.Status:
            assert tuple(member.name for member in enum) == tables[kind]
            assert [member.value for member in enum] == list(range(len(enum)))
        else:
            assert tuple(member.value for member in enum) == tables[kind], kind
    assert tuple(graspq.methods()) == tables["method"]


def test_every_status_is_one_word_with_underscores():
    tables = graspq._graspq._name_tables()
    for kind in ("status", "hull_status", "ellipsoid_status"):
        for name in tables[kind]:
            assert name.replace("_", "").isalpha() and name == name.lower(), (kind, name)
    assert graspq.convex_hull(np.eye(6)[:3]).status == "rank_deficient" == graspq.HullStatus.RANK_DEFICIENT
    flat = graspq.minimum_volume_enclosing_ellipsoid(np.eye(6)[:3])
    assert flat.status == "rank_deficient" == graspq.EllipsoidStatus.RANK_DEFICIENT


def test_enum_members_are_accepted_as_names(ellipsoid, ellipsoid_grasps):
    g = ellipsoid_grasps[1]
    by_enum = ellipsoid.evaluate(g, method=graspq.Method.BRUTE, metrics=[graspq.Metric.Q1],
                                 cone_convention=graspq.ConeConvention.UNIT_NORMAL)
    by_name = ellipsoid.evaluate(g, method="brute", metrics="q1", cone_convention="unit-normal")
    assert by_enum.q1 == by_name.q1 and by_enum.method == "brute"
    assert graspq.Status[by_name.status] is graspq.Status.ok and str(graspq.Method.PAPER) == "paper"
    assert f"{graspq.Metric.QOWS}" == "qows"


def test_method_metrics():
    assert graspq.method_metrics("ellipsoid-qhull") == ("q1", "qellipsoid")
    for method in graspq.Method:
        assert set(graspq.method_metrics(method)) <= {m.value for m in graspq.Metric}
    with pytest.raises(ValueError, match="unknown method"):
        graspq.method_metrics("")


def test_result_classes_have_a_repr_and_keep_key_access(ellipsoid, ellipsoid_grasps):
    tau = graspq.kendall_tau([1.0, 2.0, 3.0], [1.0, 3.0, 2.0])
    assert isinstance(tau, graspq.KendallTau) and tau.concordant == 2 and tau["discordant"] == 1
    assert repr(tau).startswith("KendallTau(n=3,") and tau.to_dict()["tau_b"] == pytest.approx(1 / 3)
    pair = graspq.most_discordant_pairs([1.0, 2.0], [2.0, 1.0], 1)[0]
    assert isinstance(pair, graspq.DiscordantPair) and {pair.preferred_by_x, pair.preferred_by_y} == {0, 1}
    limit = ellipsoid.limiting_disturbance(ellipsoid_grasps[1])
    assert isinstance(limit, graspq.LimitingDisturbance) and limit.position.shape == (3,)
    assert repr(limit).startswith("LimitingDisturbance(intensity=")
    assert limit.intensity == pytest.approx(ellipsoid.evaluate(ellipsoid_grasps[1]).qows, rel=1e-9)
    assert ellipsoid.limiting_disturbance(ellipsoid_grasps[0]) is None  # a pinch: not force closure
    with pytest.raises(KeyError):
        tau["nope"]


@pytest.fixture(scope="module")
def cylinder_surface(data_dir):
    with pytest.warns(graspq.MeshWarning, match="open"):  # an open cylinder (no caps)
        obj = graspq.GraspedObject(data_dir / "meshes" / "cylinder.off")
    for grasp in obj.sample_grasps(40, contacts=4, seed=2):
        if obj.evaluate(grasp).force_closure:
            return obj, grasp, obj.disturbance_surface(grasp, directions=642)
    pytest.fail("no force-closure grasp sampled on the cylinder")


def test_surface_has_a_mask_and_no_nan(cylinder_surface):
    _, _, surface = cylinder_surface
    admitted = surface.admitted
    assert admitted.dtype == np.bool_ and 0 < admitted.sum() < len(admitted)  # flat faces leave gaps
    np.testing.assert_array_equal(admitted, surface.admitting > 0)
    intensity, points = surface.intensity, surface.points
    assert isinstance(intensity, np.ma.MaskedArray) and isinstance(points, np.ma.MaskedArray)
    assert np.all(np.isfinite(intensity.data)) and np.all(np.isfinite(points.data))
    np.testing.assert_array_equal(intensity.mask, ~admitted)
    np.testing.assert_array_equal(points.mask, np.repeat(~admitted[:, None], 3, axis=1))
    # every statistic ignores the unadmitted directions and agrees with the summary
    summary = surface.to_dict()
    assert np.isfinite(intensity.min()) and intensity.min() == summary["min"]["intensity"]
    assert intensity.max() == summary["max"]["intensity"]
    assert summary["unadmitted_directions"] == int((~admitted).sum())
    assert intensity.mean() == pytest.approx(intensity.data[admitted].mean())
    np.testing.assert_allclose(np.linalg.norm(points, axis=1)[admitted], intensity.data[admitted], rtol=1e-12)
    assert np.all(admitted[surface.triangles])  # triangles use admitted corners only


def test_qows_and_the_deprecated_q_ows(cylinder_surface):
    obj, grasp, surface = cylinder_surface
    assert surface.qows == pytest.approx(obj.evaluate(grasp).qows, rel=1e-9)
    with pytest.warns(DeprecationWarning, match="use .qows"):
        assert surface.q_ows == surface.qows
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        surface.qows  # no warning
