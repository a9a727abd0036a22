"""The exercise book's command line: JSON format, statuses and notes, plain and rich reports."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys

import pytest

from mrkit import exercises
from mrkit.cli import main

STATUSES = {"agrees", "differs", "no printed value"}


@pytest.fixture(scope="module")
def book() -> dict:
    out = subprocess.run(
        [sys.executable, "-m", "mrkit", "exercises", "--json"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return json.loads(out)


def test_json_document_shape(book: dict) -> None:
    assert book, "no exercise part was run"
    for pid, entry in book.items():
        assert re.fullmatch(r"\d+\.\d+[a-z]?", pid), pid
        assert set(entry) == {"title", "answer", "book", "status", "note"}
        assert entry["status"] in STATUSES
        assert isinstance(entry["answer"], dict) and entry["answer"]


def test_every_differing_part_explains_itself(book: dict) -> None:
    for pid, entry in book.items():
        if entry["status"] == "differs":
            assert len(entry["note"]) > 20, (
                f"{pid} differs from the printed solution without a note"
            )


def test_every_printed_value_is_compared_with_a_computed_one() -> None:
    # The status compares printed and computed values by name; a printed name the part does not
    # compute would make the comparison fail silently as "differs", so every one must exist.
    for p in exercises.load().values():
        if p.book:
            ans = p.compute()
            assert set(p.book) <= set(ans), (
                f"{p.id}: printed names {set(p.book) - set(ans)} not computed"
            )


def test_chapter_2_grubler(book: dict) -> None:
    assert book["2.1"]["answer"]["dof"] == 3
    assert book["2.2a"]["answer"]["dof"] == 18
    assert book["2.2b"]["answer"]["dof"] == 16


def test_selection_and_plain_report(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["exercises", "--id", "2.2"]) == 0
    out = capsys.readouterr().out
    assert "2.2a" in out and "2.2b" in out and "2.1 " not in out
    assert main(["exercises", "--id", "9.99"]) == 2


def test_console_script_installed() -> None:
    assert shutil.which("mrkit") or (sys.prefix and shutil.which("mrkit", path=f"{sys.prefix}/bin"))


def test_version_comes_from_the_package(capsys: pytest.CaptureFixture[str]) -> None:
    import mrkit

    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    assert capsys.readouterr().out.strip() == f"mrkit {mrkit.__version__}"


def test_a_closed_pipe_ends_quietly() -> None:
    # `mrkit exercises --json | head -c 20`: the reader stops after 20 bytes.
    proc = subprocess.Popen(
        [sys.executable, "-m", "mrkit", "exercises", "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert proc.stdout is not None and proc.stderr is not None
    assert len(proc.stdout.read(20)) == 20
    proc.stdout.close()
    err = proc.stderr.read().decode()
    proc.stderr.close()
    assert proc.wait(timeout=300) == 1
    assert "Traceback" not in err and "BrokenPipeError" not in err, err


def test_plots_without_matplotlib_stop_before_computing(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    for name in [m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "matplotlib", None)

    def no_evaluation(part):  # type: ignore[no-untyped-def]
        raise AssertionError(f"{part.id} computed before the missing package was reported")

    monkeypatch.setattr(exercises, "evaluate", no_evaluation)
    assert main(["exercises", "--chapter", "9", "--plots", "figures"]) == 2
    err = capsys.readouterr().err
    assert err.strip() == 'mrkit: exercises --plots needs matplotlib: pip install "mrkit[plot]"'
