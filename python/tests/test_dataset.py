"""graspq.dataset on Dask LocalClusters (started once for the module): 2 workers equal 1 worker byte
for byte, the grasps are sample_grasps' and the values evaluate_batch's, a worker killed mid-run, an
interrupted run resumed, broken meshes among good ones, the command line with a TOML config."""
import hashlib
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

distributed = pytest.importorskip("distributed", reason="graspq.dataset needs Dask distributed (Debian: python3-distributed)")
pytest.importorskip("h5py", reason="graspq.dataset needs h5py (Debian: python3-h5py)")

import graspq  # noqa: E402
from graspq import dataset  # noqa: E402

MESHES = ["joint.off", "helmet.off", "oblong.off", "rotor.off"]
SETTINGS = {"contacts": 4, "grasps": 90, "seed": 7}
CHUNK = 16


@pytest.fixture(scope="module")
def clusters():
    """{1: address, 2: address}: LocalClusters of 1 and 2 single-threaded worker processes."""
    import dask
    dask.config.set({"distributed.scheduler.allowed-failures": 5})
    made = {n: distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                                        silence_logs=50) for n in (1, 2)}
    yield {n: c.scheduler_address for n, c in made.items()}
    for c in made.values():
        c.close()


@pytest.fixture(scope="module")
def meshes(data_dir):
    return [str(data_dir / "meshes" / m) for m in MESHES]


def file_hashes(folder):
    """{name: SHA-256} of the HDF5 files of a dataset folder."""
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.glob("*.h5*"))}


@pytest.fixture(scope="module")
def reference(clusters, meshes, tmp_path_factory):
    """The dataset of a 1-worker run: its folder and file hashes."""
    out = tmp_path_factory.mktemp("one-worker")
    manifest = dataset.run(meshes, out, SETTINGS, scheduler=clusters[1], chunk=CHUNK)
    assert manifest["complete"] == 4 and manifest["failed"] == 0
    return out, file_hashes(out)


def test_two_workers_write_the_same_bytes_as_one(clusters, meshes, reference, tmp_path):
    out = tmp_path / "two"
    manifest = dataset.run(meshes, out, SETTINGS, scheduler=clusters[2], chunk=25)  # another chunk size too
    assert (manifest["complete"], manifest["failed"], manifest["pending"]) == (4, 0, 0)
    assert manifest["runs"][-1]["worker_processes"] == 2  # both workers did some of it
    assert file_hashes(out) == reference[1]
    assert sorted(reference[1]) == sorted(m.replace(".off", ".h5") for m in MESHES)
    for entry in manifest["objects"]:
        assert entry["file_sha256"] == reference[1][entry["file"]]
        assert entry["sha256"] == hashlib.sha256(open(entry["mesh"], "rb").read()).hexdigest()


def test_files_hold_graspq_samples_and_values(meshes, reference):
    """Grasps are sample_grasps(K, n, seed), values evaluate_batch's, properties the mesh's."""
    out = reference[0]
    for mesh in meshes:
        data = dataset.read_object(out / os.path.basename(mesh).replace(".off", ".h5"))
        obj = graspq.GraspedObject(mesh)
        grasps = obj.sample_grasps(SETTINGS["grasps"], contacts=SETTINGS["contacts"], seed=SETTINGS["seed"])
        assert data["positions"].shape == (90, 4, 3)
        np.testing.assert_array_equal(data["positions"], np.stack([g.positions for g in grasps]))
        np.testing.assert_array_equal(data["normals"], np.stack([g.normals for g in grasps]))
        results = obj.evaluate_batch(grasps, threads=1)
        np.testing.assert_array_equal(data["q1"], [q.q1 for q in results])
        np.testing.assert_array_equal(data["qows"], [q.qows for q in results])
        assert "qtws" not in data  # no task wrenches: as graspq eval, not a metric
        assert list(data["status"]) == [q.status for q in results]
        np.testing.assert_array_equal(data["force_closure"], [q.force_closure for q in results])
        np.testing.assert_array_equal(data["facets_built"], [q.facets_built for q in results])
        assert 0 < data["force_closure"].sum() < 90
        a, m = data["attrs"], data["mesh"]
        assert a["complete"] and a["graspq_version"] == graspq.__version__ and a["mesh_path"] == mesh
        assert json.loads(a["settings"])["seed"] == 7 and a["metrics"] == "q1,qows" and a["friction"] == 0.5
        assert a["force_closure"] == data["force_closure"].sum()
        assert m["volume"] == obj.properties.volume and m["rho"] == obj.rho
        np.testing.assert_array_equal(m["center_of_mass"], obj.center_of_mass)


