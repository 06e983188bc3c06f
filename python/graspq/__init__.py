"""graspq: exact grasp quality for multi-finger grasps.

Ferrari-Canny Q1 and the object-wrench-space metric Q_OWS (Strandberg & Wahlberg 2006), computed
exactly by a partial convex hull of the grasp wrench space (Liu & Carpin). The C++ library is
bound in ``graspq._graspq``; everything is re-exported here. Conventions (cone edges, tangent
basis, centre of mass, torque scale, what a non-force-closure grasp returns) are those of the
``graspq`` command line; see docs/python.md and docs/conventions.md.

    >>> import numpy as np, graspq
    >>> obj = graspq.GraspedObject("examples/ellipsoid.off")
    >>> p = np.array([[0.06, 0, 0], [-0.03, 0.0346, 0], [-0.03, -0.0346, 0]])
    >>> n = p / np.linalg.norm(p, axis=1, keepdims=True)       # outward unit normals
    >>> q = obj.evaluate(p, n)                                   # method 'support': q1 and qows
    >>> q.force_closure, q.q1, q.qows, q.to_dict()["status"]

Batches of arrays: ``obj.evaluate_batch(P, N)`` with P and N of shape B x n x 3 (or lists of
n_i x 3 arrays) returns a BatchQuality of numpy arrays (q1, qows, force_closure, status, ...) and
the CLI's records (to_dicts(), to_records()). Names: the enums of graspq.names (Method, Metric,
ConeConvention, OwsModel, GwsNorm, OwsVertices, AdmissibleCone, Sampler, RankingMetric, Status,
HullStatus, EllipsoidStatus) hold exactly the names the keywords take and the results return.

Functions and classes: GraspedObject (evaluate, evaluate_batch, object_wrench_space, ows_points,
sample_surface, sample_grasps, closest_points, ray_hits, plan, disturbance_surface,
limiting_disturbance), Grasp, Quality, BatchQuality, PlanResult, DisturbanceSurface, KendallTau,
DiscordantPair, LimitingDisturbance, q1, q_ows, load_mesh, Mesh,
mesh_properties, read_grasps, read_grasp_file, read_task_wrenches, friction_cone_edges,
grasp_wrench_points, convex_hull, support_function, brute_force_quality, partial_hull_q1,
support_quality, paper_qows, minimum_volume_enclosing_ellipsoid, kendall_tau, descending_ranks,
most_discordant_pairs, icosphere_directions, methods, method_metrics; InputError (a ValueError)
and MeshWarning. Plots: graspq.plots (matplotlib).

``graspq.__version__`` is the project's one version (``project(VERSION)`` in CMakeLists.txt),
compiled into the extension module; ``graspq --version`` and the pip distribution report the same.
"""
from __future__ import annotations

import os
from functools import lru_cache
from typing import TYPE_CHECKING, List, Optional, Sequence, Union

try:
    from . import _graspq
except ImportError as error:
    raise ImportError(
        f"graspq: the compiled module graspq._graspq could not be imported from {os.path.dirname(__file__)} "
        f"({error}); build it with scripts/setup.sh (CMake option GRASPQ_BUILD_PYTHON, Debian's "
        "python3-dev and pybind11-dev) or install it with pip (docs/python.md), and import it with "
        "Debian's /usr/bin/python3") from error
from ._graspq import *  # noqa: F401,F403  (the bound library)
from ._graspq import GraspedObject, InputError  # noqa: F401  (for readers and linters)
from ._graspq import __version__  # noqa: F401  (GRASPQ_VERSION, from CMake's project(VERSION))
from .viewer import View, view  # noqa: F401  (graspq view: the HTML page, docs/viewer.md)
from .names import (AdmissibleCone, ConeConvention, ContactModel, EllipsoidStatus, GwsNorm, HullStatus, Method,  # noqa: F401
                    Metric, OwsModel, OwsVertices, RankingMetric, Sampler, Status)
