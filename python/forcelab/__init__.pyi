"""forcelab from Python: scenes, whole runs, step-wise simulation and Python controllers."""

import os
from pathlib import Path
from typing import Any, Callable, Dict, Optional, Union

import numpy as np
import numpy.typing as npt

from ._forcelab import (
    Error as Error,
    Inputs as Inputs,
    Model as Model,
    PluginError as PluginError,
    RunError as RunError,
    Scene as Scene,
    SceneError as SceneError,
    Simulation as Simulation,
    UrdfError as UrdfError,
    plugin_search_dirs as plugin_search_dirs,
)

__version__: str
"""The version of the forcelab crate this package was built from."""

def load_scene(path: Union[str, os.PathLike[str]]) -> Scene:
    """Reads and validates the scene file at ``path`` (``SceneError`` if invalid)."""

def read_log(path: Union[str, os.PathLike[str]]) -> Dict[str, npt.NDArray[np.float64]]:
    """A ``log.csv`` as a dict of numpy ``float64`` arrays by column name (parsed in Rust)."""

class Result:
    """The outputs of a finished run."""

    out_dir: Path
    """The directory of ``log.csv``, ``summary.json``, ``manifest.json``, ``plot.png``."""
    summary: Dict[str, Any]
    """``summary.json`` as a dict."""
    manifest: Dict[str, Any]
    """``manifest.json`` as a dict."""
    video: Optional[Path]
    """The run's video (MP4 file or PNG frame directory), when ``run`` filmed it."""
    def __init__(
        self, out_dir: Union[str, os.PathLike[str]], video: Optional[Union[str, os.PathLike[str]]] = None
    ) -> None:
        """The run whose outputs are in ``out_dir``."""
    @property
    def status(self) -> str:
        """``ok``, ``error``, ``crashed``, ``timeout`` or ``interrupted``."""
    @property
    def error(self) -> Optional[str]:
        """Why the run stopped, when it stopped at an error."""
    @property
    def ok(self) -> bool:
        """Whether the status is ``ok``."""
    @property
    def log(self) -> Dict[str, npt.NDArray[np.float64]]:
        """``log.csv`` as numpy arrays by column name."""
    def to_pandas(self) -> Any:
        """``log`` as a ``pandas.DataFrame``."""
    def to_polars(self) -> Any:
        """``log`` as a ``polars.DataFrame``."""

class Controller:
    """A controller written in Python: derive from it and define ``step``."""

    name: Optional[str]
    """How ``manifest.json`` names it (default: the class name)."""
    version: str
    """Its version in ``manifest.json``."""
    def declare(self) -> Optional[Dict[str, Any]]:
        """Its log channels and parameters: ``{"channels": [...], "params": [...]}``."""
    def init(self, config: Dict[str, Any]) -> None:
        """Called once before the first tick with the run's configuration."""
    def step(self, inputs: Inputs) -> Any:
        """One control tick: the commands (one per joint), or ``(commands, channels)``."""

def run(
    scene_or_path: Union[Scene, str, os.PathLike[str]],
    out: Optional[Union[str, os.PathLike[str]]] = None,
    controller: Optional[Controller] = None,
    video: Optional[Union[str, os.PathLike[str]]] = None,
    progress: Union[bool, Callable[[float, float], None]] = True,
) -> Result:
    """Runs a scene to its end as ``forcelab run`` does (filmed to ``video`` when given) and
    returns its ``Result``."""

class SweepResult:
    """The outputs of a sweep."""

    out_dir: Path
    """The directory of ``sweep.csv``, ``sweep.parquet``, ``sweep.json``, ``runs/``."""
    record: Dict[str, Any]
    """``sweep.json`` as a dict."""
    table: Dict[str, npt.NDArray[Any]]
    """``sweep.csv`` by column: ``float64`` where every cell is a number, else strings."""
    def __init__(self, out_dir: Union[str, os.PathLike[str]]) -> None:
        """The sweep whose outputs are in ``out_dir``."""
    @property
    def counts(self) -> Dict[str, int]:
        """Variants by outcome: ``variants``, ``ok``, ``invalid``, ``failed``."""
    @property
    def ok(self) -> bool:
        """Whether every variant ended ``ok``."""
    @property
    def runs(self) -> Dict[str, Result]:
        """Each variant's ``Result`` by variant id."""
    def to_pandas(self) -> Any:
        """``table`` as a ``pandas.DataFrame``."""
    def to_polars(self) -> Any:
        """``table`` as a ``polars.DataFrame``."""

def sweep(
    sweep_or_path: Union[str, os.PathLike[str]],
    jobs: Optional[int] = None,
    out: Optional[Union[str, os.PathLike[str]]] = None,
    resume: bool = False,
    timeout: Optional[float] = None,
    progress: Union[bool, Callable[[float, float], None]] = True,
) -> SweepResult:
    """Runs a sweep file as ``forcelab sweep`` does (each variant its own process)."""
