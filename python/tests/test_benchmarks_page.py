"""scripts/benchmarks.py regenerates the generated sections of docs/benchmarks.md and keeps the
sections measured by hand, which start at its marker line."""
import re
import subprocess
import sys

from conftest import SOURCE_DIR

SCRIPT = SOURCE_DIR / "scripts" / "benchmarks.py"
HAND_SECTION = "## Support on every shape, convex ones included"


def regenerate(tmp_path, page_text):
    results = tmp_path / "results"  # no runs: every generated table says "not measured"
    results.mkdir(parents=True, exist_ok=True)
    page = tmp_path / "docs" / "benchmarks.md"
    page.parent.mkdir(exist_ok=True)
    if page_text is not None:
        page.write_text(page_text)
    subprocess.run([sys.executable, str(SCRIPT), str(results), str(page)], check=True, capture_output=True, text=True)
    return page.read_text()


def marker():
    source = SCRIPT.read_text()
    match = re.search(r'HAND_WRITTEN = \(("[^)]*)\)', source, re.S)
    assert match, "benchmarks.py no longer defines HAND_WRITTEN"
    return "".join(re.findall(r'"([^"]*)"', match.group(1)))


def test_the_hand_written_sections_survive_a_regeneration(tmp_path):
    hand = marker() + "\n\n## A study\n\nMeasured by hand: 1.23x.\n"
    page = regenerate(tmp_path, "# Benchmarks\n\nan old generated table: 9.99x\n\n" + hand)
    assert page.endswith(hand)
    assert "9.99x" not in page  # the generated part is written again
    assert page.startswith("# Benchmarks\n")
    assert "not measured" in page
    assert page.count(marker()) == 1


def test_a_page_without_the_marker_is_generated_whole(tmp_path):
    page = regenerate(tmp_path, "# Benchmarks\n\nan old page without the marker: 9.99x\n")
    assert "9.99x" not in page
    assert marker() not in page
    assert regenerate(tmp_path / "fresh", None).count("## Speed targets") == 1


def test_the_committed_page_keeps_its_studies(tmp_path):
    committed = (SOURCE_DIR / "docs" / "benchmarks.md").read_text()
    assert committed.count(marker()) == 1, "docs/benchmarks.md must hold benchmarks.py's marker line once"
    studies = committed[committed.index(HAND_SECTION):]
    page = regenerate(tmp_path, committed)
    assert page.endswith(studies)
    assert page.index(marker()) < page.index(HAND_SECTION)
