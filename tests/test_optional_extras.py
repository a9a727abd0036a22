"""A missing optional package names the extra that installs it (README, "Extras")."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import mrkit
from mrkit.control.analysis import ErrorDynamics, plot_step_response
from mrkit.plot_trajectory import plot_time_scaling


def hide(monkeypatch: pytest.MonkeyPatch, top: str) -> None:
    """Make `import top` (and its submodules) fail as if the package were not installed."""
    for name in [m for m in sys.modules if m == top or m.startswith(top + ".")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, top, None)


def two_link() -> mrkit.OpenChain:
    M = np.eye(4)
    M[0, 3] = 2.0
    return mrkit.OpenChain.from_axes(M, [[0, 0, 1], [0, 0, 1]], [[0, 0, 0], [1, 0, 0]])


PLOT = 'needs matplotlib: pip install "mrkit\\[plot\\]"'


def test_chain_plot_without_matplotlib(monkeypatch: pytest.MonkeyPatch) -> None:
    hide(monkeypatch, "matplotlib")
    hide(monkeypatch, "mpl_toolkits")
    with pytest.raises(ModuleNotFoundError, match="^drawing a chain " + PLOT) as e:
        two_link().plot([0.1, 0.2])
    assert e.value.name == "matplotlib"
    with pytest.raises(ModuleNotFoundError, match=PLOT):
        mrkit.plot.animate(two_link(), np.zeros((3, 2)), "out.gif")


def test_other_plots_without_matplotlib(monkeypatch: pytest.MonkeyPatch) -> None:
    hide(monkeypatch, "matplotlib")
    with pytest.raises(ModuleNotFoundError, match="^mrkit's trajectory plots " + PLOT):
        plot_time_scaling(mrkit.trajectory.cubic(1.0))
    with pytest.raises(ModuleNotFoundError, match="^mrkit's control plots " + PLOT):
        plot_step_response(ErrorDynamics([1.0, 2.0, 1.0]))


def test_transfer_function_without_python_control(monkeypatch: pytest.MonkeyPatch) -> None:
    hide(monkeypatch, "control")
    with pytest.raises(
        ModuleNotFoundError,
        match='^ErrorDynamics.transfer_function needs control: pip install "mrkit\\[control\\]"',
    ):
        ErrorDynamics([1.0, 2.0, 1.0]).transfer_function()


def test_with_the_packages_installed_nothing_changes() -> None:
    import matplotlib

    matplotlib.use("Agg")
    fig = two_link().plot([0.1, 0.2])
    assert fig.axes
    assert ErrorDynamics([1.0, 2.0, 1.0]).transfer_function() is not None
