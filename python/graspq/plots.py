"""Figures of Liu and Carpin, "A fast algorithm for grasp quality evaluation using the object wrench
space", IEEE CASE 2015, with matplotlib (Agg; no pyplot state is touched).

- fig5 / timing_figure: time per grasp against grasp index, one line per method, log scale, from the
  CSV of ``graspq bench --csv`` (header ``grasp,method,time_us,facets_built,force_closure,q1,qows,
  qellipsoid,status``); the paper's Fig. 5.
- plot_grasp: a grasp drawn on its mesh (light-shaded triangles), contacts and friction cones.
- plot_surface: the disturbance-force surface I(u) u of a grasp (Figs. 7 and 8), from the ASCII PLY
  that ``graspq surface --ply`` writes (x y z red green blue vertices, triangle faces) or from
  arrays (vertices, triangles, intensity).
- plot_pair: two grasps side by side (Fig. 6), optionally each above its disturbance surface.

Every function returns a matplotlib Figure and, given ``png``, saves it there at a fixed pixel
size (SIZES[name] at DPI: no tight bounding box, so sizes are predictable). The command line

    python3 -m graspq.plots fig5 --csv bench.csv --png fig5.png
    python3 -m graspq.plots grasp --mesh M --grasps G.jsonl [--id ID] --png OUT.png
    python3 -m graspq.plots surface --ply S.ply --png OUT.png
    python3 -m graspq.plots pair --mesh M --grasps G.jsonl --ids A B [--ply A.ply B.ply] --png OUT.png

is what the graspq CLI's ``--plot``/``--png`` options call.
"""
from __future__ import annotations

import argparse
import csv
import io
import os
import sys
from typing import Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np
from matplotlib import cm, colors
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3d projection)
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

DPI = 100
#: Figure sizes in inches; at DPI they give the PNG sizes in pixels (width, height).
SIZES: Dict[str, Tuple[float, float]] = {
    "fig5": (8.0, 4.8),
    "grasp": (6.0, 6.0),
    "surface": (6.0, 6.0),
    "pair": (12.0, 6.0),
    "pair_surfaces": (12.0, 11.0),
    "ranking": (6.0, 5.0),
}

#: Line styles of the bench methods, in the paper's order; other methods get matplotlib's cycle.
METHOD_STYLES = {
    "brute": dict(color="#d62728", marker="s"),
    "ellipsoid-qhull": dict(color="#ff7f0e", marker="^"),
    "ellipsoid-partial": dict(color="#bcbd22", marker="v"),
    "paper": dict(color="#1f77b4", marker="o"),
    "support": dict(color="#2ca02c", marker="D"),
    "pqh": dict(color="#9467bd", marker="x"),
}

LIGHT = np.array([0.4, -0.5, 0.75]) / np.linalg.norm([0.4, -0.5, 0.75])


def pixel_size(name: str) -> Tuple[int, int]:
    """(width, height) in pixels of the PNG a figure of kind `name` is saved as."""
    w, h = SIZES[name]
    return int(round(w * DPI)), int(round(h * DPI))


def _figure(name: str) -> Figure:
    return Figure(figsize=SIZES[name], dpi=DPI)


def _save(fig: Figure, png: Optional[Union[str, os.PathLike]]) -> Figure:
    """Saves the figure as a PNG of its fixed pixel size, with a 256-colour palette (Pillow, which
    matplotlib needs anyway): a third of the size of a truecolour PNG, no visible difference."""
    if png is None:
        return fig
    directory = os.path.dirname(os.fspath(png))
    if directory:
        os.makedirs(directory, exist_ok=True)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    try:
        from PIL import Image
    except ImportError:  # pragma: no cover (Debian's python3-matplotlib depends on python3-pil)
        with open(png, "wb") as handle:
            handle.write(buffer.getvalue())
        return fig
    image = Image.open(io.BytesIO(buffer.getvalue())).convert("RGB")
    image.quantize(colors=256).save(png, format="png", optimize=True)
    return fig


# --------------------------------------------------------------------------------------------
# Fig. 5: timing


