"""An analytic tyre table for tests and benchmarks: never used by production code.

A Magic-Formula-like passenger tyre in the manner of a 195/65 R15 (Pacejka, *Tyre and Vehicle
Dynamics*, 2012, ch. 4): cornering stiffness ~70 kN/rad and longitudinal slip stiffness ~95 kN at
4.5 kN, peak friction ~1.1 falling slowly with load, camber thrust, cosine weighting for combined
slip, pneumatic trail for the aligning moment, relaxation lengths ~0.4 m (lateral) and ~0.25 m
(longitudinal). ISO 8855: positive slip angle gives negative Fy, positive slip ratio positive Fx,
positive inclination (rotation about x) negative Fy.

The camber terms can be set to those of the reference 195/65 R15 of the test rig
(:data:`REFERENCE_CAMBER`: a camber stiffness of about 0.94 Fz and a camber moment turning the
wheel towards its camber thrust) for tests whose physics hinges on them.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

FZ0 = 4500.0  # N, nominal load
C_ALPHA0 = 70e3  # N/rad at FZ0
C_KAPPA_PER_FZ = 21.0  # longitudinal slip stiffness / Fz [-]
MU0 = 1.1  # peak friction at FZ0
MU_LOAD = -0.08  # relative change of mu per unit relative load change
C_GAMMA_PER_FZ = 1.0  # camber stiffness / Fz [1/rad]
TRAIL0 = 0.035  # m, pneumatic trail at zero slip, FZ0
#: Camber stiffness / Fz [1/rad] and residual camber moment / (Fz gamma) [m/rad] giving the
#: reference 195/65 R15 table's Fy -295 N and Mz -10.0 N m at 4 deg and 4.5 kN (the residual
#: moment also outweighs the +10 N m the pneumatic trail gives the camber thrust).
REFERENCE_CAMBER = {"camber_stiffness_per_fz": 0.94, "camber_moment_per_fz": 0.065}


def mu(fz):
    """Peak friction coefficient against load [-]."""
    return MU0 * (1.0 + MU_LOAD * (fz - FZ0) / FZ0)


def cornering_stiffness(fz):
    """Cornering stiffness [N/rad] against load (saturating)."""
    shape = np.sin(2.0 * np.arctan(fz / (1.5 * FZ0)))
    return C_ALPHA0 * shape / np.sin(2.0 * np.arctan(1.0 / 1.5))


def forces(kappa, alpha, fz, gamma, camber_stiffness_per_fz: float = C_GAMMA_PER_FZ,
           camber_moment_per_fz: float = 0.0):
    """Fx, Fy [N] and Mz [N m] of the road on the tyre (ISO), broadcasting arrays.

    ``camber_stiffness_per_fz`` [1/rad] sets the camber thrust, ``camber_moment_per_fz``
    [m/rad] a residual camber moment ``-q Fz gamma`` fading with slip angle.
    """
    kappa, alpha, fz, gamma = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                                    for a in (kappa, alpha, fz, gamma)))
    d = mu(fz) * fz
    # lateral, pure slip; camber acts as an equivalent slip angle
    cy, ey = 1.3, -0.5
    by = cornering_stiffness(fz) / (cy * d)
    alpha_eq = alpha + camber_stiffness_per_fz * fz * gamma / cornering_stiffness(fz)
    x = by * alpha_eq
    fy0 = -d * np.sin(cy * np.arctan(x - ey * (x - np.arctan(x))))
    # longitudinal, pure slip
    cx, ex = 1.6, 0.0
    bx = C_KAPPA_PER_FZ * fz / (cx * d * 1.05)
    xk = bx * kappa
    fx0 = 1.05 * d * np.sin(cx * np.arctan(xk - ex * (xk - np.arctan(xk))))
    # combined slip: cosine weighting (Pacejka 2012, sec. 4.3.2)
    gxa = np.cos(np.arctan(10.0 * alpha))
    gyk = np.cos(np.arctan(8.0 * kappa))
    fx = fx0 * gxa
    fy = fy0 * gyk
    trail = TRAIL0 * np.sqrt(fz / FZ0) * np.cos(np.arctan(9.0 * alpha_eq)) * gyk
    mz = -trail * fy - camber_moment_per_fz * fz * gamma * np.cos(np.arctan(9.0 * alpha))
    return fx, fy, mz


def relaxation_lengths(fz):
    """Lateral and longitudinal relaxation lengths [m] against load."""
    fz = np.asarray(fz, dtype=float)
    return 0.26 + 0.14 * fz / FZ0, 0.16 + 0.09 * fz / FZ0


ALPHA_DEG = (0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0,
             11.0, 12.0)
KAPPA = (0.0, 0.005, 0.01, 0.02, 0.03, 0.04, 0.06, 0.08, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3)


def _mirror(half) -> np.ndarray:
    half = np.asarray(half, dtype=float)
    return np.concatenate([-half[:0:-1], half])


def make_table(fz=(1500.0, 3000.0, 4500.0, 6000.0, 7500.0), n_gamma: int = 5,
               **camber) -> xr.Dataset:
    """The tyre table in the layout of ``tyre_table.nc`` (dims slip_ratio, slip_angle, fz, camber).

    Slip grids are finer near zero slip (non-uniform, as a rig would sample them). ``camber``:
    the keyword arguments of :func:`forces` (``**REFERENCE_CAMBER`` for the reference tyre's).
    """
    kappa = _mirror(KAPPA)
    alpha = np.radians(_mirror(ALPHA_DEG))
    fz = np.asarray(fz, dtype=float)
    gamma = np.linspace(-np.radians(4.0), np.radians(4.0), n_gamma)
    k, a, z, g = np.meshgrid(kappa, alpha, fz, gamma, indexing="ij")
    fx, fy, mz = forces(k, a, z, g, **camber)
    sy, sx = relaxation_lengths(fz)
    dims = ("slip_ratio", "slip_angle", "fz", "camber")
    return xr.Dataset(
        {"Fx": (dims, fx, {"units": "N", "long_name": "longitudinal force"}),
         "Fy": (dims, fy, {"units": "N", "long_name": "lateral force"}),
         "Mz": (dims, mz, {"units": "N m", "long_name": "aligning moment"}),
         "relaxation_length_lateral": (("fz",), sy, {"units": "m"}),
         "relaxation_length_longitudinal": (("fz",), sx, {"units": "m"})},
        coords={"slip_ratio": ("slip_ratio", kappa, {"units": "1"}),
                "slip_angle": ("slip_angle", alpha, {"units": "rad"}),
                "fz": ("fz", fz, {"units": "N"}),
                "camber": ("camber", gamma, {"units": "rad"})},
        attrs={"Conventions": "CF-1.10", "axis_system": "ISO 8855",
               "title": "synthetic Magic-Formula test table (tests only)"})
