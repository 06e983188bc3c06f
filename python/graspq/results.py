"""Small result classes of graspq's analysis functions (frozen dataclasses with a repr).

Each holds exactly the keys of the JSON record `graspq compare` writes for it (to_dict() gives
that record back), built by the C++ library; reading a field by key (``tau["tau_b"]``) still
works, as it did when these functions returned dicts.
"""
from __future__ import annotations

import dataclasses
from typing import Any, Dict, Optional, Tuple

import numpy as np

__all__ = ["KendallTau", "DiscordantPair", "LimitingDisturbance"]


class _Record:
    """to_dict() and read access by key."""

    def to_dict(self) -> Dict[str, Any]:
        """The record as `graspq compare` writes it (lists for vectors)."""
        out = {}
        for field in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, field.name)
            out[field.name] = value.tolist() if isinstance(value, np.ndarray) else value
        return out

    def __getitem__(self, key: str) -> Any:
        if key not in {f.name for f in dataclasses.fields(self)}:  # type: ignore[arg-type]
            raise KeyError(key)
        return getattr(self, key)


@dataclasses.dataclass(frozen=True)
class KendallTau(_Record):
    """Kendall's tau-b of paired values with ties (kendall_tau()).

    n: pairs of values; pairs: n (n - 1) / 2; ties_x, ties_y: pairs tied in x (in y);
    ties_both: pairs tied in both; concordant, discordant: pairs ordered alike / oppositely;
    tau_b: in [-1, 1], None when n < 2 or a variable is constant.
    """
    n: int
    pairs: int
    ties_x: int
    ties_y: int
    ties_both: int
    concordant: int
    discordant: int
    tau_b: Optional[float]


@dataclasses.dataclass(frozen=True)
class DiscordantPair(_Record):
    """Two items two positive metrics order oppositely (most_discordant_pairs()).

    preferred_by_x, preferred_by_y: indices into x and y of the item each metric prefers;
    log_ratio_x = ln(x_a / x_b), log_ratio_y = ln(y_b / y_a) for a = preferred_by_x,
    b = preferred_by_y; discordance = sqrt(log_ratio_x * log_ratio_y).
    """
    preferred_by_x: int
    preferred_by_y: int
    log_ratio_x: float
    log_ratio_y: float
    discordance: float


@dataclasses.dataclass(frozen=True, eq=False)
class LimitingDisturbance(_Record):
    """The disturbance force that limits Q_OWS (GraspedObject.limiting_disturbance()).

    intensity: Q_OWS (force units of the OWS); vertex: the mesh vertex it pushes on;
    position: (3,) that vertex, mesh units; direction: (3,) the unit force direction (a cone edge);
    force: (3,) intensity * direction; torque: (3,) (position - centre of mass) x force / rho;
    facet_offset: offset of the GWS facet the wrench reaches.
    """
    intensity: float
    vertex: int
    position: np.ndarray
    direction: np.ndarray
    force: np.ndarray
    torque: np.ndarray
    facet_offset: float

    def __eq__(self, other: object) -> bool:
        if isinstance(other, dict):
            return self.to_dict() == other
        if not isinstance(other, LimitingDisturbance):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]


def _vectors(record: Dict[str, Any], names: Tuple[str, ...]) -> Dict[str, Any]:
    return {k: (np.asarray(v, dtype=float) if k in names else v) for k, v in record.items()}


def limiting_disturbance_from(record: Optional[Dict[str, Any]]) -> Optional[LimitingDisturbance]:
    """The LimitingDisturbance of the compiled module's record (None stays None)."""
    if record is None:
        return None
    return LimitingDisturbance(**_vectors(record, ("position", "direction", "force", "torque")))
