"""forcelab.run: the outputs, the log as arrays, byte-identical to the CLI, the errors."""

import subprocess
import sys
import threading
import time

import numpy as np

import pytest

import forcelab


def test_run_arm_press_matches_the_cli_byte_for_byte(arm_press, cli, tmp_path):
    result = forcelab.run(arm_press, out=tmp_path / "py")
    assert isinstance(result, forcelab.Result)
    assert result.status == "ok" and result.ok and result.error is None
    assert result.out_dir == tmp_path / "py"
    subprocess.run([str(cli), "run", str(arm_press), "--out", str(tmp_path / "cli")],
                   check=True, capture_output=True)
    ours = (tmp_path / "py" / "log.csv").read_bytes()
    theirs = (tmp_path / "cli" / "log.csv").read_bytes()
    assert ours == theirs
    assert (tmp_path / "py" / "plot.png").is_file()


def test_result_has_the_summary_manifest_and_log(arm_press, tmp_path):
    result = forcelab.run(forcelab.load_scene(arm_press), out=tmp_path)
    assert result.summary["status"] == "ok"
    assert result.summary["control_ticks"] == 750
    assert result.summary["peak_contact_force_n"] > 0.0
    assert result.manifest["forcelab_version"] == forcelab.__version__
    assert result.manifest["plugin_name"] == "joint_pd"
    log = result.log
    assert list(log)[0] == "time_s"
    assert all(isinstance(v, np.ndarray) and v.dtype == np.float64 for v in log.values())
    assert all(len(v) == 750 for v in log.values())
    assert log["time_s"][1] == pytest.approx(1 / 300)
    assert log["true_contact_force_n"].max() > 0.0
    header = (tmp_path / "log.csv").read_text().splitlines()[0].split(",")
    assert list(log) == header
    # The arrays hold the values written (shortest round-trip text).
    row = (tmp_path / "log.csv").read_text().splitlines()[100].split(",")
    assert [float(x) for x in row] == pytest.approx(
        [log[c][99] for c in header], nan_ok=True, rel=0, abs=0)
    assert "Result(status='ok'" in repr(result)


def test_to_pandas_and_to_polars(arm_press, tmp_path):
    scene = forcelab.load_scene(arm_press)
    scene["duration_s"] = 0.1
    result = forcelab.run(scene, out=tmp_path)
    pd = pytest.importorskip("pandas")
    frame = result.to_pandas()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == list(result.log)
    assert len(frame) == 30


def test_to_polars(arm_press, tmp_path):
    scene = forcelab.load_scene(arm_press)
    scene["duration_s"] = 0.1
    result = forcelab.run(scene, out=tmp_path)
    pl = pytest.importorskip("polars")
    frame = result.to_polars()
    assert isinstance(frame, pl.DataFrame)
    assert frame.columns == list(result.log)


def test_a_set_value_reaches_the_run(arm_press, tmp_path):
    scene = forcelab.load_scene(arm_press)
    scene["duration_s"] = 0.2
    scene["controller.params.kp_nm_rad"] = 3.0
    result = forcelab.run(scene, out=tmp_path)
    assert result.status == "ok"
    assert result.summary["control_ticks"] == 60
    assert result.manifest["plugin"]["params_used"]["kp_nm_rad"] == 3.0


def test_progress_callback_is_called(beam_tap, tmp_path):
    seen = []
    forcelab.run(beam_tap, out=tmp_path, progress=lambda t, d: seen.append((t, d)))
    assert seen and seen[-1] == (pytest.approx(2.0), 2.0)


def test_progress_bar_shows_on_a_terminal_only(beam_tap, tmp_path, capsys, monkeypatch):
    forcelab.run(beam_tap, out=tmp_path / "a")
    try:
        import tqdm  # noqa: F401
    except ImportError:
        assert capsys.readouterr().err == ""
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    forcelab.run(beam_tap, out=tmp_path / "b")
    err = capsys.readouterr().err
    try:
        import tqdm  # noqa: F401
    except ImportError:
        assert "forcelab: 2.000 / 2.000 s" in err
    else:
        assert "100%" in err


