"""forcelab.__version__, load_scene, Scene's dotted keys and to_toml, SceneError."""

import re

import pytest

import forcelab


def test_version_is_the_crates(repo):
    text = (repo / "Cargo.toml").read_text()
    version = re.search(r'\[workspace\.package\][^\[]*?version\s*=\s*"([^"]+)"', text, re.S)
    assert version is not None
    assert forcelab.__version__ == version.group(1)


def test_load_scene_reads_the_file(arm_press):
    scene = forcelab.load_scene(arm_press)
    assert isinstance(scene, forcelab.Scene)
    assert scene.name == "arm_press"
    assert scene.duration_s == 2.5
    assert scene.path == arm_press
    assert scene["controller.plugin"] == "joint_pd"
    assert scene["controller.params.kp_nm_rad"] == [2000.0, 4000.0, 2000.0, 50.0, 50.0, 10.0]
    assert "timing.control_rate_hz" in scene
    assert "timing.no_such_key" not in scene
    with pytest.raises(KeyError):
        scene["no.such.key"]
    # Nothing set: the file's text, its relative paths made absolute (it runs from anywhere).
    text = scene.to_toml()
    assert str(arm_press.parents[2] / "robots" / "dd_arm_ii" / "dd_arm_ii.urdf") in text
    assert 'name = "arm_press"' in text and "kp_nm_rad" in text


def test_setting_a_dotted_key_is_validated_and_kept(arm_press):
    scene = forcelab.load_scene(arm_press)
    scene["controller.params.kp_nm_rad"] = 3.0
    scene["duration_s"] = 0.5
    assert scene["controller.params.kp_nm_rad"] == 3.0
    assert scene.duration_s == 0.5
    assert scene.overrides == {"controller.params.kp_nm_rad": 3.0, "duration_s": 0.5}
    text = scene.to_toml()
    assert "kp_nm_rad = 3.0" in text
    # Relative paths are made absolute, so the text runs from anywhere.
    assert str(arm_press.parents[2] / "robots" / "dd_arm_ii" / "dd_arm_ii.urdf") in text
    copy = scene.copy()
    copy["duration_s"] = 1.0
    assert scene.duration_s == 0.5


def test_an_invalid_value_raises_a_located_scene_error_and_changes_nothing(arm_press):
    scene = forcelab.load_scene(arm_press)
    with pytest.raises(forcelab.SceneError) as info:
        scene["timing.control_rate_hz"] = -300.0
    e = info.value
    assert isinstance(e, forcelab.Error)
    assert e.key == "timing.control_rate_hz"
    assert e.file == str(arm_press)
    assert e.line > 0 and e.column > 0
    assert str(e).startswith(f"{arm_press}:{e.line}:{e.column}: `timing.control_rate_hz`")
    assert scene["timing.control_rate_hz"] == 300.0
    assert scene.overrides == {}


def test_an_unknown_key_is_refused(arm_press):
    scene = forcelab.load_scene(arm_press)
    with pytest.raises(forcelab.SceneError) as info:
        scene["timing.control_rate"] = 100.0
    assert "control_rate" in str(info.value)


def test_a_value_of_no_toml_type_is_a_type_error(arm_press):
    scene = forcelab.load_scene(arm_press)
    with pytest.raises(TypeError):
        scene["duration_s"] = object()


def test_a_malformed_file_is_a_scene_error_at_its_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\nduration_s = = 1\n')
    with pytest.raises(forcelab.SceneError) as info:
        forcelab.load_scene(bad)
    assert info.value.line == 2
    assert str(info.value).startswith(f"{bad}:2:")


def test_a_missing_file_is_a_scene_error(tmp_path):
    with pytest.raises(forcelab.SceneError, match="cannot read the scene file"):
        forcelab.load_scene(tmp_path / "none.toml")
