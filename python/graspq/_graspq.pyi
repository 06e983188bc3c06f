"""Type stub of graspq._graspq, the compiled module (python/src/*.cpp). The docstrings of the
module itself (help(graspq.GraspedObject.evaluate), ...) say the same in more words."""
from __future__ import annotations

import os
from typing import Any, Dict, Iterator, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

from .results import LimitingDisturbance
from .names import (AdmissibleCone, ConeConvention, ContactModel, GwsNorm, Method, Metric, OwsModel, OwsVertices, RankingMetric,
                    Sampler)

__version__: str
PathLike = Union[str, os.PathLike[str]]
ArrayN3 = npt.ArrayLike  # N x 3 float
ArrayN6 = npt.ArrayLike  # N x 6 float
MetricName = Literal["q1", "qows", "qellipsoid", "qtws", "msv", "isotropy", "resistance", "volume"]
Metrics = Union[None, str, Sequence[Union[MetricName, Metric]]]  # "q1,qows" or ["q1", "qows"]
MethodArg = Union[Literal["support", "pqh", "paper", "brute", "ellipsoid-qhull", "ellipsoid-partial"], Method]
ConeConventionArg = Union[Literal["unit-edges", "unit-normal"], ConeConvention]
OwsVerticesArg = Union[Literal["all", "hull"], OwsVertices]
OwsModelArg = Union[Literal["vertex", "face"], OwsModel]
GwsNormArg = Union[Literal["l1", "linf"], GwsNorm]
ContactModelArg = Union[Literal["hard", "soft", "frictionless"], ContactModel]
SamplerArg = Union[Literal["uniform", "antipodal"], Sampler]
RankingMetricArg = Union[Literal["qows", "q1", "msv", "isotropy", "volume"], RankingMetric]
AdmissibleConeArg = Union[Literal["polyhedral", "circular"], AdmissibleCone]
StatusName = Literal["ok", "not_force_closure", "degenerate_input", "numerical_failure", "limit_exceeded",
                     "time_limit", "jaws_miss", "jaws_cannot_close"]
#: positions / normals of a batch: B x n x 3, or B arrays of n_i x 3 (ragged)
BatchContacts = Union[npt.ArrayLike, Sequence[npt.ArrayLike]]


class InputError(ValueError):
    """Invalid input (file, parameter, grasp), with the command line's message."""


class MeshWarning(UserWarning):
    """A mesh was accepted with a caveat (open, no volume, skipped vertices, lenient STL)."""


# ---- meshes ---------------------------------------------------------------------------------
class Mesh:
    def __init__(self, vertices: ArrayN3, triangles: npt.ArrayLike) -> None: ...
    @property
    def vertices(self) -> np.ndarray: ...  # V x 3, read-only view
    @property
    def triangles(self) -> np.ndarray: ...  # T x 3 int32, read-only view


class LoadedMesh:
    mesh: Mesh
    format: str  # 'off', 'stl-ascii', 'stl-binary', 'obj', 'ply-ascii', 'ply-binary', 'assimp:<ext>'
    warnings: List[str]


def load_mesh(path: PathLike, lenient_stl: bool = False) -> LoadedMesh: ...


class MeshProperties:
    oriented_triangles: np.ndarray
    orientation_flipped: bool
    closed: bool
    boundary_edges: int
    nonmanifold_edges: int
    degenerate_triangles: int
    area: float
    area_centroid: np.ndarray
    volume: float
    center_of_mass: np.ndarray
    center_is_area_centroid: bool
    rho: float
    vertex_normals: np.ndarray
    normal_vertices: List[int]


def mesh_properties(mesh: Mesh) -> MeshProperties: ...


# ---- wrenches, hulls, ellipsoids ----------------------------------------------------------------
def friction_cone_edges(normal: npt.ArrayLike, friction: float = 0.5, cone_edges: int = 8,
                        cone_convention: ConeConventionArg = "unit-edges") -> np.ndarray: ...
def tangent_basis(axis: npt.ArrayLike) -> Tuple[np.ndarray, np.ndarray]: ...
def grasp_wrench_points(positions: ArrayN3, normals: ArrayN3, center: npt.ArrayLike, friction: float = 0.5,
                        cone_edges: int = 8, cone_convention: ConeConventionArg = "unit-edges",
                        torque_scale: float = 1.0) -> np.ndarray: ...


