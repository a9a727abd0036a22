"""Drawings of planar grasps: the body, contacts, normals, friction cones and labelled regions.

matplotlib is imported only when something is drawn (``pip install "mrkit[plot]"``); nothing
here calls ``plt.show()``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidInputError
from . import _checks
from .friction import friction_cone
from .moment_labels import labelled_regions

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["plot_grasp"]


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        raise ImportError(
            'mrkit.grasp.plot_grasp needs matplotlib: pip install "mrkit[plot]"'
        ) from None
    return plt


def plot_grasp(
    points: ArrayLike,
    normals: ArrayLike,
    mu: ArrayLike = 0.0,
    *,
    body: ArrayLike | None = None,
    labels: bool = True,
    bounds: ArrayLike | None = None,
    arrow: float | None = None,
    ax: Any = None,
    title: str | None = None,
) -> Figure:
    """Draw a planar grasp: body polygon, contacts, normals, friction cones and labelled regions.

    The labelled regions are those of :func:`mrkit.grasp.labelled_regions` for the friction-cone
    edges (with ``mu = 0`` the contact normals, i.e. the feasible rotation centres of section
    12.1.6): ``'+'`` filled blue, ``'-'`` filled red. Artists carry gids ``'body'``,
    ``'contacts'``, ``'cone i'``, ``'region +'``, ``'region -'``.

    Parameters
    ----------
    points, normals : (k, 2) array_like
        Contacts, normals pointing into the body.
    mu : float or (k,) array_like
        Friction coefficients (0: frictionless, normals drawn alone).
    body : (m, 2) array_like, optional
        The body's outline (a closed polygon).
    labels : bool
        Whether to draw the labelled regions.
    bounds : (x_min, y_min, x_max, y_max), optional
        Drawing box (default: the contacts and body with a margin).
    arrow : float, optional
        Length of the drawn normals and cone edges (default: a fifth of the box size).
    ax : matplotlib Axes, optional
    title : str, optional

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> from mrkit.grasp import plot_grasp
    >>> fig = plot_grasp([[-1.0, 0.0], [1.0, 0.0]], [[0, 1], [0, 1]], mu=0.3,
    ...                  body=[[-1, 0], [1, 0], [1, 1], [-1, 1]])
    >>> sorted(a.get_gid() for a in fig.axes[0].patches)
    ['body', 'region +', 'region -']
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    p, n = _checks.contacts(points, normals)
    if p.shape[1] != 2:
        raise InvalidInputError(
            f"points: plot_grasp draws planar grasps, expected (k, 2), got {p.shape}"
        )
    mus = _checks.friction(mu, p.shape[0])
    outline = None
    if body is not None:
        outline = _checks.as_float(body, "body")
        if outline.ndim != 2 or outline.shape[1] != 2 or outline.shape[0] < 3:
            raise InvalidInputError(
                f"body: expected an (m, 2) polygon with m >= 3, got {outline.shape}"
            )
    if bounds is None:
        pts = p if outline is None else np.vstack([p, outline])
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        pad = 0.5 * max(float(np.max(hi - lo)), 1e-9)
        box = np.array([lo[0] - pad, lo[1] - pad, hi[0] + pad, hi[1] + pad])
    else:
        box = _checks.as_float(bounds, "bounds")
    size = float(max(box[2] - box[0], box[3] - box[1])) if box.shape == (4,) else 1.0
    length = arrow if arrow is not None else 0.2 * size

    plt = _pyplot()
    from matplotlib.patches import Polygon

    if ax is None:
        fig = plt.figure(figsize=(5, 5))
        ax = fig.add_subplot()
    edges = [friction_cone(n[i], float(mus[i]), 8) for i in range(p.shape[0])]
    if labels:
        E = np.vstack(edges)
        P = np.repeat(p, [e.shape[0] for e in edges], axis=0)
        regions = labelled_regions(P, E, box)
        for lab, color in (("+", "tab:blue"), ("-", "tab:red")):
            poly = regions[lab]
            if poly.shape[0]:
                ax.add_patch(
                    Polygon(poly, closed=True, alpha=0.25, color=color, gid=f"region {lab}")
                )
                c = poly.mean(axis=0)
                ax.text(c[0], c[1], lab, ha="center", va="center", fontsize=16, color=color)
    if outline is not None:
        ax.add_patch(Polygon(outline, closed=True, fill=False, lw=2, color="k", gid="body"))
    for i, E in enumerate(edges):
        d = E / np.linalg.norm(E, axis=1, keepdims=True) * length
        segs = [np.array([p[i], p[i] + e]) for e in d]
        from matplotlib.collections import LineCollection

        ax.add_collection(LineCollection(segs, colors="tab:green", gid=f"cone {i}"))
        ax.annotate(
            "", xy=p[i] + n[i] * length, xytext=p[i], arrowprops={"arrowstyle": "->", "color": "k"}
        )
    ax.scatter(p[:, 0], p[:, 1], color="k", zorder=3, gid="contacts")
    ax.set_xlim(box[0], box[2])
    ax.set_ylim(box[1], box[3])
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)
    return ax.figure