INTERRUPTED = """
import sys, forcelab
scene = forcelab.load_scene(sys.argv[1])
scene["duration_s"] = 600.0
print("running", flush=True)
try:
    forcelab.run(scene, out=sys.argv[2])
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""


def test_ctrl_c_interrupts_a_run_with_its_outputs_written(arm_press, tmp_path):
    import signal
    import sys

    proc = subprocess.Popen([sys.executable, "-c", INTERRUPTED, str(arm_press), str(tmp_path)],
                            stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "running"
    time.sleep(1.5)
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 0
    assert out.strip() == "interrupted"
    result = forcelab.Result(tmp_path)
    assert result.status == "interrupted"
    assert "KeyboardInterrupt" in result.error
    assert 0 < len(result.log["time_s"]) < 600 * 300


def test_the_gil_is_released_during_a_run(arm_press, tmp_path):
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    started = time.perf_counter()
    forcelab.run(arm_press, out=tmp_path)
    elapsed = time.perf_counter() - started
    done.set()
    t.join()
    # With the GIL held the whole run, the counter would not move at all.
    assert ticks > 0.2 * elapsed / 0.001 * 0.1


def test_an_unknown_plugin_is_a_plugin_error(arm_press, tmp_path):
    scene = forcelab.load_scene(arm_press)
    scene["controller.plugin"] = "no_such_plugin"
    with pytest.raises(forcelab.PluginError) as info:
        forcelab.run(scene, out=tmp_path)
    assert isinstance(info.value, forcelab.Error)
    assert "`controller.plugin`" in str(info.value)
    assert "no_such_plugin" in str(info.value)
    # The run could not start, and said so in summary.json.
    assert forcelab.Result(tmp_path).status == "error"


def test_a_parameter_out_of_range_is_refused_at_the_start(arm_press, tmp_path):
    scene = forcelab.load_scene(arm_press)
    scene["controller.params.kd_nm_s_rad"] = -1.0
    with pytest.raises(forcelab.Error) as info:
        forcelab.run(scene, out=tmp_path)
    assert "kd_nm_s_rad" in str(info.value)


def test_a_broken_urdf_is_a_urdf_error(arm_press, tmp_path):
    urdf = tmp_path / "broken.urdf"
    urdf.write_text('<robot name="r"><link name="a"/><joint name="j" type="revolute">'
                    '<parent link="a"/><child link="missing"/></joint></robot>')
    scene = forcelab.load_scene(arm_press)
    scene["robot.urdf"] = str(urdf)
    with pytest.raises(forcelab.UrdfError) as info:
        forcelab.run(scene, out=tmp_path / "out")
    assert isinstance(info.value, forcelab.Error)
    assert "broken.urdf" in str(info.value)


def test_plugin_search_dirs(arm_press, repo):
    dirs = forcelab.plugin_search_dirs(arm_press)
    assert arm_press.parent in dirs


def test_a_run_is_filmed_to_mp4_and_to_frames(beam_tap, tmp_path):
    scene = forcelab.load_scene(beam_tap)
    scene["duration_s"] = 0.5
    plain = forcelab.run(scene, out=tmp_path / "plain", progress=False)
    filmed = forcelab.run(scene, out=tmp_path / "mp4", video=tmp_path / "v" / "tap.mp4",
                          progress=False)
    assert filmed.ok and filmed.video == tmp_path / "v" / "tap.mp4"
    data = filmed.video.read_bytes()
    assert len(data) > 1000 and data[4:8] == b"ftyp"
    # Filming does not change the physics.
    assert (tmp_path / "mp4" / "log.csv").read_bytes() == (tmp_path / "plain" / "log.csv").read_bytes()
    frames = forcelab.run(scene, out=tmp_path / "png", video=tmp_path / "frames", progress=False)
    pngs = sorted(frames.video.glob("*.png"))
    # 0.5 s at the default 30 frames/s.
    assert len(pngs) == pytest.approx(15, abs=1)
    assert pngs[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert plain.video is None
