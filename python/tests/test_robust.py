"""GraspedObject.robust: zero sigmas give the nominal values exactly, threads change nothing, the
arrays agree with the records and with `graspq robust`, bad options are clear errors."""
import json

import numpy as np
import pytest

import graspq
from conftest import ELLIPSOID, ELLIPSOID_GRASPS


def _without_times(record):
    record = {k: v for k, v in record.items() if k != "time_us"}
    if "robust" in record:
        record["robust"] = {k: v for k, v in record["robust"].items() if k != "time_us"}
    return record


NOISY = dict(sigma_position=0.002, sigma_rotation=5.0, sigma_friction=0.1, sigma_normal=2.0, seed=4)


def test_zero_sigmas_give_the_nominal_values_with_std_zero(ellipsoid, ellipsoid_grasps):
    r = ellipsoid.robust(ellipsoid_grasps, samples=4, metrics="q1,qows,msv")
    assert r["id"] == [g.id for g in ellipsoid_grasps]
    nominal = ellipsoid.evaluate_batch(ellipsoid_grasps, metrics="q1,qows,msv")
    for m in ("q1", "qows", "msv"):
        expected = np.array([q.to_dict()[m] for q in nominal])
        np.testing.assert_array_equal(r[m], expected)
        np.testing.assert_array_equal(r[m + "_mean"], expected)  # bit for bit
        np.testing.assert_array_equal(r[m + "_p5"], expected)
        np.testing.assert_array_equal(r[m + "_std"], 0.0)
        assert r["values"][m].shape == (len(ellipsoid_grasps), 4)
    np.testing.assert_array_equal(r["p_force_closure"], r["force_closure"].astype(float))


def test_threads_do_not_change_the_results(ellipsoid, ellipsoid_grasps):
    one = ellipsoid.robust(ellipsoid_grasps, samples=8, threads=1, **NOISY)
    two = ellipsoid.robust(ellipsoid_grasps, samples=8, threads=2, **NOISY)
    assert [_without_times(x) for x in one["records"]] == [_without_times(x) for x in two["records"]]
    np.testing.assert_array_equal(one["values"]["q1"], two["values"]["q1"])
    assert np.nanmax(one["q1_std"]) > 0.0  # the perturbations changed something


def test_arrays_are_the_statistics_of_the_values(ellipsoid, ellipsoid_grasps):
    r = ellipsoid.robust(ellipsoid_grasps, samples=16, **NOISY)
    values = r["values"]["qows"]
    assert np.all(r["errors"] == 0) and np.all(r["evaluated"] == 16)
    np.testing.assert_allclose(r["qows_mean"], values.mean(axis=1), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(r["qows_std"], values.std(axis=1), rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(r["qows_p5"], np.percentile(values, 5, axis=1), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(r["qows_p50"], np.percentile(values, 50, axis=1), rtol=1e-12, atol=1e-15)
    fc = r["values"]["q1"] > 0
    np.testing.assert_array_equal(r["p_force_closure"], fc.mean(axis=1))


def test_the_records_are_those_of_the_command_line(cli, ellipsoid, ellipsoid_grasps):
    result = cli("robust", "--mesh", str(ELLIPSOID), "--grasps", str(ELLIPSOID_GRASPS), "--samples", "5",
                 "--sigma-position", "0.002", "--sigma-rotation", "5", "--sigma-friction", "0.1",
                 "--sigma-normal", "2", "--seed", "4")
    lines = [json.loads(line) for line in result.stdout.splitlines()]
    r = ellipsoid.robust(ellipsoid_grasps, samples=5, **NOISY)
    assert [_without_times(x) for x in lines] == [_without_times(x) for x in r["records"]]


@pytest.mark.parametrize("keywords, message", [
    (dict(samples=0), "samples must be at least 1, got 0"),
    (dict(sigma_position=-1.0), "sigma_position must be finite and >= 0, got -1"),
    (dict(sigma_rotation=float("nan")), "sigma_rotation (degrees) must be finite and >= 0, got nan"),
    (dict(sigma_normal=181.0), "sigma_normal (degrees) must be at most 180, got 181"),
])
def test_bad_options_are_clear_errors(ellipsoid, ellipsoid_grasps, keywords, message):
    with pytest.raises(graspq.InputError) as error:
        ellipsoid.robust(ellipsoid_grasps, **keywords)
    assert str(error.value) == message
