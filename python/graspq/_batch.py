"""GraspedObject.evaluate_batch with numpy arrays (installed on the class by graspq/__init__.py).

The arrays are turned into graspq.Grasp objects here and evaluated by the compiled batch (the
C++ binding of evaluate_batch, kept as GraspedObject._evaluate_grasps: the evaluation layer's
evaluateGrasps, in parallel, GIL released); every evaluation keyword is passed through to it unchanged, so that the keywords of
evaluate_batch are exactly those of evaluate.
"""
from __future__ import annotations

from typing import Any, List, Optional, Sequence, Tuple

import numpy as np

from . import _graspq


_FORMS = ("evaluate_batch takes positions as a B x n x 3 array or a list of n_i x 3 arrays, or a list of "
          "Grasp objects, (positions, normals) tuples or grasp-file dicts")


def _is_grasp_like(item: Any) -> bool:
    """A grasp of the object form: a Grasp, a grasp-file dict or a (positions, normals) tuple."""
    return isinstance(item, (_graspq.Grasp, dict, tuple))


def _contact_arrays(value: Any, name: str) -> List[np.ndarray]:
    """B arrays of shape (n_i, 3) from a B x n x 3 array or a (ragged) sequence of n_i x 3 arrays."""
    if isinstance(value, np.ndarray) or not isinstance(value, (list, tuple)):
        array = np.asarray(value, dtype=float)
        if array.ndim != 3 or array.shape[2] != 3:
            raise _graspq.InputError(f"{name} must be a B x n x 3 array or a list of n_i x 3 arrays, "
                                     f"got shape {array.shape}")
        return list(array)
    out = []
    for i, item in enumerate(value):
        try:
            array = np.asarray(item, dtype=float)
        except (TypeError, ValueError) as error:
            raise _graspq.InputError(f"{name}[{i}] must be an n x 3 array of numbers ({error}; {_FORMS})") from None
        if array.ndim != 2 or array.shape[1] != 3:
            raise _graspq.InputError(f"{name}[{i}] must be an n x 3 array, got shape {array.shape} ({_FORMS})")
        out.append(array)
    return out


def _per_grasp(value: Any, count: int, name: str, kind: type) -> Optional[List[Any]]:
    """None for a scalar (the evaluation default), else the B values of a length-B array."""
    if value is None or np.ndim(value) == 0:
        return None
    array = np.asarray(value)
    if array.shape != (count,):
        raise _graspq.InputError(f"{name} must be a number or an array of length B = {count} (one per grasp), "
                                 f"got shape {array.shape}")
    if kind is int:
        if not np.issubdtype(array.dtype, np.integer):
            if not (np.issubdtype(array.dtype, np.floating) and np.all(np.isfinite(array))
                    and np.all(array == np.round(array))):
                raise _graspq.InputError(f"{name} must hold integers")
        return [int(v) for v in array]
    try:
        return [float(v) for v in array]
    except (TypeError, ValueError):
        raise _graspq.InputError(f"{name} must hold numbers") from None


def _grasp(positions: np.ndarray, normals: Optional[np.ndarray], grasp_id: str, friction: Optional[float],
           cone_edges: Optional[int]) -> _graspq.Grasp:
    if normals is None:
        return _graspq.Grasp(positions, None, id=grasp_id, friction=friction, cone_edges=cone_edges)
    if not np.isnan(normals).any():  # the usual case, kept cheap
        return _graspq.Grasp(positions, normals, id=grasp_id, friction=friction, cone_edges=cone_edges)
    missing = np.all(np.isnan(normals), axis=1)
    # rows of NaN normals: those contacts are snapped, as a grasp file's contacts without "normal"
    contacts = []
    for k, (p, n) in enumerate(zip(positions, normals)):
        if not np.all(np.isfinite(p)):
            raise _graspq.InputError(f"grasp {grasp_id}: contact {k}: contact position is not finite")
        contacts.append({"position": p.tolist()} if missing[k] else {"position": p.tolist(), "normal": n.tolist()})
    record: dict = {"id": grasp_id, "contacts": contacts}
    if friction is not None:
        record["friction"] = friction
    if cone_edges is not None:
        record["cone_edges"] = cone_edges
    return _graspq.Grasp.from_dict(record)


