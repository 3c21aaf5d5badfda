"""Characterisation of a tyre on the test rig into a ``TyreTable`` (seed 002, section 6.1).

Steady pure and combined slip over a grid of slip ratio, slip angle, load and camber, plus
relaxation lengths from step responses, computed with the full tyre model and cached by a hash
of the tyre and the grid. The table is what the vehicle's table tyres interpolate.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
from collections.abc import Callable
from concurrent.futures import as_completed
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from parrt import __version__
from parrt.parameters import TyreParameters, mapping_digest

if TYPE_CHECKING:
    import xarray as xr

# the rig, the model, its kernels and xarray are imported where a table is built or read:
# the cache's key and place (`parrt check`) need none of them


@dataclass(frozen=True)
class TableGrid:
    """Operating points of a characterisation.

    Attributes
    ----------
    slip_ratio : tuple of float
        Slip ratios [-].
    slip_angle_deg : tuple of float
        Slip angles [deg], symmetric about zero.
    fz : tuple of float
        Vertical loads [N].
    camber_deg : tuple of float
        Inclination angles [deg], symmetric about zero.
    speed : float
        Rig speed [m/s].
    """

    slip_ratio: tuple[float, ...] = (-0.3, -0.15, -0.08, -0.04, -0.02, -0.01, 0.0, 0.01, 0.02,
                                     0.04, 0.08, 0.15, 0.3)
    slip_angle_deg: tuple[float, ...] = (-12.0, -8.0, -5.0, -3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0,
                                         5.0, 8.0, 12.0)
    fz: tuple[float, ...] = (1500.0, 3000.0, 4500.0, 6000.0, 7500.0)
    camber_deg: tuple[float, ...] = (-4.0, 0.0, 4.0)
    speed: float = 20.0

    @classmethod
    def quick(cls) -> TableGrid:
        """A coarse grid for a first look (a few minutes less than the full one)."""
        return cls(slip_ratio=(-0.2, -0.05, -0.01, 0.0, 0.01, 0.05, 0.2),
                   slip_angle_deg=(-8.0, -3.0, -1.0, 0.0, 1.0, 3.0, 8.0),
                   fz=(3000.0, 4500.0, 6000.0), camber_deg=(0.0,))

    def __post_init__(self) -> None:
        for name in ("slip_angle_deg", "camber_deg"):
            values = np.array(getattr(self, name))
            if not np.allclose(np.sort(values), -np.sort(values)[::-1]):
                raise ValueError(f"{name} must be symmetric about zero")

    def digest(self) -> str:
        """Hash of the grid, part of the cache key."""
        return hashlib.sha256(json.dumps(asdict(self), sort_keys=True).encode()).hexdigest()[:12]


def _mirror_index(values: np.ndarray) -> np.ndarray:
    """For each value, the index of its negative."""
    return np.array([int(np.argmin(np.abs(values + v))) for v in values])


#: Patch transits the brush layer runs again for each structural iterate after a point's
#: first (which runs the full ``passes`` of :func:`parrt.rig.steady_state`, the field coming
#: from a neighbouring condition). The brushes behind the 70 % renewed remember the previous
#: iterate, whose structure differs from this one's by the iteration's last step, within
#: the tolerance at convergence: the table moves by the tolerance's own size (about 2 N of
#: 4500 N), at half the cost.
REPEAT_PASSES = 0.7


def continuation_order(values: np.ndarray) -> list[tuple[int, int, int]]:
    """Indices of a sweep over ``values`` in the order a continuation visits them.

    From the value nearest zero outward on each side, each index with its *parent* (the
    neighbour nearer zero on its side, whose steady state it starts from) and *grandparent*
    (the parent's parent, for a linear predictor); -1 where there is none.

    Parameters
    ----------
    values : numpy.ndarray
        The swept values (slip ratios [-] or slip angles [rad]), in any order.

    Returns
    -------
    list of (int, int, int)
        ``(index, parent, grandparent)`` in visiting order.
    """
    order = np.argsort(values, kind="stable")
    centre = int(np.argmin(np.abs(values[order])))
    visits = [(int(order[centre]), -1, -1)]
    for side in (1, -1):
        parent, grandparent = int(order[centre]), -1
        position = centre + side
        while 0 <= position < order.size:
            index = int(order[position])
            visits.append((index, parent, grandparent))
            parent, grandparent = index, parent
            position += side
    return visits


def _predicted(parent: tuple, grandparent: tuple | None, value: float):
    """A copy of the parent's state, its structure extrapolated linearly in the swept value
    through the grandparent's."""
    start = parent[1].copy()
    if grandparent is not None and parent[0] != grandparent[0]:
        slope = (parent[1].displacement - grandparent[1].displacement) / (parent[0]
                                                                          - grandparent[0])
        start.displacement[:] = parent[1].displacement + slope * (value - parent[0])
    return start


def characterise_camber(tyre: TyreParameters, grid: TableGrid, fz: float, camber: float,
                        worn_depth: np.ndarray | None = None, mirror: bool = True
                        ) -> np.ndarray:
    """Steady forces at one load and one camber over the slip grid.

    A continuation (:func:`continuation_order`): the slip-ratio rows from the one nearest zero
    outward, each row's first point (the slip angle nearest zero) starting from the previous
    row's, and along a row the slip angles from the one nearest zero outward on each side,
    each from its neighbour nearer zero. A point starts from that neighbour's brush field, its
    structure extrapolated linearly through the neighbour's neighbour, and its structural
    iteration from the neighbour's final Jacobian (:func:`parrt.rig.steady_state`). With
    ``mirror`` (a tyre symmetric across its tread) the camber must be non-negative and at
    zero camber only the non-negative slip angles are simulated (the others are NaN, filled
    by mirror symmetry in :func:`characterise`).

    Returns
    -------
    numpy.ndarray
        ``forces[k, a, 0:3]`` = Fx, Fy, Mz [N, N, N m] over (slip_ratio, slip_angle).
    """
    if mirror and camber < 0.0:
        raise ValueError("negative cambers follow from mirror symmetry; characterise >= 0")
    from parrt.model import TyreModel
    from parrt.rig import RigCondition, steady_state, time_step

    model = TyreModel(tyre, worn_depth=worn_depth)
    kappas = np.array(grid.slip_ratio)
    alphas = np.radians(grid.slip_angle_deg)
    forces = np.full((kappas.size, alphas.size, 3), np.nan)
    # per slip-ratio row, its first point: (slip ratio, state, Jacobian)
    row_starts: dict[int, tuple] = {}
    for k, k_parent, k_grandparent in continuation_order(kappas):
        points: dict[int, tuple] = {}  # along the row: (slip angle, state, Jacobian)
        for a, a_parent, a_grandparent in continuation_order(alphas):
            alpha = alphas[a]
            if mirror and camber == 0.0 and alpha < 0.0:
                continue
            if a_parent >= 0:
                parent = points[a_parent]
                state = _predicted(parent, points.get(a_grandparent), float(alpha))
            elif k_parent >= 0:
                parent = row_starts[k_parent]
                state = _predicted(parent, row_starts.get(k_grandparent), float(kappas[k]))
            else:
                parent, state = (None, None, None), None
            condition = RigCondition(grid.speed, float(alpha), float(kappas[k]), float(camber),
                                     fz)
            result = steady_state(model, condition, state=state,
                                  dt=time_step(model, condition), tolerance=2e-5,
                                  jacobian=parent[2], repeat_passes=REPEAT_PASSES)
            if not result.converged:
                raise FloatingPointError(
                    f"steady state did not converge at {condition}: the structure and the "
                    "contact disagree; check the structural stiffnesses")
            points[a] = (float(alpha), result.state, result.jacobian)
            if a_parent < 0:
                row_starts[k] = (float(kappas[k]), result.state.copy(), result.jacobian)
            forces[k, a] = (result.fx, result.fy, result.mz)
    return forces


def relaxation_lengths(tyre: TyreParameters, grid: TableGrid, fz: float,
                       worn_depth: np.ndarray | None = None) -> tuple[float, float]:
    """Lateral and longitudinal relaxation lengths [m] at one load, from step responses to
    1 deg of slip angle and 1 % of slip ratio at the grid's speed."""
    from parrt.kernels import TOTAL_FX
    from parrt.model import TyreModel
    from parrt.rig import RigCondition, step_response

    model = TyreModel(tyre, worn_depth=worn_depth)
    base = RigCondition(grid.speed, 0.0, 0.0, 0.0, fz)
    lateral, _, _ = step_response(model, base, RigCondition(grid.speed, math.radians(1.0), 0.0,
                                                            0.0, fz), duration=0.15)
    longitudinal, _, _ = step_response(model, base, RigCondition(grid.speed, 0.0, 0.01, 0.0,
                                                                 fz),
                                       duration=0.1, column=TOTAL_FX)
    return lateral, longitudinal


def characterisation_jobs(grid: TableGrid, mirror: bool = True) -> list[tuple[str, int, int]]:
    """The independent pieces of a characterisation, longest first.

    ``("forces", load index, camber index)`` for each load and non-negative camber (zero
    camber needs only the non-negative slip angles, so about half the work; every camber
    without ``mirror``), then
    ``("relaxation", load index, -1)``, the two short step responses of each load. Handed to
    the workers in this order, the longest pieces start first and the short ones fill the gaps
    (longest-processing-time scheduling): with two workers and five loads the last round no
    longer runs on one worker alone.
    """
    cambers = np.radians(grid.camber_deg)
    forces = [("forces", f, c) for f in range(len(grid.fz)) for c in range(cambers.size)
              if cambers[c] >= 0.0 or not mirror]
    forces.sort(key=lambda job: -1 if cambers[job[2]] != 0.0 else 0)
    return forces + [("relaxation", f, -1) for f in range(len(grid.fz))]


def mirror_symmetric(worn_depth: np.ndarray | None) -> bool:
    """Whether a tyre worn to ``worn_depth`` per row (rows symmetric about the centre line)
    is its own mirror image across the tread, so that one side's forces give the other's."""
    return worn_depth is None or bool(np.allclose(worn_depth, worn_depth[::-1], rtol=0.0,
                                                  atol=1e-9))


def _compile_rig(tyre: TyreParameters) -> None:
    """One steady state of ``tyre`` on a coarse grid: compiles the kernels a
    characterisation runs (the same argument types at any grid). What it computes is
    dropped, and so is any error (the characterisation's own points report theirs): its one
    purpose is the compilation."""
    from parrt.model import TyreModel
    from parrt.rig import RigCondition, steady_state

    with contextlib.suppress(Exception):
        coarse = TyreModel(tyre.replace(circumferential_pitch=0.02, lateral_rows=4))
        condition = RigCondition(10.0, 0.01, 0.0, 0.0, float(tyre["reference_load"]))
        # the window's march (the step responses' kernel) and the column march (the steady
        # states'), the latter at two steps a pitch, where it applies
        steady_state(coarse, condition, passes=0.2, window_pitches=1, max_iterations=1,
                     method="march")
        radius = coarse.rolling_radius(condition.fz)
        half_pitch = math.pi / coarse.grid.n_theta / condition.spin(radius)
        steady_state(coarse, condition, dt=half_pitch, max_iterations=1)


def _run_job(tyre: TyreParameters, grid: TableGrid, worn_depth: np.ndarray | None,
             mirror: bool, job: tuple[str, int, int]):
    kind, f, c = job
    fz = float(grid.fz[f])
    if kind == "forces":
        return characterise_camber(tyre, grid, fz, float(np.radians(grid.camber_deg[c])),
                                   worn_depth, mirror)
    return relaxation_lengths(tyre, grid, fz, worn_depth)


def characterise(tyre: TyreParameters, grid: TableGrid | None = None, *, workers: int = 1,
                 progress: Callable[[int, int], None] | None = None,
                 worn_depth: np.ndarray | None = None,
                 steady_forces: np.ndarray | None = None) -> xr.Dataset:
    """Characterise a tyre over a grid into a TyreTable Dataset.

    Uses the mirror symmetry ``F(alpha, kappa, -gamma) = M F(-alpha, kappa, gamma)`` (Fx kept,
    Fy and Mz change sign): only non-negative camber is simulated, and at zero camber only
    non-negative slip angles. A worn profile that is not symmetric across the tread breaks
    that symmetry (the mirrored tyre is worn on the other shoulder): it is characterised at
    every camber and slip angle, at twice the cost.

    Parameters
    ----------
    tyre
        The tyre.
    grid
        Operating points; default :class:`TableGrid`.
    workers
        Processes to spread the pieces (:func:`characterisation_jobs`) over.
    progress
        Called with (pieces done, pieces total).
    worn_depth
        Mean worn depth per lateral row [m] (:class:`parrt.model.TyreModel`); default new.
    steady_forces
        Fx, Fy, Mz ``(slip_ratio, slip_angle, fz, camber, 3)`` [N, N, N m] of a tyre with the
        same :func:`steady_digest` on this grid: only the relaxation lengths are run.
    """
    from parrt.datasets import tyre_table_dataset
    from parrt.processes import worker_pool

    grid = TableGrid() if grid is None else grid
    mirror = mirror_symmetric(worn_depth)
    jobs = characterisation_jobs(grid, mirror)
    if steady_forces is not None:
        jobs = [job for job in jobs if job[0] == "relaxation"]
    results: list = [None] * len(jobs)
    if progress:
        progress(0, len(jobs))  # the stage starts now, not when its first piece is done
    if workers > 1 and len(jobs) > 1:
        with worker_pool(min(workers, len(jobs))) as pool:
            # one worker compiles the rig's kernels (or loads them from numba's cache) before
            # the others start: on a fresh cache they would all compile the same code at once
            pool.submit(_compile_rig, tyre).result()
            futures = {pool.submit(_run_job, tyre, grid, worn_depth, mirror, job): index
                       for index, job in enumerate(jobs)}
            for done, future in enumerate(as_completed(futures), start=1):
                results[futures[future]] = future.result()
                if progress:
                    progress(done, len(jobs))
    else:
        for index, job in enumerate(jobs):
            results[index] = _run_job(tyre, grid, worn_depth, mirror, job)
            if progress:
                progress(index + 1, len(jobs))
    alphas = np.radians(grid.slip_angle_deg)
    cambers = np.radians(grid.camber_deg)
    shape = (len(grid.slip_ratio), alphas.size, len(grid.fz), cambers.size, 3)
    forces = np.full(shape, np.nan)
    if steady_forces is not None:
        if np.shape(steady_forces) != shape:
            raise ValueError(f"steady_forces of shape {np.shape(steady_forces)}, the grid's is "
                             f"{shape}")
        forces[...] = steady_forces
    lateral = np.zeros(len(grid.fz))
    longitudinal = np.zeros(len(grid.fz))
    for (kind, f, c), result in zip(jobs, results, strict=True):
        if kind == "forces":
            forces[:, :, f, c] = result
        else:
            lateral[f], longitudinal[f] = result
    alpha_mirror = _mirror_index(alphas)
    camber_mirror = _mirror_index(cambers)
    for c, camber in enumerate(cambers if mirror and steady_forces is None else ()):
        for a, alpha in enumerate(alphas):
            if camber < 0.0 or (camber == 0.0 and alpha < 0.0):
                source = forces[:, alpha_mirror[a], :, camber_mirror[c]]
                forces[:, a, :, c] = source * np.array([1.0, -1.0, -1.0])
    return tyre_table_dataset(
        tyre, np.array(grid.slip_ratio), alphas, np.array(grid.fz, dtype=float), cambers,
        forces[..., 0], forces[..., 1], forces[..., 2], lateral, longitudinal, grid.speed,
        table_grid=asdict(grid),
        worn_depth_m=[] if worn_depth is None else [float(d) for d in worn_depth])


#: Revision of what the rig measures for given parameters: part of the cache key, raised with
#: every change of the model or its numerics that moves the table (2: camber reduction factor;
#: 3: the brush spring at mid-step, two steps per pitch; 4: a sliding tip's inertia by the
#: trapezoidal rule; 5: the ring's gyroscopic coupling with the sign of dL/dt = M, which moves
#: the relaxation lengths; 6: the force sweep a continuation with warm-started structural
#: iterations, which moves the table within the iteration's tolerance; 7: each iterate's brush
#: field the steady one exactly, by the column march, without the previous iterate's memory),
#: so that no cached table of an older model is reused.
TABLE_REVISION = 7


#: Parameters the rig's steady forces do not depend on: :func:`parrt.rig.steady_state` holds
#: the ring and plate still at their static deflection, which only the stiffnesses set, so
#: the structure's dampers and its masses and inertias do no work there and exert no force
#: (the brushes' own mass and damping, from the compound, stay). Tyres that differ only in
#: these, or in their wear law (which removes rubber from the brushes' records, not from
#: the tread the rig's run rolls on), share their steady forces; their relaxation lengths
#: (step responses) are their own.
STEADY_INDEPENDENT: tuple[str, ...] = (
    "R_sy", "R_sx", "R_sc", "R_st", "R_rz", "R_rx", "R_rc", "R_rt", "R_sz", "R_sw",
    "ring_mass", "ring_spin_inertia", "ring_tilt_inertia", "plate_mass", "plate_yaw_inertia",
)


def steady_digest(tyre: TyreParameters) -> str:
    """Hash of what the rig's steady forces depend on: every value but the name, the wear
    law and :data:`STEADY_INDEPENDENT`.

    Parameters
    ----------
    tyre : TyreParameters
        The tyre.
    """
    data = tyre.to_dict()
    data.pop("name")
    data.pop("wear")
    for values in data.values():
        for name in STEADY_INDEPENDENT:
            values.pop(name, None)
    return mapping_digest(data)


def cache_directory() -> Path:
    """Where tables are cached: ``$PARRT_CACHE_DIR``, else ``~/.cache/parrt``."""
    return Path(os.environ.get("PARRT_CACHE_DIR", Path.home() / ".cache" / "parrt"))


def cached_table_path(tyre: TyreParameters, grid: TableGrid,
                      worn_depth: np.ndarray | None = None) -> Path:
    """Where the table of ``tyre`` (worn by ``worn_depth`` per row [m]) on ``grid`` is cached."""
    return _cache_path(f"tyre_table_{tyre.digest()}", grid, worn_depth)


def _cache_path(stem: str, grid: TableGrid, worn_depth: np.ndarray | None) -> Path:
    """``stem`` keyed further by the grid, the worn profile, the version and the revision."""
    worn = ""
    if worn_depth is not None:
        # to 0.1 um: the profile's own resolution is far coarser
        rounded = np.round(np.asarray(worn_depth, dtype=float), 7)
        # "_wornfull": characterised without the mirror symmetry where the profile breaks it
        worn = "_wornfull" + hashlib.sha256(rounded.tobytes()).hexdigest()[:12]
    return cache_directory() / (f"{stem}_{grid.digest()}{worn}_{__version__}_"
                                f"r{TABLE_REVISION}.nc")


def cached_forces_path(tyre: TyreParameters, grid: TableGrid,
                       worn_depth: np.ndarray | None = None) -> Path:
    """Where the steady forces of every tyre with the :func:`steady_digest` of ``tyre`` (worn
    by ``worn_depth`` per row [m]) on ``grid`` are cached.

    Parameters
    ----------
    tyre : TyreParameters
        The tyre.
    grid : TableGrid
        The operating points.
    worn_depth : numpy.ndarray, optional
        Mean worn depth per lateral row [m], rounded as :func:`cached_table` rounds it.
    """
    return _cache_path(f"tyre_forces_{steady_digest(tyre)}", grid, worn_depth)


def cached_table(tyre: TyreParameters, grid: TableGrid | None = None, *, workers: int = 1,
                 progress: Callable[[int, int], None] | None = None, use_cache: bool = True,
                 worn_depth: np.ndarray | None = None) -> tuple[xr.Dataset, bool]:
    """The TyreTable of a tyre (new, or worn by ``worn_depth`` per row [m]), from the cache
    when a verified copy exists.

    A cache entry that is unreadable or whose checksum does not match is rebuilt.

    Returns
    -------
    (xarray.Dataset, bool)
        The table, and whether it came from the cache.
    """
    from parrt.datasets import read_verified, write_atomic

    grid = TableGrid() if grid is None else grid
    if worn_depth is not None:
        # to 0.1 um: the profile's own resolution is far coarser. The table is characterised
        # for the rounded profile, so that a hit returns what a miss computes (a run's table
        # does not depend on which nearby profile was cached first)
        worn_depth = np.round(np.asarray(worn_depth, dtype=float), 7)
    path = cached_table_path(tyre, grid, worn_depth)
    forces_path = cached_forces_path(tyre, grid, worn_depth)
    steady = None
    if use_cache:
        table = read_verified(path)
        if table is not None:
            return table, True
        shared = read_verified(forces_path)
        if shared is not None:
            steady = shared["forces"].values
    table = characterise(tyre, grid, workers=workers, progress=progress, worn_depth=worn_depth,
                         steady_forces=steady)
    if use_cache:
        if steady is None:
            write_atomic(_forces_dataset(table), forces_path)
        write_atomic(table, path)
    return table, False


def _forces_dataset(table: xr.Dataset) -> xr.Dataset:
    """The steady forces of a table, stacked as :func:`characterise` takes them."""
    import xarray as xr

    stacked = np.stack([table[name].values for name in ("Fx", "Fy", "Mz")], axis=-1)
    return xr.Dataset({"forces": (("slip_ratio", "slip_angle", "fz", "camber", "force"),
                                  stacked, {"long_name": "steady Fx [N], Fy [N], Mz [N m]"})})
