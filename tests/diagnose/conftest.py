"""Helpers for the recording tests: small CSV tables and schema datasets written by hand."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr


@pytest.fixture
def write_csv(tmp_path: Path):
    """Write ``lines`` (strings) as a CSV file and return its path."""

    def write(lines: list[str], name: str = "run.csv") -> Path:
        path = tmp_path / name
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
        return path

    return write


def vehicle_dataset(n: int = 250, step: float = 0.04) -> xr.Dataset:
    """A schema dataset in non-SI units: 90 km/h, 0.1 g, 4 kN on two wheels, 25 Hz."""
    time = np.arange(n) * step
    return xr.Dataset(
        {"vx": ("time", np.full(n, 90.0), {"units": "km/h"}),
         "ax": ("time", np.full(n, 0.1), {"units": "g"}),
         "Fz": (("time", "wheel"), np.full((n, 2), 4.0), {"units": "kN"})},
        coords={"time": ("time", time, {"units": "s"}), "wheel": ("wheel", ["LF", "RR"])})
