"""Plots of a wear run and the self-contained HTML report."""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np
import xarray as xr

from toolbox.figures import png_base64, pyplot
from toolbox.files import atomic_output


def transverse_profiles(results: xr.Dataset) -> str:
    """Worn depth across the tread for every wheel (PNG, base64)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    y = results["y"].values * 1e3
    for wheel in results["wheel"].values:
        ax.plot(y, results["rubber_depth_profile"].sel(wheel=wheel).values * 1e6, marker=".",
                label=str(wheel))
    ax.set_xlabel("lateral position y [mm] (ISO: + left)")
    ax.set_ylabel("worn rubber depth, mean around [µm]")
    ax.set_title("transverse worn profiles")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return png_base64(fig)


def wear_maps(results: xr.Dataset) -> str:
    """Worn depth over the rolling surface (theta, y) of every wheel (PNG, base64)."""
    return png_base64(wear_map_figure(results))


def wear_map_figure(results: xr.Dataset):
    """The figure of :func:`wear_maps`: one panel per wheel run, a shared colour scale."""
    plt = pyplot()
    wheels = list(results["wheel"].values)
    # one panel per wheel that was run: 1 x n up to two wheels, 2 x 2 beyond
    rows, columns = (1, len(wheels)) if len(wheels) <= 2 else (2, 2)
    fig, axes = plt.subplots(rows, columns, figsize=(5 * columns, 3.5 * rows + 0.5),
                             sharex=True, sharey=True, squeeze=False)
    depth = results["rubber_depth"].values * 1e6
    top = float(depth.max()) or 1.0
    shown = []
    for index, ax in enumerate(axes.ravel()):
        if index >= len(wheels):
            ax.remove()
            continue
        shown.append(ax)
        image = ax.pcolormesh(results["y"].values * 1e3, np.degrees(results["theta"].values),
                              depth[index], vmin=0.0, vmax=top, shading="nearest",
                              cmap="magma")
        ax.set_title(str(wheels[index]))
        ax.set_xlabel("y [mm]")
        ax.set_ylabel("theta [deg]")
    fig.colorbar(image, ax=shown, label="worn rubber depth [µm]")
    return fig


def section_bars(results: xr.Dataset) -> str:
    """Mass lost per track section and wheel (PNG, base64)."""
    plt = pyplot()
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
    return png_base64(fig)


def mileage_profiles(results: xr.Dataset) -> str:
    """Transverse worn profile of every wheel after the long mileage, with the profile
    feedback and (when compared) without, and below them the difference of the two, deeper
    downwards as above (PNG, base64); thin lines: earlier intervals."""
    plt = pyplot()
    wheels = list(results["wheel"].values)
    compared = "mileage_rubber_depth_profile_no_feedback" in results
    fig, axes = plt.subplots(2 if compared else 1, len(wheels),
                             figsize=(4.5 * len(wheels), 6.5 if compared else 4),
                             sharex=True, sharey="row", squeeze=False)
    y = results["y"].values * 1e3
    profiles = results["mileage_rubber_depth_profile"].values * 1e3
    km = results["mileage_distance"].values[-1] / 1e3
    feedback = results.attrs["mileage_profile_feedback"]
    for k, (ax, wheel) in enumerate(zip(axes[0], wheels, strict=True)):
        for earlier in profiles[:-1, k]:
            ax.plot(y, earlier, color="tab:blue", alpha=0.25, linewidth=0.8)
        ax.plot(y, profiles[-1, k], color="tab:blue", marker=".",
                label=f"{feedback} feedback")
        if compared:
            base = results["mileage_rubber_depth_profile_no_feedback"].values[-1, k] * 1e3
            ax.plot(y, base, color="tab:red", linestyle="--", marker=".", label="no feedback")
            below = axes[1, k]
            below.axhline(0.0, color="0.5", linewidth=0.8)
            below.plot(y, (profiles[-1, k] - base) * 1e3, color="tab:purple", marker=".")
            below.set_xlabel("lateral position y [mm] (ISO: + left)")
            below.grid(True, alpha=0.3)
        else:
            ax.set_xlabel("lateral position y [mm] (ISO: + left)")
        ax.set_title(f"{wheel} after {km:g} km")
        ax.grid(True, alpha=0.3)
    axes[0, 0].invert_yaxis()  # depth downwards, as the tread is worn (the row shares y)
    axes[0, 0].set_ylabel("worn rubber depth, mean around [mm]")
    axes[0, 0].legend()
    if compared:
        axes[1, 0].invert_yaxis()
        axes[1, 0].set_ylabel(f"{feedback} feedback minus none [um]")
    fig.tight_layout()
    return png_base64(fig)


def mileage_rows(results: xr.Dataset) -> list[dict[str, str]]:
    """Per wheel: mass lost and deepest row after the long mileage, with and without
    feedback."""
    rows = []
    compared = "mileage_mass_no_feedback" in results
    for k, wheel in enumerate(results["wheel"].values):
        profile = results["mileage_rubber_depth_profile"].values[-1, k]
        row = {"wheel": str(wheel),
               "mass lost [g]": f"{results['mileage_mass'].values[-1, k] * 1e3:.0f}",
               "deepest row [mm]": f"{profile.max() * 1e3:.2f}",
               "shallowest row [mm]": f"{profile.min() * 1e3:.2f}"}
        if "mileage_rms_fy_difference" in results:
            drift = results["mileage_rms_fy_difference"].values[:, k]
            row["RMS Fy difference to the car, first / last lap [N]"] = \
                f"{drift[0]:.0f} / {drift[-1]:.0f}"
        if compared:
            base = results["mileage_rubber_depth_profile_no_feedback"].values[-1, k]
            row.update({
                "no feedback: mass [g]":
                    f"{results['mileage_mass_no_feedback'].values[-1, k] * 1e3:.0f}",
                "no feedback: deepest [mm]": f"{base.max() * 1e3:.2f}",
                "no feedback: shallowest [mm]": f"{base.min() * 1e3:.2f}"})
        rows.append(row)
    return rows


def _table(rows: list[dict]) -> str:
    head = "".join(f"<th>{html.escape(k)}</th>" for k in rows[0]) if rows else ""
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(str(v))}</td>" for v in row.values()) + "</tr>"
        for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def wheel_order_note(wheels: list[str], rates: np.ndarray, left_share: float) -> str:
    """The report's sentence on which tyre wears most, against the curve direction.

    Parameters
    ----------
    wheels
        Wheel labels (some of LF, RF, LR, RR).
    rates
        Their rubber depth rates [mm/1000 km].
    left_share
        :func:`wearmaps.maps.left_curve_share` of the run [-].
    """
    rates = np.asarray(rates, dtype=float)
    ratio = dict(zip(wheels, rates / rates.max(), strict=True))
    most = wheels[int(np.argmax(rates))]
    side = "left" if left_share >= 0.5 else "right"
    share = left_share if side == "left" else 1.0 - left_share
    text = (f"{side}-hand curves carry {100 * share:.0f} % of the lateral acceleration over "
            f"distance; {most} wears most")
    outer = "RF" if side == "left" else "LF"
    if outer in ratio:
        text += (f"; the outer front of those curves, {outer}, is at {ratio[outer]:.2f} of it")
    fronts = [w for w in ("LF", "RF") if w in ratio]
    rears = [w for w in ("LR", "RR") if w in ratio]
    if fronts and rears:
        lowest_front = min(ratio[w] for w in fronts)
        highest_rear = max(ratio[w] for w in rears)
        relation = ("every front wears more than every rear" if lowest_front > highest_rear
                    else "a rear wears at least as much as a front")
        text += (f"; {relation} (least worn front {lowest_front:.2f}, most worn rear "
                 f"{highest_rear:.2f})")
    return text


def summary_row(wheel: str, wear_mass: np.ndarray, distance: float, rate: float,
                ratio: float, fy_difference: np.ndarray | None) -> dict[str, str]:
    """One wheel's line of the report's summary table.

    Parameters
    ----------
    wheel
        Its label.
    wear_mass
        Lost mass per brush over the lap [kg].
    distance
        Lap distance [m].
    rate
        Rubber depth rate [mm/1000 km]: what a tread-depth gauge on the ribs reads.
    ratio
        Rate over the most worn wheel's [-].
    fy_difference
        Brush tyre's Fy minus the car's over the chunks [N]; None in coupled mode, where the
        car drove on the brush tyre's own forces.
    """
    return {
        "wheel": wheel,
        "mass lost [mg]": f"{wear_mass.sum() * 1e6:.1f}",
        "per km [mg/km]": f"{wear_mass.sum() * 1e6 / distance * 1e3:.0f}",
        "rubber depth rate [mm/1000 km]": f"{rate:.3f}",
        "relative to most worn": f"{ratio:.2f}",
        "RMS Fy difference to vehicle [N]":
            "-" if fy_difference is None else f"{np.sqrt(np.mean(fy_difference ** 2)):.0f}",
    }


#: How the notes of a results file (attributes ``note_*``) are headed for a reader.
NOTE_LABELS = {
    "note_coupling": "How the car and the tyres were coupled",
    "note_grid": "Brush grid",
    "note_lap": "Lap",
    "note_not_drivable": "Sections the car could not drive as the track asks",
    "note_ratios": "Depth rate of each wheel relative to the most worn",
    "note_wheel_order": "Which wheel wears most",
    "note_mileage": "Long mileage",
}


def note_label(key: str) -> str:
    """A reader's heading for the note attribute ``key``."""
    return NOTE_LABELS.get(key, key.removeprefix("note_").replace("_", " ").capitalize())


