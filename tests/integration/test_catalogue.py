"""The catalogue a newcomer reads: `parrt list`, `parrt --version`, docs/parameters.md, options."""

from __future__ import annotations

from importlib.metadata import version
from pathlib import Path

import numpy as np
import xarray as xr

from scenarios.catalogue import parameter_reference, registries
from scenarios.cli import main
from toolbox.files import write_netcdf

ROOT = Path(__file__).resolve().parents[2]


def test_parameter_reference_page_is_current():
    page = (ROOT / "docs" / "parameters.md").read_text(encoding="utf-8")
    assert page == parameter_reference(), (
        "docs/parameters.md is out of date: python -m scenarios.catalogue > docs/parameters.md")


def test_parameter_reference_names_every_tyre_and_vehicle_parameter():
    from parrt.parameters import PARAMETERS as TYRE
    from vehicle.parameters import PARAMETERS as VEHICLE

    page = parameter_reference()
    for name, parameter in {**TYRE, **VEHICLE}.items():
        assert f"| `{name}`" in page, name
        assert f"`{parameter.unit}`" in page


def test_list_shows_every_registered_entry(capsys):
    assert main(["list"]) == 0
    shown = " ".join(capsys.readouterr().out.split())
    for registry in registries().values():
        for name in registry.names():
            assert name in shown, name


def test_version_is_the_installed_one(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"parrt {version('parrt')}"


def test_workers_below_one_is_a_usage_error_on_every_command(tmp_path):
    for command in (["run", "x.yaml"], ["drive", "x.yaml"], ["testrig", "x.yaml"],
                    ["route", "x.csv", "--map", "m.nc"]):
        assert main([*command, "-o", str(tmp_path / "o"), "--workers", "0"]) == 2, command


def test_compressed_netcdf_reads_back_bit_for_bit_and_smaller(tmp_path):
    rng = np.random.default_rng(1)
    # a smooth field, as wear maps and histories are, plus exact zeros (unworn brushes)
    field = np.outer(np.sin(np.linspace(0.0, 3.0, 400)), np.linspace(0.0, 1.0, 20))
    field[::3] = 0.0
    data = xr.Dataset({"wear": (("theta", "y"), field, {"units": "kg"}),
                       "noise": ("time", rng.normal(size=100), {"units": "1"}),
                       "label": ("wheel", np.array(["LF", "RF"]))},
                      coords={"time": np.arange(100) * 0.01})
    plain = tmp_path / "plain.nc"
    data.to_netcdf(plain)
    packed = write_netcdf(data, tmp_path / "packed.nc")
    with xr.open_dataset(packed) as back:
        for name in data.variables:
            assert np.array_equal(back[name].values, data[name].values), name
    assert packed.stat().st_size < plain.stat().st_size
