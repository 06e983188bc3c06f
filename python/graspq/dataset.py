"""graspq.dataset: label grasp datasets on a Dask cluster, one HDF5 file per object.

    /usr/bin/python3 -m graspq.dataset --meshes data/meshes --out labels --contacts 4 --grasps 2000 --seed 1

Each object's grasps are ``GraspedObject.sample_grasps(grasps, contacts, seed)``: grasp i is drawn
from its own generator (seed, i), exactly as ``graspq plan`` and ``graspq compare --sample`` draw
theirs, so a dataset does not depend on the number of workers, the chunk size or the order in which
tasks finish. The work is split into tasks (object, chunk of grasps) run by Dask distributed: a
LocalCluster of ``--workers`` processes on this machine, or the running cluster at ``--scheduler``.
A worker loads an object once and keeps it (with its object wrench space) for the object's other
chunks. The client writes each chunk into the object's file as it arrives (``NAME.h5.partial``,
renamed to ``NAME.h5`` when complete) and keeps ``manifest.json`` up to date, so an interrupted run
is resumed by running the same command again. The layout of the files is in docs/dataset.md.

``run()`` is the Python entry point (the command line calls it); ``read_object()`` reads a file back.
"""
from __future__ import annotations

import argparse
import collections
import contextlib
import hashlib
import json
import logging
import math
import os
import pathlib
import sys
import time
import uuid
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence

import numpy as np

from .names import Status

FORMAT = "graspq-dataset"
FORMAT_VERSION = 1
MANIFEST = "manifest.json"
PARTIAL_SUFFIX = ".partial"
# Extensions taken from a folder given to --meshes (a file named explicitly may be in any format
# graspq reads, assimp's included).
MESH_EXTENSIONS = (".off", ".stl", ".obj", ".ply", ".dae", ".3ds", ".fbx", ".gltf", ".glb", ".x3d")
# graspq's evaluation statuses (graspq.Status: its names and codes), stored as an HDF5 enum (uint8).
STATUSES = {s.name: int(s) for s in Status}
# The metrics a dataset may store (resistance needs a wrench per object, which datasets do not set).
ALL_METRICS = ("q1", "qows", "qellipsoid", "qtws", "msv", "isotropy", "volume")

# The settings that decide the dataset (stored in every file and in the manifest). `chunk`,
# `workers`, `threads` and `retries` decide only how the work is run, never what is written.
DEFAULTS: Dict[str, Any] = {
    "contacts": 4,
    "grasps": 1000,
    "seed": 0,
    "method": "support",
    "metrics": None,           # every metric the method computes (graspq.method_metrics)
    "friction": 0.5,
    "cone_edges": 8,
    "cone_convention": "unit-edges",
    "torque_scale": None,      # the object's rho
    "ows_model": "vertex",
    "gws": "l1",               # or linf: GraspIt!'s L-infinity grasp wrench space (methods support and brute)
    "contact_model": "hard",
    "torsional_friction": None,  # soft contacts' gamma, in the mesh's length unit (None: 1% of the object's rho)
    "task_wrenches": None,     # a task wrench file (graspq eval's --tws) for metric qtws; every worker reads it
    "lenient_stl": False,
}
RUN_DEFAULTS: Dict[str, Any] = {"chunk": 500, "workers": None, "threads": 1, "retries": 3}
EVALUATION_KEYS = ("method", "friction", "cone_edges", "cone_convention", "torque_scale", "ows_model", "gws", "contact_model",
                   "torsional_friction", "task_wrenches")


# ---- settings -----------------------------------------------------------------------------------

def _metric_list(settings: Dict[str, Any]) -> List[str]:
    import graspq
    metrics = settings.get("metrics")
    if settings["method"] not in graspq.methods():
        raise ValueError(f"unknown method {settings['method']!r} (graspq.methods(): {', '.join(graspq.methods())})")
    default = metrics is None
    if default:
        metrics = graspq.method_metrics(settings["method"])
    if isinstance(metrics, str):
        metrics = [m.strip() for m in metrics.split(",") if m.strip()]
    if default and settings.get("task_wrenches") is None:
        metrics = [m for m in metrics if m != "qtws"]  # as graspq eval: qtws only with task wrenches
    unknown = [m for m in metrics if m not in ALL_METRICS]
    if unknown or not metrics:
        raise ValueError(f"metrics must be a subset of {', '.join(ALL_METRICS)}, got {metrics!r}")
    return list(metrics)


