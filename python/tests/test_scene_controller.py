"""`controller.python = "module:Class"`: a scene that names its Python controller, run from
Python, refused by the forcelab binary at its key."""

import subprocess
import sys

import pytest

import forcelab

MODULE = '''
import forcelab


class HoldPd(forcelab.Controller):
    """Joint PD on the reference, parameters declared."""

    def declare(self):
        return {"params": [{"name": "kp_nm_rad", "min": 0.0}, {"name": "kd_nm_s_rad", "default": 1.0}]}

    def init(self, config):
        self.kp = config["params"]["kp_nm_rad"]
        self.kd = config["params"]["kd_nm_s_rad"]
        self.period_s = config["control_period_s"]
        self.last = None

    def step(self, inputs):
        q = inputs.q[0]
        qd = 0.0 if self.last is None else (q - self.last) / self.period_s
        self.last = q
        return [self.kp * (inputs.references["q_beam_joint"] - q) - self.kd * qd]
'''


@pytest.fixture
def python_scene(beam_tap, tmp_path):
    """beam_tap.toml with `controller.python = "tap_ctl:HoldPd"`, its module beside it."""
    (tmp_path / "tap_ctl.py").write_text(MODULE)
    text = forcelab.load_scene(beam_tap).to_toml()
    text = text.replace('plugin = "joint_pd"', 'python = "tap_ctl:HoldPd"')
    assert 'python = "tap_ctl:HoldPd"' in text
    path = tmp_path / "python_tap.toml"
    path.write_text(text)
    return path


def test_a_scene_names_its_python_controller(python_scene, beam_tap, tmp_path):
    result = forcelab.run(python_scene, out=tmp_path / "py", progress=False)
    assert result.ok, result.error
    assert result.manifest["plugin_name"] == "HoldPd"
    # The same law as the bundled joint_pd plugin (no gravity term on the beam): same press.
    plugin = forcelab.run(beam_tap, out=tmp_path / "plugin", progress=False)
    assert result.summary["peak_contact_force_n"] == pytest.approx(
        plugin.summary["peak_contact_force_n"], rel=0.05
    )


def test_a_simulation_opens_a_scene_with_a_python_controller(python_scene, tmp_path):
    with forcelab.Simulation(python_scene, out=tmp_path / "sim") as sim:
        sim.run_until(0.05)
        assert sim.ticks > 0


def test_python_m_forcelab_runs_it(python_scene, tmp_path):
    done = subprocess.run([sys.executable, "-m", "forcelab", "run", str(python_scene), "--out",
                           str(tmp_path / "m"), "--quiet"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert forcelab.Result(tmp_path / "m").ok


def test_the_binary_refuses_it_at_its_key(python_scene, tmp_path, cli):
    done = subprocess.run([str(cli), "run", str(python_scene), "--out", str(tmp_path / "cli")],
                          capture_output=True, text=True)
    assert done.returncode == 2
    assert "python_tap.toml:" in done.stderr
    assert "controller.python" in done.stderr
    assert "python -m forcelab run" in done.stderr


@pytest.mark.parametrize(
    "value, message",
    [
        ('"tap_ctl"', "must be `module:Class`"),
        ('"no_such_module:X"', "cannot import module `no_such_module`"),
        ('"tap_ctl:Missing"', "cannot make a `Missing`"),
    ],
)
def test_a_bad_python_controller_is_a_located_scene_error(python_scene, tmp_path, value, message):
    text = python_scene.read_text().replace('"tap_ctl:HoldPd"', value)
    bad = python_scene.with_name("bad.toml")
    bad.write_text(text)
    with pytest.raises(forcelab.SceneError, match=message) as e:
        forcelab.run(bad, out=tmp_path / "bad", progress=False)
    assert e.value.key == "controller.python"
    assert e.value.line > 0


def test_plugin_and_python_together_are_refused(python_scene):
    text = python_scene.read_text().replace(
        'python = "tap_ctl:HoldPd"', 'python = "tap_ctl:HoldPd"\nplugin = "joint_pd"'
    )
    both = python_scene.with_name("both.toml")
    both.write_text(text)
    with pytest.raises(forcelab.SceneError, match="both name the controller"):
        forcelab.load_scene(both)
