"""Headless drawings of planar grasps (mrkit.grasp.plot_grasp)."""

from __future__ import annotations

import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mrkit import grasp

SQ = [[0, 0], [1, 0], [1, 1], [0, 1]]


def test_plot_frictionless_form_closure_has_no_regions():
    fig = grasp.plot_grasp(
        [[0.3, 0.0], [1.0, 0.7], [0.7, 1.0], [0.0, 0.3]],
        [[0, 1], [-1, 0], [0, -1], [1, 0]],
        body=SQ,
        title="form closure",
    )
    ax = fig.axes[0]
    gids = {a.get_gid() for a in ax.patches} | {a.get_gid() for a in ax.collections}
    assert "body" in gids and "contacts" in gids and not {"region +", "region -"} & gids
    assert ax.get_title() == "form closure"
    plt.close(fig)


def test_plot_regions_match_labelled_regions(tmp_path):
    pts, nrm = [[0.2, 0.0], [0.8, 0.0]], [[0, 1], [0, 1]]
    fig = grasp.plot_grasp(pts, nrm, mu=0.2, body=SQ, bounds=(-2, -2, 3, 3))
    ax = fig.axes[0]
    drawn = {a.get_gid(): a for a in ax.patches}
    E = np.vstack([grasp.friction_cone(n, 0.2) for n in nrm])
    ref = grasp.labelled_regions(np.repeat(pts, 2, axis=0), E, (-2, -2, 3, 3))
    for sign in "+-":
        assert np.allclose(drawn[f"region {sign}"].get_xy()[:-1], ref[sign])
    assert {c.get_gid() for c in ax.collections} >= {"cone 0", "cone 1"}
    fig.savefig(tmp_path / "grasp.png")
    assert (tmp_path / "grasp.png").stat().st_size > 0
    plt.close(fig)


def test_plot_rejects_spatial_and_names_the_extra_when_matplotlib_is_missing(monkeypatch):
    with pytest.raises(ValueError, match="points: plot_grasp draws planar grasps"):
        grasp.plot_grasp(np.eye(3), -np.eye(3))
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    with pytest.raises(ImportError, match='pip install "mrkit\\[plot\\]"'):
        grasp.plot_grasp([[0.0, 0.0]], [[0.0, 1.0]])