def normalise_settings(settings: Dict[str, Any]) -> Dict[str, Any]:
    """The dataset settings with defaults filled in and metrics spelled out, checked (unknown keys,
    counts and the evaluation options, by evaluating nothing)."""
    unknown = sorted(set(settings) - set(DEFAULTS))
    if unknown:
        raise ValueError(f"unknown dataset setting(s): {', '.join(unknown)} (known: {', '.join(DEFAULTS)})")
    out = dict(DEFAULTS)
    out.update({k: v for k, v in settings.items() if v is not None})
    for key in ("contacts", "grasps", "seed", "cone_edges"):
        out[key] = int(out[key])
    if out["contacts"] < 1 or out["grasps"] < 1 or out["seed"] < 0:
        raise ValueError("contacts and grasps must be >= 1 and seed >= 0")
    out["friction"] = float(out["friction"])
    if out["torsional_friction"] is not None:
        out["torsional_friction"] = float(out["torsional_friction"])
    if out["torque_scale"] is not None:
        out["torque_scale"] = float(out["torque_scale"])
    out["lenient_stl"] = bool(out["lenient_stl"])
    if out["task_wrenches"] is not None:
        out["task_wrenches"] = os.path.abspath(os.fspath(out["task_wrenches"]))
    out["metrics"] = _metric_list(out)
    _check_evaluation(out)
    return out


def _check_evaluation(settings: Dict[str, Any]) -> None:
    """Raises graspq.InputError (a ValueError) now, on the client, for evaluation settings graspq
    refuses, by evaluating one grasp on a tetrahedron."""
    import graspq
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    triangles = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], np.int32)
    tetrahedron = graspq.GraspedObject(graspq.Mesh(vertices, triangles))
    positions, normals = _sample(tetrahedron, 1, settings["contacts"], 0)
    _evaluate(tetrahedron, positions, normals, settings, 1)


def read_config(path: str) -> Dict[str, Any]:
    """One JSON or TOML (tomllib) file of settings: the keys of DEFAULTS and RUN_DEFAULTS, flat, with
    underscores (cone_edges = 8), plus optionally `meshes` (a list) and `out`."""
    text = pathlib.Path(path).read_bytes()
    if path.endswith(".toml"):
        import tomllib
        config = tomllib.loads(text.decode())
    else:
        config = json.loads(text)
    if not isinstance(config, dict):
        raise ValueError(f"{path}: the configuration must be a table/object of settings")
    return {k.replace("-", "_"): v for k, v in config.items()}


def _settings_json(settings: Dict[str, Any]) -> str:
    return json.dumps(settings, sort_keys=True)


# ---- the adapter to graspq's Python API (the one place that calls it per grasp) ----------------

def _sample(obj, count: int, contacts: int, seed: int):
    """positions, normals (count x contacts x 3) of sample_grasps(count, contacts, seed)."""
    grasps = obj.sample_grasps(count, contacts=contacts, seed=seed)
    positions = np.stack([g.positions for g in grasps]).reshape(count, contacts, 3)
    normals = np.stack([g.normals for g in grasps]).reshape(count, contacts, 3)
    return positions, normals


def _evaluate(obj, positions: np.ndarray, normals: np.ndarray, settings: Dict[str, Any], threads: int):
    """Evaluates B grasps (B x n x 3 arrays): {metric: B floats, 'status': B uint8, 'force_closure':
    B bool, 'facets_built': B int64, 'messages': {row: message} for failed evaluations}."""
    options = {k: settings[k] for k in EVALUATION_KEYS}
    began, cpu_began = time.perf_counter(), time.process_time()
    batch = obj.evaluate_batch(positions, normals, metrics=settings["metrics"], threads=threads, **options)
    seconds, cpu_seconds = time.perf_counter() - began, time.process_time() - cpu_began
    out: Dict[str, Any] = {m: np.asarray(getattr(batch, m), dtype=np.float64) for m in settings["metrics"]}
    out["status"] = np.asarray(batch.status, dtype=np.uint8)
    out["force_closure"] = np.asarray(batch.force_closure, dtype=bool)
    out["facets_built"] = np.asarray(batch.facets_built, dtype=np.int64)
    failed = (out["status"] != Status.ok) & (out["status"] != Status.not_force_closure)
    out["messages"] = {int(i): batch.message[i] for i in np.flatnonzero(failed) if batch.message[i]}
    out["evaluation_seconds"] = seconds  # inside graspq's evaluate_batch only
    out["evaluation_cpu_seconds"] = cpu_seconds
    return out


# ---- what runs on the workers ---------------------------------------------------------------------

def sha256_file(path: str) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


# Per worker process: the objects loaded so far (a GraspedObject keeps its OWS and support index
# once built), keyed by (mesh path, SHA-256, loading options).
_OBJECTS: "collections.OrderedDict[tuple, Any]" = collections.OrderedDict()
_OBJECTS_LIMIT = 4
_OBJECTS_STATS = {"loads": 0, "hits": 0}


