"""Rigid-ring structure (eq. 1 of seed 002): hub, belt ring and contact plate.

The hub's motion is imposed (test rig) or given by the hub history (simulation mode). The ring
has six degrees of freedom relative to the hub, tied to it by the sidewall springs and dampers
(``K_s*``, ``R_s*``); the contact plate has three (x, y, yaw, parallel to the road), tied to the
ring's lowest point by the residual ones (``K_rx``, ``K_rt``). Vertical and camber residual
elements (``K_rz``, ``K_rc``) act through the footprint. Stiffness and damping are re-evaluated
for the current load and inflation pressure; the spinning ring adds gyroscopic coupling between
camber and yaw. Validity is bounded by the first belt bending mode (about 60-80 Hz): above it a
rigid ring cannot represent the tyre.

Degrees of freedom, in order (:mod:`parrt.kernels`): ring x, y, z, camber (about x), torsion
(about the spin axis y), yaw (about z), all relative to the hub; plate x, y, yaw in the hub frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from parrt.kernels import (
    N_STRUCTURE,
    PLATE_X,
    PLATE_Y,
    PLATE_YAW,
    RING_CAMBER,
    RING_TORSION,
    RING_X,
    RING_Y,
    RING_YAW,
    RING_Z,
)
from parrt.parameters import TyreParameters


@dataclass(frozen=True)
class Structure:
    """Mass, damping (with gyroscopic terms) and stiffness matrices of ring and plate."""

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray

    def effective_inverse(self, dt: float) -> np.ndarray:
        """Inverse of ``K + 2 C/dt + 4 M/dt**2`` for :func:`parrt.kernels.newmark_step`.

        Parameters
        ----------
        dt
            Step [s].
        """
        return np.linalg.inv(self.stiffness + 2.0 / dt * self.damping
                             + 4.0 / dt ** 2 * self.mass)

    def static_deflection(self, force: np.ndarray) -> np.ndarray:
        """Displacements under a constant generalised force.

        Parameters
        ----------
        force
            Generalised force, laid out as the degrees of freedom
            (:mod:`parrt.kernels.layout`) [N, N m].
        """
        return np.linalg.solve(self.stiffness, force)


def residual_load_factor(fz: float, reference_load: float, load_exponent: float) -> float:
    """Factor on the residual elements at load ``fz`` [N]: ``(Fz/Fz_ref)**load_exponent``, the
    load kept above a thousandth of the reference [-].

    Parameters
    ----------
    fz
        Vertical load [N].
    reference_load
        The reference load [N].
    load_exponent
        The tyre's ``load_exponent`` [-].
    """
    return (max(fz, 1e-3 * reference_load) / reference_load) ** load_exponent


def scaled_elements(tyre: TyreParameters, fz: float) -> dict[str, float]:
    """Sidewall and residual stiffness/damping at load ``fz`` [N] and the tyre's inflation.

    Sidewall elements scale with ``(p/p_ref)**pressure_exponent``; residual ones (longer patch,
    stiffer local belt) with ``(Fz/Fz_ref)**load_exponent``.

    Parameters
    ----------
    tyre
        The tyre.
    fz
        Vertical load [N].
    """
    v = tyre.values
    pressure_factor = (v["inflation_pressure"] / v["reference_pressure"]) ** v["pressure_exponent"]
    load_factor = residual_load_factor(fz, v["reference_load"], v["load_exponent"])
    out = {}
    for name in ("K_sx", "K_sy", "K_sz", "K_sc", "K_st", "K_sw",
                 "R_sx", "R_sy", "R_sz", "R_sc", "R_st", "R_sw"):
        out[name] = v[name] * pressure_factor
    for name in ("K_rx", "K_rt", "K_rc", "R_rx", "R_rt", "R_rc", "R_rz"):
        out[name] = v[name] * load_factor
    return out


_SIDEWALL = ((RING_X, "K_sx", "R_sx"), (RING_Y, "K_sy", "R_sy"), (RING_Z, "K_sz", "R_sz"),
             (RING_CAMBER, "K_sc", "R_sc"), (RING_TORSION, "K_st", "R_st"),
             (RING_YAW, "K_sw", "R_sw"))


@dataclass(frozen=True)
class StructureBasis:
    """What of the structure matrices does not depend on load and spin, for one tyre.

    A lap asks for the stepping matrices at a new load and spin every chunk, some fifteen
    thousand times a wheel; built from this the matrices cost a few array operations.
    """

    mass: np.ndarray
    sidewall_stiffness: np.ndarray
    sidewall_damping: np.ndarray
    # the residual springs' direction products: longitudinal, lateral (both K_rx, R_rx), yaw
    directions: tuple[np.ndarray, np.ndarray, np.ndarray]
    residual_stiffness: tuple[float, float]  # K_rx, K_rt at the reference load
    residual_damping: tuple[float, float, float, float]  # R_rx, R_rt, R_rz, R_rc at it
    spin_inertia: float
    reference_load: float
    load_exponent: float

    @classmethod
    def of(cls, tyre: TyreParameters) -> StructureBasis:
        """The basis of ``tyre``.

        Parameters
        ----------
        tyre
            Tyre parameters.
        """
        v = tyre.values
        elements = scaled_elements(tyre, v["reference_load"])
        radius = v["unloaded_radius"]
        mass = np.diag([v["ring_mass"], v["ring_mass"], v["ring_mass"], v["ring_tilt_inertia"],
                        v["ring_spin_inertia"], v["ring_tilt_inertia"], v["plate_mass"],
                        v["plate_mass"], v["plate_yaw_inertia"]])
        stiffness = np.zeros((N_STRUCTURE, N_STRUCTURE))
        damping = np.zeros((N_STRUCTURE, N_STRUCTURE))
        for dof, k_name, r_name in _SIDEWALL:
            stiffness[dof, dof] += elements[k_name]
            damping[dof, dof] += elements[r_name]
        longitudinal = np.zeros(N_STRUCTURE)
        longitudinal[[RING_X, RING_TORSION, PLATE_X]] = (-1.0, radius, 1.0)
        lateral = np.zeros(N_STRUCTURE)
        lateral[[RING_Y, RING_CAMBER, PLATE_Y]] = (-1.0, -radius, 1.0)
        yaw = np.zeros(N_STRUCTURE)
        yaw[[RING_YAW, PLATE_YAW]] = (-1.0, 1.0)
        return cls(mass, stiffness, damping,
                   tuple(np.outer(d, d) for d in (longitudinal, lateral, yaw)),
                   (v["K_rx"], v["K_rt"]), (v["R_rx"], v["R_rt"], v["R_rz"], v["R_rc"]),
                   v["ring_spin_inertia"], v["reference_load"], v["load_exponent"])

    def structure(self, fz: float, spin: float) -> Structure:
        """The structure matrices (:func:`build_structure`).

        Parameters
        ----------
        fz
            Vertical load [N], for the load-dependent elements.
        spin
            Ring spin rate about +y [rad/s], for the gyroscopic terms.
        """
        load_factor = residual_load_factor(fz, self.reference_load, self.load_exponent)
        k_rx, k_rt = (k * load_factor for k in self.residual_stiffness)
        r_rx, r_rt, r_rz, r_rc = (r * load_factor for r in self.residual_damping)
        longitudinal, lateral, yaw = self.directions
        stiffness = self.sidewall_stiffness + k_rx * longitudinal
        stiffness += k_rx * lateral
        stiffness += k_rt * yaw
        damping = self.sidewall_damping + r_rx * longitudinal
        damping += r_rx * lateral
        damping += r_rt * yaw
        # residual vertical and camber damping act between ring and road (through the
        # footprint)
        damping[RING_Z, RING_Z] += r_rz
        damping[RING_CAMBER, RING_CAMBER] += r_rc
        # gyroscopic coupling of the spinning ring. Rolling forward it spins about +y (ISO),
        # and a camber phi (about x) and yaw psi (about z) tilt its axis to
        # y + phi z - psi x, so L = I_s Omega (y + phi z - psi x) + I_t (phi_dot x + psi_dot z)
        # and dL/dt = M: I_t phi_ddot - I_s Omega psi_dot = M_x,
        # I_t psi_ddot + I_s Omega phi_dot = M_z
        gyro = self.spin_inertia * spin
        damping[RING_CAMBER, RING_YAW] -= gyro
        damping[RING_YAW, RING_CAMBER] += gyro
        return Structure(self.mass, damping, stiffness)


def build_structure(tyre: TyreParameters, fz: float, spin: float) -> Structure:
    """Structure matrices at load ``fz`` [N] and ring spin rate ``spin`` [rad/s].

    Sidewall springs and dampers between hub and ring (scaled with inflation), residual ones
    between the ring's lowest point and the plate (scaled with load), residual vertical and
    camber damping between ring and road, and the spinning ring's gyroscopic coupling of camber
    and yaw (:class:`StructureBasis`).

    Parameters
    ----------
    tyre
        Tyre parameters.
    fz
        Vertical load [N], for the load-dependent elements.
    spin
        Ring spin rate about +y [rad/s], for the gyroscopic terms: positive rolling forward
        (``parrt.rig.RigCondition.spin``).
    """
    return StructureBasis.of(tyre).structure(fz, spin)


def lateral_stiffness(tyre: TyreParameters, fz: float) -> float:
    """Static lateral stiffness of the carcass at the contact: sidewall and residual in series
    with the ring's camber rotation [N/m].

    Parameters
    ----------
    tyre
        The tyre.
    fz
        Vertical load [N].
    """
    structure = build_structure(tyre, fz, 0.0)
    force = np.zeros(N_STRUCTURE)
    force[PLATE_Y] = 1.0
    return 1.0 / structure.static_deflection(force)[PLATE_Y]


def longitudinal_stiffness(tyre: TyreParameters, fz: float) -> float:
    """Static longitudinal stiffness of the carcass at the contact, rim held [N/m].

    Parameters
    ----------
    tyre
        The tyre.
    fz
        Vertical load [N].
    """
    structure = build_structure(tyre, fz, 0.0)
    force = np.zeros(N_STRUCTURE)
    force[PLATE_X] = 1.0
    return 1.0 / structure.static_deflection(force)[PLATE_X]


def yaw_stiffness(tyre: TyreParameters, fz: float) -> float:
    """Static yaw stiffness of the plate relative to the hub [N m/rad].

    Parameters
    ----------
    tyre
        The tyre.
    fz
        Vertical load [N].
    """
    structure = build_structure(tyre, fz, 0.0)
    force = np.zeros(N_STRUCTURE)
    force[PLATE_YAW] = 1.0
    return 1.0 / structure.static_deflection(force)[PLATE_YAW]


def vertical_stiffness(tyre: TyreParameters) -> float:
    """Secant vertical stiffness at the reference load: sidewall and footprint in series [N/m].

    Parameters
    ----------
    tyre
        The tyre.
    """
    e = scaled_elements(tyre, tyre.values["reference_load"])
    return 1.0 / (1.0 / e["K_sz"] + 1.0 / tyre.values["K_rz"])