def write_report(results: xr.Dataset, path: str | Path, title: str, summary_rows: list[dict],
                 extra_images: dict[str, str]) -> Path:
    """Write the self-contained HTML report (images embedded)."""
    images = {
        "Transverse worn profiles": transverse_profiles(results),
        "Wear maps over the rolling surface": wear_maps(results),
        "Mass lost per track section": section_bars(results),
        **extra_images,
    }
    figures = "".join(f"<h2>{html.escape(name)}</h2><img src='data:image/png;base64,{data}'/>"
                      for name, data in images.items())
    if "mileage_rubber_depth_profile" in results:
        km = results["mileage_distance"].values[-1] / 1e3
        figures = (f"<h2>Long mileage: {km:g} km</h2>{_table(mileage_rows(results))}"
                   f"<img src='data:image/png;base64,{mileage_profiles(results)}'/>") + figures
    notes = "".join(f"<li><b>{html.escape(note_label(k))}:</b> {html.escape(str(v))}</li>"
                    for k, v in results.attrs.items() if k.startswith("note_"))
    page = f"""<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:auto}}table{{border-collapse:collapse}}
td,th{{border:1px solid #999;padding:4px 8px;text-align:right}}img{{max-width:100%}}</style>
</head><body><h1>{html.escape(title)}</h1>
<p>Coupling mode: {html.escape(str(results.attrs["coupling"]))}</p>
{_table(summary_rows)}<ul>{notes}</ul>{figures}</body></html>"""
    path = Path(path)
    with atomic_output(path) as temporary:
        temporary.write_text(page, encoding="utf-8")
    return path
