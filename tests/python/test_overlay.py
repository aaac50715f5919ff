# load_scenario(..., overlays=[...]): the CLI's --overlay, kept by with_sets, errors naming the overlay.
import subprocess

import pytest

import wmr


def test_overlay_merges_before_sets_and_equals_the_cli(tmp_path, source, cli):
    ov = tmp_path / "ov.yaml"
    ov.write_text("time: {duration: 6.0}\ncontrollers:\n  hsmc: {c1: 4.5}\n")
    path = source / "configs/paper/line.yaml"
    s = wmr.load_scenario(path, overlays=[ov])
    assert s["time.duration"] == 6.0 and s["controllers.hsmc.c1"] == 4.5
    assert s["controllers.hsmc.c4"] == wmr.load_scenario(path)["controllers.hsmc.c4"]  # merged key by key
    out = subprocess.run([cli, "validate", path, "--overlay", ov, "--print"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout == s.to_yaml()
    assert wmr.load_scenario(path, sets={"time.duration": 4}, overlays=[ov])["time.duration"] == 4.0
    again = s.with_sets({"time.duration": 3})  # the copy keeps the overlay
    assert again["time.duration"] == 3.0 and again["controllers.hsmc.c1"] == 4.5


def test_bad_overlay_names_its_file_line_and_key(tmp_path, source):
    ov = tmp_path / "bad.yaml"
    ov.write_text("controllers:\n  hsmc:\n    c1: -3\n")
    with pytest.raises(wmr.ConfigError) as e:
        wmr.load_scenario(source / "configs/paper/line.yaml", overlays=[ov])
    assert f"{ov}:3: controllers.hsmc.c1: must be > 0" in str(e.value)