def read_bench_csv(path: Union[str, os.PathLike]) -> Dict[str, List[Tuple[int, float]]]:
    """Rows of a ``graspq bench --csv`` file as {method: [(grasp index, time_us), ...]}, methods
    in order of first appearance. `grasp` may be an integer index or an id (then grasps are
    numbered in order of first appearance)."""
    series: Dict[str, List[Tuple[int, float]]] = {}
    index_of: Dict[str, int] = {}
    with open(path, newline="") as handle:
        reader = csv.DictReader(handle)
        missing = {"grasp", "method", "time_us"} - set(reader.fieldnames or [])
        if missing:
            raise ValueError(f"{path}: not a graspq bench CSV (missing column(s) {', '.join(sorted(missing))})")
        for row in reader:
            grasp = row["grasp"]
            if grasp not in index_of:
                index_of[grasp] = int(grasp) if grasp.isdigit() else len(index_of)
            series.setdefault(row["method"], []).append((index_of[grasp], float(row["time_us"])))
    if not series:
        raise ValueError(f"{path}: the CSV has no rows")
    return series


def timing_figure(csv_path: Union[str, os.PathLike, Dict[str, List[Tuple[int, float]]]],
                  png: Optional[Union[str, os.PathLike]] = None, title: Optional[str] = None) -> Figure:
    """The paper's Fig. 5: time per grasp (ms, log scale) against grasp index, one line per
    method, each labelled with its median. `csv_path` is a bench CSV or read_bench_csv()'s dict."""
    series = read_bench_csv(csv_path) if not isinstance(csv_path, dict) else csv_path
    fig = _figure("fig5")
    ax = fig.add_subplot()
    for method, points in series.items():
        points = sorted(points)
        x = np.array([p[0] for p in points])
        y = np.array([p[1] for p in points]) / 1000.0
        style = METHOD_STYLES.get(method, {})
        ax.plot(x, y, linewidth=1.0, markersize=3, label=f"{method} (median {np.median(y):.3g} ms)", **style)
    ax.set_yscale("log")
    ax.set_xlabel("grasp index")
    ax.set_ylabel("time per grasp (ms, log scale)")
    ax.grid(True, which="both", linewidth=0.3, alpha=0.6)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(title or "Time per grasp by method (object set-up excluded)")
    fig.tight_layout()
    return _save(fig, png)


fig5 = timing_figure


# --------------------------------------------------------------------------------------------
# Meshes, grasps and cones in 3-D


def shaded_mesh(vertices: np.ndarray, triangles: np.ndarray, color=(0.72, 0.74, 0.78), alpha: float = 1.0,
                face_colors: Optional[np.ndarray] = None, ambient: float = 0.35) -> Poly3DCollection:
    """A Poly3DCollection of the triangles, each lit by a fixed light: its colour times
    ambient + (1 - ambient) max(0, n . light) (n its outward unit normal)."""
    v = np.asarray(vertices, dtype=float)
    t = np.asarray(triangles, dtype=int)
    corners = v[t]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    lengths = np.linalg.norm(normals, axis=1)
    normals = normals / np.where(lengths > 0, lengths, 1.0)[:, None]
    shade = ambient + (1.0 - ambient) * np.clip(normals @ LIGHT, 0.0, 1.0)
    base = np.asarray(face_colors, dtype=float) if face_colors is not None else np.tile(colors.to_rgb(color), (len(t), 1))
    rgb = np.clip(base[:, :3] * shade[:, None], 0.0, 1.0)
    rgba = np.concatenate([rgb, np.full((len(t), 1), alpha)], axis=1)
    collection = Poly3DCollection(corners, facecolors=rgba, edgecolors="none", linewidths=0.0)
    return collection


