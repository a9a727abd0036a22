"""The ``mrkit`` command line.

``mrkit exercises [--chapter N] [--id ID] [--json] [--plots DIR] [--view]`` runs the exercise
book: every computational practice exercise solved by the library, each answer next to the
printed solution; ``--view`` then opens the parts' robots in the 3D viewer (until Ctrl-C).
``mrkit --version`` prints the package version (``mrkit.__version__``).

Output may be piped into a program that stops reading early (``mrkit exercises --json | head``):
the command then ends quietly with exit status 1, without a traceback.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["main"]


def _format_value(x: Any) -> str:
    if isinstance(x, (bool, np.bool_)):
        return str(bool(x))
    if type(x).__module__.startswith("sympy"):
        return str(x)
    if isinstance(x, str):
        return x
    try:
        a = np.asarray(x)
    except (TypeError, ValueError):
        return str(x)
    if a.dtype.kind in "biufc":
        a = np.where(np.abs(a) < 5e-13, 0, a) if a.dtype.kind != "b" else a
        return np.array2string(
            np.asarray(a), precision=4, suppress_small=True, max_line_width=72, separator=", "
        )
    return str(x)


def _format_answer(ans: dict[str, Any] | None) -> str:
    if ans is None:
        return "-"
    return "\n".join(f"{k} = {_format_value(v)}" for k, v in ans.items())


def _select(parts: dict[str, Any], chapter: int | None, ids: Sequence[str] | None) -> list[Any]:
    chosen = []
    for pid, p in parts.items():
        if chapter is not None and p.chapter != chapter:
            continue
        if ids and not any(
            pid == i or (pid.startswith(i) and not pid[len(i) :].isdigit()) for i in ids
        ):
            continue
        chosen.append(p)
    return sorted(chosen, key=lambda p: _sort_key(p.id))


def _sort_key(pid: str) -> tuple[int, int, str]:
    ch, _, rest = pid.partition(".")
    num = "".join(c for c in rest if c.isdigit())
    return (int(ch), int(num or 0), rest[len(num) :])


def _write_plots(results: list[Any], outdir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    for r in results:
        for filename, make in r.part.plots:
            fig = make()
            path = outdir / filename
            fig.savefig(path, dpi=100)
            plt.close(fig)
            written.append(path)
    return written


def _report(results: list[Any], omitted: list[Any], out: Any) -> None:
    try:
        from rich.console import Console
        from rich.table import Table
    except ImportError:  # plain text
        for r in results:
            print(f"[{r.part.id}] {r.part.title}  ({r.status})", file=out)
            print(
                "  computed: " + _format_answer(r.answer).replace("\n", "\n            "), file=out
            )
            print(
                "  book:     " + _format_answer(r.part.book).replace("\n", "\n            "),
                file=out,
            )
            if r.part.note:
                print(f"  note: {r.part.note}", file=out)
        for o in omitted:
            print(f"[{o.id}] not computable from the text: {o.reason}", file=out)
        return
    from rich import box
    from rich.markup import escape

    console = Console(file=out, width=max(150, Console(file=out).width), soft_wrap=False)
    console.rule("[bold]Modern Robotics practice exercises, solved by mrkit[/]")
    colour = {"agrees": "green", "differs": "yellow", "no printed value": "cyan"}
    for r in results:
        console.print(
            f"\n[bold]{r.part.id}[/]  {escape(r.part.title)}  [{colour[r.status]}]({r.status})[/]"
        )
        table = Table(box=box.SIMPLE_HEAD, show_edge=False, pad_edge=False)
        table.add_column("computed by mrkit", overflow="fold")
        table.add_column("printed solution", overflow="fold")
        table.add_row(escape(_format_answer(r.answer)), escape(_format_answer(r.part.book)))
        console.print(table)
        if r.part.note:
            console.print(f"note: {escape(r.part.note)}", style="italic")
    if omitted:
        console.print("\nLeft out, not computable from the text:")
        for o in omitted:
            console.print(f"  {o.id}: {o.reason}")
    counts: dict[str, int] = {}
    for r in results:
        counts[r.status] = counts.get(r.status, 0) + 1
    summary = [f"{len(results)} parts"] + [f"{v} {k}" for k, v in sorted(counts.items())]
    if omitted:
        summary.append(f"{len(omitted)} left out (not computable from the text)")
    console.print("\n" + ", ".join(summary))


def _exercises(args: argparse.Namespace) -> int:
    from . import exercises
    from ._optional import available, missing_message

    if args.view and not available("viser"):
        print(f"mrkit: {missing_message('viser', 'exercises --view')}", file=sys.stderr)
        return 2
    if args.plots and not available("matplotlib"):
        # Checked before the exercises are computed, not after.
        print(f"mrkit: {missing_message('matplotlib', 'exercises --plots')}", file=sys.stderr)
        return 2

    parts = exercises.load()
    chosen = _select(parts, args.chapter, args.id)
    omitted = sorted(
        _select(exercises.OMITTED, args.chapter, args.id), key=lambda o: _sort_key(o.id)
    )
    if not chosen and not omitted:
        print("no exercise part matches the selection", file=sys.stderr)
        return 2
    results = [exercises.evaluate(p) for p in chosen]
    if args.plots:
        _write_plots(results, Path(args.plots))
    if args.json:
        doc = {
            r.part.id: {
                "title": r.part.title,
                "answer": exercises.to_json_value(r.answer),
                "book": exercises.to_json_value(r.part.book),
                "status": r.status,
                "note": r.part.note,
            }
            for r in results
        }
        json.dump(doc, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        _report(results, omitted, sys.stdout)
    if args.view:
        from .viewer.exercises import view_parts

        if not view_parts(chosen, out=sys.stderr if args.json else sys.stdout):
            print("the selected exercise parts build no open chain to view", file=sys.stderr)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    try:
        status = _main(argv)
        sys.stdout.flush()
        return status
    except BrokenPipeError:
        # The reader of our stdout has gone (`mrkit exercises --json | head`). Point stdout at
        # /dev/null so that the interpreter's final flush does not raise again, and stop.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1


def _main(argv: Sequence[str] | None) -> int:
    from . import __version__

    parser = argparse.ArgumentParser(prog="mrkit", description="mrkit command line")
    parser.add_argument("--version", action="version", version=f"mrkit {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    ex = sub.add_parser("exercises", help="solve the book's practice exercises")
    ex.add_argument("--chapter", type=int, help="only this chapter (2, 3, 4, 5, 6, 8, 9, 11)")
    ex.add_argument(
        "--id", action="append", help="only this part or exercise (e.g. 3.4d or 3.4); repeatable"
    )
    ex.add_argument("--json", action="store_true", help="write one JSON object to stdout")
    ex.add_argument("--plots", metavar="DIR", help="also write the exercises' figures as PNG files")
    ex.add_argument(
        "--view", action="store_true", help="open the parts' robots in the 3D viewer (browser)"
    )
    from .mobile import cli as mobile_cli

    mobile_cli.add_parser(sub)
    args = parser.parse_args(argv)
    if args.command == "exercises":
        return _exercises(args)
    if args.command == "youbot":
        return mobile_cli.run_command(args)
    return 2  # pragma: no cover


if __name__ == "__main__":
    sys.exit(main())
