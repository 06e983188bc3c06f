"""scripts/benchmarks.py regenerates the generated sections of docs/benchmarks.md and keeps the
sections measured by hand, which start at its marker line."""
import json
import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR

SCRIPT = SOURCE_DIR / "scripts" / "benchmarks.py"
HAND_SECTION = "## Support on every shape, convex ones included"


def write_page(results, page):
    """benchmarks.py on the runs in `results`, writing `page`; returns the page's text."""
    subprocess.run([sys.executable, str(SCRIPT), str(results), str(page)], check=True, capture_output=True, text=True)
    return page.read_text()


def regenerate(tmp_path, page_text):
    results = tmp_path / "results"  # no runs: every generated table says "not measured"
    results.mkdir(parents=True, exist_ok=True)
    page = tmp_path / "docs" / "benchmarks.md"
    page.parent.mkdir(exist_ok=True)
    if page_text is not None:
        page.write_text(page_text)
    return write_page(results, page)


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


def test_the_held_out_tables_come_from_the_runs_json_and_csv(tmp_path):
    results = tmp_path / "results"
    results.mkdir()

    def method(median, p90, **ratios):
        return dict(median_us=median, p90_us=p90, max_rel_diff=2e-15, **ratios)

    for kind, brute_ratio in (("sampled", 210.0), ("symmetric", 31.0)):
        name = f"heldout-{kind}-can"
        (results / f"{name}.json").write_text(json.dumps({"grasps": 3, "methods": {
            "support": method(100.0, 250.0, median_speedup_vs_brute=brute_ratio, median_speedup_vs_paper=12.5,
                              worst_speedup_vs_brute=9.0),
            "pqh": method(40.0, 60.0, median_speedup_vs_qhull_q1=120.0)}}))
        (results / f"{name}.cmd").write_text(f"graspq bench --mesh data/heldout/can.off ({kind})")
        # support / pqh grasp by grasp: 2, 3 and 5 (a grasp that is not force closure is left out)
        rows = ["grasp,method,time_us,facets_built,force_closure,q1,qows,qellipsoid,status"]
        for grasp, (support, pqh, closure) in enumerate([(80, 40, 1), (90, 30, 1), (100, 20, 1), (900, 10, 0)]):
            rows.append(f"{grasp},support,{support},1,{closure},0,0.1,0,ok")
            rows.append(f"{grasp},pqh,{pqh},1,{closure},0.1,0,0,ok")
        (results / f"{name}.csv").write_text("\n".join(rows) + "\n")
    text = write_page(results, tmp_path / "benchmarks.md")
    assert "## Held-out convex objects: sampled and symmetric grasps" in text
    assert "| can | 3 | 100 | 2.5 | 210 | 12.5 | 9 | 40 | 120 | 3.00 | 2.0e-15 |" in text
    assert "| can | 3 | 100 | 2.5 | 31 | 12.5 | 9 | 40 | 120 | 3.00 | 2.0e-15 |" in text
    assert "sampled grasps: `support` Q_OWS >= 150x `brute` on each (the smallest) | 210.0x | yes |" in text
    assert "symmetric grasps: `support` Q_OWS >= 150x `brute` on each (the smallest) | 31.0x | no |" in text


def test_a_set_up_ratio_against_a_stopped_qhull_is_a_lower_bound_and_the_date_and_commit_are_the_runs(tmp_path):
    results = tmp_path / "results"
    results.mkdir()
    support = dict(metric="qows", median_us=100.0, p90_us=150.0, median_facets=300, max_rel_diff=1e-15,
                   median_speedup_vs_brute=250.0, median_speedup_vs_paper=80.0)
    for stem, ratio in (("bunny", 1500.0), ("bunny-70k", 932.3), ("elephant", 640.0)):
        lower_bound = stem != "elephant"  # qhull stopped on the bunnies, finished on the elephant
        setup = dict(speedup=ratio, speedup_is_lower_bound=lower_bound, graspq_seconds=0.05, graspq_mib=12.0,
                     qhull_status="timeout" if lower_bound else "ok", qhull_seconds=60.0, qhull_timeout_s=60,
                     qhull_memory_mib=8192, qhull_peak_mib=900.0, qhull_detail="")
        (results / f"fig5-{stem}.json").write_text(json.dumps(dict(
            mesh=f"data/meshes/{stem}.off", vertices=1000, ows_points=8000, methods={"support": support}, setup=setup)))
        os.utime(results / f"fig5-{stem}.json", (1798700000, 1798700000))  # 2026-12-31 06:53:20 UTC
    (results / "commit").write_text("abc1234\n")
    text = write_page(results, tmp_path / "benchmarks.md")
    assert "| bunny-70k: object set-up >= 1000x CH(OWS) by qhull (qhull did not finish: lower bound) | at least 932.3x | not known |" in text
    assert "| bunny: object set-up >= 1000x CH(OWS) by qhull (qhull did not finish: lower bound) | at least 1,500.0x | yes |" in text
    assert "| elephant: object set-up >= 1000x CH(OWS) by qhull | 640.0x | no |" in text
    assert "- date: 2026-12-31 06:53 UTC (the last run)" in text
    assert "- graspq commit measured: abc1234;" in text