def _equal_axes(ax, points: np.ndarray, margin: float = 0.05, zoom: float = 1.25) -> None:
    """Equal scales on the three axes around `points` (the box zoomed by `zoom`: 1.25 for a grasp
    drawn without axes, less when the axes' tick labels must stay inside the figure)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2 * (1 + margin)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1), zoom=zoom)


def _grasp_arrays(grasp) -> Tuple[np.ndarray, np.ndarray]:
    """(positions, normals), n x 3 each, of a graspq.Grasp, a (positions, normals) pair or a
    grasp-file dict whose contacts all have normals; a ValueError says what is wrong otherwise."""
    if hasattr(grasp, "positions") and hasattr(grasp, "normals"):
        positions, normals = grasp.positions, grasp.normals
    elif isinstance(grasp, dict):
        contacts = grasp.get("contacts")
        if not isinstance(contacts, list) or not all(isinstance(c, dict) and "position" in c and "normal" in c
                                                     for c in contacts):
            raise ValueError("a grasp dict must have \"contacts\": [{\"position\": [x, y, z], \"normal\": [x, y, z]}, "
                             "...] (to draw a contact without a normal, make a graspq.Grasp and evaluate it first)")
        positions, normals = [c["position"] for c in contacts], [c["normal"] for c in contacts]
    elif isinstance(grasp, (tuple, list)) and len(grasp) == 2:
        positions, normals = grasp
    else:
        raise ValueError(f"a grasp to draw must be a graspq.Grasp, a (positions, normals) pair or a grasp-file dict, "
                         f"got {type(grasp).__name__}")
    positions, normals = np.asarray(positions, float), np.asarray(normals, float)
    if positions.ndim != 2 or positions.shape[1] != 3 or normals.shape != positions.shape or len(positions) == 0:
        raise ValueError(f"a grasp to draw needs positions and normals of shape n x 3 (n >= 1), got "
                         f"{positions.shape} and {normals.shape}")
    return positions, normals


def draw_grasp(ax, obj, grasp, friction: Optional[float] = None, cone_edges: Optional[int] = None,
               cone_length: Optional[float] = None, title: Optional[str] = None) -> None:
    """Draws a grasp on a 3-D axes: the object's mesh (light shading), the contacts (red) and
    their friction cones (the d edges of graspq.friction_cone_edges, drawn outside the object,
    apex at the contact), of length cone_length (default 0.35 rho)."""
    from . import friction_cone_edges  # the bound library (lazy: fig5 needs only matplotlib)

    positions, normals = _grasp_arrays(grasp)
    mu = friction if friction is not None else (getattr(grasp, "friction", None) or 0.5)
    d = cone_edges if cone_edges is not None else (getattr(grasp, "cone_edges", None) or 8)
    vertices = np.asarray(obj.mesh.vertices)
    # painter's order by layer, not by depth: mesh, cones, then contacts and disturbances on top
    ax.computed_zorder = False
    mesh = shaded_mesh(vertices, np.asarray(obj.properties.oriented_triangles), alpha=0.55)
    mesh.set_zorder(1)
    ax.add_collection3d(mesh)
    length = cone_length if cone_length is not None else 0.35 * obj.rho
    cone_faces = []
    for p, n in zip(positions, normals):
        edges = np.asarray(friction_cone_edges(n, friction=mu, cone_edges=d))
        tips = p - length * edges / np.linalg.norm(edges, axis=1, keepdims=True)  # outward: forces push in
        for j in range(len(tips)):
            cone_faces.append([p, tips[j], tips[(j + 1) % len(tips)]])
        for tip in tips:
            ax.plot(*np.stack([p, tip]).T, color="#1f4e9c", linewidth=0.6, zorder=3)
    if cone_faces:
        cones = Poly3DCollection(np.array(cone_faces), facecolors=(0.2, 0.45, 0.9, 0.25), edgecolors="none")
        cones.set_zorder(2)
        ax.add_collection3d(cones)
    ax.scatter(*positions.T, color="#d62728", s=28, depthshade=False, zorder=10)
    _equal_axes(ax, np.vstack([vertices, positions - length * normals]))
    ax.set_axis_off()
    if title:
        ax.set_title(title, fontsize=10)


def draw_disturbance(ax, disturbance, length: float, color: str = "#ff7f0e") -> None:
    """Draws a disturbance force as an arrow of `length` (mesh units) pushing on the surface:
    ``disturbance`` has 'position' and 'direction' (a unit force), as the LimitingDisturbance of
    GraspedObject.limiting_disturbance() (or its to_dict())."""
    p = np.asarray(disturbance["position"], float)  # a LimitingDisturbance or its dict
    u = np.asarray(disturbance["direction"], float)
    tail = p - length * u
    ax.quiver(*tail, *(length * u), color=color, linewidth=2.5, arrow_length_ratio=0.3, zorder=8)
    ax.scatter(*p, color=color, s=20, depthshade=False, zorder=9)


def plot_grasp(obj, grasp, png: Optional[Union[str, os.PathLike]] = None, title: Optional[str] = None,
               friction: Optional[float] = None, cone_edges: Optional[int] = None,
               cone_length: Optional[float] = None, elevation: float = 25.0, azimuth: float = -60.0,
               vertical_axis: str = "z") -> Figure:
    """A grasp on its mesh with contacts and friction cones. `obj` is a graspq.GraspedObject;
    `grasp` a graspq.Grasp, a (positions, normals) pair or a grasp-file dict. `vertical_axis`:
    the mesh axis drawn upwards ('y' for elephant.off and the bunny)."""
    _check_vertical_axis(vertical_axis)
    fig = _figure("grasp")
    ax = fig.add_subplot(projection="3d")
    draw_grasp(ax, obj, grasp, friction=friction, cone_edges=cone_edges, cone_length=cone_length, title=title)
    ax.view_init(elev=elevation, azim=azimuth, vertical_axis=vertical_axis)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.94)
    return _save(fig, png)


# --------------------------------------------------------------------------------------------
# Disturbance surfaces (Figs. 7 and 8)


class PlySurface:
    """A triangle surface read from an ASCII PLY: vertices (V x 3), faces (F x 3) and, when the
    file has them as vertex properties, colors (red, green, blue; V x 3 in [0, 1]) and intensity
    (V; ``graspq surface --ply`` writes I(u) there)."""

    def __init__(self, vertices: np.ndarray, faces: np.ndarray, colors: Optional[np.ndarray],
                 intensity: Optional[np.ndarray] = None):
        self.vertices, self.faces, self.colors, self.intensity = vertices, faces, colors, intensity


def read_ply(path: Union[str, os.PathLike]) -> PlySurface:
    """Reads an ASCII PLY with a vertex element (x, y, z and optionally red, green, blue) and a face
    element (a list of vertex indices; polygons are fan-triangulated)."""
    with open(path) as handle:
        if handle.readline().strip() != "ply":
            raise ValueError(f"{path}: not a PLY file")
        elements: List[Tuple[str, int, List[str]]] = []
        fmt = None
        for line in handle:
            words = line.split()
            if not words or words[0] in ("comment", "obj_info"):
                continue
            if words[0] == "format":
                fmt = words[1]
            elif words[0] == "element":
                elements.append((words[1], int(words[2]), []))
            elif words[0] == "property":
                elements[-1][2].append(words[-1])
            elif words[0] == "end_header":
                break
        if fmt != "ascii":
            raise ValueError(f"{path}: only ASCII PLY is read here (format {fmt})")
        vertices = faces = vertex_colors = intensity = None
        for name, count, properties in elements:
            rows = [handle.readline().split() for _ in range(count)]
            if name == "vertex":
                data = np.array(rows, dtype=float).reshape(count, len(properties))
                column = {p: k for k, p in enumerate(properties)}
                vertices = data[:, [column["x"], column["y"], column["z"]]]
                if all(c in column for c in ("red", "green", "blue")):
                    vertex_colors = data[:, [column["red"], column["green"], column["blue"]]] / 255.0
                if "intensity" in column:
                    intensity = data[:, column["intensity"]]
            elif name == "face":
                triangles = []
                for row in rows:
                    k = int(row[0])
                    corners = [int(v) for v in row[1:1 + k]]
                    triangles += [[corners[0], corners[i], corners[i + 1]] for i in range(1, k - 1)]
                faces = np.array(triangles, dtype=int).reshape(-1, 3)
    if vertices is None or faces is None:
        raise ValueError(f"{path}: the PLY needs a vertex and a face element")
    return PlySurface(vertices, faces, vertex_colors, intensity)


def _surface_arrays(surface) -> Tuple[np.ndarray, np.ndarray, Optional[np.ndarray], Optional[np.ndarray]]:
    """(vertices, faces, vertex colours or None, intensity or None) of a PLY path, a PlySurface,
    an object with .points/.triangles/.intensity (the bound disturbance surface) or a tuple
    (vertices, faces[, intensity])."""
    if isinstance(surface, (str, os.PathLike)):
        surface = read_ply(surface)
    if isinstance(surface, PlySurface):
        return surface.vertices, surface.faces, surface.colors, surface.intensity
    if hasattr(surface, "points") and hasattr(surface, "triangles"):
        if getattr(surface, "force_closure", True) is False:
            raise ValueError(f"no disturbance surface to draw: the grasp is not force closure "
                             f"(status {getattr(surface, 'status', 'not_force_closure')})")
        # the bound surface: masked where no vertex admits the direction (NaN here, left out)
        return (np.ma.filled(np.ma.asarray(surface.points, dtype=float), np.nan), np.asarray(surface.triangles),
                None, np.ma.filled(np.ma.asarray(surface.intensity, dtype=float), np.nan))
    vertices, faces, *rest = surface
    return np.asarray(vertices, float), np.asarray(faces, int), None, (np.asarray(rest[0], float) if rest else None)


def draw_surface(ax, surface, title: Optional[str] = None, colorbar_figure: Optional[Figure] = None):
    """Draws a disturbance-force surface on a 3-D axes, coloured by intensity (the PLY's own
    colours, or `viridis` over the intensity |p| of each vertex), with the force axes through the
    origin."""
    vertices, faces, vertex_colors, known_intensity = _surface_arrays(surface)
    # I(u) = |I(u) u| for a unit u: the distance from the origin when the file does not store it
    intensity = known_intensity if known_intensity is not None else np.linalg.norm(vertices, axis=1)
    finite = np.all(np.isfinite(vertices[faces]), axis=(1, 2))
    faces = faces[finite]
    norm = colors.Normalize(vmin=float(np.nanmin(intensity)), vmax=float(np.nanmax(intensity)))
    if vertex_colors is not None and known_intensity is None:
        face_colors = vertex_colors[faces].mean(axis=1)  # the file's colours, the intensity being unknown
    else:
        face_colors = cm.viridis(norm(intensity[faces].mean(axis=1)))[:, :3]
    # light shading only, so that the colours still read against the colour bar
    ax.add_collection3d(shaded_mesh(vertices, faces, face_colors=face_colors, alpha=0.95, ambient=0.7))
    reach = np.nanmax(np.abs(vertices[np.all(np.isfinite(vertices), axis=1)])) * 1.15
    for axis in np.eye(3):
        ax.plot(*np.stack([-reach * axis, reach * axis]).T, color="0.35", linewidth=0.6)
    _equal_axes(ax, np.vstack([vertices[np.all(np.isfinite(vertices), axis=1)], [[0, 0, 0]]]), zoom=1.05)
    ax.set_xlabel("$f_x$", labelpad=2)
    ax.set_ylabel("$f_y$", labelpad=2)
    ax.set_zlabel("$f_z$", labelpad=2)
    ax.tick_params(labelsize=7, pad=1)
    if title:
        ax.set_title(title, fontsize=10)
    if colorbar_figure is not None:
        mappable = cm.ScalarMappable(norm=norm, cmap=cm.viridis)
        # pad: clear of the z tick labels and the z label, which a 3-D axes draws outside its box
        colorbar_figure.colorbar(mappable, ax=ax, shrink=0.55, pad=0.06, label="disturbance intensity I(u)")


def plot_surface(surface, png: Optional[Union[str, os.PathLike]] = None, title: Optional[str] = None,
                 elevation: float = 25.0, azimuth: float = -60.0, vertical_axis: str = "z") -> Figure:
    """The disturbance-force surface I(u) u of a grasp (Figs. 7 and 8): `surface` is the PLY of
    ``graspq surface --ply`` (path), a PlySurface, the bound surface object, or (vertices, faces,
    intensity). The larger the enclosed volume, the more robust the grasp."""
    _check_vertical_axis(vertical_axis)
    fig = _figure("surface")
    ax = fig.add_subplot(projection="3d")
    draw_surface(ax, surface, title=title, colorbar_figure=fig)
    ax.view_init(elev=elevation, azim=azimuth, vertical_axis=vertical_axis)
    fig.subplots_adjust(left=0, right=0.92, bottom=0.02, top=0.94)
    return _save(fig, png)


# --------------------------------------------------------------------------------------------
# Two grasps side by side


def _pair(value, name: str) -> list:
    """A sequence of two (one per grasp), or a ValueError naming the argument."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ValueError(f"plot_pair: {name} must be two values, one per grasp (or True / None), got {value!r}")
    return list(value)


