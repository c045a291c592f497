"""forcelab.Simulation: stepping, reading channels, setting references and parameters."""

import pytest

import forcelab


def test_stepping_reads_channels_and_sets_references(beam_tap, tmp_path):
    sim = forcelab.Simulation(beam_tap, out=tmp_path)
    assert sim.time_s == 0.0 and sim.ticks == 0 and sim.tick_count == 2000
    assert sim.channel_names[0] == "time_s"
    assert set(sim.channels) == set(sim.channel_names)
    assert sim.step() is True
    assert sim.ticks == 1
    assert sim.time_s == pytest.approx(0.001)
    assert sim.run_until(0.5) is True
    assert sim.time_s == pytest.approx(0.5)
    assert sim.channels["true_contact_force_n"] == 0.0
    assert sim.channel("q_beam_joint_rad") == pytest.approx(-0.225, abs=0.05)
    sim.run_until(1.5)
    assert sim.channel("true_contact_force_n") > 0.0
    sim.set_reference("q_beam_joint", -0.5)
    assert sim.run_until(10.0) is False
    assert sim.is_finished
    assert sim.step() is False
    assert sim.channel("true_contact_force_n") == 0.0
    with pytest.raises(KeyError):
        sim.channel("no_such_column")
    result = sim.finish()
    assert isinstance(result, forcelab.Result)
    assert result.status == "ok"
    assert result.out_dir == tmp_path
    assert len(result.log["time_s"]) == 2000
    with pytest.raises(forcelab.RunError):
        sim.finish()


def test_a_stepped_run_writes_the_log_of_a_whole_run(beam_tap, tmp_path):
    whole = forcelab.run(beam_tap, out=tmp_path / "whole")
    sim = forcelab.Simulation(forcelab.load_scene(beam_tap), out=tmp_path / "stepped")
    while sim.step():
        pass
    stepped = sim.finish()
    assert (whole.out_dir / "log.csv").read_bytes() == (stepped.out_dir / "log.csv").read_bytes()


def test_an_unknown_reference_is_a_run_error(beam_tap, tmp_path):
    with forcelab.Simulation(beam_tap, out=tmp_path) as sim:
        with pytest.raises(forcelab.RunError, match="no reference channel `nope`"):
            sim.set_reference("nope", 1.0)
        sim.run_until(0.01)
    # Leaving the block finished the run.
    assert forcelab.Result(tmp_path).status == "ok"
    assert sim.is_finished


def test_a_parameter_the_plugin_does_not_change_is_refused(beam_tap, tmp_path):
    sim = forcelab.Simulation(beam_tap, out=tmp_path)
    sim.step()
    with pytest.raises(forcelab.PluginError, match="kp_nm_rad"):
        sim.set_param("kp_nm_rad", 3.0)
    assert sim.step() is True  # the run goes on
    sim.finish()


def test_set_param_on_a_finished_run_is_a_run_error(beam_tap, tmp_path):
    scene = forcelab.load_scene(beam_tap)
    scene["duration_s"] = 0.01
    sim = forcelab.Simulation(scene, out=tmp_path)
    sim.run_until(1.0)
    with pytest.raises(forcelab.RunError, match="at its end"):
        sim.set_param("kp_nm_rad", 3.0)
    sim.finish()
