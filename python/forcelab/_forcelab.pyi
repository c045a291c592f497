"""The extension module under ``forcelab`` (Rust, pyo3); use the names ``forcelab`` exports."""

import os
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import Controller

__version__: str
"""The crate's version."""

class Error(Exception):
    """Every error forcelab raises: its message is the located one ``forcelab run`` prints."""

class SceneError(Error):
    """A scene file (or a value set on a ``Scene``) is malformed or invalid."""

    file: str
    """The scene file."""
    line: int
    """1-based line of the offending key or value (0 when none applies)."""
    column: int
    """1-based column of the offending key or value (0 when none applies)."""
    key: str
    """The dotted key (``controller.params.kp_nm_rad``), empty when none applies."""
    reason: str
    """What is wrong, in words."""

class UrdfError(Error):
    """The scene's URDF is malformed or invalid."""

class PluginError(Error):
    """The controller could not be found, loaded or created, or refused a call."""

class RunError(Error):
    """A run could not start or stopped (plant, devices, outputs, a finished run)."""

class Scene:
    """A validated scene; values are set by the dotted keys of sweep files."""

    def __init__(self, path: Union[str, os.PathLike[str]]) -> None:
        """Reads and validates the scene file at ``path``."""
    @property
    def path(self) -> Path:
        """The scene file it was read from."""
    @property
    def name(self) -> str:
        """The scene's ``name``."""
    @property
    def duration_s(self) -> float:
        """The scene's duration, s."""
    @property
    def control_period_s(self) -> float:
        """The control period, s."""
    @property
    def overrides(self) -> Dict[str, Any]:
        """The dotted keys set on this scene and their values, in order."""
    def __getitem__(self, key: str) -> Any:
        """The value at dotted ``key``; ``KeyError`` if unset."""
    def __setitem__(self, key: str, value: Any) -> None:
        """Sets dotted ``key``; validated at once (``SceneError`` leaves the scene as it was)."""
    def __contains__(self, key: str) -> bool:
        """Whether dotted ``key`` has a value."""
    def to_toml(self) -> str:
        """The scene's text as TOML (with the values set and relative paths made absolute)."""
    def copy(self) -> "Scene":
        """A copy, to change apart from this one."""

class Inputs:
    """What a Python controller gets at a tick: all measured, as a plugin gets it."""

    @property
    def tick(self) -> int:
        """Control tick counter."""
    @property
    def time_s(self) -> float:
        """Tick time, s."""
    @property
    def q(self) -> List[float]:
        """Measured joint positions, one per joint."""
    @property
    def wrench(self) -> Optional[List[float]]:
        """Measured wrench ``[fx, fy, fz, tx, ty, tz]`` in the sensor frame, or ``None``."""
    @property
    def wrench_age_s(self) -> float:
        """Age of the sample behind ``wrench``, s."""
    @property
    def gauges(self) -> Optional[List[float]]:
        """Raw strain gauges of that sample, when modelled."""
    @property
    def qd_est(self) -> Optional[List[float]]:
        """The host's joint velocity estimate, when enabled."""
    @property
    def references(self) -> Dict[str, float]:
        """Reference channel values at the tick, by name."""
    @property
    def model(self) -> "Model":
        """The nominal model's kinematics and dynamics."""