def _prepared(path: str, sha256: str, settings: Dict[str, Any]):
    key = (path, sha256, settings["lenient_stl"])
    obj = _OBJECTS.get(key)
    if obj is not None:
        _OBJECTS.move_to_end(key)
        _OBJECTS_STATS["hits"] += 1
        return obj
    import warnings
    import graspq
    found = sha256_file(path)
    if found != sha256:
        raise graspq.InputError(f"{path}: this worker reads a different file (SHA-256 {found[:12]}..., the "
                                f"client's is {sha256[:12]}...): every machine must see the same meshes")
    with warnings.catch_warnings():  # graspq.MeshWarning: the file keeps them (obj.warnings)
        warnings.simplefilter("ignore", graspq.MeshWarning)
        obj = graspq.GraspedObject(path, lenient_stl=settings["lenient_stl"])
    _OBJECTS[key] = obj
    _OBJECTS_STATS["loads"] += 1
    while len(_OBJECTS) > _OBJECTS_LIMIT:
        _OBJECTS.popitem(last=False)
    return obj


def describe_object(path: str, sha256: str, settings: Dict[str, Any]) -> Dict[str, Any]:
    """Task: loads the object (once per worker) and returns its properties for the file and its
    sampled grasps (positions, normals: K x n x 3), drawn once here rather than on every worker."""
    obj = _prepared(path, sha256, settings)
    began = time.process_time()
    positions, normals = _sample(obj, settings["grasps"], settings["contacts"], settings["seed"])
    sample_cpu_seconds = time.process_time() - began
    p = obj.properties
    return {"positions": positions, "normals": normals, "sample_cpu_seconds": sample_cpu_seconds,
        "format": obj.format, "warnings": list(obj.warnings),
        "vertices": int(obj.mesh.vertices.shape[0]), "triangles": int(obj.mesh.triangles.shape[0]),
        "volume": float(p.volume), "area": float(p.area), "center_of_mass": np.asarray(p.center_of_mass, float),
        "center_is_area_centroid": bool(p.center_is_area_centroid), "rho": float(p.rho), "closed": bool(p.closed),
        "orientation_flipped": bool(p.orientation_flipped), "boundary_edges": int(p.boundary_edges),
        "nonmanifold_edges": int(p.nonmanifold_edges), "degenerate_triangles": int(p.degenerate_triangles),
    }


def evaluate_chunk(path: str, sha256: str, settings: Dict[str, Any], positions: np.ndarray, normals: np.ndarray,
                   start: int, threads: int = 1) -> Dict[str, Any]:
    """Task: evaluates grasps [start, start + len(positions)) of an object; returns their qualities
    and the time spent inside graspq's evaluation."""
    began, cpu_began = time.perf_counter(), time.process_time()
    obj = _prepared(path, sha256, settings)
    result = _evaluate(obj, positions, normals, settings, threads)
    result.update(start=start, stop=start + len(positions),
                  task_seconds=time.perf_counter() - began, task_cpu_seconds=time.process_time() - cpu_began,
                  pid=os.getpid())
    return result


# ---- the files --------------------------------------------------------------------------------------

def _file_name(path: str, taken: Dict[str, int]) -> str:
    stem = pathlib.Path(path).stem or "object"
    name = f"{stem}.h5"
    if name in taken:  # two meshes of the same name in different folders
        name = f"{stem}-{hashlib.sha256(path.encode()).hexdigest()[:8]}.h5"
    taken[name] = 1
    return name