class ConvexHull:
    status: Literal["ok", "rank_deficient", "qhull_error"]  # graspq.HullStatus
    message: str
    options: str
    rank: int
    normals: np.ndarray  # F x 6
    offsets: np.ndarray  # F
    vertices: List[int]
    def __len__(self) -> int: ...


def convex_hull(points: ArrayN6, qhull_options: str = "Qt", rank_tolerance: float = 1e-10,
                want_vertices: bool = False) -> ConvexHull: ...
def support_function(points: ArrayN6, directions: ArrayN6) -> np.ndarray: ...


class Ellipsoid:
    status: Literal["converged", "iteration_limit", "rank_deficient", "numerical_failure"]  # graspq.EllipsoidStatus
    message: str
    rank: int
    shape: np.ndarray
    shape_inverse: np.ndarray
    log_det_shape: float
    log_volume: float
    volume_ratio_bound: float
    max_mahalanobis: float
    iterations: int
    newton_steps: int
    support: List[int]
    weights: np.ndarray
    valid: bool
    def support_function(self, directions: ArrayN6) -> np.ndarray: ...


def minimum_volume_enclosing_ellipsoid(points: ArrayN6, epsilon: float = 1e-7,
                                       max_iterations: int = 1000000) -> Ellipsoid: ...


class ObjectWrenchSpace:
    def __init__(self, points: ArrayN6) -> None: ...
    @property
    def points(self) -> np.ndarray: ...  # m*d x 6, read-only view
    @property
    def empty(self) -> bool: ...
    def __len__(self) -> int: ...
    def build_support_index(self) -> int: ...
    def support(self, directions: ArrayN6) -> np.ndarray: ...
    def enclosing_ellipsoid(self) -> Ellipsoid: ...
    def hull_vertices(self, memory_budget_mib: int = 8192) -> List[int]: ...
    @staticmethod
    def estimate_hull(points: int) -> Dict[str, int]: ...


# ---- grasps and their quality ------------------------------------------------------------------
def methods() -> List[str]: ...
def method_metrics(method: MethodArg) -> Tuple[str, ...]: ...
def _name_tables() -> Dict[str, Tuple[str, ...]]: ...


class Quality:
    id: str
    force_closure: bool
    q1: Optional[float]
    qows: Optional[float]
    qellipsoid: Optional[float]
    qtws: Optional[float]
    msv: Optional[float]
    isotropy: Optional[float]
    resistance: Optional[float]
    volume: Optional[float]
    contact_model: Optional[str]
    method: str
    status: StatusName  # graspq.Status[status] is its code
    time_us: float
    facets_built: int
    full_hull_facets: int
    friction: Optional[float]
    cone_edges: Optional[int]
    message: Optional[str]
    snapped: List[Dict[str, Any]]  # contacts given without a normal: contact, distance, position, normal
    warnings: List[str]  # unknown grasp keys, normals or positions off the surface (the record's "warnings")
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...


