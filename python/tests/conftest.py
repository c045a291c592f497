"""Shared fixtures: the checkout, its scenes, and the `forcelab` CLI built beside the plugins."""

import os
import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def target_release() -> Path:
    """`$CARGO_TARGET_DIR/release` when set, else the checkout's `target/release`."""
    target = os.environ.get("CARGO_TARGET_DIR")
    return (Path(target) if target else REPO / "target") / "release"


@pytest.fixture(scope="session", autouse=True)
def plugin_path():
    """Puts the build's plugins on FORCELAB_PLUGIN_PATH (the tests' own target dir first)."""
    dirs = [str(target_release())]
    if os.environ.get("FORCELAB_PLUGIN_PATH"):
        dirs.append(os.environ["FORCELAB_PLUGIN_PATH"])
    os.environ["FORCELAB_PLUGIN_PATH"] = os.pathsep.join(dirs)
    yield


@pytest.fixture(scope="session")
def repo() -> Path:
    """The checkout's root."""
    return REPO


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `forcelab` binary (FORCELAB_CLI, else the build's target/release/forcelab)."""
    candidates = [os.environ.get("FORCELAB_CLI"), str(target_release() / "forcelab"),
                  shutil.which("forcelab")]
    for c in candidates:
        if c and Path(c).is_file():
            return Path(c)
    pytest.skip("no forcelab binary: build it with `cargo build --release -p forcelab`")


@pytest.fixture
def arm_press(repo) -> Path:
    """scenes/demo/arm_press.toml."""
    return repo / "scenes" / "demo" / "arm_press.toml"


@pytest.fixture
def beam_tap(repo) -> Path:
    """scenes/demo/beam_tap.toml."""
    return repo / "scenes" / "demo" / "beam_tap.toml"
