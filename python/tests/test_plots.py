"""Plots are produced, non-empty, of the expected pixel size, from the documented inputs."""
import csv
import subprocess
import sys

import numpy as np
import pytest
from matplotlib import image

import graspq
from graspq import plots

BENCH_HEADER = ["grasp", "method", "time_us", "facets_built", "force_closure", "q1", "qows", "qellipsoid", "status"]


def check_png(path, kind):
    """A PNG of the size plots.SIZES says, with more than a blank background in it."""
    assert path.exists() and path.stat().st_size > 0
    pixels = image.imread(path)
    width, height = plots.pixel_size(kind)
    assert pixels.shape[:2] == (height, width)
    rgb = pixels[..., :3].reshape(-1, 3)
    assert (rgb < 0.9).any(axis=1).mean() > 0.005, "the image is (almost) blank"
    assert len(np.unique(rgb.round(2), axis=0)) > 20, "the image has hardly any colours"
    return pixels


@pytest.fixture(scope="module")
def bench_csv(tmp_path_factory, ellipsoid):
    """A CSV in `graspq bench --csv`'s format, timed by the bindings on the example grasps."""
    path = tmp_path_factory.mktemp("bench") / "bench.csv"
    grasps = [g for g in graspq.read_grasps(plots_example_grasps()) if len(g) > 2]
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(BENCH_HEADER)
        for i, g in enumerate(grasps):
            for method in ("brute", "ellipsoid-qhull", "ellipsoid-partial", "paper", "support"):
                q = ellipsoid.evaluate(g, method=method)
                d = q.to_dict()
                writer.writerow([i, method, q.time_us, q.facets_built, int(q.force_closure), d.get("q1", ""),
                                 d.get("qows", ""), d.get("qellipsoid", ""), q.status])
    return path


def plots_example_grasps():
    from conftest import ELLIPSOID_GRASPS
    return ELLIPSOID_GRASPS


def test_read_bench_csv(bench_csv):
    series = plots.read_bench_csv(bench_csv)
    assert list(series) == ["brute", "ellipsoid-qhull", "ellipsoid-partial", "paper", "support"]
    assert [i for i, _ in series["support"]] == list(range(len(series["brute"])))
    assert all(t > 0 for points in series.values() for _, t in points)


def test_fig5_from_bench_csv(bench_csv, tmp_path):
    png = tmp_path / "fig5.png"
    fig = plots.fig5(bench_csv, png, title="ellipsoid")
    check_png(png, "fig5")
    ax = fig.axes[0]
    assert ax.get_yscale() == "log"
    assert [line.get_label().split(" ")[0] for line in ax.get_lines()] == list(plots.read_bench_csv(bench_csv))