def evaluate_batch(self: _graspq.GraspedObject, positions: Any, normals: Any = None, *, friction: Any = 0.5,
                   cone_edges: Any = 8, ids: Optional[Sequence[str]] = None, threads: Optional[int] = None,
                   **options: Any) -> Any:
    """evaluate_batch(positions, normals=None, *, friction=0.5, cone_edges=8, ids=None, threads=None,
    method='support', metrics=None, ...) -> BatchQuality

    Quality of B grasps at once, in parallel (TBB, the GIL released), in input order.

    Arguments:
      positions: contact positions, a B x n x 3 array (B grasps of n contacts each) or a list of
          B arrays of n_i x 3 (ragged: each grasp its own number of contacts). Mesh units.
      normals: outward unit surface normals, the same shape as positions; None: every contact is
          moved to the closest surface point and takes that triangle's normal; a row of NaN: that
          contact only is moved so (see Quality.snapped).
      friction: Coulomb coefficient mu > 0, one number for every grasp or a length-B array.
      cone_edges: friction cone edges d >= 3, one integer or a length-B array of integers.
      ids: B grasp ids for the records (default '0', '1', ...).
      threads: worker threads (None or 0: every core). Results do not depend on it (but time_us).
      method, metrics, torque_scale, cone_convention, task_wrenches, ows_vertices,
          memory_budget_mib, ows_model, ...: exactly evaluate()'s keywords (help(GraspedObject.evaluate)).

    Returns a BatchQuality: numpy arrays of length B per field (q1, qows, force_closure, status
    as graspq.Status codes, time_us, ...), to_dicts() / to_records() for the `graspq eval`
    records. Every grasp is validated before any is evaluated; an invalid one raises InputError
    (a ValueError) naming it ('grasp <id>: contact <k>: ...'), a wrong shape a ValueError naming
    the argument.

    The older form, evaluate_batch(grasps, ...) with a sequence of Grasp objects, (positions,
    normals) tuples or grasp-file dicts, still works and returns a list of Quality.
    """
    if normals is None and isinstance(positions, (list, tuple)) and \
            (len(positions) == 0 or _is_grasp_like(positions[0])):  # the object form (an empty list too)
        return self._evaluate_grasps(positions, friction=friction, cone_edges=cone_edges, threads=threads, **options)
    rows = _contact_arrays(positions, "positions")
    count = len(rows)
    normal_rows: List[Optional[np.ndarray]] = [None] * count
    if normals is not None:
        normal_rows = list(_contact_arrays(normals, "normals"))
        if len(normal_rows) != count:
            raise _graspq.InputError(f"normals must hold one array per grasp: {len(normal_rows)} for {count} "
                                     "positions")
        for i, (p, n) in enumerate(zip(rows, normal_rows)):
            if n is not None and n.shape != p.shape:
                raise _graspq.InputError(f"normals[{i}] has shape {n.shape}, positions[{i}] has shape {p.shape}")
    frictions = _per_grasp(friction, count, "friction", float)
    edges = _per_grasp(cone_edges, count, "cone_edges", int)
    if ids is not None:
        ids = [str(i) for i in ids]
        if len(ids) != count:
            raise _graspq.InputError(f"ids must hold B = {count} ids, got {len(ids)}")
    grasps = [_grasp(rows[i], normal_rows[i], ids[i] if ids is not None else str(i),
                     frictions[i] if frictions is not None else None, edges[i] if edges is not None else None)
              for i in range(count)]
    defaults = {"friction": friction if frictions is None else 0.5,
                "cone_edges": cone_edges if edges is None else 8}
    return _graspq.BatchQuality(self._evaluate_grasps(grasps, threads=threads, **defaults, **options))

