"""The names graspq accepts and returns, as Python enums.

Each enum's values are exactly the names of the C++ library's name tables (include/graspq/names.h
and the tables next to each enum), which the command line, the JSON records and every keyword of
graspq use; ``tests/test_names.py`` checks that they agree. The string enums (Method, Metric,
ConeConvention, OwsModel, OwsVertices, AdmissibleCone, Sampler, RankingMetric, HullStatus,
EllipsoidStatus) are ``str`` subclasses, so a member can be passed wherever the plain name is
accepted, and compares equal to it::

    obj.evaluate(p, n, method=graspq.Method.BRUTE)   # same as method="brute"
    graspq.Method.BRUTE == "brute"                   # True

Status is an ``enum.IntEnum``: its values are the small integer codes of BatchQuality.status
(int8) and its member names are the record's spelling (``graspq.Status(1).name ==
'not_force_closure'``).
"""
from __future__ import annotations

import enum

__all__ = ["Method", "Metric", "ConeConvention", "ContactModel", "OwsModel", "GwsNorm", "OwsVertices", "AdmissibleCone", "Sampler",
           "RankingMetric", "Status", "HullStatus", "EllipsoidStatus"]


class _Name(str, enum.Enum):
    """A name of a C++ name table; str() and format() give the name itself."""

    def __str__(self) -> str:
        return str(self.value)

    def __format__(self, spec: str) -> str:
        return format(str(self.value), spec)


class Method(_Name):
    """How a grasp's quality is computed (keyword ``method``), fastest exact method first."""
    SUPPORT = "support"                      #: exact, fastest: q1, qows, qtws
    PQH = "pqh"                              #: Liu and Carpin's partial QuickHull: q1
    PAPER = "paper"                          #: Algorithm 1 of Liu and Carpin's OWS paper: qows
    BRUTE = "brute"                          #: the full hull by qhull (the reference): q1, qows, qtws
    ELLIPSOID_QHULL = "ellipsoid-qhull"      #: the OWS's enclosing ellipsoid in the full hull: q1, qellipsoid
    ELLIPSOID_PARTIAL = "ellipsoid-partial"  #: the same ellipsoid by the partial hull: qellipsoid


class Metric(_Name):
    """A grasp metric (keyword ``metrics``), in the order of the records."""
    Q1 = "q1"                  #: Ferrari-Canny Q1
    QOWS = "qows"              #: Q_OWS (Strandberg and Wahlberg 2006)
    QELLIPSOID = "qellipsoid"  #: the ellipsoid approximation of Q_OWS
    QTWS = "qtws"              #: Q_TWS of a task wrench space
    MSV = "msv"                #: smallest singular value of the grasp matrix (Dex-Net's min_singular)
    ISOTROPY = "isotropy"      #: smallest over largest singular value (Dex-Net's grasp_isotropy)
    RESISTANCE = "resistance"  #: largest multiple of a given wrench the grasp resists
    VOLUME = "volume"          #: 6-D volume of the torque-scaled GWS (GraspIt!'s volume quality)


class ContactModel(_Name):
    """What a contact transmits (keyword ``contact_model``; docs/design.md, contact models)."""
    HARD = "hard"                  #: point contact with Coulomb friction
    SOFT = "soft"                  #: adds a torsional moment about the normal (torsional_friction)
    FRICTIONLESS = "frictionless"  #: the normal force only


class ConeConvention(_Name):
    """How the friction cone's edge forces are scaled (keyword ``cone_convention``)."""
    UNIT_EDGES = "unit-edges"    #: unit edge forces (the paper's)
    UNIT_NORMAL = "unit-normal"  #: unit normal component (GraspIt!, Dex-Net)


class OwsModel(_Name):
    """Which normals the object wrench space's cones use (keyword ``ows_model``)."""
    VERTEX = "vertex"  #: the vertex normals (Liu and Carpin's model, the default)
    FACE = "face"      #: each triangle's own normal at its corners (independent of tessellation)