def test_fig5_command_line(bench_csv, tmp_path):
    """The interface the C++ CLI calls: python3 -m graspq.plots fig5 --csv <csv> --png <png>."""
    png = tmp_path / "cli.png"
    result = subprocess.run([sys.executable, "-m", "graspq.plots", "fig5", "--csv", str(bench_csv), "--png", str(png)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    check_png(png, "fig5")


def test_fig5_rejects_other_csv(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n")
    result = subprocess.run([sys.executable, "-m", "graspq.plots", "fig5", "--csv", str(bad), "--png",
                             str(tmp_path / "x.png")], capture_output=True, text=True, timeout=120)
    assert result.returncode == 1 and "not a graspq bench CSV" in result.stderr
    assert not (tmp_path / "x.png").exists()


def test_grasp_on_its_mesh(ellipsoid, ellipsoid_grasps, tmp_path):
    png = tmp_path / "grasp.png"
    fig = plots.plot_grasp(ellipsoid, ellipsoid_grasps[3], png, title="four-finger")
    check_png(png, "grasp")
    ax = fig.axes[0]
    # the mesh and the cones (one triangle per cone edge) as collections, 4 x 8 edge lines
    assert len(ax.collections) >= 3 and len(ax.get_lines()) == 4 * 8


def write_star_ply(path, intensity):
    """A star-shaped surface I(u) u over an octahedron's directions, in graspq surface --ply's format."""
    directions = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    faces = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    points = directions * np.asarray(intensity)[:, None]
    with open(path, "w") as handle:
        handle.write("ply\nformat ascii 1.0\ncomment disturbance surface\nelement vertex 6\n"
                     "property double x\nproperty double y\nproperty double z\n"
                     "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                     "element face 8\nproperty list uchar int vertex_indices\nend_header\n")
        for p, i in zip(points, intensity):
            level = int(255 * (i - min(intensity)) / (max(intensity) - min(intensity)))
            handle.write(f"{p[0]!r} {p[1]!r} {p[2]!r} {level} {64} {255 - level}\n")
        for f in faces:
            handle.write("3 %d %d %d\n" % f)
    return points, faces


def test_read_ply(tmp_path):
    points, faces = write_star_ply(tmp_path / "s.ply", [0.2, 0.3, 0.25, 0.25, 0.1, 0.4])
    surface = plots.read_ply(tmp_path / "s.ply")
    np.testing.assert_array_equal(surface.vertices, points)
    np.testing.assert_array_equal(surface.faces, faces)
    assert surface.colors.shape == (6, 3) and surface.colors.max() <= 1.0


def test_surface_from_ply(tmp_path):
    write_star_ply(tmp_path / "s.ply", [0.2, 0.3, 0.25, 0.25, 0.1, 0.4])
    png = tmp_path / "surface.png"
    result = subprocess.run([sys.executable, "-m", "graspq.plots", "surface", "--ply", str(tmp_path / "s.ply"),
                             "--png", str(png)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    check_png(png, "surface")


def test_surface_from_arrays(tmp_path):
    points, faces = write_star_ply(tmp_path / "s.ply", [0.2, 0.3, 0.25, 0.25, 0.1, 0.4])
    png = tmp_path / "arrays.png"
    plots.plot_surface((points, faces, np.linalg.norm(points, axis=1)), png)
    check_png(png, "surface")


def test_two_grasps_side_by_side(ellipsoid, ellipsoid_grasps, tmp_path):
    png = tmp_path / "pair.png"
    limit = ellipsoid.limiting_disturbance(ellipsoid_grasps[1])
    fig = plots.plot_pair(ellipsoid, ellipsoid_grasps[1], ellipsoid_grasps[5], png, titles=["tripod", "power"],
                          disturbances=[limit, None])
    check_png(png, "pair")
    assert [ax.get_title() for ax in fig.axes] == ["tripod", "power"]
    assert limit["intensity"] == pytest.approx(ellipsoid.evaluate(ellipsoid_grasps[1]).qows, rel=1e-9)
    write_star_ply(tmp_path / "a.ply", [0.2, 0.3, 0.25, 0.25, 0.1, 0.4])
    write_star_ply(tmp_path / "b.ply", [0.3, 0.3, 0.2, 0.2, 0.3, 0.3])
    png = tmp_path / "pair_surfaces.png"
    from conftest import ELLIPSOID, ELLIPSOID_GRASPS
    result = subprocess.run([sys.executable, "-m", "graspq.plots", "pair", "--mesh", str(ELLIPSOID), "--grasps",
                             str(ELLIPSOID_GRASPS), "--ids", "tripod", "power", "--ply", str(tmp_path / "a.ply"),
                             str(tmp_path / "b.ply"), "--png", str(png)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    check_png(png, "pair_surfaces")


def test_pair_with_computed_surfaces_and_disturbances(ellipsoid, ellipsoid_grasps, tmp_path):
    """surfaces=True and disturbances=True compute them (a TypeError once)."""
    png = tmp_path / "pair_true.png"
    fig = plots.plot_pair(ellipsoid, ellipsoid_grasps[1], ellipsoid_grasps[5], png, titles=["tripod", "power"],
                          surfaces=True, disturbances=True, directions=162)
    check_png(png, "pair_surfaces")
    assert len([ax for ax in fig.axes if ax.name == "3d"]) == 4
    plots.plot_surface(ellipsoid.disturbance_surface(ellipsoid_grasps[1], directions=162))  # masked arrays


@pytest.mark.parametrize("kwargs, match", [
    (dict(surfaces=["only-one.ply"]), r"surfaces must be two values, one per grasp"),
    (dict(titles="ab"), r"titles must be two values"),
    (dict(disturbances=[None]), r"disturbances must be two values"),
    (dict(vertical_axis="w"), r"vertical_axis must be 'x', 'y' or 'z', got 'w'"),
])
def test_pair_arguments_are_checked(ellipsoid, ellipsoid_grasps, kwargs, match):
    with pytest.raises(ValueError, match=match):
        plots.plot_pair(ellipsoid, ellipsoid_grasps[1], ellipsoid_grasps[5], **kwargs)


def test_surface_of_a_grasp_without_force_closure_is_a_clear_error(ellipsoid, ellipsoid_grasps):
    surface = ellipsoid.disturbance_surface(ellipsoid_grasps[0], directions=162)  # a pinch
    with pytest.raises(ValueError, match="not force closure"):
        plots.plot_surface(surface)


def test_grasp_command_skips_unrelated_bad_lines(tmp_path):
    """python3 -m graspq.plots grasp --id X reads the file as eval does: bad lines are skipped."""
    from conftest import ELLIPSOID, ELLIPSOID_GRASPS
    lines = ELLIPSOID_GRASPS.read_text().splitlines()
    grasps = tmp_path / "g.jsonl"
    grasps.write_text("\n".join([lines[0], "{not json", '{"id": "bad", "contacts": []}', *lines[1:]]) + "\n")
    png = tmp_path / "grasp.png"
    run = [sys.executable, "-m", "graspq.plots", "grasp", "--mesh", str(ELLIPSOID), "--grasps", str(grasps)]
    result = subprocess.run(run + ["--id", "tripod", "--png", str(png)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "warning: skipped" in result.stderr and ":2:" in result.stderr
    check_png(png, "grasp")
    result = subprocess.run(run + ["--id", "bad", "--png", str(png)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 1 and "graspq.plots: error:" in result.stderr and ":3:" in result.stderr
    with pytest.raises(ValueError, match="no grasp with id nope"):
        plots._pick_grasps(str(grasps), ["nope"])
    assert [g.id for g in plots._pick_grasps(str(grasps), None)] == [line.split('"')[3] for line in lines]


@pytest.mark.parametrize("grasp, match", [
    (42, "must be a graspq.Grasp, a \\(positions, normals\\) pair or a grasp-file dict, got int"),
    ((np.zeros((3, 3)), np.zeros((2, 3))), r"shape n x 3 \(n >= 1\), got \(3, 3\) and \(2, 3\)"),
    ({"contacts": [{"position": [0, 0, 0]}]}, "a grasp dict must have"),
])
def test_grasp_arguments_are_checked(ellipsoid, grasp, match):
    with pytest.raises(ValueError, match=match):
        plots.plot_grasp(ellipsoid, grasp)