from .results import DiscordantPair, KendallTau, LimitingDisturbance  # noqa: F401
from . import _batch
from . import names as _names
from . import results as _results

__all__ = [name for name in dir(_graspq) if not name.startswith("_")] + [
    "q1", "q_ows", "load_object", "view", "View", "__version__", "KendallTau", "DiscordantPair",
    "LimitingDisturbance", "kendall_tau", "most_discordant_pairs"] + list(_names.__all__)


# ---- the Python layer over the compiled module ------------------------------------------------
# GraspedObject.evaluate_batch takes arrays (graspq/_batch.py); the compiled batch stays reachable
# as _evaluate_grasps, which the array form calls with every evaluation keyword passed through.
if not hasattr(_graspq.GraspedObject, "_evaluate_grasps"):
    _graspq.GraspedObject._evaluate_grasps = _graspq.GraspedObject.evaluate_batch  # type: ignore[assignment,method-assign]
    _graspq.GraspedObject.evaluate_batch = _batch.evaluate_batch  # type: ignore[assignment,method-assign]
    _compiled_limiting_disturbance = _graspq.GraspedObject.limiting_disturbance

    def _limiting_disturbance(self, grasp, normals=None, *, friction=0.5, cone_edges=8, **options):
        """limiting_disturbance(grasp, normals=None, *, friction=0.5, cone_edges=8) -> LimitingDisturbance | None

        The disturbance that limits Q_OWS (Fig. 6 of Liu and Carpin's OWS paper, CASE 2015), as
        `graspq compare` reports it: every unit disturbance force (any vertex, any cone edge) is
        resisted up to intensity Q_OWS, and this one, pushing at `position` along `direction`,
        reaches the GWS boundary exactly there. `grasp`: a Grasp, or contact positions (n x 3, mesh
        units) with `normals` (n x 3 outward unit normals; None: snapped to the surface). friction:
        mu > 0; cone_edges: d >= 3; contact_model, torsional_friction: as evaluate(); gws: 'l1' or
        'linf' (the disturbance of GraspIt!'s L-infinity GWS, as `graspq compare --gws linf`). None
        unless the grasp is force closure.
        """
        return _results.limiting_disturbance_from(
            _compiled_limiting_disturbance(self, grasp, normals, friction=friction, cone_edges=cone_edges, **options))

    _graspq.GraspedObject.limiting_disturbance = _limiting_disturbance  # type: ignore[assignment,method-assign]



def kendall_tau(x: Union[Sequence[float], "np.ndarray"], y: Union[Sequence[float], "np.ndarray"]) -> KendallTau:
    """Kendall's tau-b of paired values x and y (sequences of floats of equal length), with ties,
    by Knight's O(n log n) algorithm; `graspq compare` ranks Q1 (x) against Q_OWS (y) with it.
    Returns a KendallTau (n, pairs, ties_x, ties_y, ties_both, concordant, discordant, tau_b;
    tau_b None when n < 2 or a variable is constant)."""
    return KendallTau(**_graspq._kendall_tau(x, y))


def most_discordant_pairs(x: Union[Sequence[float], "np.ndarray"], y: Union[Sequence[float], "np.ndarray"],
                          count: int = 5) -> List[DiscordantPair]:
    """The `count` pairs of items that two positive metrics x and y (sequences of floats of equal
    length) order most oppositely, largest discordance sqrt(ln(x_a/x_b) ln(y_b/y_a)) first, as
    DiscordantPair objects (indices into x and y)."""
    return [DiscordantPair(**pair) for pair in _graspq._most_discordant_pairs(x, y, count)]

if TYPE_CHECKING:
    import numpy as np

    from ._graspq import ConeConventionArg, MethodArg
PathLike = Union[str, "os.PathLike[str]"]  # type: ignore[misc]  # the stub has the same alias


@lru_cache(maxsize=8)
def _cached_object(path: str, mtime_ns: int, size: int, lenient_stl: bool) -> GraspedObject:
    del mtime_ns, size  # part of the cache key only: a changed file is read again
    return GraspedObject(path, lenient_stl=lenient_stl)