class _ObjectWriter:
    """The HDF5 file of one object, written under NAME.h5.partial and renamed when complete. Every
    dataset is created at full size (filled with NaN, 0) before any chunk is written, so the file's
    bytes do not depend on the order in which chunks arrive. The grasps are written at creation."""

    def __init__(self, final: pathlib.Path, mesh: str, sha256: str, settings: Dict[str, Any],
                 info: Dict[str, Any], positions: np.ndarray, normals: np.ndarray, version: str):
        import h5py
        self.final = final
        self.partial = final.with_name(final.name + PARTIAL_SUFFIX)
        self.settings = settings
        self.count = settings["grasps"]
        self.done = np.zeros(self.count, dtype=bool)
        self.messages: Dict[int, str] = {}
        self.force_closure = 0
        self.partial.unlink(missing_ok=True)
        f = self.file = h5py.File(self.partial, "w", libver=("earliest", "v108"), track_order=False)
        f.attrs["format"] = FORMAT
        f.attrs["format_version"] = FORMAT_VERSION
        f.attrs["graspq_version"] = version
        f.attrs["mesh_path"] = mesh
        f.attrs["mesh_sha256"] = sha256
        f.attrs["settings"] = _settings_json(settings)
        for key, value in settings.items():
            f.attrs[key] = "none" if value is None else (",".join(value) if key == "metrics" else value)
        m = f.create_group("mesh")
        for key, value in info.items():
            m.attrs[key] = json.dumps(value) if key == "warnings" else value
        n, K = settings["contacts"], self.count
        g = f.create_group("grasps")
        assert positions.shape == normals.shape == (K, n, 3)
        g.create_dataset("positions", data=positions, track_times=False)
        g.create_dataset("normals", data=normals, track_times=False)
        q = f.create_group("quality")
        self.metrics = {name: q.create_dataset(name, data=np.full(K, np.nan), track_times=False)
                        for name in settings["metrics"]}
        status_type = h5py.enum_dtype(STATUSES, basetype="u1")
        self.status = q.create_dataset("status", data=np.zeros(K, np.uint8), dtype=status_type, track_times=False)
        self.fc = q.create_dataset("force_closure", data=np.zeros(K, bool), track_times=False)
        self.facets = q.create_dataset("facets_built", data=np.zeros(K, np.int64), track_times=False)

    def write(self, chunk: Dict[str, Any]) -> None:
        a, b = chunk["start"], chunk["stop"]
        if self.done[a:b].all():
            return  # a task that ran twice (a retried worker) writes the same values: keep the first
        for name, dataset in self.metrics.items():
            dataset[a:b] = chunk[name]
        self.status[a:b] = chunk["status"]
        self.fc[a:b] = chunk["force_closure"]
        self.facets[a:b] = chunk["facets_built"]
        self.force_closure += int(np.count_nonzero(chunk["force_closure"]))
        self.messages.update({a + int(i): m for i, m in chunk["messages"].items()})
        self.done[a:b] = True

    @property
    def complete(self) -> bool:
        return bool(self.done.all())

    def finish(self) -> str:
        """Marks the file complete, renames it into place and returns its SHA-256."""
        q = self.file["quality"]
        q.attrs["messages"] = json.dumps({str(k): self.messages[k] for k in sorted(self.messages)})
        self.file.attrs["force_closure"] = self.force_closure
        self.file.attrs["complete"] = True
        self.file.close()
        digest = sha256_file(str(self.partial))
        os.replace(self.partial, self.final)
        return digest

    def abandon(self) -> None:
        with contextlib.suppress(Exception):
            self.file.close()
        self.partial.unlink(missing_ok=True)


def read_object(path) -> Dict[str, Any]:
    """An object's file as numpy arrays and attributes: {'attrs', 'mesh', 'positions', 'normals',
    'status' (strings), 'force_closure', 'facets_built', 'messages', and one array per metric}."""
    import h5py
    with h5py.File(path, "r") as f:
        out: Dict[str, Any] = {"attrs": dict(f.attrs), "mesh": dict(f["mesh"].attrs)}
        out["positions"] = f["grasps/positions"][()]
        out["normals"] = f["grasps/normals"][()]
        q = f["quality"]
        names = {v: k for k, v in h5py.check_enum_dtype(q["status"].dtype).items()}
        out["status"] = np.array([names[v] for v in q["status"][()]])
        out["force_closure"] = q["force_closure"][()]
        out["facets_built"] = q["facets_built"][()]
        out["messages"] = json.loads(q.attrs["messages"])
        for metric in ALL_METRICS:
            if metric in q:
                out[metric] = q[metric][()]
    return out


def _file_is_complete(path: pathlib.Path, entry: Dict[str, Any], sha256: str, settings_json: str) -> bool:
    import h5py
    if entry.get("status") != "complete" or entry.get("sha256") != sha256 or not path.is_file():
        return False
    if entry.get("file_sha256") != sha256_file(str(path)):
        return False
    try:
        with h5py.File(path, "r") as f:
            return (bool(f.attrs.get("complete", False)) and f.attrs.get("mesh_sha256") == sha256
                    and f.attrs.get("settings") == settings_json)
    except OSError:
        return False


# ---- progress ---------------------------------------------------------------------------------------

class Progress:
    """Tasks done, grasps/s and time left: one rewritten line on a terminal, plain lines (every
    `interval` seconds) otherwise."""

    def __init__(self, stream, tasks: int, grasps: int, interval: float = 10.0):
        self.stream, self.tasks, self.grasps = stream, tasks, grasps
        self.tty = bool(stream is not None and hasattr(stream, "isatty") and stream.isatty())
        self.interval = 0.2 if self.tty else interval
        self.start = time.monotonic()
        self.last = -math.inf
        self.done_tasks = self.done_grasps = 0

    def update(self, tasks: int = 0, grasps: int = 0, force: bool = False) -> None:
        self.done_tasks += tasks
        self.done_grasps += grasps
        now = time.monotonic()
        if self.stream is None or (not force and now - self.last < self.interval):
            return
        self.last = now
        elapsed = now - self.start
        rate = self.done_grasps / elapsed if elapsed > 0 else 0.0
        left = (self.grasps - self.done_grasps) / rate if rate > 0 else math.nan
        eta = "--:--" if math.isnan(left) else f"{int(left) // 60:02d}:{int(left) % 60:02d}"
        line = (f"tasks {self.done_tasks}/{self.tasks}, grasps {self.done_grasps}/{self.grasps}, "
                f"{rate:,.0f} grasps/s, {eta} left")
        if self.tty:
            self.stream.write("\r" + line.ljust(78))
        else:
            self.stream.write(f"dataset: {line}\n")
        self.stream.flush()

    def message(self, text: str) -> None:
        if self.stream is None:
            return
        self.stream.write(("\r\033[K" if self.tty else "") + f"dataset: {text}\n")
        self.stream.flush()
        self.last = -math.inf

    def close(self) -> None:
        self.update(force=True)
        if self.tty and self.stream is not None:
            self.stream.write("\n")
            self.stream.flush()


