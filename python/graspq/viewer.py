"""graspq.view: the page of ``graspq view`` from Python, shown inline in Jupyter (docs/viewer.md)."""
from __future__ import annotations

import html
import json
import os
import warnings as _warnings
from typing import Any, Iterable, List, Optional, Union

from . import _graspq

PathLike = Union[str, "os.PathLike[str]"]


class View:
    """A written viewer page: ``html`` (the page), ``path`` (where it was written, or None) and
    ``warnings`` (grasps without a result, results without a grasp, skipped lines). In Jupyter it
    shows inline (an iframe whose srcdoc is the page)."""

    def __init__(self, page: str, path: Optional[str], warnings: List[str]) -> None:
        self.html = page
        self.path = path
        self.warnings = warnings

    def save(self, path: PathLike) -> str:
        """Writes the page to ``path`` and returns the path."""
        path = os.fspath(path)
        with open(path, "w", encoding="utf-8") as out:
            out.write(self.html)
        self.path = path
        return path

    def _repr_html_(self) -> str:
        return ('<iframe style="width: 100%; height: 640px; border: 1px solid #ccd;" sandbox="allow-scripts allow-downloads" '
                f'srcdoc="{html.escape(self.html, quote=True)}"></iframe>')

    def __repr__(self) -> str:
        where = f" at {self.path}" if self.path else ""
        return f"<graspq.View{where}: {len(self.html)} bytes, {len(self.warnings)} warnings>"


def _is_path(value: Any) -> bool:
    return isinstance(value, (str, os.PathLike))


def _record_json(value: Any, record_type: type, what: str) -> str:
    """One JSON record: a `record_type` (graspq.Grasp or graspq.Quality), a dict or a JSON string."""
    if isinstance(value, record_type):
        return value.to_json()
    if isinstance(value, dict):
        return json.dumps(value)
    if isinstance(value, str):
        return value
    raise _graspq.InputError(f"view: a {what} is a graspq.{record_type.__name__}, a dict or a JSON string, "
                             f"not {type(value).__name__}")


def view(obj: Union[PathLike, "_graspq.GraspedObject", "_graspq.Mesh"], grasps: Union[PathLike, Iterable[Any]],
         results: Union[None, PathLike, Iterable[Any]] = None, surface: Optional[PathLike] = None,
         path: Optional[PathLike] = None, *, title: str = "", friction: float = 0.5, cone_edges: int = 8,
         contact_model: Optional[str] = None, torsional_friction: Optional[float] = None) -> View:
    """The page of ``graspq view``: one self-contained HTML file (three.js bundled in, no network)
    with the mesh, each grasp's contacts, normals and friction cones, a sortable table of the
    grasps and their metrics (click a row to show that grasp), the disturbance-force surface with
    its colour bar, orbit controls and a Save PNG button.

    Arguments:
      obj: a GraspedObject, a Mesh, or a mesh file.
      grasps: a grasp file (JSON Lines; malformed lines are skipped with a warning, as graspq view
          does), or a list of Grasp objects, dicts of the grasp format or JSON strings.
      results: graspq eval records matched to the grasps by id: a JSON Lines file, or a list of
          Quality objects (GraspedObject.evaluate), dicts or JSON strings. None: no metrics.
      surface: a PLY written by ``graspq surface`` (or graspq.DisturbanceSurface's PLY).
      path: write the page there too. title: the page's title (default: the mesh's file name).
      friction, cone_edges: the cones drawn for grasps that do not give their own.
      contact_model, torsional_friction: the contact model of grasps that do not give their own, as
          ``graspq view --contact-model`` and Grasp(): 'hard', 'soft' (a torsional moment, gamma =
          torsional_friction >= 0; None: 1% of the object's rho) or 'frictionless' (no cone
          drawn); None: hard, and soft for jaw grasps. The page shows each grasp's and contact's model. The page computes no quality
          (results come from evaluate() or graspq eval), so it takes no gws.

    Returns a View (``.html``, ``.path``, ``.warnings``) that Jupyter shows inline. Raises
    InputError for invalid input, or when graspq was built without the viewer (no npm).
    """
    from . import load_object  # the package's cached loader (a Mesh becomes a GraspedObject)

    if isinstance(obj, _graspq.Mesh):
        obj = _graspq.GraspedObject(obj)
    obj = load_object(obj)
    grasp_file, grasp_lines = "", []
    if _is_path(grasps):
        grasp_file = os.fspath(grasps)
    else:
        grasp_lines = [_record_json(g, _graspq.Grasp, "grasp") for g in grasps]
    result_lines, results_name = [], ""
    if results is not None:
        if _is_path(results):
            results_name = os.path.basename(os.fspath(results))
            try:
                with open(os.fspath(results), encoding="utf-8") as lines:
                    result_lines = [line for line in lines if line.strip()]
            except OSError as error:
                raise _graspq.InputError(f"{os.fspath(results)}: cannot open results file ({error.strerror})") from None
        else:
            result_lines = [_record_json(r, _graspq.Quality, "result") for r in results]
            results_name = "results"
    page, warnings = _graspq._view_page(obj, grasp_lines, grasp_file=grasp_file, result_lines=result_lines,
                                        results_name=results_name, surface=os.fspath(surface) if surface else "",
                                        title=title, friction=friction, cone_edges=cone_edges,
                                        contact_model=contact_model, torsional_friction=torsional_friction)
    result = View(page.decode("utf-8", errors="replace"), None, list(warnings))
    for warning in result.warnings:
        _warnings.warn(warning, stacklevel=2)
    if path is not None:
        result.save(path)
    return result
