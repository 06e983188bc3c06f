"""scripts/touching_facets.py, the study behind docs/benchmarks.md "Why symmetric grasps cost
more": it runs on the held-out objects, checks qhull's Q1 against pqh's on every grasp, and its
table still says what the page says of it."""
import subprocess
import sys

from conftest import SOURCE_DIR

SCRIPT = SOURCE_DIR / "scripts" / "touching_facets.py"


def test_the_study_runs_and_symmetric_grasps_build_more_of_the_hull():
    out = subprocess.run([sys.executable, str(SCRIPT)], check=True, capture_output=True, text=True).stdout
    rows = [line.strip("|").split("|") for line in out.splitlines()[2:]]
    table = {cells[0].strip(): [c.strip() for c in cells[1:]] for cells in rows}
    objects = sorted((SOURCE_DIR / "data" / "heldout").glob("*.off"))
    assert len(objects) == 8 and len(table) == 16, out
    for path in objects:
        sampled, symmetric = table[f"{path.stem}, sampled"], table[f"{path.stem}, symmetric"]
        assert int(sampled[0]) > 0 and int(symmetric[0]) > 0
        assert sampled[4] == "1", out  # the ball touches one GWS facet of a sampled grasp
        share = lambda row: float(row[7].split()[0])  # noqa: E731 (built / full hull, median)
        assert share(symmetric) > 2 * share(sampled), out