def _check_vertical_axis(vertical_axis: str) -> None:
    if vertical_axis not in ("x", "y", "z"):
        raise ValueError(f"vertical_axis must be 'x', 'y' or 'z', got {vertical_axis!r}")


def plot_pair(obj, grasp_a, grasp_b, png: Optional[Union[str, os.PathLike]] = None,
              titles: Optional[Sequence[str]] = None, surfaces: Union[None, bool, Sequence] = None,
              friction: Optional[float] = None, cone_edges: Optional[int] = None,
              suptitle: Optional[str] = None, elevation: float = 25.0, azimuth: float = -60.0,
              vertical_axis: str = "z", disturbances: Union[None, bool, Sequence] = None,
              directions: int = 642) -> Figure:
    """Two grasps of one object side by side (Fig. 6), each above its disturbance surface when
    `surfaces` is given (Figs. 7 and 8).

    Arguments:
      obj: the graspq.GraspedObject; grasp_a, grasp_b: Grasp objects, (positions, normals) pairs
          or grasp-file dicts.
      png: where to save the figure (SIZES['pair'] or SIZES['pair_surfaces'] at DPI), or None.
      titles: two titles (default: none).
      surfaces: None or False (no surfaces), True (computed here by obj.disturbance_surface with
          `directions`, friction and cone_edges), or two surfaces (PLY paths, DisturbanceSurface
          objects or (vertices, faces[, intensity]) tuples). The surfaces are drawn in the object's
          frame (force directions), viewed like the object.
      friction, cone_edges: the friction model of the cones drawn (and of surfaces=True); default
          each grasp's own, else 0.5 and 8.
      disturbances: None, True (each grasp's LimitingDisturbance, computed here) or two
          disturbances (LimitingDisturbance, its dict, or None) drawn as arrows.
      elevation, azimuth: the view in degrees; vertical_axis: 'x', 'y' or 'z', the mesh axis drawn up.

    Raises ValueError for an argument that is not one of these.
    """
    _check_vertical_axis(vertical_axis)
    titles = _pair(titles, "titles") if titles is not None else ["", ""]
    grasps = (grasp_a, grasp_b)
    if surfaces is True:
        surfaces = [obj.disturbance_surface(g, **_model_keywords(friction, cone_edges), directions=directions)
                    for g in map(_as_grasp, grasps)]
    elif surfaces is False:
        surfaces = None
    elif surfaces is not None:
        surfaces = _pair(surfaces, "surfaces")
    if disturbances is True:
        disturbances = [obj.limiting_disturbance(g, **_model_keywords(friction, cone_edges))
                        for g in map(_as_grasp, grasps)]
    elif disturbances is False:
        disturbances = None
    elif disturbances is not None:
        disturbances = _pair(disturbances, "disturbances")
    fig = _figure("pair_surfaces" if surfaces is not None else "pair")
    rows = 2 if surfaces is not None else 1
    for k, grasp in enumerate(grasps):
        ax = fig.add_subplot(rows, 2, k + 1, projection="3d")
        draw_grasp(ax, obj, grasp, friction=friction, cone_edges=cone_edges, title=titles[k])
        if disturbances is not None and disturbances[k] is not None:
            draw_disturbance(ax, disturbances[k], length=0.7 * obj.rho)
        ax.view_init(elev=elevation, azim=azimuth, vertical_axis=vertical_axis)
        if surfaces is not None:
            surface_ax = fig.add_subplot(rows, 2, k + 3, projection="3d")
            draw_surface(surface_ax, surfaces[k], colorbar_figure=fig)
            surface_ax.view_init(elev=elevation, azim=azimuth, vertical_axis=vertical_axis)
    if suptitle:
        fig.suptitle(suptitle, fontsize=12, y=0.995)
    top = (0.86 if suptitle else 0.9) if surfaces is None else (0.92 if suptitle else 0.95)
    fig.subplots_adjust(left=0.02, right=0.95, bottom=0.02, top=top, wspace=0.1, hspace=0.12)
    return _save(fig, png)


