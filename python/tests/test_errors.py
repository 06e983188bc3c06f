"""Invalid input raises graspq.InputError (a ValueError) with the command line's message."""
import json
import warnings

import numpy as np
import pytest

import graspq
from conftest import ELLIPSOID, ELLIPSOID_GRASPS, cli_error

TRIPOD = (np.array([[0.06, 0, 0], [-0.03, 0.034641016151, 0], [-0.03, -0.034641016151, 0]]),
          np.array([[1.0, 0, 0], [-0.3592106040535496, 0.9332565252573828, 0],
                    [-0.35921060405355015, -0.9332565252573826, 0]]))


def test_input_error_is_a_value_error():
    assert issubclass(graspq.InputError, ValueError)


@pytest.mark.parametrize("flags,kwargs", [
    (["--method", "quickhull"], dict(method="quickhull")),
    (["--friction", "-1"], dict(friction=-1.0)),
    (["--cone-edges", "2"], dict(cone_edges=2)),
    (["--torque-scale", "0"], dict(torque_scale=0.0)),
    (["--method", "pqh", "--metric", "qows"], dict(method="pqh", metrics="qows")),
])
def test_bad_options_same_message_as_cli(flags, kwargs, cli, ellipsoid):
    expected = cli_error(cli, "eval", "--mesh", ELLIPSOID, "--grasps", ELLIPSOID_GRASPS, *flags)
    with pytest.raises(graspq.InputError) as error:
        ellipsoid.evaluate(*TRIPOD, **kwargs)
    assert str(error.value) == expected
    with pytest.raises(graspq.InputError) as error:
        ellipsoid.evaluate_batch([TRIPOD], **kwargs)
    assert str(error.value) == expected


def test_messages_name_the_front_ends_own_parameter(cli, ellipsoid):
    # The library says what is missing; each front end names its own way to give it.
    assert cli_error(cli, "eval", "--mesh", ELLIPSOID, "--grasps", ELLIPSOID_GRASPS, "--metric", "qtws") == \
        "metric qtws needs a task wrench space (--tws FILE)"
    for call in (lambda: ellipsoid.evaluate(*TRIPOD, metrics="qtws"),
                 lambda: ellipsoid.evaluate_batch([TRIPOD], metrics="qtws")):
        with pytest.raises(graspq.InputError) as error:
            call()
        assert str(error.value) == "metric qtws needs a task wrench space (task_wrenches=)"


def test_missing_mesh_same_message_as_cli(cli, tmp_path):
    missing = tmp_path / "missing.off"
    expected = cli_error(cli, "info", "--mesh", missing)
    with pytest.raises(graspq.InputError) as error:
        graspq.GraspedObject(missing)
    assert str(error.value) == expected
    with pytest.raises(graspq.InputError) as error:
        graspq.load_mesh(str(missing))
    assert str(error.value) == expected


def test_malformed_mesh_same_message_as_cli(cli, tmp_path):
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 nan\n3 0 1 2\n")
    expected = cli_error(cli, "info", "--mesh", bad)
    with pytest.raises(graspq.InputError) as error:
        graspq.GraspedObject(bad)
    assert str(error.value) == expected


def test_bad_stl_files_same_message_as_cli(cli, data_dir):
    files = sorted((data_dir / "bad-inputs").glob("*.stl"))
    assert files
    for path in files:
        result = cli("info", "--mesh", path, check=False)
        if result.returncode == 0:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", graspq.MeshWarning)
                graspq.GraspedObject(path)  # accepted by both (perhaps with warnings)
            continue
        expected = result.stderr.strip().splitlines()[-1][len("graspq: error: "):]
        # The library's message; each front end names its own way to read a file leniently.
        expected = expected.replace("; use --lenient-stl to read it anyway", "; pass lenient_stl=True to read it anyway")
        with pytest.raises(graspq.InputError) as error:
            graspq.GraspedObject(path)
        assert str(error.value) == expected, path.name


def test_malformed_grasp_lines_same_message_as_cli(cli, tmp_path):
    grasps = tmp_path / "bad.grasps.jsonl"
    good = json.loads(ELLIPSOID_GRASPS.read_text().splitlines()[1])
    zero_normal = json.loads(json.dumps(good))
    zero_normal["contacts"][1]["normal"] = [0, 0, 0]
    zero_normal["id"] = "zero"
    grasps.write_text("\n".join([json.dumps(good), "{not json", json.dumps(zero_normal),
                                 json.dumps({"id": "nocontacts"})]) + "\n")
    result = cli("eval", "--mesh", ELLIPSOID, "--grasps", grasps, check=False)
    assert result.returncode == 2
    records = [json.loads(line) for line in result.stdout.splitlines()]
    lines = graspq.read_grasp_file(grasps)
    assert [line.id for line in lines] == [r["id"] for r in records]
    assert [line.error for line in lines] == [r.get("message") if r["status"] == "error" else None for r in records]
    assert lines[0].grasp is not None and lines[1].grasp is None
    with pytest.raises(graspq.InputError) as error:
        graspq.read_grasps(grasps)
    assert str(error.value) == records[1]["message"]
    # the same grasp as a dict, through the same parser
    with pytest.raises(graspq.InputError, match="contact 1: contact normal has zero length"):
        graspq.Grasp.from_dict(zero_normal)


