"""Figures of the report: SVG embedded in the HTML, high-resolution PNG in the PDF.

The HTML report is self-contained: each SVG is embedded as a ``data:`` URI in an ``<img>`` (so that
the ids inside one matplotlib SVG cannot collide with those of another, as they could if inlined).
The PDF uses the PNG twin of the same figure, referenced by file URI; its resolution at the printed
width is checked against a minimum so that a low-resolution raster cannot slip into the PDF. Both
media print a figure at its natural width (capped at the text width).
"""

from __future__ import annotations

import base64
from dataclasses import dataclass, field
from pathlib import Path

from sim.reporting.inputs import ReportInputError, check_svg, png_info

CM_PER_INCH = 2.54
DPI_TOLERANCE = 0.5  # the PNG pHYs chunk stores pixels per metre, so 200 dpi reads as 199.9996


@dataclass
class Figure:
    """A captioned figure made of an SVG (screen) and a PNG (print) of the same plot."""

    label: str
    caption: str
    svg: Path
    png: Path
    alt: str = ""
    number: int | str = 0
    width_cm: float = 0.0
    kind: str = field(default="figure", init=False)

    def check(self, text_width_cm: float, min_dpi: float) -> float:
        """Check both files, fix the printed width and return the PNG's dpi at that width.

        A figure is printed at its natural size (PNG pixels / the dpi stored in the file), so that
        its lettering keeps the size it was drawn with, but never wider than the text; a PNG that
        does not state its dpi is printed at the text width. Raises :class:`ReportInputError`
        naming the file if either is unreadable or the PNG would print below ``min_dpi``.
        """
        check_svg(self.svg)
        width_px, _height_px, dpi = png_info(self.png)
        natural_cm = width_px / dpi * CM_PER_INCH if dpi else text_width_cm
        self.width_cm = min(natural_cm, text_width_cm)
        effective = width_px / (self.width_cm / CM_PER_INCH)
        if effective < min_dpi - DPI_TOLERANCE:
            raise ReportInputError(
                f"PNG figure {self.png} is {width_px} px wide: {effective:.0f} dpi at its printed "
                f"width of {self.width_cm:.1f} cm, below the minimum of {min_dpi:.0f} dpi "
                "(report.min_png_dpi); save it at a higher dpi"
            )
        return effective

    def svg_data_uri(self) -> str:
        """The SVG as a base64 ``data:`` URI (for the self-contained HTML)."""
        data = base64.b64encode(check_svg(self.svg).encode("utf-8")).decode("ascii")
        return f"data:image/svg+xml;base64,{data}"

    def png_uri(self) -> str:
        """The PNG as an absolute ``file://`` URI (for weasyprint)."""
        return self.png.resolve().as_uri()
