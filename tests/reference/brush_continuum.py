"""Continuum limit of the brush layer with independent brushes, by ODE integration (scipy).

With no neighbour springs and a rigid carcass, every brush of a row sees the same history in
steady rolling: it enters at the row's leading edge undeformed, its tip moving with its base,
and is carried through the patch at the rolling speed ``V_r`` (``x = x_lead - V_r t``) until
the pressure vanishes at the trailing edge, where it leaves. One brush's pass is the ODE of a
tip of modal mass ``m`` on a shear spring ``k`` and damper ``c`` to its base (velocity
``v_b`` over the road), with ``u`` the tip's deflection from its base and ``v`` its velocity
over the road::

    du/dt = v - v_b,
    m dv/dt = -k u - c (v - v_b) - mu_d(p, |v|) F_n v / |v|      (sliding),
    v = 0 while |k u - c v_b| <= mu_s(p) F_n                       (sticking).

All of ``m, k, c, F_n`` are proportional to the brush's area, so the pass depends on their
ratios only, per unit of (compressed) rubber area: ``F_n / A = p / land_ratio``. A row's
brushes pass at ``V_r / pitch`` per second, each of area ``width * pitch``, so the row's
frictional power is ``width V_r * integral(w dt)`` and its wear rate under ``energy_rate``
``rho width V_r k_w * integral(w**a_w dt)``, with ``w = mu_d F_n |v| / A`` the power density:
independent of the pitch. That is the limit a refined grid of independent brushes must reach
(docs/tyre.md, Small slip), whatever it does about edges, exits and steps.

The integration switches between the sliding ODE (LSODA) and the sticking one at events: a
sliding tip whose speed falls to ``SPEED_FLOOR`` sticks unless the force to hold it exceeds
the static limit; a stuck tip starts to slide where that force reaches the limit, along it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp

SPEED_FLOOR = 1e-9  # m/s: a sliding tip slower than this has stopped
MAX_SWITCHES = 200


def brush_pass(mass: float, stiffness: float, damping: float, base_velocity: np.ndarray,
               rolling_speed: float, lead: float, trail: float,
               pressure_at: Callable[[float], float], factor_at: Callable[[float], float],
               sliding_coefficient: Callable[[float, float], float], mu_static: float,
               land_ratio: float, exponent: float) -> tuple[float, float]:
    """One brush's pass through a row of the patch.

    Parameters
    ----------
    mass, stiffness, damping
        Tip modal mass [kg m-2], shear stiffness [N m-3] and damping [N s m-3] per unit of
        rubber area.
    base_velocity
        Velocity of the brush base over the road [m/s], (2,).
    rolling_speed
        Speed of the belt through the patch [m/s], > 0.
    lead, trail
        The row's leading and trailing edge [m].
    pressure_at, factor_at
        Nominal footprint pressure [Pa] and friction pressure factor [-] at abscissa x.
    sliding_coefficient
        ``mu_d(factor, speed)`` [-].
    mu_static
        Static coefficient at a pressure factor of 1 [-].
    land_ratio
        Rubber share of the nominal area [-].
    exponent
        Exponent ``a_w`` of the wear law.

    Returns
    -------
    (float, float)
        ``integral(w dt)`` [J m-2] and ``integral(w**a_w dt)`` over the pass.
    """
    t_exit = (lead - trail) / rolling_speed
    v_base = np.asarray(base_velocity, dtype=float)

    def x_of(t: float) -> float:
        return lead - rolling_speed * t

    def normal(t: float) -> float:
        return max(pressure_at(x_of(t)), 0.0) / land_ratio

    def sliding(t, s):
        u, v = s[0:2], s[2:4]
        speed = math.hypot(v[0], v[1])
        p_n = normal(t)
        mu = sliding_coefficient(factor_at(x_of(t)), speed)
        acceleration = (-stiffness * u - damping * (v - v_base) - mu * p_n * v / speed) / mass
        w = mu * p_n * speed
        return [v[0] - v_base[0], v[1] - v_base[1], acceleration[0], acceleration[1], w,
                w ** exponent if w > 0.0 else 0.0]

    def sticking(t, s):
        return [-v_base[0], -v_base[1], 0.0, 0.0, 0.0, 0.0]

    def hold(s):
        # friction force (per area) that holds the tip at rest
        return stiffness * s[0:2] - damping * v_base

    def excess(t, s):
        f = hold(s)
        return math.hypot(f[0], f[1]) - mu_static * factor_at(x_of(t)) * normal(t)

    def stops(t, s):
        return math.hypot(s[2], s[3]) - SPEED_FLOOR

    excess.terminal, excess.direction = True, 1
    stops.terminal, stops.direction = True, -1

    def start_sliding(s):
        # from rest, the tip moves off along the force friction no longer holds
        f = hold(s)
        s[2:4] = -2.0 * SPEED_FLOOR * f / math.hypot(f[0], f[1])

    state = np.array([0.0, 0.0, v_base[0], v_base[1], 0.0, 0.0])
    t = 0.0
    slides = True
    for _ in range(MAX_SWITCHES):
        if t >= t_exit * (1.0 - 1e-12):
            break
        if slides:
            solution = solve_ivp(sliding, (t, t_exit), state, method="LSODA", events=stops,
                                 rtol=1e-10, atol=[1e-13, 1e-13, 1e-11, 1e-11, 1e-14, 1e-14],
                                 max_step=t_exit / 4000)
            state, t = solution.y[:, -1].copy(), float(solution.t[-1])
            if solution.status == 1:
                state[2:4] = 0.0
                slides = False
        elif excess(t, state) > 0.0:
            start_sliding(state)
            slides = True
        else:
            solution = solve_ivp(sticking, (t, t_exit), state, method="RK45", events=excess,
                                 rtol=1e-12, atol=1e-15, max_step=t_exit / 4000)
            state, t = solution.y[:, -1].copy(), float(solution.t[-1])
            if solution.status == 1:
                t = float(solution.t_events[0][0])
                state = solution.y_events[0][0].copy()
                start_sliding(state)
                slides = True
    else:
        raise RuntimeError("the brush switched between stick and slip too often")
    return float(state[4]), float(state[5])


def savkoor(values: dict) -> Callable[[float, float], float]:
    """Savkoor's ``mu_d(factor, speed)`` (eq. 4 of seed 002) from the law's values."""
    mu_0, mu_m, v_m, h = values["mu_0"], values["mu_m"], values["v_m"], values["h"]

    def coefficient(factor: float, speed: float) -> float:
        decades = math.log10(speed / v_m)
        return factor * (mu_0 + (mu_m - mu_0) * math.exp(-h * h * decades * decades))

    return coefficient


def independent_brush_limit(model, condition) -> tuple[float, float]:
    """Frictional power [W] and ``energy_rate`` wear rate [kg/s] of a refined grid of
    independent brushes on a rigid carcass at a steady condition (Savkoor friction).

    The model's grid supplies only each row's width and its brushes' property ratios (mass,
    stiffness and damping per area), its footprint the pressure and friction factor along
    each row.
    """
    tyre = model.tyre
    values = tyre.values
    footprint = model.footprint(condition.fz)
    factor = model.factor_grid(footprint)
    radius = model.rolling_radius(condition.fz)
    hub_vx, hub_vy = condition.hub_velocity
    rolling = hub_vx * (1.0 + condition.slip_ratio)
    base_velocity = np.array([hub_vx - rolling, hub_vy])
    grid = model.grid
    compression = radius / values["unloaded_radius"]
    wear = tyre.wear.values
    coefficient = savkoor(tyre.friction.values)
    power = 0.0
    wear_rate = 0.0
    for j in range(grid.n_y):
        area = grid.area[j] * compression
        energy, powered = brush_pass(
            grid.mass[j] / area, grid.stiffness[j] / area, grid.damping[j] / area,
            base_velocity, rolling, footprint.lead[j], footprint.trail[j],
            lambda x, j=j: float(np.interp(x, footprint.x, footprint.pressure[:, j])),
            lambda x, j=j: float(np.interp(x, footprint.x, factor[:, j])),
            coefficient, tyre.friction.values["mu_0"], values["land_ratio"], wear["a_w"])
        power += grid.width[j] * rolling * energy
        wear_rate += values["rho"] * grid.width[j] * rolling * wear["k_w"] * powered
    return power, wear_rate