class BatchQuality:
    """Many evaluated grasps: numpy arrays of length B per record field."""
    def __init__(self, qualities: Sequence[Quality]) -> None: ...
    def __len__(self) -> int: ...
    def __getitem__(self, index: int) -> Quality: ...
    def __iter__(self) -> Iterator[Quality]: ...
    @property
    def id(self) -> List[str]: ...
    @property
    def force_closure(self) -> npt.NDArray[np.bool_]: ...
    @property
    def q1(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def qows(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def qellipsoid(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def qtws(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def msv(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def isotropy(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def resistance(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def volume(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def status(self) -> npt.NDArray[np.int8]: ...  # graspq.Status codes
    @property
    def time_us(self) -> npt.NDArray[np.float64]: ...
    @property
    def facets_built(self) -> npt.NDArray[np.int64]: ...
    @property
    def full_hull_facets(self) -> npt.NDArray[np.int64]: ...
    @property
    def friction(self) -> npt.NDArray[np.float64]: ...
    @property
    def cone_edges(self) -> npt.NDArray[np.int32]: ...
    @property
    def method(self) -> List[str]: ...
    @property
    def message(self) -> List[Optional[str]]: ...
    def to_dicts(self) -> List[Dict[str, Any]]: ...
    def to_records(self) -> List[str]: ...


class Grasp:
    id: str
    friction: Optional[float]
    cone_edges: Optional[int]
    contacts_without_normal: List[int]
    torsional_friction: Optional[float]
    def __init__(self, positions: ArrayN3, normals: Optional[ArrayN3] = None, id: str = "",
                 friction: Optional[float] = None,
                 cone_edges: Optional[int] = None, *, contact_model: Optional[ContactModelArg] = None,
                 torsional_friction: Optional[float] = None,
                 contact_models: Optional[Sequence[Optional[ContactModelArg]]] = None) -> None: ...
    @property
    def contact_model(self) -> Optional[str]: ...
    @property
    def contact_models(self) -> List[Optional[str]]: ...
    @property
    def positions(self) -> np.ndarray: ...
    @property
    def normals(self) -> np.ndarray: ...
    @property
    def jaw(self) -> Optional[Dict[str, Any]]: ...
    @staticmethod
    def from_jaw(center: npt.ArrayLike, axis: npt.ArrayLike, width: float, approach: npt.ArrayLike, id: str = "",
                 friction: Optional[float] = None, cone_edges: Optional[int] = None,
                 contact_model: Optional[ContactModelArg] = None) -> Grasp: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...
    @staticmethod
    def from_dict(grasp: Dict[str, Any]) -> Grasp: ...
    @staticmethod
    def from_json(line: str) -> Grasp: ...


class JawClosure:
    @property
    def status(self) -> StatusName: ...
    @property
    def ok(self) -> bool: ...
    @property
    def message(self) -> Optional[str]: ...
    @property
    def positions(self) -> np.ndarray: ...
    @property
    def normals(self) -> np.ndarray: ...
    @property
    def travel(self) -> Tuple[float, float]: ...


class GraspLine:
    line: int
    id: str
    grasp: Optional[Grasp]
    error: Optional[str]


def read_grasp_file(path: PathLike) -> List[GraspLine]: ...
def read_grasps(path: PathLike) -> List[Grasp]: ...
def read_task_wrenches(path: PathLike) -> np.ndarray: ...


GraspLike = Union[Grasp, Tuple[ArrayN3, ArrayN3], Dict[str, Any]]


class GraspedObject:
    def __init__(self, mesh: Union[PathLike, Mesh], lenient_stl: bool = False) -> None: ...
    @property
    def mesh(self) -> Mesh: ...
    @property
    def properties(self) -> MeshProperties: ...
    @property
    def rho(self) -> float: ...
    @property
    def center_of_mass(self) -> np.ndarray: ...
    @property
    def source(self) -> str: ...
    @property
    def format(self) -> str: ...
    @property
    def warnings(self) -> List[str]: ...
    def object_wrench_space(self, friction: float = 0.5, cone_edges: int = 8, cone_convention: ConeConventionArg = "unit-edges",
                            torque_scale: Optional[float] = None) -> ObjectWrenchSpace: ...
    def ows_points(self, friction: float = 0.5, cone_edges: int = 8, cone_convention: ConeConventionArg = "unit-edges",
                   torque_scale: Optional[float] = None) -> np.ndarray: ...
    def evaluate(self, positions: Union[ArrayN3, Grasp], normals: Optional[ArrayN3] = None, *,
                 method: MethodArg = "support", metrics: Metrics = None, friction: float = 0.5, cone_edges: int = 8,
                 torque_scale: Optional[float] = None, cone_convention: ConeConventionArg = "unit-edges",
                 task_wrenches: Union[None, ArrayN6, PathLike] = None, ows_vertices: OwsVerticesArg = "all",
                 memory_budget_mib: int = 8192, ows_model: OwsModelArg = "vertex", gws: GwsNormArg = "l1", max_points: int = 65535, max_facets: int = 200000,
                 time_limit_ms: float = 0.0, contact_model: Optional[ContactModelArg] = None, torsional_friction: Optional[float] = None,
                 wrench: Optional[Sequence[float]] = None, gravity: Optional[Sequence[float]] = None,
                 mass: Optional[float] = None,
                 normal_tolerance_deg: float = 30.0, distance_tolerance: Optional[float] = None, id: str = "") -> Quality: ...
    @overload
    def evaluate_batch(self, positions: BatchContacts, normals: Optional[BatchContacts] = None, *,
                       friction: Union[float, npt.ArrayLike] = 0.5, cone_edges: Union[int, npt.ArrayLike] = 8,
                       ids: Optional[Sequence[str]] = None, threads: Optional[int] = None,
                       method: MethodArg = "support", metrics: Metrics = None, torque_scale: Optional[float] = None,
                       cone_convention: ConeConventionArg = "unit-edges",
                       task_wrenches: Union[None, ArrayN6, PathLike] = None, ows_vertices: OwsVerticesArg = "all",
                       memory_budget_mib: int = 8192, ows_model: OwsModelArg = "vertex", gws: GwsNormArg = "l1", max_points: int = 65535, max_facets: int = 200000,
                 time_limit_ms: float = 0.0, contact_model: Optional[ContactModelArg] = None, torsional_friction: Optional[float] = None,
                 wrench: Optional[Sequence[float]] = None, gravity: Optional[Sequence[float]] = None,
                 mass: Optional[float] = None,
                       normal_tolerance_deg: float = 30.0, distance_tolerance: Optional[float] = None) -> BatchQuality: ...
    @overload
    def evaluate_batch(self, positions: Sequence[GraspLike], normals: None = None, *, friction: float = 0.5,
                       cone_edges: int = 8, threads: Optional[int] = None, method: MethodArg = "support",
                       metrics: Metrics = None, torque_scale: Optional[float] = None,
                       cone_convention: ConeConventionArg = "unit-edges",
                       task_wrenches: Union[None, ArrayN6, PathLike] = None, ows_vertices: OwsVerticesArg = "all",
                       memory_budget_mib: int = 8192, ows_model: OwsModelArg = "vertex", gws: GwsNormArg = "l1", max_points: int = 65535, max_facets: int = 200000,
                 time_limit_ms: float = 0.0, contact_model: Optional[ContactModelArg] = None, torsional_friction: Optional[float] = None,
                 wrench: Optional[Sequence[float]] = None, gravity: Optional[Sequence[float]] = None,
                 mass: Optional[float] = None,
                       normal_tolerance_deg: float = 30.0, distance_tolerance: Optional[float] = None) -> List[Quality]: ...
    # the compiled batch of Grasp objects that evaluate_batch calls (graspq/_batch.py)
    def _evaluate_grasps(self, grasps: Sequence[GraspLike], *, method: MethodArg = "support",
                         metrics: Metrics = None, friction: float = 0.5, cone_edges: int = 8,
                         torque_scale: Optional[float] = None, cone_convention: ConeConventionArg = "unit-edges",
                         task_wrenches: Union[None, ArrayN6, PathLike] = None, ows_vertices: OwsVerticesArg = "all",
                         memory_budget_mib: int = 8192, ows_model: OwsModelArg = "vertex", gws: GwsNormArg = "l1", max_points: int = 65535, max_facets: int = 200000,
                 time_limit_ms: float = 0.0, contact_model: Optional[ContactModelArg] = None, torsional_friction: Optional[float] = None,
                 wrench: Optional[Sequence[float]] = None, gravity: Optional[Sequence[float]] = None,
                 mass: Optional[float] = None,
                         normal_tolerance_deg: float = 30.0, distance_tolerance: Optional[float] = None, threads: Optional[int] = None) -> List[Quality]: ...
    def close_jaws(self, grasp: Grasp) -> JawClosure: ...
    # graspq robust (docs/robust.md): a dict of numpy arrays, one entry per grasp
    def robust(self, grasps: Sequence[GraspLike], *, samples: int = 50, sigma_position: float = 0.0,
               sigma_rotation: float = 0.0, sigma_friction: float = 0.0, sigma_normal: float = 0.0, seed: int = 1,
               method: MethodArg = "support", metrics: Metrics = None, friction: float = 0.5, cone_edges: int = 8,
               torque_scale: Optional[float] = None, cone_convention: ConeConventionArg = "unit-edges",
               task_wrenches: Union[None, ArrayN6, PathLike] = None, ows_vertices: OwsVerticesArg = "all",
               memory_budget_mib: int = 8192, ows_model: OwsModelArg = "vertex", gws: GwsNormArg = "l1",
               max_points: int = 65535, max_facets: int = 200000, time_limit_ms: float = 0.0,
               contact_model: Optional[ContactModelArg] = None,
               torsional_friction: Optional[float] = None, wrench: Optional[Sequence[float]] = None,
               gravity: Optional[Sequence[float]] = None, mass: Optional[float] = None,
               normal_tolerance_deg: float = 30.0, distance_tolerance: Optional[float] = None,
               threads: Optional[int] = None) -> Dict[str, Any]: ...
    def sample_surface(self, count: int, seed: int = 0) -> Tuple[np.ndarray, np.ndarray, np.ndarray]: ...
    def sample_grasps(self, count: int, contacts: int = 4, seed: int = 0) -> List[Grasp]: ...
    # (positions, normals, distances, triangles)
    def closest_points(self, points: ArrayN3) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]: ...
    def ray_hits(self, origin: npt.ArrayLike, direction: npt.ArrayLike,
                 min_distance: float = 0.0) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]: ...
    def plan(self, contacts: int, *, samples: int = 1000, top: int = 10, metric: RankingMetricArg = "qows", seed: int = 1,
             threads: Optional[int] = None, min_separation: float = 0.0, sampler: SamplerArg = "uniform",
             friction: float = 0.5, cone_edges: int = 8, ows_model: OwsModelArg = "vertex",
             gripper: Literal["contacts", "jaw"] = "contacts", max_width: Optional[float] = None,
             contact_model: Optional[ContactModelArg] = None, torsional_friction: Optional[float] = None,
             gws: GwsNormArg = "l1") -> PlanResult: ...
    def disturbance_surface(self, grasp: Union[Grasp, ArrayN3], normals: Optional[ArrayN3] = None, *,
                            directions: int = 2562, friction: float = 0.5, cone_edges: int = 8,
                            cone: AdmissibleConeArg = "polyhedral", angular_tolerance: float = 1e-9,
                            ows_model: OwsModelArg = "vertex", contact_model: Optional[ContactModelArg] = None,
                            torsional_friction: Optional[float] = None, gws: GwsNormArg = "l1") -> DisturbanceSurface: ...
    def limiting_disturbance(self, grasp: Union[Grasp, ArrayN3], normals: Optional[ArrayN3] = None, *,
                             friction: float = 0.5, cone_edges: int = 8, contact_model: Optional[ContactModelArg] = None,
                             torsional_friction: Optional[float] = None,
                             gws: GwsNormArg = "l1") -> Optional[LimitingDisturbance]: ...


# ---- metrics on raw wrench point sets ----------------------------------------------------------
def brute_force_quality(gws: ArrayN6, ows: Optional[ArrayN6] = None, metrics: Metrics = None) -> Quality: ...
def partial_hull_q1(gws: ArrayN6) -> Quality: ...
def support_quality(gws: ArrayN6, disturbance: Union[ArrayN6, Ellipsoid]) -> Quality: ...
def paper_qows(gws: ArrayN6, ows_vertices: ArrayN6) -> Quality: ...


# ---- planning, disturbance surfaces, rankings ------------------------------------------------
class PlannedGrasp:
    rank: int
    candidate: int
    grasp: Grasp
    quality: Quality
    def to_dict(self) -> Dict[str, Any]: ...


class PlanResult:
    ranking: List[PlannedGrasp]
    candidates: int
    evaluated: int
    force_closure: int
    not_force_closure: int
    failed: int
    rejected_too_close: int
    rejected_ray_missed: int
    rejected_jaws: int
    stopped: bool
    seconds: float
    threads: int
    def records(self) -> List[Dict[str, Any]]: ...
    def __len__(self) -> int: ...


class DisturbanceSurface:
    force_closure: bool
    status: str
    message: Optional[str]
    volume: Optional[float]
    qows: Optional[float]
    q_ows: Optional[float]  # deprecated alias of qows (DeprecationWarning)
    directions: np.ndarray  # N x 3 unit force directions
    admitted: npt.NDArray[np.bool_]  # N: some vertex admits the direction
    intensity: np.ma.MaskedArray[Any, Any]  # N, I(u); masked (data 0.0) where not admitted
    points: np.ma.MaskedArray[Any, Any]  # N x 3, I(u) u; rows masked where not admitted
    triangles: np.ndarray  # complete triangles, into points
    sphere_triangles: np.ndarray
    vertex: np.ndarray
    admitting: np.ndarray
    def to_dict(self) -> Dict[str, Any]: ...


def _kendall_tau(x: Sequence[float], y: Sequence[float]) -> Dict[str, Any]: ...  # graspq.kendall_tau wraps it
def descending_ranks(values: Sequence[float]) -> List[int]: ...
def _most_discordant_pairs(x: Sequence[float], y: Sequence[float], count: int = 5) -> List[Dict[str, Any]]: ...
def icosphere_directions(count: int = 2562) -> Tuple[np.ndarray, np.ndarray]: ...


# The page of graspq view (graspq.view in python/graspq/viewer.py wraps it).
def _view_page(object: GraspedObject, grasp_lines: Sequence[str], grasp_file: str = "",
               result_lines: Sequence[str] = ..., results_name: str = "", surface: str = "", title: str = "",
               friction: float = 0.5, cone_edges: int = 8, contact_model: Optional[str] = None,
               torsional_friction: Optional[float] = None) -> Tuple[bytes, List[str]]: ...
def _viewer_available() -> bool: ...
def _three_version() -> str: ...
