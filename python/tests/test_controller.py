"""Python controllers: a forcelab.Controller given to run and Simulation."""

import pytest

import forcelab


class BeamPd(forcelab.Controller):
    """Joint PD on the reference `q_beam_joint`, the velocity by differencing."""

    version = "1.0"

    def declare(self):
        return {"channels": [("error", "rad"), {"name": "u", "unit": "N*m"}]}

    def init(self, config):
        self.config = config
        self.kp = 20.0
        self.kd = 1.0
        self.period_s = config["control_period_s"]
        self.last_q = None

    def step(self, inputs):
        q = inputs.q[0]
        ref = inputs.references["q_beam_joint"]
        qd = 0.0 if self.last_q is None else (q - self.last_q) / self.period_s
        self.last_q = q
        u = self.kp * (ref - q) - self.kd * qd
        return [u], {"error": ref - q, "u": u}

    def set_param(self, name, value):
        if name != "kp":
            raise KeyError(name)
        self.kp = value


def test_a_python_controller_drives_a_run(beam_tap, tmp_path):
    ctl = BeamPd()
    result = forcelab.run(beam_tap, out=tmp_path, controller=ctl)
    assert result.status == "ok", result.error
    assert ctl.config["joints"] == ["beam_joint"]
    assert ctl.config["references"] == ["q_beam_joint"]
    assert ctl.config["params"] == {"kp_nm_rad": 20.0, "kd_nm_s_rad": 1.0}
    assert result.manifest["plugin_name"] == "BeamPd"
    assert result.manifest["plugin_version"] == "1.0"
    assert result.summary["peak_contact_force_n"] > 0.0
    log = result.log
    u_columns = [c for c in log if "u" in c and c.startswith("ctl_")]
    assert u_columns, list(log)
    assert log["tau_cmd_beam_joint_nm"][5] == pytest.approx(log[u_columns[-1]][5])


def test_a_python_controller_in_a_simulation_takes_parameters(beam_tap, tmp_path):
    ctl = BeamPd()
    sim = forcelab.Simulation(beam_tap, out=tmp_path, controller=ctl)
    sim.run_until(0.1)
    sim.set_param("kp", 5.0)
    assert ctl.kp == 5.0
    with pytest.raises(forcelab.PluginError):
        sim.set_param("nope", 1.0)
    sim.run_until(0.2)
    result = sim.finish()
    assert result.status == "ok"
    assert result.summary["param_changes"][0]["name"] == "kp"


class Failing(forcelab.Controller):
    """Raises at tick 10."""

    def step(self, inputs):
        if inputs.tick == 10:
            raise ValueError("boom at ten")
        return [0.0]


def test_an_exception_in_step_ends_the_run_with_its_traceback(beam_tap, tmp_path):
    result = forcelab.run(beam_tap, out=tmp_path, controller=Failing())
    assert result.status == "error"
    assert "Traceback" in result.error
    assert "ValueError: boom at ten" in result.error
    assert "test_controller.py" in result.error
    assert result.summary["control_ticks"] == 10
    # Every row written is whole: ten ticks, one row each.
    lines = (tmp_path / "log.csv").read_text().splitlines()
    assert len(lines) == 11
    assert len(result.log["time_s"]) == 10


def test_an_exception_in_a_simulation_step_is_raised_with_its_cause(beam_tap, tmp_path):
    sim = forcelab.Simulation(beam_tap, out=tmp_path, controller=Failing())
    with pytest.raises(forcelab.PluginError) as info:
        sim.run_until(1.0)
    assert isinstance(info.value.__cause__, ValueError)
    assert sim.is_finished
    assert sim.finish().status == "error"


def test_wrong_commands_are_an_error(beam_tap, tmp_path):
    class TwoCommands(forcelab.Controller):
        def step(self, inputs):
            return [0.0, 0.0]

    result = forcelab.run(beam_tap, out=tmp_path, controller=TwoCommands())
    assert result.status == "error"
    assert "2 commands for 1 joints" in result.error


def test_a_bad_declaration_raises_before_the_run(beam_tap, tmp_path):
    class BadChannel(forcelab.Controller):
        def declare(self):
            return {"channels": [("not a name", "N")]}

        def step(self, inputs):
            return [0.0]

    with pytest.raises(ValueError, match="channel name"):
        forcelab.run(beam_tap, out=tmp_path, controller=BadChannel())


def test_the_base_class_step_is_not_implemented(beam_tap, tmp_path):
    result = forcelab.run(beam_tap, out=tmp_path, controller=forcelab.Controller())
    assert result.status == "error"
    assert "NotImplementedError" in result.error
