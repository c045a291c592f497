"""forcelab from Python: scenes, whole runs, step-wise simulation and Python controllers.

A thin layer over the Rust runtime's library API (``forcelab-runtime``): a run from Python
writes the same ``log.csv``, ``summary.json``, ``manifest.json`` and ``plot.png`` as
``forcelab run``, and the same scene gives a byte-identical ``log.csv``.

Plugins named by a scene are looked up in ``FORCELAB_PLUGIN_PATH`` (``:``-separated), the
scene's directory, then ``target/release`` of the checkout the scene is in
(see :func:`plugin_search_dirs`).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any, Callable, Dict, Optional, Sequence, Union

from . import _forcelab
from ._forcelab import (
    Error,
    Inputs,
    Model,
    PluginError,
    RunError,
    Scene,
    SceneError,
    Simulation,
    UrdfError,
    plugin_search_dirs,
)

__version__: str = _forcelab.__version__

__all__ = [
    "__version__",
    "Controller",
    "Error",
    "Inputs",
    "Model",
    "PluginError",
    "Result",
    "RunError",
    "Scene",
    "SceneError",
    "Simulation",
    "UrdfError",
    "load_scene",
    "plugin_search_dirs",
    "read_log",
    "run",
    "sweep",
    "SweepResult",
]


def load_scene(path: Union[str, os.PathLike]) -> Scene:
    """Reads and validates the scene file at ``path``; raises :class:`SceneError` (located
    at file:line:column and key) for a malformed or invalid scene."""
    return Scene(os.fspath(path))


def read_log(path: Union[str, os.PathLike]) -> Dict[str, "Any"]:
    """Reads a ``log.csv`` into a dict of numpy ``float64`` arrays by column name, in column
    order. The text is parsed in Rust; Python only views the values as arrays."""
    import numpy as np

    names, buffer, rows = _forcelab.read_log(os.fspath(path))
    values = np.frombuffer(buffer, dtype=np.float64).reshape(len(names), rows)
    return {name: values[i] for i, name in enumerate(names)}


class Result:
    """The outputs of a finished run in ``out_dir``: ``status``, ``summary`` and ``manifest``
    (the JSON files as dicts), ``log`` (``log.csv`` as numpy arrays, read on first use)."""

    def __init__(
        self, out_dir: Union[str, os.PathLike], video: Optional[Union[str, os.PathLike]] = None
    ) -> None:
        """The run whose outputs are in ``out_dir`` (and its video at ``video``, if filmed)."""
        import json

        self.out_dir: Path = Path(out_dir)
        """The directory of ``log.csv``, ``summary.json``, ``manifest.json``, ``plot.png``."""
        self.video: Optional[Path] = None if video is None else Path(video)
        """The run's video (an MP4 file or a directory of PNG frames), when ``run`` filmed it."""
        with open(self.out_dir / "summary.json", encoding="utf-8") as f:
            self.summary: Dict[str, Any] = json.load(f)
            """``summary.json`` as a dict."""
        manifest = self.out_dir / "manifest.json"
        self.manifest: Dict[str, Any] = {}
        """``manifest.json`` as a dict (empty for a run that could not start)."""
        if manifest.is_file():
            with open(manifest, encoding="utf-8") as f:
                self.manifest = json.load(f)
        self._log: Optional[Dict[str, Any]] = None

    @property
    def status(self) -> str:
        """How the run ended: ``ok``, ``error``, ``crashed``, ``timeout`` or ``interrupted``."""
        return self.summary["status"]

    @property
    def error(self) -> Optional[str]:
        """Why the run stopped, when it stopped at an error (``summary.json``'s ``error``)."""
        return self.summary.get("error")

    @property
    def ok(self) -> bool:
        """Whether the status is ``ok``."""
        return self.status == "ok"

    @property
    def log(self) -> Dict[str, Any]:
        """``log.csv`` as a dict of numpy ``float64`` arrays by column name (read in Rust)."""
        if self._log is None:
            self._log = read_log(self.out_dir / "log.csv")
        return self._log

    def to_pandas(self) -> Any:
        """``log`` as a ``pandas.DataFrame`` (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self.log, copy=False)

    def to_polars(self) -> Any:
        """``log`` as a ``polars.DataFrame`` (needs polars)."""
        import polars as pl

        return pl.DataFrame(self.log)

    def __repr__(self) -> str:
        return f"Result(status={self.status!r}, out_dir={str(self.out_dir)!r})"


class Controller:
    """A controller written in Python: derive from it and define ``step``.

    ``declare()`` returns ``{"channels": [...], "params": [...]}`` (or ``None``), as a plugin
    declares them (ABI 1.2). ``channels``: the log channels it writes, each
    ``(name, unit, role)`` (columns ``ctl_<name>_<unit>`` as a plugin's), the role one of
    ``none``, ``regime``, ``axis_force``, ``filtered_force``, ``axis_velocity``. ``params``:
    dicts with ``name`` and optional ``kind`` (``number``, the default; ``bool``, ``string``,
    ``number_array``, ``per_joint``, ``number_or_array``), ``unit``, ``doc``, ``min``, ``max``,
    ``min_exclusive``, ``max_exclusive``, ``default`` and ``required``: the scene's
    ``[controller.params]`` is checked against them (an unknown name, a wrong kind or a value
    out of range is a :class:`SceneError` at its line) and completed with the defaults, and
    :meth:`Simulation.set_param` checks a change the same way before calling ``set_param``.

    ``init(config)`` gets ``params``, ``joints``, ``references``, ``control_period_s``,
    ``duration_s``, ``seed`` and ``model`` (a :class:`Model`: the nominal model's Jacobian,
    gravity, mass matrix, link pose and inverse dynamics). ``step(inputs)`` gets an
    :class:`Inputs` (``inputs.model`` too) and returns one command per joint, or
    ``(commands, channels)`` with the channels as a dict by name or a sequence in declared
    order. An exception in ``step`` ends the run with status ``error`` and its traceback in
    ``summary.json``.

    A scene names a Python controller with ``controller.python = "module:Class"`` (the module
    looked up from the scene's directory first); ``forcelab.run`` and :class:`Simulation`
    then make one with ``Class()``.
    """

    name: Optional[str] = None
    """How ``manifest.json`` names it (default: the class name)."""
    version: str = "0"
    """Its version in ``manifest.json``."""

    def declare(self) -> Optional[Dict[str, Any]]:
        """Its log channels and parameters: ``{"channels": [...], "params": [...]}``; none by
        default."""
        return None

    def init(self, config: Dict[str, Any]) -> None:
        """Called once before the first tick with the run's configuration."""

    def step(self, inputs: Inputs) -> Any:
        """One control tick: returns the commands (one per joint)."""
        raise NotImplementedError(f"{type(self).__name__}.step")


def _progress_bar(unit: str = "s sim") -> Callable[[float, float], None]:
    """A progress display: tqdm when installed (in a terminal or Jupyter), else a line on
    standard error when it is a terminal, else nothing."""
    try:
        from tqdm.auto import tqdm  # type: ignore[import-not-found]
    except ImportError:
        tqdm = None
    if tqdm is not None:
        bar = None

        def show(t: float, duration: float) -> None:
            nonlocal bar
            if bar is None:
                bar = tqdm(total=round(duration, 6), unit=unit)
            bar.n = round(min(t, duration), 6)
            bar.refresh()
            if t >= duration:
                bar.close()

        return show

    def show_line(t: float, duration: float) -> None:
        end = "\n" if t >= duration else "\r"
        sys.stderr.write(f"forcelab: {t:.3f} / {duration:.3f} {unit}{end}")
        sys.stderr.flush()

    def silent(t: float, duration: float) -> None:
        pass

    return show_line if sys.stderr is not None and sys.stderr.isatty() else silent


def _progress_callback(
    progress: Union[bool, Callable[[float, float], None]], unit: str
) -> Optional[Callable[[float, float], None]]:
    if progress is True:
        return _progress_bar(unit)
    if callable(progress):
        return progress
    return None


def run(
    scene_or_path: Union[Scene, str, os.PathLike],
    out: Optional[Union[str, os.PathLike]] = None,
    controller: Optional[Controller] = None,
    video: Optional[Union[str, os.PathLike]] = None,
    progress: Union[bool, Callable[[float, float], None]] = True,
) -> Result:
    """Runs a scene (a :class:`Scene` or a path) to its end, as ``forcelab run`` does, and
    returns its :class:`Result`. ``out`` overrides the output directory (default: the
    scene's ``output.dir``, else ``out/<name>``); ``controller`` replaces the scene's
    controller; ``video`` films it as ``forcelab run --video/--frames`` does (a path ending
    in ``.mp4``: an H.264 MP4; any other: a directory of numbered PNG frames; the scene's
    ``[video]`` table or its defaults; rendered off-screen with wgpu, on the CPU where there is
    no GPU), ``Result.video`` its path, a warning if it could not be made; ``progress`` shows
    a bar (tqdm when installed, in a terminal or Jupyter; else a line on a terminal), or
    calls a ``f(t_s, duration_s)``; ``False`` for none.

    The GIL is released while Rust runs. A run that could not start raises the
    :class:`Error` subclass; one that stopped at an error returns with that status. Ctrl-C
    ends the run with status ``interrupted``, its outputs written, then raises
    ``KeyboardInterrupt``."""
    if isinstance(scene_or_path, (str, os.PathLike)):
        scene_or_path = os.fspath(scene_or_path)
    callback = _progress_callback(progress, "s")
    out_dir, filmed = _forcelab.run(
        scene_or_path,
        None if out is None else os.fspath(out),
        controller,
        callback,
        None if video is None else os.fspath(video),
    )
    return Result(out_dir, filmed)


def _columns(rows: Sequence[Sequence[str]], names: Sequence[str]) -> Dict[str, Any]:
    """CSV cells by column: ``float64`` arrays where every cell is a number (an empty cell
    is NaN), else arrays of strings."""
    import numpy as np

    table: Dict[str, Any] = {}
    for i, name in enumerate(names):
        cells = [row[i] if i < len(row) else "" for row in rows]
        try:
            table[name] = np.array(
                [float(c) if c != "" else float("nan") for c in cells], dtype=np.float64
            )
        except ValueError:
            table[name] = np.array(cells, dtype=str)
    return table


class SweepResult:
    """The outputs of a sweep in ``out_dir``: ``record`` (``sweep.json`` as a dict),
    ``table`` (``sweep.csv`` as numpy arrays by column: numbers as ``float64``, the rest as
    strings), ``runs`` (each variant's :class:`Result` by id)."""

    def __init__(self, out_dir: Union[str, os.PathLike]) -> None:
        """The sweep whose outputs are in ``out_dir``."""
        import csv
        import json

        self.out_dir: Path = Path(out_dir)
        """The directory of ``sweep.csv``, ``sweep.parquet``, ``sweep.json``, ``runs/``."""
        with open(self.out_dir / "sweep.json", encoding="utf-8") as f:
            self.record: Dict[str, Any] = json.load(f)
            """``sweep.json`` as a dict."""
        with open(self.out_dir / "sweep.csv", encoding="utf-8", newline="") as f:
            reader = csv.reader(f)
            names = next(reader, [])
            rows = list(reader)
        self.table: Dict[str, Any] = _columns(rows, names)
        """``sweep.csv`` as arrays by column name, in column order."""

    @property
    def counts(self) -> Dict[str, int]:
        """Variants by outcome: ``variants``, ``ok``, ``invalid``, ``failed``."""
        return dict(self.record.get("counts", {}))

    @property
    def ok(self) -> bool:
        """Whether every variant ended ``ok``."""
        c = self.counts
        return c.get("ok") == c.get("variants")

    @property
    def runs(self) -> Dict[str, "Result"]:
        """Each variant that left a ``summary.json``, as a :class:`Result` by variant id."""
        runs: Dict[str, Result] = {}
        for vid in self.table.get("id", []):
            d = self.out_dir / "runs" / str(vid)
            if (d / "summary.json").is_file():
                runs[str(vid)] = Result(d)
        return runs

    def to_pandas(self) -> Any:
        """``table`` as a ``pandas.DataFrame`` (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self.table, copy=False)

    def to_polars(self) -> Any:
        """``table`` as a ``polars.DataFrame`` (needs polars)."""
        import polars as pl

        return pl.DataFrame(self.table)

    def __repr__(self) -> str:
        return f"SweepResult(counts={self.counts!r}, out_dir={str(self.out_dir)!r})"


def sweep(
    sweep_or_path: Union[str, os.PathLike],
    jobs: Optional[int] = None,
    out: Optional[Union[str, os.PathLike]] = None,
    resume: bool = False,
    timeout: Optional[float] = None,
    progress: Union[bool, Callable[[float, float], None]] = True,
) -> SweepResult:
    """Runs the sweep file at ``sweep_or_path`` (format: ``scenes/SWEEPS.md``) as
    ``forcelab sweep`` does, writing the same ``sweep.csv``, ``sweep.parquet``,
    ``sweep.json``, ``sweep.png`` and ``runs/<id>/``, and returns its :class:`SweepResult`.

    Each variant runs in its own process (``python -m forcelab run``, this interpreter), so
    a plugin that crashes ends only its variant (status ``crashed``), and a scene may name a
    Python controller (``controller.python``). ``jobs``: variants at once (default: the
    number of cores); ``out``: the output directory (default ``out/<sweep file name>``);
    ``resume``: skip variants whose outputs are complete and whose scene is unchanged;
    ``timeout``: each variant's wall-clock limit, s (status ``timeout``); ``progress``: a bar,
    or a ``f(done, total)``. A sweep file that cannot be used raises :class:`SceneError`.
    Ctrl-C starts no new variant, writes the outputs, then raises ``KeyboardInterrupt``."""
    if not isinstance(sweep_or_path, (str, os.PathLike)):
        raise TypeError("sweep() takes the path of a sweep file")
    if jobs is not None and jobs < 1:
        raise ValueError("jobs must be at least 1")
    out_dir = _forcelab.sweep(
        os.fspath(sweep_or_path),
        sys.executable,
        None if out is None else os.fspath(out),
        jobs,
        resume,
        timeout,
        _progress_callback(progress, "variants"),
    )
    return SweepResult(out_dir)