def load_object(source: Union[PathLike, GraspedObject], lenient_stl: bool = False) -> GraspedObject:
    """The GraspedObject of a mesh file, read once and cached (up to 8 files, keyed by path and
    modification time), so that repeated q1()/q_ows() calls on a path reuse its object wrench
    space. A GraspedObject is returned as is."""
    if isinstance(source, GraspedObject):
        return source
    path = os.path.abspath(os.fspath(source))
    try:
        stat = os.stat(path)
    except OSError:
        return GraspedObject(path, lenient_stl=lenient_stl)  # raises InputError with the library's message
    return _cached_object(path, stat.st_mtime_ns, stat.st_size, lenient_stl)


def q1(obj: Union[PathLike, GraspedObject], positions, normals, *, friction: float = 0.5, cone_edges: int = 8,
       torque_scale: Optional[float] = None, cone_convention: ConeConventionArg = "unit-edges",
       method: MethodArg = "pqh") -> float:
    """Ferrari-Canny Q1 of one grasp: the radius of the largest origin-centred ball inside the grasp
    wrench space, torques divided by ``torque_scale`` (default: the object's rho, GraspIt!'s
    convention). 0.0 when the grasp is not force closure.

    Arguments:
      obj: a GraspedObject, or a mesh file (read once and cached, see load_object).
      positions, normals: contact positions and outward unit surface normals, N x 3 each.
      friction: Coulomb coefficient mu > 0 (0.5); cone_edges: friction cone edges d >= 3 (8).
      cone_convention: 'unit-edges' (unit forces, the paper) or 'unit-normal' (GraspIt!/Dex-Net).
      method: 'pqh' (partial QuickHull, fastest for Q1), 'support', 'brute' or 'ellipsoid-qhull';
          every one is exact.

    Raises InputError (a ValueError) for invalid input, with the library's message. For the
    status, facet counts and time, call GraspedObject.evaluate(..., metrics='q1').
    """
    quality = load_object(obj).evaluate(positions, normals, method=method, metrics="q1", friction=friction,
                                        cone_edges=cone_edges, torque_scale=torque_scale,
                                        cone_convention=cone_convention)
    return float(quality.q1 or 0.0)


def q_ows(obj: Union[PathLike, GraspedObject], positions, normals, *, friction: float = 0.5, cone_edges: int = 8,
          cone_convention: ConeConventionArg = "unit-edges", method: MethodArg = "support") -> float:
    """Q_OWS of one grasp (Strandberg & Wahlberg 2006; Eq. 3 of Liu & Carpin): how far the object
    wrench space can be inflated inside the grasp wrench space, i.e. the largest disturbance force
    that, pushing anywhere on the object's surface (within the friction cone there), the grasp
    resists with unit contact forces. 0.0 when the grasp is not force closure. Invariant under the
    torque scale and under uniform scaling of the object.

    Arguments:
      obj: a GraspedObject, or a mesh file (read once and cached, see load_object). The object's
          OWS (m vertices x d cone edges) and its support index are built on the first call for a
          (friction, cone_edges, cone_convention) and reused afterwards.
      positions, normals: contact positions and outward unit surface normals, N x 3 each.
      friction: Coulomb coefficient mu > 0 (0.5); cone_edges: friction cone edges d >= 3 (8).
      cone_convention: 'unit-edges' (unit forces, the paper) or 'unit-normal' (GraspIt!/Dex-Net).
      method: 'support' (exact, fastest), 'paper' (Algorithm 1 of Liu and Carpin, CASE 2015) or 'brute'
          (the full hull by qhull); all exact.

    Raises InputError (a ValueError) for invalid input, with the library's message. For the
    status, facet counts and time, call GraspedObject.evaluate(..., metrics='qows').
    """
    quality = load_object(obj).evaluate(positions, normals, method=method, metrics="qows", friction=friction,
                                        cone_edges=cone_edges, cone_convention=cone_convention)
    return float(quality.qows or 0.0)
