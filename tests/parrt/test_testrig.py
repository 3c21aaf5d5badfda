"""The test rig's TyreTable: layout, mirrored entries against the rig, cache reuse and
corruption."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from parrt.testrig import TableGrid, cached_table
from scenarios.cli import main

from .conftest import REFERENCE_TYRE

SMALL = TableGrid(slip_ratio=(-0.05, 0.0, 0.05), slip_angle_deg=(-3.0, 0.0, 3.0),
                  fz=(4500.0,), camber_deg=(-2.0, 0.0, 2.0))


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("cache")


@pytest.fixture(scope="module")
def table(reference_tyre, cache):
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("PARRT_CACHE_DIR", str(cache))
        data, from_cache = cached_table(reference_tyre, SMALL)
    assert not from_cache
    return data


def test_table_layout_and_units(table):
    assert table["Fy"].dims == ("slip_ratio", "slip_angle", "fz", "camber")
    assert table["Fx"].attrs["units"] == "N" and table["Mz"].attrs["units"] == "N m"
    assert table.attrs["Conventions"] == "CF-1.10"
    assert np.isfinite(table["Fy"].values).all()


MIRROR_GRID = TableGrid(slip_ratio=(-0.05, 0.05), slip_angle_deg=(-3.0, 0.0, 3.0),
                        fz=(4500.0,), camber_deg=(-2.0, 0.0, 2.0))
# (slip ratio, slip angle [deg], camber [deg]) of table entries filled by mirroring
MIRRORED_POINTS = ((0.05, -3.0, -2.0), (-0.05, -3.0, 0.0), (-0.05, 0.0, -2.0),
                   (-0.05, 3.0, -2.0))
# of the resultant force (Mz: three times this, relative): the two ways of reaching a point
# differ by the steady iteration's tolerance (measured up to 6e-4, and 1.2e-3 on Mz); 2 deg of
# camber with the wrong sign moves Fy by twice the camber thrust, about 300 N (77 N per deg,
# docs/tyre.md), 7 % of the resultant at zero slip angle
MIRROR_TOLERANCE = 2e-3


def test_mirrored_entries_are_what_the_rig_measures_there(reference_tyre):
    """The table's negative slip angles at zero camber and its negative cambers are mirror
    images of simulated points; the rig run directly at a few of them (negative slip angle,
    slip ratio and camber, from a fresh tyre) gives the same forces. A sign error on one
    side of the tyre (camber, slip angle, or the left-right layout of the grid) would change
    them by tens of per cent; the tolerance is the steady states' own convergence."""
    from parrt.model import TyreModel
    from parrt.rig import RigCondition, steady_state
    from parrt.testrig import characterise

    tyre = reference_tyre.replace(circumferential_pitch=0.01, lateral_rows=6)
    table = characterise(tyre, MIRROR_GRID)
    model = TyreModel(tyre)
    for kappa, alpha_deg, camber_deg in MIRRORED_POINTS:
        entry = table.sel(slip_ratio=kappa, slip_angle=np.radians(alpha_deg), fz=4500.0,
                          camber=np.radians(camber_deg), method="nearest")
        direct = steady_state(model, RigCondition(MIRROR_GRID.speed, np.radians(alpha_deg),
                                                  kappa, np.radians(camber_deg), 4500.0),
                              tolerance=2e-6)
        assert direct.converged
        scale = np.hypot(direct.fx, direct.fy)
        point = f"kappa {kappa}, alpha {alpha_deg} deg, camber {camber_deg} deg"
        assert float(entry["Fx"]) == pytest.approx(direct.fx, abs=MIRROR_TOLERANCE * scale), point
        assert float(entry["Fy"]) == pytest.approx(direct.fy, abs=MIRROR_TOLERANCE * scale), point
        assert float(entry["Mz"]) == pytest.approx(direct.mz, rel=3 * MIRROR_TOLERANCE), point


def test_signs_follow_iso(table):
    k0 = 1
    assert table["Fy"].values[k0, 2, 0, 1] < 0.0 < table["Mz"].values[k0, 2, 0, 1]
    assert table["Fx"].values[2, 1, 0, 1] > 0.0 > table["Fx"].values[0, 1, 0, 1]
    # camber thrust: positive camber (top leaning to -y) pushes towards -y
    assert table["Fy"].values[k0, 1, 0, 2] < 0.0


def test_relaxation_lengths_are_physical(table):
    assert 0.2 < float(table["relaxation_length_lateral"][0]) < 0.8