class GwsNorm(_Name):
    """Which norm of the contact forces bounds the grasp wrench space (keyword ``gws``)."""
    L1 = "l1"      #: the normal forces sum to at most 1: the hull of the contacts' wrenches (the default)
    LINF = "linf"  #: each normal force at most 1: GraspIt!'s L-infinity GWS (methods support and brute)


class OwsVertices(_Name):
    """Which OWS points method 'paper' uses (keyword ``ows_vertices``)."""
    ALL = "all"    #: every OWS point (exact)
    HULL = "hull"  #: V(CH(OWS)) by qhull, as in the paper


class AdmissibleCone(_Name):
    """Which directions a vertex admits on a disturbance surface (keyword ``cone``)."""
    POLYHEDRAL = "polyhedral"  #: the d edges of its friction cone
    CIRCULAR = "circular"      #: the Coulomb cone


class Sampler(_Name):
    """How GraspedObject.plan draws candidate contacts (keyword ``sampler``)."""
    UNIFORM = "uniform"      #: uniform by area
    ANTIPODAL = "antipodal"  #: antipodal-biased, 2 or 3 contacts


class RankingMetric(_Name):
    """Which value GraspedObject.plan ranks by (keyword ``metric``)."""
    QOWS = "qows"
    Q1 = "q1"
    MSV = "msv"            #: smallest singular value of the grasp matrix (Dex-Net's min_singular)
    ISOTROPY = "isotropy"  #: its ratio to the largest (Dex-Net's grasp_isotropy)
    VOLUME = "volume"      #: 6-D volume of the torque-scaled GWS (GraspIt!'s volume quality)


class Status(enum.IntEnum):
    """The status of an evaluated grasp: Quality.status is the name, BatchQuality.status the code."""
    ok = 0                 #: force closure; the requested metrics are exact
    not_force_closure = 1  #: the origin is not strictly inside the GWS (includes rank < 6): metrics 0
    degenerate_input = 2   #: the input cannot define the metric (for example an empty OWS)
    numerical_failure = 3  #: the hull computation failed; message says how; metrics 0
    limit_exceeded = 4     #: past max_points or max_facets; message says which and how to raise it; metrics 0
    time_limit = 5         #: stopped at time_limit_ms; metrics 0
    jaws_miss = 6          #: a jaw grasp whose jaws meet no surface within their width: metrics 0
    jaws_cannot_close = 7  #: a jaw grasp with a jaw starting inside the object (wider than the width): metrics 0


class HullStatus(_Name):
    """ConvexHull.status."""
    OK = "ok"
    RANK_DEFICIENT = "rank_deficient"  #: the points span fewer than 6 dimensions
    QHULL_ERROR = "qhull_error"        #: qhull raised an error (message)
    FACET_LIMIT = "facet_limit"        #: qhull was stopped past max_facets (no facets returned)
    TIME_LIMIT = "time_limit"          #: qhull was stopped at the deadline


class EllipsoidStatus(_Name):
    """Ellipsoid.status (minimum_volume_enclosing_ellipsoid)."""
    CONVERGED = "converged"                  #: the stopping rule holds
    ITERATION_LIMIT = "iteration_limit"      #: max_iterations reached: enclosing, not minimal
    RANK_DEFICIENT = "rank_deficient"        #: the points span fewer than 6 dimensions: no ellipsoid
    NUMERICAL_FAILURE = "numerical_failure"  #: the factorization failed: no ellipsoid


#: The enum of each C++ name table (graspq._graspq._name_tables()), for the consistency test.
TABLES = {
    "method": Method, "metric": Metric, "status": Status, "cone_convention": ConeConvention,
    "ows_model": OwsModel, "gws": GwsNorm, "contact_model": ContactModel, "ows_vertices": OwsVertices, "admissible_cone": AdmissibleCone,
    "hull_status": HullStatus, "ellipsoid_status": EllipsoidStatus, "sampler": Sampler,
    "ranking_metric": RankingMetric,
}