# ---- the run ----------------------------------------------------------------------------------------

def find_meshes(sources: Iterable) -> List[str]:
    """Absolute paths of the meshes: files as given, folders searched (recursively, sorted) for the
    extensions of MESH_EXTENSIONS. Duplicates are dropped."""
    out: List[str] = []
    for source in sources:
        path = pathlib.Path(source)
        if path.is_dir():
            out += sorted(str(p.resolve()) for p in path.rglob("*")
                          if p.is_file() and p.suffix.lower() in MESH_EXTENSIONS)
        else:
            out.append(str(path.resolve()) if path.exists() else os.path.abspath(str(path)))
    return list(dict.fromkeys(out))


def _write_json(path: pathlib.Path, data: Any) -> None:
    temporary = path.with_name(path.name + ".tmp")
    temporary.write_text(json.dumps(data, indent=1) + "\n")
    os.replace(temporary, path)


def _read_manifest(path: pathlib.Path) -> Dict[str, Any]:
    try:
        manifest = json.loads(path.read_text())
        return manifest if manifest.get("format") == FORMAT + "-manifest" else {}
    except (OSError, ValueError):
        return {}


class Interrupted(Exception):
    """Raised by run() after Ctrl-C, once the futures are cancelled and the manifest is written."""


class _IgnoreInterrupt:
    """Worker plugin of the LocalCluster: its worker processes ignore SIGINT. Ctrl-C reaches the whole
    foreground process group; the client alone handles it (cancels, saves, closes the cluster)."""
    name = "graspq-dataset-ignore-sigint"

    def setup(self, worker) -> None:
        import signal
        with contextlib.suppress(ValueError):  # not the main thread: nothing to do
            signal.signal(signal.SIGINT, signal.SIG_IGN)


# Dask settings of the LocalCluster (set while it runs; a cluster at --scheduler keeps its own). Its
# background work is tuned down for long CPU-bound tasks: with Dask's defaults an idle LocalCluster of
# 2 workers costs 40 ms of CPU a second in this process (the scheduler) and 26 ms a second in each
# worker, most of it the workers' statistical profiler (it samples every thread each 10 ms, for the
# dashboard's profile page); with these, 11 and 3.5 ms a second (docs/benchmarks.md), CPU that goes
# back to the evaluation when the workers have the cores to themselves.
LOCAL_CLUSTER_CONFIG: Dict[str, Any] = {
    # A task whose worker dies is rescheduled; it counts as failed (KilledWorker) only after this many.
    "distributed.scheduler.allowed-failures": 5,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "500ms",          # event-loop health check (default 20 ms)
    "distributed.admin.system-monitor.interval": "2s",   # CPU and memory figures (default 500 ms)
    "distributed.worker.memory.monitor-interval": "1s",  # the nanny's memory limit check (default 100 ms)
}


def _start_cluster(workers: Optional[int], threads: int):
    from distributed import LocalCluster
    count = workers or len(os.sched_getaffinity(0))
    return LocalCluster(n_workers=count, threads_per_worker=threads, processes=True, dashboard_address=":0",
                        silence_logs=logging.ERROR)


