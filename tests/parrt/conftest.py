"""Shared fixtures of the tyre tests: the reference tyre and the analytic-limit tyre."""

from __future__ import annotations

from pathlib import Path

import pytest

from parrt.parameters import TyreParameters, load_tyre

ROOT = Path(__file__).resolve().parents[2]
REFERENCE_TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"


@pytest.fixture(scope="session")
def reference_tyre() -> TyreParameters:
    """The documented 195/65 R15 reference tyre."""
    return load_tyre(REFERENCE_TYRE)


@pytest.fixture(scope="session")
def analytic_tyre(reference_tyre: TyreParameters) -> TyreParameters:
    """The reference tyre reduced to the analytic brush model's assumptions: Coulomb friction
    with equal static and sliding coefficients, independent undamped brushes, parabolic pressure
    over a 140 mm patch."""
    return (reference_tyre.replace(neighbour_coupling=0.0, tan_delta=0.0)
            .with_law("friction", "coulomb", mu_s=1.0, mu_d=1.0)
            .with_law("footprint", "parabolic", half_length=0.07))


@pytest.fixture(scope="session")
def tyre(reference_tyre: TyreParameters) -> TyreParameters:
    """The reference tyre, under the name the kernel twin tests use."""
    return reference_tyre