def test_a_worker_killed_mid_run(clusters, meshes, reference, tmp_path):
    killed = []

    def kill_a_busy_worker(info):
        if killed or info["kind"] != "chunk":
            return
        client = info["client"]
        deadline = time.monotonic() + 10
        while not (busy := [address for address, keys in client.processing().items() if keys]):
            assert time.monotonic() < deadline, "no task in flight to kill"
            time.sleep(0.002)
        pid = client.run(os.getpid, workers=busy[:1])[busy[0]]
        os.kill(pid, signal.SIGKILL)
        killed.append(pid)

    # Small chunks (the output does not depend on them): many tasks, so that some are still in flight
    # when the first result arrives, however fast this machine is.
    manifest = dataset.run(meshes, tmp_path, SETTINGS, scheduler=clusters[2], chunk=2, on_result=kill_a_busy_worker)
    assert killed
    assert (manifest["complete"], manifest["failed"]) == (4, 0)
    assert file_hashes(tmp_path) == reference[1]


def test_an_interrupted_run_resumes(clusters, meshes, reference, tmp_path):
    def interrupt_after_the_first_object(info):
        manifest = json.loads((tmp_path / dataset.MANIFEST).read_text())
        if manifest["complete"] >= 1:
            raise KeyboardInterrupt

    with pytest.raises(dataset.Interrupted):
        dataset.run(meshes, tmp_path, SETTINGS, scheduler=clusters[2], chunk=CHUNK,
                    on_result=interrupt_after_the_first_object)
    manifest = json.loads((tmp_path / dataset.MANIFEST).read_text())
    done = [o["file"] for o in manifest["objects"] if o["status"] == "complete"]
    assert 1 <= len(done) < 4 and manifest["pending"] == 4 - len(done)
    assert not list(tmp_path.glob("*.partial"))  # unfinished files are not left behind
    assert set(file_hashes(tmp_path)) == set(done)
    before = {name: (tmp_path / name).stat().st_mtime_ns for name in done}

    manifest = dataset.run(meshes, tmp_path, SETTINGS, scheduler=clusters[2], chunk=CHUNK)
    assert manifest["complete"] == 4 and manifest["runs"][-1]["skipped"] == len(done)
    assert {name: (tmp_path / name).stat().st_mtime_ns for name in done} == before  # kept, not redone
    assert file_hashes(tmp_path) == reference[1]

    # A complete file that was changed since is redone; one that is fine is kept.
    damaged = tmp_path / done[0]
    damaged.write_bytes(damaged.read_bytes()[:-10] + b"0123456789")
    manifest = dataset.run(meshes, tmp_path, SETTINGS, scheduler=clusters[2], chunk=CHUNK)
    assert manifest["runs"][-1]["skipped"] == 3 and manifest["runs"][-1]["objects"] == 1
    assert file_hashes(tmp_path) == reference[1]


def test_broken_meshes_are_recorded_and_stop_nothing(clusters, meshes, reference, data_dir, tmp_path):
    bad = [str(data_dir / "bad-inputs" / name) for name in ("empty.stl", "incorrectFaceCounter.bin.stl", "twoVertices.ascii.stl")]
    missing = str(tmp_path / "missing.off")
    out = tmp_path / "out"
    manifest = dataset.run([bad[0], meshes[0], bad[1], meshes[1], missing, meshes[2], bad[2], meshes[3]], out,
                           SETTINGS, scheduler=clusters[2], chunk=CHUNK)
    assert (manifest["complete"], manifest["failed"]) == (4, 4)
    failures = {f["mesh"]: f["error"] for f in manifest["failures"]}
    assert sorted(failures) == sorted(bad + [missing])
    for path in bad:
        with pytest.raises(graspq.InputError) as error:
            graspq.GraspedObject(path)
        assert failures[path] == str(error.value)  # graspq's own message
    assert "No such file" in failures[missing]
    assert file_hashes(out) == reference[1]


