"""The shared plot style of every figure (colours, matplotlib rc, reproducible PNG + SVG)."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from sim.io import atomic_path

__all__ = [
    "OKABE_ITO",
    "PHASE_COLOURS",
    "PLATFORM_COLOURS",
    "STYLE",
    "platform_colour",
    "save_figure",
    "shades",
]

# Okabe & Ito (2008) colour-blind-safe palette.
OKABE_ITO = ("#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442", "#000000")
PHASE_COLOURS = {
    "ground": "#BBBBBB",
    "takeoff": "#E69F00",
    "hover_start": "#F0E442",
    "cruise": "#56B4E9",
    "hover_end": "#CC79A7",
    "landing": "#009E73",
    "hover": "#F0E442",
}
#: One colour per platform in every figure (the M100 family shares one).
PLATFORM_COLOURS = {
    "iris": "#0072B2",
    "typhoon_h480": "#E69F00",
    "octocopter": "#009E73",
    "m100": "#CC79A7",
}


def platform_colour(platform: str) -> str:
    """The platform's colour (``m100*`` platforms share the M100's; others grey)."""
    if platform.startswith("m100"):
        return PLATFORM_COLOURS["m100"]
    return PLATFORM_COLOURS.get(platform, "#555555")


def shades(colour: str, n: int) -> list[tuple[float, float, float]]:
    """``n`` shades of ``colour`` from light to full (the lightest still 45 % of the colour),
    for the payloads of one platform."""
    from matplotlib.colors import to_rgb

    r, g, b = to_rgb(colour)
    if n == 1:
        return [(r, g, b)]
    out = []
    for i in range(n):
        w = 0.45 + 0.55 * i / (n - 1)
        out.append((1 - w + w * r, 1 - w + w * g, 1 - w + w * b))
    return out


STYLE = {
    "font.size": 9,
    "axes.labelsize": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.grid": True,
    "grid.color": "#E5E5E5",
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.2,
    "svg.hashsalt": "uav-energy",
    "svg.fonttype": "none",
}


def save_figure(fig: plt.Figure, stem: str | os.PathLike[str], dpi: int) -> list[Path]:
    """Save ``fig`` as ``<stem>.png`` (``dpi``) and ``<stem>.svg``, atomically and reproducibly."""
    stem = Path(stem)
    out = []
    for ext, meta in (("png", {"Software": None}), ("svg", {"Date": None, "Creator": None})):
        target = stem.with_suffix(f".{ext}")
        with atomic_path(target) as tmp:
            fig.savefig(tmp, format=ext, dpi=dpi, metadata=meta, bbox_inches="tight")
        out.append(target)
    plt.close(fig)
    return out