def run(meshes: Sequence, out, settings: Optional[Dict[str, Any]] = None, *, workers: Optional[int] = None,
        scheduler: Optional[str] = None, chunk: int = 500, threads: int = 1, retries: int = 3,
        stream=None, on_result: Optional[Callable[[Dict[str, Any]], None]] = None) -> Dict[str, Any]:
    """Labels the meshes into `out` (one HDF5 file per object and manifest.json); returns the manifest.

    meshes: files and folders (find_meshes). settings: DEFAULTS' keys. workers: a LocalCluster of that
    many processes (default: the cores), `threads` threads each (evaluate_batch's threads), unless
    `scheduler` ('tcp://host:port') names a running cluster. chunk: grasps per task. retries: how many
    times a task that raised is run again (a task whose worker died is rescheduled by the scheduler).
    stream: where progress goes (None: nowhere). on_result(info): called on the client after each
    finished task with {'kind', 'object', 'client'} (tests use it to kill workers or interrupt).
    A complete object of an earlier run with the same settings is kept; the rest are (re)done.
    Raises Interrupted after Ctrl-C (KeyboardInterrupt) once everything is cancelled and saved.
    """
    import graspq
    from distributed import Client, as_completed

    wall_start = time.perf_counter()
    settings = normalise_settings(settings or {})
    settings_json = _settings_json(settings)
    if chunk < 1:
        raise ValueError("chunk must be >= 1")
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    manifest_path = out / MANIFEST
    previous = _read_manifest(manifest_path)
    previous_objects = {o["mesh"]: o for o in previous.get("objects", [])}
    for stale in out.glob("*" + PARTIAL_SUFFIX):
        stale.unlink()  # the partial file of an interrupted run: its object is done again

    paths = find_meshes(meshes)
    taken: Dict[str, int] = {}
    objects: List[Dict[str, Any]] = []
    for path in paths:
        entry: Dict[str, Any] = {"mesh": path, "file": _file_name(path, taken), "grasps": settings["grasps"]}
        try:
            entry["sha256"] = sha256_file(path)
        except OSError as error:
            entry.update(status="failed", error=f"{path}: {error.strerror or error}")
            objects.append(entry)
            continue
        old = previous_objects.get(path, {})
        if old.get("file") == entry["file"] and _file_is_complete(out / entry["file"], old, entry["sha256"], settings_json):
            entry = dict(old)
            entry["skipped"] = True
        else:
            entry["status"] = "pending"
        objects.append(entry)

    manifest: Dict[str, Any] = {
        "format": FORMAT + "-manifest", "format_version": FORMAT_VERSION, "graspq_version": graspq.__version__,
        "settings": settings, "objects": objects, "runs": previous.get("runs", []) if previous.get("settings") == settings else [],
    }
    todo = [i for i, o in enumerate(objects) if o["status"] == "pending"]
    run_record = {"started": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "objects": len(todo),
                  "skipped": sum(1 for o in objects if o.get("skipped")), "chunk": chunk}
    manifest["runs"].append(run_record)

    def save() -> None:
        manifest["complete"] = sum(o["status"] == "complete" for o in objects)
        manifest["failed"] = sum(o["status"] == "failed" for o in objects)
        manifest["pending"] = sum(o["status"] == "pending" for o in objects)
        manifest["failures"] = [{"mesh": o["mesh"], "error": o["error"]} for o in objects if o["status"] == "failed"]
        _write_json(manifest_path, manifest)

    save()
    chunks_per_object = math.ceil(settings["grasps"] / chunk)
    progress = Progress(stream, len(todo) * (1 + chunks_per_object), len(todo) * settings["grasps"])
    if not todo:
        run_record["wall_seconds"] = time.perf_counter() - wall_start
        save()
        progress.message(f"nothing to do: {manifest['complete']} objects complete, {manifest['failed']} failed")
        return manifest

    cluster = None
    client = None
    writers: Dict[int, _ObjectWriter] = {}
    futures = None
    timing = collections.Counter()
    pids = set()
    stack = contextlib.ExitStack()  # LOCAL_CLUSTER_CONFIG while the LocalCluster runs
    try:
        if scheduler:
            client = Client(scheduler, set_as_default=False)
        else:
            import dask
            stack.enter_context(dask.config.set(LOCAL_CLUSTER_CONFIG))
            cluster = _start_cluster(workers, threads)
            client = Client(cluster, set_as_default=False)
            client.register_worker_plugin(_IgnoreInterrupt())
        run_record["workers"] = len(client.scheduler_info()["workers"])
        run_record["cluster_seconds"] = time.perf_counter() - wall_start
        progress.start = time.monotonic()
        processing_start = time.perf_counter()
        client_cpu_start = time.process_time()  # with a LocalCluster, this process also runs the scheduler
        client_thread_cpu_start = time.thread_time()  # this thread: results, HDF5, manifest
        worker_cpu_start = client.run(time.process_time)
        progress.message(f"{len(todo)} objects x {settings['grasps']} grasps on {run_record['workers']} workers "
                         f"({'scheduler ' + scheduler if scheduler else 'LocalCluster'}), chunk {chunk}")
        # Earlier objects first (higher priority), so files complete one after another.
        futures = as_completed(loop=client.loop)
        meta: Dict[str, tuple] = {}  # future key -> (kind, object, rank)
        token = uuid.uuid4().hex[:12]  # keys unique to this run (a shared cluster may run others)
        for rank, i in enumerate(todo):
            o = objects[i]
            future = _submit(client, describe_object, o["mesh"], o["sha256"], settings, key=f"graspq-describe-{i}-{token}",
                                   priority=len(todo) - rank + 1_000_000, retries=retries)
            meta[future.key] = ("describe", i, rank)
            futures.add(future)
        for future, result in _results(futures):
            kind, i, rank = meta.pop(future.key)
            o = objects[i]
            if isinstance(result, BaseException):
                if i in writers:
                    writers.pop(i).abandon()
                if o["status"] == "pending":
                    progress.grasps -= settings["grasps"]
                    o.update(status="failed", error=str(result) or type(result).__name__)
                    progress.message(f"{o['mesh']}: failed: {o['error']}")
                    save()
                progress.update(tasks=1 + (chunks_per_object if kind == "describe" else 0))
            elif kind == "describe":
                positions, normals = result.pop("positions"), result.pop("normals")
                timing["sample_cpu_seconds"] += result.pop("sample_cpu_seconds")
                o["properties"] = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in result.items()}
                began = time.perf_counter()
                writers[i] = _ObjectWriter(out / o["file"], o["mesh"], o["sha256"], settings, result, positions, normals,
                                           graspq.__version__)
                timing["write_seconds"] += time.perf_counter() - began
                o.update(started=time.perf_counter() - wall_start, evaluation_seconds=0.0)
                starts = list(range(0, settings["grasps"], chunk))
                n = len(starts)
                chunk_futures = _map(client, evaluate_chunk, [o["mesh"]] * n, [o["sha256"]] * n, [settings] * n,
                                     [positions[a:a + chunk] for a in starts], [normals[a:a + chunk] for a in starts],
                                     starts, [threads] * n, key=[f"graspq-chunk-{i}-{start}-{token}" for start in starts],
                                     priority=len(todo) - rank, retries=retries)
                for f in chunk_futures:
                    meta[f.key] = ("chunk", i, rank)
                    futures.add(f)
                progress.update(tasks=1)
            else:
                writer = writers.get(i)
                if writer is None:
                    continue  # the object already failed
                began = time.perf_counter()
                writer.write(result)
                timing["evaluation_seconds"] += result["evaluation_seconds"]
                timing["task_seconds"] += result["task_seconds"]
                timing["evaluation_cpu_seconds"] += result["evaluation_cpu_seconds"]
                timing["task_cpu_seconds"] += result["task_cpu_seconds"]
                pids.add(result["pid"])
                o["evaluation_seconds"] += result["evaluation_seconds"]
                if writer.complete:
                    o["file_sha256"] = writer.finish()
                    del writers[i]
                    o.update(status="complete", force_closure=writer.force_closure,
                             seconds=time.perf_counter() - wall_start - o.pop("started"))
                    save()
                timing["write_seconds"] += time.perf_counter() - began
                progress.update(tasks=1, grasps=result["stop"] - result["start"])
            if on_result is not None:
                on_result({"kind": kind, "object": i, "client": client})
    except KeyboardInterrupt:
        progress.message("interrupted: cancelling the tasks; run the same command again to resume")
        if futures is not None:
            with contextlib.suppress(Exception):
                client.cancel(list(futures.futures))
        raise Interrupted() from None
    finally:
        for writer in writers.values():
            writer.abandon()
        for o in objects:
            o.pop("started", None)
        wall = time.perf_counter() - wall_start
        if "cluster_seconds" in run_record:
            run_record["processing_seconds"] = time.perf_counter() - processing_start
            run_record["client_cpu_seconds"] = time.process_time() - client_cpu_start
            run_record["client_thread_cpu_seconds"] = time.thread_time() - client_thread_cpu_start
            with contextlib.suppress(Exception):  # CPU time of the worker processes that lived throughout
                worker_cpu_end = client.run(time.process_time)
                run_record["worker_cpu_seconds"] = sum(worker_cpu_end[a] - worker_cpu_start[a]
                                                       for a in worker_cpu_end if a in worker_cpu_start)
        run_record.update(wall_seconds=wall, evaluation_seconds=timing["evaluation_seconds"],
                          task_seconds=timing["task_seconds"],
                          evaluation_cpu_seconds=timing["evaluation_cpu_seconds"],
                          task_cpu_seconds=timing["task_cpu_seconds"],
                          sample_cpu_seconds=timing["sample_cpu_seconds"], write_seconds=timing["write_seconds"],
                          worker_processes=len(pids))
        save()
        progress.close()
        if client is not None:
            with contextlib.suppress(Exception):
                client.close()
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close()
        stack.close()
    progress.message(f"{manifest['complete']} objects complete, {manifest['failed']} failed, "
                     f"{wall:.1f} s; {manifest_path}")
    return manifest


