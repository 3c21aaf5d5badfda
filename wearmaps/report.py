"""Plots of a wear run and the self-contained HTML report."""

from __future__ import annotations

import base64
import html
import io
from pathlib import Path

import numpy as np
import xarray as xr

from parrt.files import atomic_output


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _png(fig) -> str:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100)
    _pyplot().close(fig)
    return base64.b64encode(buffer.getvalue()).decode()


def transverse_profiles(results: xr.Dataset) -> str:
    """Worn depth across the tread for every wheel (PNG, base64)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    y = results["y"].values * 1e3
    for wheel in results["wheel"].values:
        ax.plot(y, results["transverse_profile"].sel(wheel=wheel).values * 1e9, marker=".",
                label=str(wheel))
    ax.set_xlabel("lateral position y [mm] (ISO: + left)")
    ax.set_ylabel("worn depth, mean around [nm]")
    ax.set_title("transverse worn profiles")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return _png(fig)


def wear_maps(results: xr.Dataset) -> str:
    """Worn depth over the rolling surface (theta, y) of every wheel (PNG, base64)."""
    plt = _pyplot()
    wheels = list(results["wheel"].values)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True, sharey=True)
    depth = results["wear_depth"].values * 1e9
    top = float(depth.max()) or 1.0
    for ax, wheel in zip(axes.ravel(), wheels, strict=False):
        image = ax.pcolormesh(results["y"].values * 1e3, np.degrees(results["theta"].values),
                              depth[wheels.index(wheel)], vmin=0.0, vmax=top, shading="nearest",
                              cmap="magma")
        ax.set_title(str(wheel))
        ax.set_xlabel("y [mm]")
        ax.set_ylabel("theta [deg]")
    fig.colorbar(image, ax=axes, label="worn depth [nm]")
    return _png(fig)


def section_bars(results: xr.Dataset) -> str:
    """Mass lost per track section and wheel (PNG, base64)."""
    plt = _pyplot()
    sections = list(results["section"].values)
    wheels = list(results["wheel"].values)
    fig, ax = plt.subplots(figsize=(9, 4))
    width = 0.8 / len(wheels)
    x = np.arange(len(sections))
    for k, wheel in enumerate(wheels):
        ax.bar(x + (k - (len(wheels) - 1) / 2) * width,
               results["mass_loss"].sel(wheel=wheel).values * 1e6, width, label=str(wheel))
    ax.set_xticks(x, sections)
    ax.set_ylabel("mass lost [mg]")
    ax.set_title("tread mass lost per track section")
    ax.legend()
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    return _png(fig)


def write_report(results: xr.Dataset, path: str | Path, title: str, summary_rows: list[dict],
                 extra_images: dict[str, str]) -> Path:
    """Write the self-contained HTML report (images embedded)."""
    rows = "".join(
        "<tr>" + "".join(f"<td>{html.escape(str(v))}</td>" for v in row.values()) + "</tr>"
        for row in summary_rows)
    head = "".join(f"<th>{html.escape(k)}</th>" for k in summary_rows[0]) if summary_rows else ""
    images = {
        "Transverse worn profiles": transverse_profiles(results),
        "Wear maps over the rolling surface": wear_maps(results),
        "Mass lost per track section": section_bars(results),
        **extra_images,
    }
    figures = "".join(f"<h2>{html.escape(name)}</h2><img src='data:image/png;base64,{data}'/>"
                      for name, data in images.items())
    notes = "".join(f"<li>{html.escape(str(k))}: {html.escape(str(v))}</li>"
                    for k, v in results.attrs.items() if k.startswith("note_"))
    page = f"""<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:auto}}table{{border-collapse:collapse}}
td,th{{border:1px solid #999;padding:4px 8px;text-align:right}}img{{max-width:100%}}</style>
</head><body><h1>{html.escape(title)}</h1>
<table><tr>{head}</tr>{rows}</table><ul>{notes}</ul>{figures}</body></html>"""
    path = Path(path)
    with atomic_output(path) as temporary:
        temporary.write_text(page, encoding="utf-8")
    return path