def test_bad_settings_are_refused_before_any_work(meshes, tmp_path):
    with pytest.raises(ValueError, match="method"):
        dataset.run(meshes, tmp_path, {"method": "nonsense"}, scheduler="tcp://127.0.0.1:1")
    with pytest.raises(ValueError, match="unknown dataset setting"):
        dataset.normalise_settings({"grasp": 10})
    with pytest.raises(ValueError, match="friction"):
        dataset.normalise_settings({"friction": -1})
    with pytest.raises(ValueError, match="contact model"):
        dataset.normalise_settings({"contact_model": "sticky"})
    assert not list(tmp_path.iterdir())


def test_statuses_and_metrics_are_graspqs(reference):
    # The status enum of the files is graspq.Status, whatever statuses graspq has.
    import h5py
    with h5py.File(next(reference[0].glob("*.h5")), "r") as f:
        assert h5py.check_enum_dtype(f["quality/status"].dtype) == {s.name: s.value for s in graspq.Status}
    assert set(dataset.ALL_METRICS) == {m.value for m in graspq.Metric} - {"resistance"}
    soft = dataset.normalise_settings({"contact_model": "soft", "contacts": 2, "metrics": "q1,msv"})
    assert soft["contact_model"] == "soft" and soft["metrics"] == ["q1", "msv"]
    assert soft["torsional_friction"] is None  # each object's default, 1% of its rho, as evaluate()'s
    assert dataset.normalise_settings({"torsional_friction": "0.002"})["torsional_friction"] == 0.002


def test_command_line_with_a_toml_config(clusters, meshes, reference, tmp_path):
    config = tmp_path / "labels.toml"
    config.write_text(f'meshes = {json.dumps(meshes[:2])}\ncontacts = 4\ngrasps = 90\nseed = 3\nchunk = 40\n')
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(graspq.__file__)))
    command = [sys.executable, "-m", "graspq.dataset", "--config", str(config), "--out", str(out), "--seed", "7",
               "--scheduler", clusters[2]]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120, env=env)
    assert result.returncode == 0, result.stderr
    assert "2 objects complete, 0 failed" in result.stderr
    hashes = file_hashes(out)
    assert hashes == {name: reference[1][name] for name in hashes} and len(hashes) == 2  # --seed 7 overrides 3
    result = subprocess.run(command, capture_output=True, text=True, timeout=120, env=env)
    assert result.returncode == 0 and "nothing to do" in result.stderr
    help_text = subprocess.run([sys.executable, "-m", "graspq.dataset", "--help"], capture_output=True, text=True,
                               env=env, timeout=60).stdout
    assert "--scheduler" in help_text and "--workers" in help_text


def test_ctrl_c_on_the_command_line(clusters, meshes, tmp_path):
    """SIGINT (what Ctrl-C sends) stops the client cleanly: status 130, the finished objects kept, the
    rest pending in the manifest, no partial file left."""
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(graspq.__file__)))
    process = subprocess.Popen([sys.executable, "-m", "graspq.dataset", "--meshes", *meshes, "--out", str(out),
                                "--grasps", "20000", "--chunk", "500", "--scheduler", clusters[2]],
                               stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 60
    while not list(out.glob("*.h5")) and process.poll() is None:
        assert time.monotonic() < deadline, "no object completed"
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr
    manifest = json.loads((out / dataset.MANIFEST).read_text())
    assert manifest["complete"] >= 1 and manifest["pending"] >= 1 and manifest["failed"] == 0
    assert not list(out.glob("*.partial"))


def test_own_local_cluster_runs_with_quiet_dask_settings(meshes, reference, tmp_path):
    """With no scheduler, run() starts its LocalCluster under LOCAL_CLUSTER_CONFIG (the workers' profiler
    off, ...), writes what the other runs write, and leaves this process's Dask settings as they were."""
    import dask
    before = dask.config.get("distributed.worker.profile.enabled")
    seen = []

    def look(info):
        if not seen:
            seen.append(info["client"].run(lambda: dask.config.get("distributed.worker.profile.enabled")))

    manifest = dataset.run(meshes[:1], tmp_path, SETTINGS, workers=1, chunk=45, on_result=look)
    assert manifest["complete"] == 1 and manifest["runs"][-1]["workers"] == 1
    assert seen and list(seen[0].values()) == [False]
    assert dask.config.get("distributed.worker.profile.enabled") == before
    name = os.path.basename(meshes[0]).replace(".off", ".h5")
    assert file_hashes(tmp_path)[name] == reference[1][name]
