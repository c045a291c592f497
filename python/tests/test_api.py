"""The package's surface: its names, their docstrings, the stubs and py.typed."""

import inspect
from pathlib import Path

import forcelab

PUBLIC = ["Controller", "Error", "Inputs", "Model", "PluginError", "Result", "RunError", "Scene",
          "SceneError", "Simulation", "SweepResult", "UrdfError", "load_scene",
          "plugin_search_dirs", "read_log", "run", "sweep"]


def test_every_public_name_is_exported_and_documented():
    assert sorted(PUBLIC) == sorted(n for n in forcelab.__all__ if n != "__version__")
    for name in PUBLIC:
        obj = getattr(forcelab, name)
        assert (obj.__doc__ or "").strip(), name
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for attr, value in vars(obj).items():
                if attr.startswith("_") or not callable(value) and not isinstance(value, property) \
                        and not inspect.isgetsetdescriptor(value):
                    continue
                assert (getattr(value, "__doc__", None) or "").strip(), f"{name}.{attr}"


def test_the_error_classes_derive_from_forcelab_error():
    for cls in (forcelab.SceneError, forcelab.UrdfError, forcelab.PluginError, forcelab.RunError):
        assert issubclass(cls, forcelab.Error)
        assert cls.__module__ == "forcelab"
    assert issubclass(forcelab.Error, Exception)


def test_the_package_ships_its_stubs():
    package = Path(forcelab.__file__).parent
    assert (package / "py.typed").is_file()
    assert (package / "__init__.pyi").is_file()
    assert (package / "_forcelab.pyi").is_file()
    stub = (package / "__init__.pyi").read_text()
    for name in PUBLIC:
        assert name in stub, name