def _as_grasp(grasp):
    """A graspq.Grasp of any form _grasp_arrays reads (a Grasp is returned as is)."""
    from . import Grasp

    if isinstance(grasp, Grasp):
        return grasp
    if isinstance(grasp, dict):
        return Grasp.from_dict(grasp)
    positions, normals = _grasp_arrays(grasp)
    return Grasp(positions, normals)


def _model_keywords(friction: Optional[float], cone_edges: Optional[int]) -> Dict[str, Union[float, int]]:
    """friction= and cone_edges= of a computation (a grasp's own values override them)."""
    out: Dict[str, Union[float, int]] = {}
    if friction is not None:
        out["friction"] = friction
    if cone_edges is not None:
        out["cone_edges"] = cone_edges
    return out


# --------------------------------------------------------------------------------------------
# Command line


def _pick_grasps(path: str, ids: Optional[Iterable[str]]):
    """The grasps of a grasp file with these ids (all of them when None). Malformed lines are
    skipped with a warning on stderr, as `graspq eval` skips them, unless a requested id is on one
    (then its line's error is raised)."""
    from . import read_grasp_file

    lines = read_grasp_file(path)
    good = [line.grasp for line in lines if line.grasp is not None]
    bad = [line for line in lines if line.grasp is None]
    wanted = list(ids) if ids else None
    for line in bad:
        if wanted is None or line.id not in wanted:
            print(f"graspq.plots: warning: skipped {line.error}", file=sys.stderr)
    if wanted is None:
        if not good:
            raise ValueError(f"{path}: no valid grasp in the file")
        return good
    by_id = {g.id: g for g in good}
    for i in wanted:
        if i not in by_id:
            broken = [line.error for line in bad if line.id == i]
            if broken:
                raise ValueError(broken[0])
            raise ValueError(f"{path}: no grasp with id {i}")
    return [by_id[i] for i in wanted]


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python3 -m graspq.plots", description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    p = commands.add_parser("fig5", help="time per grasp by method from a graspq bench CSV (Fig. 5)")
    p.add_argument("--csv", required=True, help="graspq bench --csv output")
    p.add_argument("--png", required=True)
    p.add_argument("--title")
    p = commands.add_parser("grasp", help="a grasp on its mesh with contacts and friction cones")
    p.add_argument("--mesh", required=True)
    p.add_argument("--grasps", required=True, help="grasp file (JSON Lines); the first grasp unless --id")
    p.add_argument("--id")
    p.add_argument("--friction", type=float)
    p.add_argument("--cone-edges", type=int)
    p.add_argument("--vertical-axis", choices="xyz", default="z", help="mesh axis drawn upwards")
    p.add_argument("--png", required=True)
    p = commands.add_parser("surface", help="a disturbance-force surface from graspq surface --ply (Figs. 7, 8)")
    p.add_argument("--ply", required=True)
    p.add_argument("--png", required=True)
    p.add_argument("--title")
    p.add_argument("--vertical-axis", choices="xyz", default="z")
    p = commands.add_parser("pair", help="two grasps side by side, optionally above their surfaces")
    p.add_argument("--mesh", required=True)
    p.add_argument("--grasps", required=True)
    p.add_argument("--ids", nargs=2, required=True, metavar=("A", "B"))
    p.add_argument("--ply", nargs=2, metavar=("A.ply", "B.ply"))
    p.add_argument("--friction", type=float)
    p.add_argument("--cone-edges", type=int)
    p.add_argument("--vertical-axis", choices="xyz", default="z")
    p.add_argument("--png", required=True)
    args = parser.parse_args(argv)

    try:
        if args.command == "fig5":
            timing_figure(args.csv, args.png, title=args.title)
        elif args.command == "surface":
            plot_surface(args.ply, args.png, title=args.title or os.path.basename(args.ply),
                         vertical_axis=args.vertical_axis)
        else:
            from . import GraspedObject

            obj = GraspedObject(args.mesh)
            if args.command == "grasp":
                grasp = _pick_grasps(args.grasps, [args.id] if args.id else None)[0]
                plot_grasp(obj, grasp, args.png, title=grasp.id, friction=args.friction, cone_edges=args.cone_edges,
                           vertical_axis=args.vertical_axis)
            else:
                a, b = _pick_grasps(args.grasps, args.ids)
                plot_pair(obj, a, b, args.png, titles=[a.id, b.id], surfaces=args.ply, friction=args.friction,
                          cone_edges=args.cone_edges, vertical_axis=args.vertical_axis)
    except (OSError, ValueError) as error:  # graspq.InputError is a ValueError
        print(f"graspq.plots: error: {error}", file=sys.stderr)
        return 1
    print(f"graspq.plots: wrote {args.png}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