class Model:
    """The controller's nominal model (``[model_error]`` applied), on joint vectors in the
    order of ``config["joints"]``; arrays are numpy ``float64``."""

    @property
    def dof(self) -> int:
        """Joints (degrees of freedom) of the model."""
    @property
    def link_names(self) -> List[str]:
        """Link names, by index."""
    def jacobian(self, q: Sequence[float], link: Union[str, int, None] = None) -> npt.NDArray[np.float64]:
        """Geometric Jacobian (6 × dof, rows vx vy vz wx wy wz in the root frame) of ``link``
        (default the scene's ``robot.tool_link``, else the last link) at ``q``."""
    def link_pose(self, q: Sequence[float], link: Union[str, int, None] = None) -> npt.NDArray[np.float64]:
        """Pose of ``link``'s frame in the root frame, a 4 × 4 homogeneous transform (m)."""
    def mass_matrix(self, q: Sequence[float]) -> npt.NDArray[np.float64]:
        """Joint-space mass matrix D(q), dof × dof."""
    def gravity(self, q: Sequence[float]) -> npt.NDArray[np.float64]:
        """Gravity torques g(q), N·m or N."""
    def coriolis(self, q: Sequence[float], qd: Sequence[float]) -> npt.NDArray[np.float64]:
        """Coriolis and centripetal torques h(q, qd) without gravity."""
    def inverse_dynamics(
        self, q: Sequence[float], qd: Sequence[float], qdd: Sequence[float]
    ) -> npt.NDArray[np.float64]:
        """τ = D(q)·qdd + h(q, qd) + g(q) by recursive Newton–Euler; no friction."""

class Simulation:
    """A run advanced by its caller, one control tick at a time."""

    def __init__(
        self,
        scene: Union[Scene, str, os.PathLike[str]],
        out: Optional[Union[str, os.PathLike[str]]] = None,
        controller: Optional[Controller] = None,
    ) -> None:
        """Opens ``scene`` with its plugin, or with ``controller`` instead."""
    def step(self) -> bool:
        """Advances one control tick; ``False`` at the run's end."""
    def run_until(self, t_s: float) -> bool:
        """Advances until the simulated time reaches ``t_s``; ``False`` if the run ended first."""
    def run_to_end(self) -> None:
        """Advances to the end of the run."""
    @property
    def time_s(self) -> float:
        """Simulated time reached, s."""
    @property
    def ticks(self) -> int:
        """Control ticks run."""
    @property
    def tick_count(self) -> int:
        """Control ticks of the whole run."""
    @property
    def is_finished(self) -> bool:
        """Whether the run is at its end."""
    @property
    def channels(self) -> Dict[str, float]:
        """The last tick's values by ``log.csv`` column name."""
    @property
    def channel_names(self) -> List[str]:
        """The column names of ``log.csv``, in order."""
    def channel(self, name: str) -> float:
        """The last tick's value of column ``name``."""
    def set_reference(self, name: str, value: float) -> None:
        """Holds reference channel ``name`` at ``value`` from the next tick on."""
    def set_param(self, name: str, value: Any) -> None:
        """Changes the controller's declared parameter ``name`` from the next tick on."""
    @property
    def out_dir(self) -> Path:
        """Where the outputs go."""
    def finish(self) -> Any:
        """Ends the run where it is and returns its ``forcelab.Result``."""
    def __enter__(self) -> "Simulation":
        """The simulation itself."""
    def __exit__(self, *exc: Any) -> bool:
        """Finishes the run if it is not finished yet."""

def run(
    scene: Union[Scene, str],
    out: Optional[str] = None,
    controller: Optional[Controller] = None,
    progress: Optional[Callable[[float, float], None]] = None,
    video: Optional[str] = None,
) -> Tuple[Path, Optional[Path]]:
    """Runs a scene to its end (GIL released); returns its output directory and its video's
    path (when filmed)."""

def sweep(
    sweep: str,
    python: str,
    out: Optional[str] = None,
    jobs: Optional[int] = None,
    resume: bool = False,
    timeout_s: Optional[float] = None,
    progress: Optional[Callable[[int, int], None]] = None,
) -> Path:
    """Runs a sweep file, each variant by ``python -m forcelab run``; returns its output
    directory."""

def plugin_search_dirs(scene: Union[Scene, str, os.PathLike[str]]) -> List[Path]:
    """The directories searched for the scene's plugin, in order."""

def read_log(path: Union[str, os.PathLike[str]]) -> Tuple[List[str], bytearray, int]:
    """``log.csv`` as ``(names, values, rows)``, values column-major native ``float64``."""
