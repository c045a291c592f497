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

    def __init__(self, out_dir: Union[str, os.PathLike]) -> None:
        """The run whose outputs are in ``out_dir``."""
        import json

        self.out_dir: Path = Path(out_dir)
        """The directory of ``log.csv``, ``summary.json``, ``manifest.json``, ``plot.png``."""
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

    ``declare()`` returns ``{"channels": [(name, unit, role), ...]}`` (or ``None``): the log
    channels it writes (column ``ctl_<name>_<unit>``-style names as a plugin's), each role
    one of ``none``, ``regime``, ``axis_force``, ``filtered_force``, ``axis_velocity``.
    ``init(config)`` gets the scene's ``params``, ``joints``, ``references``,
    ``control_period_s``, ``duration_s`` and ``seed``. ``step(inputs)`` gets an
    :class:`Inputs` and returns one command per joint, or ``(commands, channels)`` with the
    channels as a dict by name or a sequence in declared order. An exception in ``step`` ends
    the run with status ``error`` and its traceback in ``summary.json``.
    """

    name: Optional[str] = None
    """How ``manifest.json`` names it (default: the class name)."""
    version: str = "0"
    """Its version in ``manifest.json``."""

    def declare(self) -> Optional[Dict[str, Any]]:
        """The log channels it writes: ``{"channels": [...]}``; none by default."""
        return None

    def init(self, config: Dict[str, Any]) -> None:
        """Called once before the first tick with the run's configuration."""

    def step(self, inputs: Inputs) -> Any:
        """One control tick: returns the commands (one per joint)."""
        raise NotImplementedError(f"{type(self).__name__}.step")


def _progress_bar() -> Callable[[float, float], None]:
    """A progress display: tqdm when installed, else a line on stderr."""
    try:
        from tqdm.auto import tqdm  # type: ignore[import-not-found]
    except ImportError:
        tqdm = None
    if tqdm is not None:
        bar = None

        def show(t: float, duration: float) -> None:
            nonlocal bar
            if bar is None:
                bar = tqdm(total=round(duration, 6), unit="s sim")
            bar.n = round(min(t, duration), 6)
            bar.refresh()
            if t >= duration:
                bar.close()

        return show

    def show_line(t: float, duration: float) -> None:
        end = "\n" if t >= duration else "\r"
        sys.stderr.write(f"forcelab: {t:.3f} / {duration:.3f} s{end}")
        sys.stderr.flush()

    return show_line


def run(
    scene_or_path: Union[Scene, str, os.PathLike],
    out: Optional[Union[str, os.PathLike]] = None,
    controller: Optional[Controller] = None,
    progress: Union[bool, Callable[[float, float], None]] = False,
) -> Result:
    """Runs a scene (a :class:`Scene` or a path) to its end, as ``forcelab run`` does, and
    returns its :class:`Result`. ``out`` overrides the output directory (default: the
    scene's ``output.dir``, else ``out/<name>``); ``controller`` replaces the scene's plugin;
    ``progress`` shows a bar (tqdm when installed) or calls a ``f(t_s, duration_s)``.

    The GIL is released while Rust runs. A run that could not start raises the
    :class:`Error` subclass; one that stopped at an error returns with that status. Ctrl-C
    ends the run with status ``interrupted``, its outputs written, then raises
    ``KeyboardInterrupt``."""
    if isinstance(scene_or_path, (str, os.PathLike)):
        scene_or_path = os.fspath(scene_or_path)
    callback: Optional[Callable[[float, float], None]]
    if progress is True:
        callback = _progress_bar()
    elif callable(progress):
        callback = progress
    else:
        callback = None
    out_dir = _forcelab.run(
        scene_or_path,
        None if out is None else os.fspath(out),
        controller,
        callback,
    )
    return Result(out_dir)
