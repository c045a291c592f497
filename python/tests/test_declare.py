"""A Python controller's declared parameters (checked as a plugin's are) and its model
services (`inputs.model`, the nominal model)."""

import numpy as np
import pytest

import forcelab


class DeclaredPd(forcelab.Controller):
    """Joint PD with declared parameters, holding the beam at its reference."""

    def declare(self):
        return {
            "channels": [("error", "rad", "none")],
            "params": [
                {"name": "kp_nm_rad", "unit": "N*m/rad", "min": 0.0, "max": 1000.0},
                {"name": "kd_nm_s_rad", "unit": "N*m*s/rad", "min": 0.0, "default": 0.5},
                {"name": "bias_nm", "unit": "N*m", "default": 0.25},
                {"name": "label", "kind": "string", "default": "pd"},
            ],
        }

    def init(self, config):
        self.params = dict(config["params"])
        self.model = config["model"]
        self.last_q = None
        self.period_s = config["control_period_s"]

    def step(self, inputs):
        q = inputs.q[0]
        ref = inputs.references["q_beam_joint"]
        qd = 0.0 if self.last_q is None else (q - self.last_q) / self.period_s
        self.last_q = q
        p = self.params
        u = p["kp_nm_rad"] * (ref - q) - p["kd_nm_s_rad"] * qd
        return [u], [ref - q]

    def set_param(self, name, value):
        self.params[name] = value


def test_declared_defaults_complete_the_scenes_params(beam_tap, tmp_path):
    ctl = DeclaredPd()
    result = forcelab.run(beam_tap, out=tmp_path, controller=ctl)
    assert result.ok, result.error
    # The scene gives kp and kd; the rest are the declared defaults.
    assert ctl.params == {
        "kp_nm_rad": 20.0,
        "kd_nm_s_rad": 1.0,
        "bias_nm": 0.25,
        "label": "pd",
    }


def test_an_undeclared_or_out_of_range_parameter_is_a_located_scene_error(beam_tap, tmp_path):
    scene = forcelab.load_scene(beam_tap)
    scene["controller.params.kp_nm_radd"] = 3.0
    with pytest.raises(forcelab.SceneError) as e:
        forcelab.run(scene, out=tmp_path, controller=DeclaredPd())
    assert e.value.key == "controller.params.kp_nm_radd"
    assert "did you mean `kp_nm_rad`" in str(e.value)
    scene = forcelab.load_scene(beam_tap)
    scene["controller.params.kp_nm_rad"] = 5000.0
    with pytest.raises(forcelab.SceneError) as e:
        forcelab.run(scene, out=tmp_path, controller=DeclaredPd())
    assert e.value.key == "controller.params.kp_nm_rad"
    assert "1000" in str(e.value)


def test_set_param_is_checked_against_the_declaration(beam_tap, tmp_path):
    ctl = DeclaredPd()
    with forcelab.Simulation(beam_tap, out=tmp_path, controller=ctl) as sim:
        sim.run_until(0.05)
        sim.set_param("kp_nm_rad", 30.0)
        assert ctl.params["kp_nm_rad"] == 30.0
        with pytest.raises(forcelab.PluginError, match="1000"):
            sim.set_param("kp_nm_rad", -1.0)
        with pytest.raises(forcelab.PluginError, match="kind|number"):
            sim.set_param("label", 3.0)
        assert ctl.params["kp_nm_rad"] == 30.0


@pytest.mark.parametrize(
    "declared, message",
    [
        ({"params": [{"name": "k", "kind": "matrix"}]}, "unknown parameter kind"),
        ({"params": [{"name": "k", "minimum": 0}]}, "unknown key `minimum`"),
        ({"params": [{"name": "k"}, {"name": "k"}]}, "declared twice"),
        ({"params": [{"name": "k k"}]}, "made of"),
        ({"params": [{"name": "k", "default": "x"}]}, "default is not a number"),
        ({"channel": []}, "unknown key `channel`"),
    ],
)
def test_a_malformed_declaration_is_refused(beam_tap, tmp_path, declared, message):
    class Bad(forcelab.Controller):
        def declare(self):
            return declared

        def step(self, inputs):
            return [0.0]

    with pytest.raises((ValueError, TypeError), match=message):
        forcelab.run(beam_tap, out=tmp_path, controller=Bad())


class ModelProbe(forcelab.Controller):
    """Records the model services at the first tick and holds zero torque."""

    def init(self, config):
        self.model = config["model"]
        self.seen = None

    def step(self, inputs):
        if self.seen is None:
            m = inputs.model
            q = inputs.q
            self.seen = {
                "q": list(q),
                "gravity": m.gravity(q),
                "mass": m.mass_matrix(q),
                "jacobian": m.jacobian(q),
                "pose": m.link_pose(q),
                "rnea": m.inverse_dynamics(q, [0.0] * len(q), [1.0] * len(q)),
                "coriolis": m.coriolis(q, [0.5] * len(q)),
            }
        return [0.0] * len(inputs.q)


def test_the_model_services_are_consistent(repo, tmp_path):
    arm = repo / "scenes" / "demo" / "arm_press.toml"
    scene = forcelab.load_scene(arm)
    scene["duration_s"] = 0.01
    ctl = ModelProbe()
    result = forcelab.run(scene, out=tmp_path, controller=ctl)
    assert result.ok, result.error
    s = ctl.seen
    n = ctl.model.dof
    assert n == 6 and len(s["q"]) == 6
    mass = s["mass"]
    assert mass.shape == (6, 6)
    np.testing.assert_allclose(mass, mass.T, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(mass) > 0.0)
    # RNEA with zero velocity and unit acceleration is D·1 + g.
    np.testing.assert_allclose(s["rnea"], mass @ np.ones(6) + s["gravity"], rtol=1e-9, atol=1e-9)
    assert s["jacobian"].shape == (6, 6)
    assert s["pose"].shape == (4, 4)
    np.testing.assert_allclose(s["pose"][3], [0.0, 0.0, 0.0, 1.0])
    # The pose of the default link (robot.tool_link) equals that link's by name.
    np.testing.assert_allclose(ctl.model.link_pose(s["q"], "tcp"), s["pose"])
    # The Jacobian's linear rows by finite differences of the tool position.
    h = 1e-6
    for k in range(6):
        dq = list(s["q"])
        dq[k] += h
        dp = (ctl.model.link_pose(dq)[:3, 3] - s["pose"][:3, 3]) / h
        np.testing.assert_allclose(s["jacobian"][:3, k], dp, atol=1e-5)
    # h(q, qd) is quadratic in qd.
    np.testing.assert_allclose(
        ctl.model.coriolis(s["q"], [1.0] * 6), 4.0 * s["coriolis"], rtol=1e-9, atol=1e-12
    )


def test_the_model_refuses_bad_vectors_and_links(repo, tmp_path):
    arm = repo / "scenes" / "demo" / "arm_press.toml"
    scene = forcelab.load_scene(arm)
    scene["duration_s"] = 0.01
    ctl = ModelProbe()
    forcelab.run(scene, out=tmp_path, controller=ctl)
    m = ctl.model
    with pytest.raises(ValueError, match="6 joints"):
        m.gravity([0.0, 0.0])
    with pytest.raises(ValueError, match="not finite"):
        m.gravity([float("nan")] * 6)
    with pytest.raises(KeyError, match="no link"):
        m.jacobian([0.0] * 6, "nope")
    with pytest.raises(ValueError, match="links"):
        m.jacobian([0.0] * 6, 1000)
    assert "tcp" in m.link_names
