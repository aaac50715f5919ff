# A robot of the zoo from Python: the model's robot (robot.from_model) in the loaded scenario, and
# compare()'s matrix with the paper's model beside a robot with an offset, as the CLI's.
import subprocess

import wmr


def test_from_model_in_python(source):
    s = wmr.load_scenario(source / "configs/examples/robots/turtlebot3_burger-line.yaml")
    assert s["robot.from_model"] is True
    assert abs(s["robot.mass"] - 1.00173292) < 1e-9 and abs(s["robot.com_offset"] + 0.0304238) < 1e-6
    assert s["plant.names.base"] == "base_link"


def test_offset_compare_same_directory_as_the_cli(cli, source, tmp_path):
    configs = [source / "configs/examples/robots/pioneer3dx-line.yaml"]
    sets = ["time.duration=3"]
    subprocess.run([cli, "compare", *configs, "--controllers", "hsmc", "--plants", "analytic,mujoco",
                    "--set", sets[0], "--out", tmp_path / "cli"], check=True, capture_output=True)
    c = wmr.compare(configs, controllers=["hsmc"], plants=["analytic", "mujoco"], sets=sets, jobs=2, out=tmp_path / "py")
    assert [r.plant for r in c.runs] == ["analytic", "mujoco", "analytic"]
    for f in ("table.md", "table.csv", "gap.md", "gap.csv", "gap-offset.md", "gap-offset.csv",
              "pioneer3dx-line/analytic-d0/hsmc/timeseries.csv", "pioneer3dx-line/analytic-d0/hsmc/scenario.yaml",
              "pioneer3dx-line/analytic/hsmc/timeseries.csv"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    assert c.gap_offset() == (tmp_path / "cli/gap-offset.md").read_text()
