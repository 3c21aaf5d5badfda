"""Plots of the tyre's characterisation: friction circle (Fy-Fx) and Mz-Fx (figures 5-6 of 002)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _nearest(values: np.ndarray, wanted: float) -> int:
    return int(np.argmin(np.abs(values - wanted)))


def combined_slip_diagram(table: xr.Dataset, variable: str, path: str | Path,
                          loads: tuple[float, ...] = (3000.0, 4500.0, 6000.0)) -> Path:
    """Draw the Fy-Fx friction circle (``variable="Fy"``) or the Mz-Fx diagram ("Mz").

    Each curve holds the slip angle and sweeps the slip ratio, as in seed 002's figures 5-6;
    loads missing from the table are drawn at the nearest tabulated load.

    Parameters
    ----------
    table
        A tyre table (:func:`parrt.datasets.tyre_table_dataset`).
    variable
        ``"Fy"`` or ``"Mz"``, drawn against Fx.
    path
        Image file to write.
    loads
        Vertical loads of the curves [N].
    """
    plt = _pyplot()
    zero_camber = _nearest(table["camber"].values, 0.0)
    fz_values = table["fz"].values
    angles = table["slip_angle"].values
    fig, axes = plt.subplots(1, len(loads), figsize=(4.2 * len(loads), 4.2), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, load in zip(axes, loads, strict=True):
        f = _nearest(fz_values, load)
        for a, angle in enumerate(angles):
            if angle < 0.0:
                continue
            fx = table["Fx"].values[:, a, f, zero_camber]
            y = table[variable].values[:, a, f, zero_camber]
            ax.plot(fx, y, marker=".", label=f"{np.degrees(angle):.0f} deg")
        ax.set_title(f"Fz = {fz_values[f]:.0f} N")
        ax.set_xlabel("Fx [N]")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("Fy [N]" if variable == "Fy" else "Mz [N m]")
    axes[-1].legend(title="slip angle", fontsize=8)
    kind = "friction circle" if variable == "Fy" else "aligning moment"
    fig.suptitle(f"{table.attrs.get('tyre_name', 'tyre')}: {kind} (slip ratio swept, camber 0, "
                 f"{float(table.attrs.get('rig_speed', 0.0)):.0f} m/s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110, format="png")
    plt.close(fig)
    return Path(path)


def pure_slip_curves(table: xr.Dataset, path: str | Path) -> Path:
    """Fy and Mz against slip angle and Fx against slip ratio at every load (camber 0).

    Parameters
    ----------
    table
        A tyre table (:func:`parrt.datasets.tyre_table_dataset`).
    path
        Image file to write.
    """
    plt = _pyplot()
    zero_camber = _nearest(table["camber"].values, 0.0)
    k0 = _nearest(table["slip_ratio"].values, 0.0)
    a0 = _nearest(table["slip_angle"].values, 0.0)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for f, load in enumerate(table["fz"].values):
        label = f"{load:.0f} N"
        degrees = np.degrees(table["slip_angle"].values)
        axes[0].plot(degrees, table["Fy"].values[k0, :, f, zero_camber], marker=".", label=label)
        axes[1].plot(degrees, table["Mz"].values[k0, :, f, zero_camber], marker=".", label=label)
        axes[2].plot(table["slip_ratio"].values, table["Fx"].values[:, a0, f, zero_camber],
                     marker=".", label=label)
    for ax, (xlabel, ylabel) in zip(axes, (("slip angle [deg]", "Fy [N]"),
                                           ("slip angle [deg]", "Mz [N m]"),
                                           ("slip ratio [-]", "Fx [N]")), strict=True):
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    axes[0].legend(title="Fz", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110, format="png")
    plt.close(fig)
    return Path(path)
