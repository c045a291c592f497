"""``python -m forcelab``: runs from the command line through the Python package, for scenes
whose controller is a Python class (``controller.python``) and for ``forcelab.sweep``'s
variants.

``python -m forcelab run SCENE [--out DIR] [--quiet]`` runs the scene as ``forcelab run``
does and exits with its statuses: 0 ok, 1 error, 2 bad input (scene, URDF or controller
unusable), 3 crashed, 4 timeout, 130 interrupted. ``python -m forcelab sweep FILE [--out DIR]
[--jobs N] [--resume] [--timeout S] [--quiet]`` runs a sweep file as ``forcelab sweep`` does:
0 when every variant ended ok, 1 otherwise, 2 for a sweep file that cannot be used.
"""

from __future__ import annotations

import argparse
import sys
from typing import List, Optional

import forcelab

#: The exit status of each run status, as ``forcelab run`` exits.
EXIT_STATUS = {"ok": 0, "error": 1, "crashed": 3, "timeout": 4, "interrupted": 130}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m forcelab", description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run a scene to its end")
    run.add_argument("scene")
    run.add_argument("--out", help="output directory (default: the scene's output.dir, else out/<name>)")
    run.add_argument("--quiet", action="store_true", help="no progress display")
    sweep = commands.add_parser("sweep", help="run every variant of a sweep file")
    sweep.add_argument("file")
    sweep.add_argument("--out", help="output directory (default: out/<sweep file name>)")
    sweep.add_argument("--jobs", type=int, help="variants at once (default: the cores)")
    sweep.add_argument("--resume", action="store_true", help="skip variants already complete")
    sweep.add_argument("--timeout", type=float, help="each variant's wall-clock limit, s")
    sweep.add_argument("--quiet", action="store_true", help="no progress display")
    return parser


def _run(args: argparse.Namespace) -> int:
    try:
        result = forcelab.run(args.scene, out=args.out, progress=not args.quiet)
    except KeyboardInterrupt:
        return EXIT_STATUS["interrupted"]
    except (forcelab.SceneError, forcelab.UrdfError, forcelab.PluginError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except forcelab.Error as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    if not result.ok and result.error:
        print(f"error: {result.error}", file=sys.stderr)
    return EXIT_STATUS.get(result.status, 1)


def _sweep(args: argparse.Namespace) -> int:
    try:
        result = forcelab.sweep(
            args.file,
            jobs=args.jobs,
            out=args.out,
            resume=args.resume,
            timeout=args.timeout,
            progress=not args.quiet,
        )
    except KeyboardInterrupt:
        return EXIT_STATUS["interrupted"]
    except forcelab.SceneError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except forcelab.Error as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    c = result.counts
    print(
        f"{args.file}: {c.get('variants', 0)} variants; {c.get('ok', 0)} ok, "
        f"{c.get('invalid', 0)} invalid, {c.get('failed', 0)} failed; {result.out_dir / 'sweep.csv'}"
    )
    return 0 if result.ok else 1


def main(argv: Optional[List[str]] = None) -> int:
    """The command line: ``run`` or ``sweep``; returns the exit status."""
    args = _parser().parse_args(argv)
    return _run(args) if args.command == "run" else _sweep(args)


if __name__ == "__main__":
    sys.exit(main())
