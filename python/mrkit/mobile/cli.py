"""``mrkit youbot``: the capstone pick-and-place run from the command line.

``mrkit youbot --cube-initial 1,0,0 --cube-final 0,-1,-1.5708 --kp 6 --ki 9 --out DIR`` writes
``robot.csv`` (the CoppeliaSim youBot scene's 13 columns), ``X_err.csv``, ``reference.csv`` and
``X_err.png`` into DIR, with a progress bar on stderr.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

__all__ = ["add_parser", "run_command"]


def _triple(text: str) -> tuple[float, float, float]:
    try:
        parts = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected x,y,phi as three numbers, got {text!r}"
        ) from None
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected x,y,phi as three numbers, got {text!r}")
    return parts[0], parts[1], parts[2]


def add_parser(sub: Any) -> None:
    """Add the ``youbot`` subcommand to an argparse subparsers object."""
    p = sub.add_parser("youbot", help="run the youBot pick-and-place capstone and write the CSVs")
    p.add_argument("--cube-initial", type=_triple, default=(1.0, 0.0, 0.0), metavar="X,Y,PHI")
    p.add_argument(
        "--cube-final", type=_triple, default=(0.0, -1.0, -1.5707963267948966), metavar="X,Y,PHI"
    )
    p.add_argument("--kp", type=float, default=6.0, help="proportional gain (default 6)")
    p.add_argument("--ki", type=float, default=9.0, help="integral gain (default 9)")
    p.add_argument("--method", choices=["screw", "cartesian"], default="screw")
    p.add_argument(
        "--max-speed", type=float, default=30.0, help="speed limit of wheels and joints (rad/s)"
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument("--no-plot", action="store_true", help="do not write X_err.png")


def _progress(done: int, total: int) -> None:
    if done % 50 and done != total:
        return
    width = 40
    filled = width * done // total
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total}")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def run_command(args: argparse.Namespace) -> int:
    """Run the capstone with the parsed arguments; print the files and the final errors."""
    from . import pick_place as pp

    result = pp.run(
        args.cube_initial,
        args.cube_final,
        args.kp,
        args.ki,
        method=args.method,
        max_speed=args.max_speed,
        progress=_progress,
    )
    files = result.write_csv(args.out)
    if not args.no_plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        ax = pp.plot_error(result)
        path = files[0].parent / "X_err.png"
        ax.figure.savefig(path, dpi=100)
        plt.close(ax.figure)
        files.append(path)
    for f in files:
        print(f)
    place = result.reference.starts[6] - 1
    dp, da = result.error_at(place)
    print(
        f"gripper at the goal before release: position error {dp * 1e3:.3f} mm, rotation error {da:.2e} rad"
    )
    return 0