# Client.submit and Client.map record the source code of their caller (for the dashboard's
# "computations") with inspect.getsource: 10 to 20 ms a call here, as much as evaluating 200 grasps.
# Ignoring every module skips it. The chunks of an object are also submitted by one map.
_NO_CODE = {"distributed.diagnostics.computations.ignore-modules": [".*"]}


def _submit(client, function, *args, **options):
    import dask
    with dask.config.set(_NO_CODE):
        return client.submit(function, *args, **options)


def _map(client, function, *iterables, **options):
    import dask
    with dask.config.set(_NO_CODE):
        return client.map(function, *iterables, **options)


def _results(futures):
    """(future, result or the exception it raised) as futures finish."""
    for future in futures:
        try:
            yield future, future.result()
        except Exception as error:  # noqa: BLE001  (a failed task is recorded, not fatal)
            yield future, error
        finally:
            future.release()


# ---- the command line -------------------------------------------------------------------------------

def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python3 -m graspq.dataset",
        description="Label grasps of many objects on a Dask cluster: one HDF5 file per object and a manifest "
                    "(docs/dataset.md). Rerun the same command to resume an interrupted run.")
    p.add_argument("--meshes", nargs="+", metavar="M", help="mesh files and folders (searched recursively)")
    p.add_argument("--out", metavar="DIR", help="output folder (the HDF5 files and manifest.json)")
    p.add_argument("--config", metavar="FILE", help="JSON or TOML file of settings (flags override it)")
    p.add_argument("--contacts", type=int, help=f"contacts per grasp ({DEFAULTS['contacts']})")
    p.add_argument("--grasps", type=int, help=f"grasps per object ({DEFAULTS['grasps']})")
    p.add_argument("--seed", type=int, help=f"sampling seed: grasp i is drawn from (seed, i) ({DEFAULTS['seed']})")
    p.add_argument("--method", help="graspq eval's --method (support)")
    p.add_argument("--metric", dest="metrics", help="metrics, e.g. q1,qows (default: every metric of the method)")
    p.add_argument("--friction", type=float, help="Coulomb friction (0.5)")
    p.add_argument("--cone-edges", type=int, help="friction cone edges (8)")
    p.add_argument("--cone-convention", help="unit-edges or unit-normal (unit-edges)")
    p.add_argument("--torque-scale", type=float, help="torque scale for Q1 (the object's rho)")
    p.add_argument("--ows-model", help="vertex or face (vertex)")
    p.add_argument("--gws", help="l1 or linf, the grasp wrench space's norm (l1)")
    p.add_argument("--contact-model", help="hard, soft or frictionless (hard)")
    p.add_argument("--torsional-friction", type=float, help="soft contacts' torsional friction, a length (default: 1%% of each object's rho)")
    p.add_argument("--lenient-stl", action="store_true", default=None, help="accept STL files with minor defects")
    p.add_argument("--workers", type=int, help="LocalCluster processes (default: the cores)")
    p.add_argument("--threads", type=int, help="threads per worker (1)")
    p.add_argument("--scheduler", metavar="ADDR", help="use the running cluster at tcp://host:port")
    p.add_argument("--chunk", type=int, help=f"grasps per task ({RUN_DEFAULTS['chunk']})")
    p.add_argument("--retries", type=int, help=f"reruns of a task that raised ({RUN_DEFAULTS['retries']})")
    p.add_argument("--quiet", action="store_true", help="no progress")
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        config = read_config(args.config) if args.config else {}
    except (OSError, ValueError) as error:
        parser.error(f"--config: {error}")
    given = {k: v for k, v in vars(args).items() if v is not None and k not in ("config", "quiet")}
    merged = {**config, **given}
    meshes = merged.pop("meshes", None)
    out = merged.pop("out", None)
    if not meshes or not out:
        parser.error("--meshes and --out are required (on the command line or in --config)")
    run_options = {k: merged.pop(k, RUN_DEFAULTS[k]) for k in RUN_DEFAULTS}
    scheduler = merged.pop("scheduler", None)
    if isinstance(meshes, str):
        meshes = [meshes]
    try:
        settings = normalise_settings(merged)
    except (ValueError, TypeError) as error:
        parser.error(str(error))
    try:
        manifest = run(meshes, out, settings, workers=run_options["workers"], scheduler=scheduler, chunk=run_options["chunk"],
                       threads=run_options["threads"], retries=run_options["retries"],
                       stream=None if args.quiet else sys.stderr)
    except Interrupted:
        return 130
    except (OSError, ValueError) as error:
        print(f"dataset: {error}", file=sys.stderr)
        return 1
    return 0 if manifest["failed"] == 0 else 2


if __name__ == "__main__":
    # Run the module's own copy (graspq.dataset, not __main__), so the tasks pickle by a name the
    # workers can import.
    from graspq.dataset import main as _main
    sys.exit(_main())
