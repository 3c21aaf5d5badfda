"""Matplotlib off screen, and a figure as a base64 PNG for a self-contained HTML report."""

from __future__ import annotations

import base64
import io


def pyplot():
    """``matplotlib.pyplot`` on the non-interactive Agg backend (imported on first use)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def png_base64(fig, dpi: int = 100) -> str:
    """The figure as a base64 PNG at ``dpi`` [dots per inch]; the figure is closed.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to encode.
    dpi : int
        Resolution of the PNG.
    """
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    pyplot().close(fig)
    return base64.b64encode(buffer.getvalue()).decode()