def test_missing_grasp_file_same_message_as_cli(cli, tmp_path):
    missing = tmp_path / "none.jsonl"
    expected = cli_error(cli, "eval", "--mesh", ELLIPSOID, "--grasps", missing)
    with pytest.raises(graspq.InputError) as error:
        graspq.read_grasp_file(missing)
    assert str(error.value) == expected


def test_bad_arrays(ellipsoid):
    positions, normals = TRIPOD
    with pytest.raises(graspq.InputError, match=r"positions must be an N x 3 array, got shape \(3, 2\)"):
        ellipsoid.evaluate(positions[:, :2], normals)
    with pytest.raises(graspq.InputError, match="same number of rows, got 3 and 2"):
        ellipsoid.evaluate(positions, normals[:2])
    with pytest.raises(graspq.InputError, match="normals must be an array of numbers"):
        ellipsoid.evaluate(positions, "up")
    zero = normals.copy()
    zero[2] = 0
    with pytest.raises(graspq.InputError, match="^contact 2: contact normal has zero length$"):
        ellipsoid.evaluate(positions, zero)
    with pytest.raises(graspq.InputError, match=r"grasps\[1\] \(grasp 1\): contact 2: contact normal has zero length"):
        ellipsoid.evaluate_batch([TRIPOD, (positions, zero)])
    nan = positions.copy()
    nan[0, 0] = np.nan
    with pytest.raises(graspq.InputError, match="grasp g: contact 0: contact position is not finite"):
        graspq.Grasp(nan, normals, id="g")
    with pytest.raises(graspq.InputError, match="a grasp needs at least 1 contact"):
        ellipsoid.evaluate(np.zeros((0, 3)), np.zeros((0, 3)))
    with pytest.raises(graspq.InputError, match="unknown cone convention 'graspit'"):
        ellipsoid.evaluate(*TRIPOD, cone_convention="graspit")
    with pytest.raises(graspq.InputError, match="unknown metric 'q2'"):
        ellipsoid.evaluate(*TRIPOD, metrics="q1,q2")
    with pytest.raises(graspq.InputError, match="threads must be >= 0"):
        ellipsoid.evaluate_batch([TRIPOD], threads=-1)
    with pytest.raises(graspq.InputError, match=r"positions\[0\] must be an n x 3 array, got shape \(\) \(evaluate_batch takes .* a list of "
                       "Grasp objects"):
        ellipsoid.evaluate_batch([42])
    with pytest.raises(graspq.InputError, match="a grasp must be a graspq.Grasp"):
        ellipsoid.evaluate_batch([TRIPOD, 42])


def test_memory_budget_error_names_the_estimate(ellipsoid):
    with pytest.raises(graspq.InputError, match="over the memory budget of 1 MiB"):
        ellipsoid.evaluate(*TRIPOD, method="paper", ows_vertices="hull", memory_budget_mib=1)


def test_bad_mesh_arrays():
    with pytest.raises(graspq.InputError, match="triangle 0 has vertex index 3 out of range"):
        graspq.Mesh(np.eye(3), [[0, 1, 3]])
    with pytest.raises(graspq.InputError, match="every triangle of the mesh has zero area"):
        graspq.Mesh(np.zeros((3, 3)), [[0, 1, 2]])


@pytest.mark.parametrize("read", [graspq.load_mesh, graspq.GraspedObject])
def test_strict_stl_error_names_the_python_keyword(read, data_dir):
    """An input given from Python is named as Python spells it: the keyword, not the CLI flag."""
    with pytest.raises(graspq.InputError) as error:
        read(data_dir / "bad-inputs" / "solidNameMismatch.ascii.stl")
    assert str(error.value).endswith("; pass lenient_stl=True to read it anyway")
    assert "--lenient-stl" not in str(error.value)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", graspq.MeshWarning)  # GraspedObject reports the leniency
        read(data_dir / "bad-inputs" / "solidNameMismatch.ascii.stl", lenient_stl=True)
