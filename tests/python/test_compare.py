# compare(): the CLI's matrix and tables; Python controllers take part, one instance per run.
import json
import subprocess

import pytest

import wmr
from hsmc_law import PyHsmc


def test_same_directory_as_the_cli(cli, source, tmp_path):
    configs = [source / "configs/paper/line.yaml", source / "configs/paper/sine.yaml"]
    sets = ["time.duration=3"]
    subprocess.run([cli, "compare", *configs, "--controllers", "hsmc,ahftsmc", "--plants", "analytic,mujoco",
                    "--set", sets[0], "--out", tmp_path / "cli"], check=True, capture_output=True)
    c = wmr.compare(configs, controllers=["hsmc", "ahftsmc"], plants=["analytic", "mujoco"], sets=sets, jobs=2,
                    out=tmp_path / "py")
    assert len(c.runs) == 8 and all(r.complete for r in c.runs)
    assert [(r.scenario.name, r.plant, r.controller) for r in c.runs][:3] == [
        ("paper-line", "analytic", "hsmc"), ("paper-line", "analytic", "ahftsmc"), ("paper-line", "mujoco", "hsmc")]
    for f in ("table.md", "table.csv", "gap.md", "gap.csv", "paper-sine/mujoco/ahftsmc/timeseries.csv",
              "paper-line/analytic/hsmc/scenario.yaml"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    assert c.table() == (tmp_path / "cli/table.md").read_text()


def test_python_controller_in_the_matrix(line, tmp_path):
    c = wmr.compare([line.with_sets({"time.duration": 2})], controllers=["hsmc", PyHsmc()], plants=["analytic"], jobs=2)
    hsmc, mine = c.runs
    assert mine.controller == "pyhsmc" and mine.complete
    assert (mine.columns["x"] == hsmc.columns["x"]).all()
    assert "| paper-line | analytic | pyhsmc |" in c.table()
    c.save(tmp_path / "out")
    assert (tmp_path / "out/paper-line/analytic/pyhsmc/timeseries.csv").exists()


def test_every_config_problem_before_any_run(source, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ntime: {duration: -1}\n")
    with pytest.raises(wmr.ConfigError) as e:
        wmr.compare([source / "configs/paper/line.yaml", bad, source / "configs/paper/line.yaml"],
                    controllers=["hsmc"], out=tmp_path / "out")
    keys = [p.key for p in e.value.problems]
    assert "time.duration" in keys and "name" in keys  # the duplicated scenario name too
    assert not (tmp_path / "out").exists()


def test_failed_and_unstartable_runs_stay_in_the_table(line):
    class Broken(wmr.Controller):
        name = "broken"

        def compute(self, ctx):
            raise ZeroDivisionError("nope")

    c = wmr.compare([line.with_sets({"time.duration": 1})], controllers=["hsmc", Broken], plants=["analytic"])
    assert c.runs[0].complete and not c.runs[1].complete and "ZeroDivisionError" in c.runs[1].failure
    assert "| paper-line | analytic | broken |" in c.table()
    with pytest.raises(ValueError, match="named twice"):
        wmr.compare([line], controllers=["hsmc", "hsmc"])


def test_sweep_writes_the_clis_lines_and_takes_python_laws(cli, source, tmp_path):
    sweep = source / "configs/sweeps/paper-robustness.yaml"
    subprocess.run([cli, "sweep", sweep, "--controllers", "hsmc", "--draws", "2", "--out", tmp_path / "cli", "-q"],
                   capture_output=True)  # exit 1 when a run fails: a result
    assert wmr.sweep(sweep, "hsmc", draws=2, out=tmp_path / "py") == str(tmp_path / "py")  # one name: a list of one
    for f in ("sweep.json", "table.md", "table.csv"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    lines = lambda d: sorted((d / "results.jsonl").read_text().splitlines())  # the CLI's in the order runs end
    assert lines(tmp_path / "py") == lines(tmp_path / "cli")
    wmr.sweep(sweep, ["hsmc", PyHsmc()], plants=["analytic"], draws=2, out=tmp_path / "mixed")
    mine = [json.loads(x) for x in lines(tmp_path / "mixed") if '"pyhsmc"' in x]
    assert [m["draw"] for m in sorted(mine, key=lambda m: m["draw"])] == [0, 1] and all(m["complete"] for m in mine)
    with pytest.raises(wmr.OutputError):  # the output rules: an existing directory needs force
        wmr.sweep(sweep, ["hsmc"], plants=["analytic"], draws=1, out=tmp_path / "py")
    with pytest.raises(ValueError, match="named twice"):
        wmr.sweep(sweep, ["hsmc", "hsmc"], draws=1, out=tmp_path / "twice")
    assert not (tmp_path / "twice").exists()

    class Clash(PyHsmc):  # a log column the plant has: refused as compare refuses it
        def log_columns(self):
            return ["slip_r"]

        def log_values(self):
            return [0.0]
    with pytest.raises(ValueError, match="slip_r"):
        wmr.sweep(sweep, [Clash()], plants="mujoco", draws=1, out=tmp_path / "clash")
    assert not (tmp_path / "clash").exists()
