"""Print the tables of a benchmark result (``benchmarks/run.py``'s JSON) as Markdown.

Used to refresh ``docs/performance.md`` and the README after ``make bench``::

    .venv/bin/python benchmarks/to_markdown.py [benchmarks/results/latest.json]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from run import fmt_ratio, fmt_t


def operations_table(ops: list[dict]) -> str:
    rows = [
        "| operation | robot | mrkit | drop-in | reference | Pinocchio | mrkit / Pinocchio "
        "| reference / drop-in |",
        "|---|---|---:|---:|---:|---:|---:|---:|",
    ]
    for o in ops:
        s = o["seconds"]
        star = set(o.get("scaled", []))

        def cell(k: str) -> str:
            return fmt_t(s.get(k)) + ("\\*" if k in star else "")

        rows.append(
            f"| {o['op']} | {o['robot']} | {cell('mrkit')} | {cell('drop-in')} | "
            f"{cell('reference')} | {cell('pinocchio')} | {fmt_ratio(o.get('mrkit/pinocchio'))} "
            f"| {fmt_ratio(o.get('reference/drop-in'))} |"
        )
    return "\n".join(rows)


def dropin_table(rows_in: list[dict]) -> str:
    rows = ["| function | drop-in | reference | speed-up | target |", "|---|---:|---:|---:|---:|"]
    for d in rows_in:
        ok = "✓" if d["speedup"] >= d["target"] else "✗"
        rows.append(
            f"| {d['function']} | {fmt_t(d['drop-in'])} | {fmt_t(d['reference'])} | "
            f"{fmt_ratio(d['speedup'])}× | {d['target']}× {ok} |"
        )
    return "\n".join(rows)


def main() -> None:
    path = (
        Path(sys.argv[1])
        if len(sys.argv) > 1
        else Path(__file__).parent / "results" / "latest.json"
    )
    d = json.loads(path.read_text())
    print(operations_table(d["operations"]))
    print()
    print(dropin_table(d["dropin"]))


if __name__ == "__main__":
    main()