def test_cache_is_reused_and_a_corrupt_entry_rebuilt(reference_tyre, table, cache, monkeypatch):
    monkeypatch.setenv("PARRT_CACHE_DIR", str(cache))
    again, from_cache = cached_table(reference_tyre, SMALL)
    assert from_cache
    xr.testing.assert_identical(again.drop_attrs(), table.drop_attrs())
    (entry,) = cache.glob("tyre_table_*.nc")
    raw = bytearray(entry.read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    entry.write_bytes(bytes(raw))
    rebuilt, from_cache = cached_table(reference_tyre, SMALL)
    assert not from_cache
    np.testing.assert_allclose(rebuilt["Fy"].values, table["Fy"].values, rtol=1e-12)


def test_command_writes_table_and_plots(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PARRT_CACHE_DIR", str(tmp_path / "cache"))
    out = tmp_path / "out"
    code = main(["testrig", str(REFERENCE_TYRE), "-o", str(out), "--quick", "--loads", "4500",
                 "--workers", "1"])
    assert code == 0
    for name in ("tyre_table.nc", "friction_circle.png", "mz_fx.png", "pure_slip.png",
                 "summary.json"):
        assert (out / name).stat().st_size > 0
    assert not list(out.glob(".*"))
    assert "cornering stiffness" in capsys.readouterr().out


def test_worn_tyre_has_its_own_table(reference_tyre, tmp_path, monkeypatch):
    """A worn profile is part of the cache key and of the table's record, and the worn
    (shorter, stiffer) tread gives more side force at small slip."""
    monkeypatch.setenv("PARRT_CACHE_DIR", str(tmp_path))
    tiny = TableGrid(slip_ratio=(0.0,), slip_angle_deg=(-1.0, 0.0, 1.0), fz=(4500.0,),
                     camber_deg=(0.0,))
    worn_depth = np.full(int(reference_tyre["lateral_rows"]), 0.5 * reference_tyre["tread_depth"])
    new, _ = cached_table(reference_tyre, tiny)
    worn, from_cache = cached_table(reference_tyre, tiny, worn_depth=worn_depth)
    assert not from_cache and len(list(tmp_path.glob("tyre_table_*.nc"))) == 2
    assert cached_table(reference_tyre, tiny, worn_depth=worn_depth)[1]
    assert np.allclose(json.loads(worn.attrs["worn_depth_m"]), worn_depth)
    assert json.loads(new.attrs["worn_depth_m"]) == []
    side_new = -float(new["Fy"].sel(slip_angle=np.radians(1.0), method="nearest")[0, 0, 0])
    side_worn = -float(worn["Fy"].sel(slip_angle=np.radians(1.0), method="nearest")[0, 0, 0])
    assert side_worn > 1.02 * side_new


def test_a_tyre_worn_on_one_shoulder_is_characterised_on_both_sides(reference_tyre, tmp_path,
                                                                      monkeypatch):
    """Mirror symmetry (F(alpha, kappa, -gamma) = M F(-alpha, kappa, gamma)) holds for a tyre
    that is its own mirror image; one worn on one shoulder is not, so the negative slip angles
    and cambers of its table are simulated, not mirrored: they are the tyre's own, and the
    mirror image's side force at the opposite slip angle is another tyre's."""
    from parrt.testrig import characterise, characterise_camber, mirror_symmetric

    monkeypatch.setenv("PARRT_CACHE_DIR", str(tmp_path))
    tyre = reference_tyre.replace(circumferential_pitch=0.01, lateral_rows=6)
    one_sided = np.linspace(0.0, 0.5, 6) * tyre["tread_depth"]
    assert not mirror_symmetric(one_sided) and mirror_symmetric(np.r_[one_sided, one_sided[::-1]])
    tiny = TableGrid(slip_ratio=(0.0,), slip_angle_deg=(-2.0, 0.0, 2.0), fz=(4500.0,),
                     camber_deg=(0.0,))
    table = characterise(tyre, tiny, worn_depth=one_sided)
    fy = table["Fy"].values[0, :, 0, 0]
    direct = characterise_camber(tyre, tiny, 4500.0, 0.0, one_sided, mirror=False)[0, :, 1]
    np.testing.assert_allclose(fy, direct, rtol=1e-12)
    mirror_image = characterise_camber(tyre, tiny, 4500.0, 0.0, one_sided[::-1])[0, 2, 1]
    # the tyre at -2 deg is the mirror image at +2 deg, not the tyre itself at +2 deg
    assert abs(fy[0] + mirror_image) < 2e-3 * abs(fy[0])
    assert abs(fy[0] + fy[2]) > 0.01 * abs(fy[0])


def _damped_and_heavier(tyre):
    """The tyre with every structural damper and every ring and plate mass and inertia 25 %
    up."""
    from parrt.testrig import STEADY_INDEPENDENT

    return tyre.replace(**{name: 1.25 * tyre[name] for name in STEADY_INDEPENDENT})


def test_steady_forces_do_not_depend_on_structural_damping_inertia_or_wear(reference_tyre):
    """At steady rolling the ring and plate are at rest at their static deflection, K x = F:
    their dampers (forces R x_dot) and masses (m x_ddot) exert nothing there, so a tyre with
    all of them 25 % up rolls with the same forces, to the bit."""
    from parrt.model import TyreModel
    from parrt.rig import RigCondition, steady_state
    tyre = reference_tyre.replace(circumferential_pitch=0.01, lateral_rows=6)
    other = _damped_and_heavier(tyre)
    condition = RigCondition(20.0, np.radians(2.0), 0.02, np.radians(2.0), 4500.0)
    base = steady_state(TyreModel(tyre), condition, tolerance=2e-5)
    changed = steady_state(TyreModel(other), condition, tolerance=2e-5)
    assert base.converged and changed.converged
    assert (base.fx, base.fy, base.mz) == (changed.fx, changed.fy, changed.mz)
    assert base.plate_yaw == changed.plate_yaw
    # the wear law takes rubber off the brushes' records, not off the tread of the run: twice
    # the wear constant and a steeper exponent wear far more at the same forces
    wearing = tyre.with_law("wear", "energy_rate", k_w=2.0 * tyre.wear.values["k_w"],
                            a_w=1.3)
    worn = steady_state(TyreModel(wearing), condition, tolerance=2e-5)
    assert (worn.fx, worn.fy, worn.mz) == (base.fx, base.fy, base.mz)
    assert worn.wear_rate > 2.0 * base.wear_rate


def test_tyres_differing_only_in_damping_share_the_steady_forces(reference_tyre, tmp_path,
                                                                 monkeypatch):
    """The second tyre's table runs only its step responses (the force sweep is read from
    the first's entry) and is the table a full characterisation of it gives; a stiffness
    change shares nothing."""
    import parrt.testrig as testrig

    monkeypatch.setenv("PARRT_CACHE_DIR", str(tmp_path))
    tyre = reference_tyre.replace(circumferential_pitch=0.01, lateral_rows=6)
    tiny = TableGrid(slip_ratio=(0.0, 0.03), slip_angle_deg=(-2.0, 0.0, 2.0), fz=(4500.0,),
                     camber_deg=(0.0,))
    first, _ = cached_table(tyre, tiny)
    other = _damped_and_heavier(tyre)
    stiffer = tyre.replace(K_sy=1.25 * tyre["K_sy"])
    assert testrig.steady_digest(other) == testrig.steady_digest(tyre)
    assert testrig.steady_digest(tyre.with_law("wear", "energy_rate", k_w=1e-10,
                                               a_w=1.2)) == testrig.steady_digest(tyre)
    assert testrig.steady_digest(stiffer) != testrig.steady_digest(tyre)
    assert testrig.cached_forces_path(stiffer, tiny) != testrig.cached_forces_path(tyre, tiny)
    full = testrig.characterise(other, tiny)

    def no_sweep(*args, **kwargs):
        raise AssertionError("the steady force sweep ran again")

    monkeypatch.setattr(testrig, "characterise_camber", no_sweep)
    shared, from_cache = cached_table(other, tiny)
    assert not from_cache
    for name in ("Fx", "Fy", "Mz", "relaxation_length_lateral",
                 "relaxation_length_longitudinal"):
        np.testing.assert_array_equal(shared[name].values, full[name].values, err_msg=name)
    np.testing.assert_array_equal(shared["Fy"].values, first["Fy"].values)


def test_the_continuation_goes_outward_from_zero_on_each_side():
    """Every grid value is visited once; each starts from its neighbour nearer zero on its
    own side (never from the other side of zero), and the predictor's second point is that
    neighbour's own parent. Written out by hand for an unsorted, asymmetric grid."""
    from parrt.testrig import continuation_order

    values = np.array([0.3, -0.1, 0.0, 0.1, -0.3, 0.05, 0.2])
    assert continuation_order(values) == [
        (2, -1, -1),                                   # 0.0
        (5, 2, -1), (3, 5, 2), (6, 3, 5), (0, 6, 3),   # 0.05, 0.1, 0.2, 0.3
        (1, 2, -1), (4, 1, 2),                         # -0.1, -0.3
    ]
