"""Typed use of graspq, checked by mypy against the stub (test_docs.py); not run by pytest."""
from typing import Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

import graspq
from graspq import plots


def batch(obj: graspq.GraspedObject, positions: npt.NDArray[np.float64], normals: npt.NDArray[np.float64]) -> float:
    result: graspq.BatchQuality = obj.evaluate_batch(positions, normals, friction=np.full(len(positions), 0.4),
                                                     cone_edges=8, method=graspq.Method.SUPPORT, threads=2)
    q1: Optional[npt.NDArray[np.float64]] = result.q1
    closure: npt.NDArray[np.bool_] = result.force_closure
    codes: npt.NDArray[np.int8] = result.status
    names: List[str] = [graspq.Status(int(code)).name for code in codes]
    records: List[Dict[str, object]] = result.to_dicts()
    lines: List[str] = result.to_records()
    ragged = obj.evaluate_batch([positions[0], positions[1][:3]], method="brute", metrics=["q1", graspq.Metric.QOWS])
    one: graspq.Quality = ragged[0]
    del names, records, lines, closure, one
    return float(q1.max()) if q1 is not None else 0.0


def objects(obj: graspq.GraspedObject, grasps: List[graspq.Grasp]) -> List[Optional[float]]:
    qualities: List[graspq.Quality] = obj.evaluate_batch(grasps, method="paper", ows_vertices="hull")
    single = obj.evaluate(grasps[0], method="ellipsoid-qhull", cone_convention="unit-normal", ows_model="face")
    status: str = single.status
    metrics: Tuple[str, ...] = graspq.method_metrics("support")
    del status, metrics
    return [q.qows for q in qualities]


def analysis(obj: graspq.GraspedObject, grasp: graspq.Grasp) -> float:
    surface = obj.disturbance_surface(grasp, directions=642, cone="circular")
    admitted: npt.NDArray[np.bool_] = surface.admitted
    lowest = float(surface.intensity.min())
    limit: Optional[graspq.LimitingDisturbance] = obj.limiting_disturbance(grasp)
    tau: graspq.KendallTau = graspq.kendall_tau([1.0, 2.0], [2.0, 1.0])
    plan = obj.plan(3, samples=50, sampler="antipodal", metric="q1")
    plots.plot_pair(obj, grasp, grasp, surfaces=True)
    del admitted, plan
    return lowest + (limit.intensity if limit is not None else 0.0) + (tau.tau_b or 0.0) + (surface.qows or 0.0)


def jaws(obj: graspq.GraspedObject) -> float:
    grasp = graspq.Grasp.from_jaw([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.08, [0.0, 0.0, 1.0], id="pinch")
    closure: graspq.JawClosure = obj.close_jaws(grasp)
    status: str = closure.status
    travel: Tuple[float, float] = closure.travel
    quality = obj.evaluate(grasp, contact_model=graspq.ContactModel.SOFT)
    del status
    return travel[0] + (quality.q1 or 0.0)
