#!/usr/bin/python3
"""tools/report_robots.py on a real `wmr compare` of two zoo robots: the ranking is the order of
the runs' position RMSE (or of the primary index once the runs carry one), a run that did not
finish ranks last, and the gap table's numbers are the medians of gap.csv / gap-offset.csv.

    /usr/bin/python3 tests/report_robots_test.py build/wmr
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import report_robots as R  # noqa: E402

ORDER = ["hsmc", "kanayama"]
ROBOTS = ("pioneer3dx", "turtlebot3_burger")


def rows_of(lines, robot, plant):
    for ln in lines:
        if ln.startswith(f"| {robot} | {plant} |"):
            return [c.strip() for c in ln.strip("|").split("|")][2:]
    raise AssertionError(f"no ranking row for {robot} on {plant}")


def position_rmse(d, sc, plant, c):
    with open(os.path.join(d, sc, plant, c, "metrics.json")) as f:
        ax = json.load(f)["axes"]
    return math.hypot(ax["x"]["rmse"], ax["y"]["rmse"])


def ranked_index(d, sc, plant, c):
    """The index the section ranks by: the primary index once the runs carry one."""
    with open(os.path.join(d, sc, plant, c, "metrics.json")) as f:
        m = json.load(f)
    return m["primary"]["value"] if "primary" in m else position_rmse(d, sc, plant, c)


def check_ranking(lines, d):
    for robot in ROBOTS:
        for plant in R.PLANTS:
            score = {c: ranked_index(d, f"{robot}-line", plant, c) for c in ORDER}
            want = sorted(ORDER, key=lambda c: score[c])
            got = [cell.removeprefix("= ").split()[0] for cell in rows_of(lines, robot, plant)]
            assert got == want, (robot, plant, got, want)
            assert rows_of(lines, robot, plant)[0].split()[1] == R.L.fmt(score[want[0]], 3)


def check_gaps(lines, d):
    with open(os.path.join(d, "gap-offset.csv")) as f:
        off = [r for r in csv.DictReader(f) if r["scenario"] == "pioneer3dx-line"]
    assert len(off) == len(ORDER), off
    paper = sorted(math.hypot(float(r["paper_gap_x"]), float(r["paper_gap_y"])) for r in off)
    want = R.L.fmt(0.5 * (paper[0] + paper[1]))
    row = next(ln for ln in lines if ln.startswith("| pioneer3dx | 0.07467 |"))
    assert row.split("|")[3].strip() == want, (row, want)


def set_table_complete(d, run, complete):
    """The run's row of table.csv says complete or not, as its metrics.json now does."""
    path = os.path.join(d, "table.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        if r["dir"] == run:
            r["complete"] = "true" if complete else "false"
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def main():
    wmr = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "wmr")
    tmp = tempfile.mkdtemp(prefix="report-robots-")
    try:
        d = os.path.join(tmp, "cmp")
        cfg = [os.path.join(ROOT, "configs", "examples", "robots", f"{r}-line.yaml") for r in ROBOTS]
        subprocess.run([wmr, "compare", *cfg, "--plants", "analytic,mujoco", "--controllers", ",".join(ORDER),
                        "--set", "time.duration=7", "--out", d], check=True, capture_output=True)
        lines = R.section(d, ORDER)
        assert lines[0] == "## Robots, with default gains", lines[:2]
        check_ranking(lines, d)
        check_gaps(lines, d)
        assert any("explains a median" in ln and ln.startswith("- pioneer3dx") for ln in lines), lines
        # a run that did not finish ranks last, whatever its index
        worst = max(ORDER, key=lambda c: ranked_index(d, "pioneer3dx-line", "mujoco", c))
        best = min(ORDER, key=lambda c: ranked_index(d, "pioneer3dx-line", "mujoco", c))
        mp = os.path.join(d, "pioneer3dx-line", "mujoco", best, "metrics.json")
        m = json.load(open(mp))
        m["complete"] = False
        json.dump(m, open(mp, "w"))
        set_table_complete(d, f"pioneer3dx-line/mujoco/{best}", False)  # the compare's table says so too
        cells = rows_of(R.section(d, ORDER), "pioneer3dx", "mujoco")
        assert cells[0].startswith(worst) and cells[-1] == f"{best} (did not finish)", cells
        # the primary index, once the runs have one, is the ranking's: here the reverse order
        for root, _, files in os.walk(d):
            if "metrics.json" in files:
                p = os.path.join(root, "metrics.json")
                m = json.load(open(p))
                m["complete"] = True
                set_table_complete(d, os.path.relpath(root, d), True)
                m["primary"] = {"name": "test index", "unit": "m", "value": 1.0 / (1e-6 + position_rmse(
                    *[d] + os.path.relpath(root, d).split(os.sep)))}
                json.dump(m, open(p, "w"))
        lines = R.section(d, ORDER)
        assert any(ln.startswith("Ranking by test index [m]") for ln in lines), lines
        got = [c.split()[0] for c in rows_of(lines, "turtlebot3_burger", "analytic")]
        score = {c: position_rmse(d, "turtlebot3_burger-line", "analytic", c) for c in ORDER}
        assert got == sorted(ORDER, key=lambda c: -score[c]), got
        # values within the declared tolerance tie: marked '=', and only those
        for c, v in (("hsmc", 1.0), ("kanayama", 1.01)):
            for root, _, files in os.walk(os.path.join(d)):
                if "metrics.json" in files and root.endswith(os.path.join("analytic", c)) and "turtlebot3_burger" in root:
                    p = os.path.join(root, "metrics.json")
                    m = json.load(open(p))
                    m["primary"]["value"] = v
                    json.dump(m, open(p, "w"))
        cells = rows_of(R.section(d, ORDER), "turtlebot3_burger", "analytic")
        assert cells[0].startswith("hsmc 1 ") and cells[1].startswith("= kanayama 1.01 "), cells
        assert not any(c.startswith("= ") for c in rows_of(R.section(d, ORDER), "pioneer3dx", "mujoco")), "a tie"
        head = R.headline(d, ORDER)
        assert "turtlebot3_burger hsmc = kanayama" in head.split("; on mujoco")[0], head
        # a complete run without the index (shorter than its settling allowance) ranks last too
        mp = os.path.join(d, "pioneer3dx-line", "analytic", best, "metrics.json")
        m = json.load(open(mp))
        m["primary"]["value"] = None
        json.dump(m, open(mp, "w"))
        assert rows_of(R.section(d, ORDER), "pioneer3dx", "analytic")[-1] == f"{best} (no index)"
        assert R.pct(-0.001) == "0 %" and R.share_phrase(0.02, 0.05).startswith("explains almost none")
        print("report_robots: ok")
    finally:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
