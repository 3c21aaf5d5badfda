"""Pure-numpy twins of :mod:`vehicle.kernels`, written from the documented equations.

Where the kernels loop over wheels with scalars, these work on length-4 arrays (LF, RF, LR, RR);
the table lookup gathers the 16 corners (values and slopes) with fancy indexing. Same inputs, same
physics, a second implementation: the tests compare the two.
"""

from __future__ import annotations

import numpy as np

from vehicle import kernels as vk

SIDE = np.array([1.0, -1.0, 1.0, -1.0])
FRONT = np.array([True, True, False, False])


def locate(grid, x):
    """Cell index and weight of each ``x`` (clamped), vectorised."""
    x = np.asarray(x, dtype=float)
    i = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, grid.size - 2)
    w = np.clip((x - grid[i]) / (grid[i + 1] - grid[i]), 0.0, 1.0)
    return i, w


def hermite_weights(t, h):
    """(2, 2, n) cubic Hermite weights: [end][value, slope] at ``t`` on cells of width ``h``."""
    return np.array([[1.0 - 3.0 * t**2 + 2.0 * t**3, h * t * (1.0 - t) ** 2],
                     [t**2 * (3.0 - 2.0 * t), h * t**2 * (t - 1.0)]])


def lookup(kg, ag, zg, cg, table, kappa, alpha, fz, gamma):
    """(n, 3) Fx, Fy, Mz at arrays of operating points: bicubic Hermite in (slip ratio, slip
    angle) from ``table[..., q, :]`` (value, d/dkappa, d/dalpha, cross), linear in load, camber."""
    kappa, alpha, fz, gamma = np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, float))
                                                    for a in (kappa, alpha, fz, gamma)))
    fz_c = np.clip(fz, zg[0], zg[-1])
    (ik, tk), (ia, ta), (iz, wz), (ic, wc) = [
        locate(g, x) for g, x in ((kg, kappa), (ag, alpha), (zg, fz_c), (cg, gamma))]
    hk = hermite_weights(tk, kg[ik + 1] - kg[ik])
    ha = hermite_weights(ta, ag[ia + 1] - ag[ia])
    out = np.zeros(kappa.shape + (3,))
    # q = 0 value, 1 slope in kappa, 2 slope in alpha, 3 both: (kappa part, alpha part)
    parts = ((0, 0), (1, 0), (0, 1), (1, 1))
    for corner in range(16):
        a, b, c, d = ((corner >> bit) & 1 for bit in range(4))
        linear = (wz if c else 1.0 - wz) * (wc if d else 1.0 - wc)
        for q, (pk, pa) in enumerate(parts):
            weight = linear * hk[a, pk] * ha[b, pa]
            out += weight[..., None] * table[ik + a, ia + b, iz + c, ic + d, q]
    scale = np.where(fz > 0.0, fz / fz_c, 0.0)
    return out * scale[..., None]


def transient_slip(xi_x, xi_y, xid_x, xid_y, sigma_x, sigma_y, vx, tau_low, v_low):
    """Slip ratio and slip angle from deflections (see the kernel's docstring)."""
    tau = tau_low * np.maximum(0.0, 1.0 - np.abs(vx) / v_low)
    return (xi_x + tau * xid_x) / sigma_x, np.arctan(-(xi_y + tau * xid_y) / sigma_y)


def geometry(vp):
    """x, y of the four wheels."""
    x = np.where(FRONT, vp[vk.VP_A], -vp[vk.VP_B])
    y = SIDE * 0.5 * np.where(FRONT, vp[vk.VP_TF], vp[vk.VP_TR])
    return x, y


def contact_velocity(state, x, y, delta):
    vxc = state[vk.S_U] - state[vk.S_R] * y
    vyc = state[vk.S_V] + state[vk.S_R] * x
    return vxc * np.cos(delta) + vyc * np.sin(delta), -vxc * np.sin(delta) + vyc * np.cos(delta)


def wheel_kinematics(state, vp):
    """Inclination, steer angle, load and wheel-frame contact velocity of the four wheels."""
    x, y = geometry(vp)
    zw = state[vk.S_ZW:vk.S_ZW + 4]
    zwd = state[vk.S_ZWD:vk.S_ZWD + 4]
    comp = zw - (state[vk.S_Z] + y * state[vk.S_PHI] - x * state[vk.S_TH])
    camber = np.where(FRONT, vp[vk.VP_CAMF] + vp[vk.VP_CGF] * comp,
                      vp[vk.VP_CAMR] + vp[vk.VP_CGR] * comp)
    toe = np.where(FRONT, vp[vk.VP_TOEF] + vp[vk.VP_TGF] * comp,
                   vp[vk.VP_TOER] + vp[vk.VP_TGR] * comp)
    gamma = -SIDE * camber + state[vk.S_PHI]
    delta = np.where(FRONT, state[vk.S_DELTA], 0.0) - SIDE * (toe + vp[vk.VP_TOE0:vk.VP_TOE0 + 4])
    fz = np.maximum(vp[vk.VP_FZ0:vk.VP_FZ0 + 4] - vp[vk.VP_KT] * zw - vp[vk.VP_CT] * zwd, 0.0)
    vxw, vyw = contact_velocity(state, x, y, delta)
    return gamma, delta, fz, vxw, vyw


def rolling_radius(vp, omega):
    """Rolling radius grown with the square of the peripheral speed."""
    return vp[vk.VP_RE] + vp[vk.VP_RE] * vp[vk.VP_GROWTH] * (omega * vp[vk.VP_RE]) ** 2


def wheel_inputs(state, vp):
    """(4, N_HUB) of what an external tyre model needs of each wheel."""
    gamma, _, fz, vxw, vyw = wheel_kinematics(state, vp)
    hub = np.zeros((4, vk.N_HUB))
    hub[:, vk.H_VX], hub[:, vk.H_VY], hub[:, vk.H_GAMMA], hub[:, vk.H_FZ] = vxw, vyw, gamma, fz
    hub[:, vk.H_OMEGA] = state[vk.S_OM:vk.S_OM + 4]
    return hub


def vehicle_forces(state, t_axle, t_brake, vp, table, tyre_forces=None, spin_slope=None):
    """Per-wheel quantities (4, N_WQ) and accelerations (N_ACC) of one state.

    With ``tyre_forces`` (4, 3) the forces are those given (and ``spin_slope`` the tyres'
    dFx/d omega), not the table's: the kernel's ``external_forces``.
    """
    kg, ag, zg, cg, hermite, sgz, sgy, sgx = table
    x, y = geometry(vp)
    zw = state[vk.S_ZW:vk.S_ZW + 4]
    zwd = state[vk.S_ZWD:vk.S_ZWD + 4]
    comp = zw - (state[vk.S_Z] + y * state[vk.S_PHI] - x * state[vk.S_TH])
    gamma, delta, fz, vxw, vyw = wheel_kinematics(state, vp)
    fz_c = np.clip(fz, sgz[0], sgz[-1])
    sig_y = vp[vk.VP_RELAX] * np.array([np.interp(fz_c[i], sgz, sgy[i]) for i in range(4)])
    sig_x = vp[vk.VP_RELAX] * np.array([np.interp(fz_c[i], sgz, sgx[i]) for i in range(4)])
    xix = state[vk.S_XIX:vk.S_XIX + 4]
    xiy = state[vk.S_XIY:vk.S_XIY + 4]
    omega = state[vk.S_OM:vk.S_OM + 4]
    xid_x = -(vxw - omega * rolling_radius(vp, omega)) - np.abs(vxw) * xix / sig_x
    xid_y = -vyw - np.abs(vxw) * xiy / sig_y
    kappa, alpha = transient_slip(xix, xiy, xid_x, xid_y, sig_x, sig_y, vxw, vp[vk.VP_TAULOW],
                                  vp[vk.VP_VLOW])
    if tyre_forces is None:
        mu = vp[vk.VP_MU]  # the road's friction: the curves stretched and scaled by mu
        f = mu * np.stack([lookup(kg, ag, zg, cg, hermite[i], kappa[i:i + 1] / mu,
                                  np.arctan(np.tan(alpha[i:i + 1]) / mu), fz[i:i + 1],
                                  gamma[i:i + 1])[0] for i in range(4)])
        slope = np.zeros(4)
    else:
        f = np.asarray(tyre_forces, dtype=float)
        slope = np.asarray(spin_slope, dtype=float)
    fx, fy, mz = f[:, 0], f[:, 1], f[:, 2]
    fxb = fx * np.cos(delta) - fy * np.sin(delta)
    fyb = fx * np.sin(delta) + fy * np.cos(delta)
    wq = np.zeros((4, vk.N_WQ))
    for col, val in ((vk.W_FX, fx), (vk.W_FY, fy), (vk.W_FZ, fz), (vk.W_MZ, mz),
                     (vk.W_ALPHA, alpha), (vk.W_KAPPA, kappa), (vk.W_GAMMA, gamma),
                     (vk.W_DELTA, delta), (vk.W_VXW, vxw), (vk.W_VYW, vyw), (vk.W_SIGX, sig_x),
                     (vk.W_SIGY, sig_y), (vk.W_FXB, fxb), (vk.W_FYB, fyb), (vk.W_XIDX, xid_x),
                     (vk.W_XIDY, xid_y), (vk.W_DFXDOM, slope)):
        wq[:, col] = val
    share = np.where(FRONT, vp[vk.VP_DRIVEF], 1.0 - vp[vk.VP_DRIVEF])
    wq[:, vk.W_TDRIVE] = 0.5 * t_axle * share
    wq[:, vk.W_TBRAKE] = 0.5 * t_brake * np.where(FRONT, vp[vk.VP_BFRONT], 1.0 - vp[vk.VP_BFRONT])
    acc = np.zeros(vk.N_ACC)
    drag = 0.5 * vp[vk.VP_RHO] * vp[vk.VP_CDA] * state[vk.S_U] * abs(state[vk.S_U])
    ax = (fxb.sum() - drag) / vp[vk.VP_M]
    ay = fyb.sum() / vp[vk.VP_M]
    acc[vk.A_AX], acc[vk.A_AY] = ax, ay
    # the motion feels gravity along a graded or banked road; the accelerometer reads ax, ay
    acc[vk.A_UD] = ax + state[vk.S_V] * state[vk.S_R] - vp[vk.VP_G] * np.sin(vp[vk.VP_GRADE])
    acc[vk.A_VD] = ay - state[vk.S_U] * state[vk.S_R] + vp[vk.VP_G] * np.sin(vp[vk.VP_BANK])
    acc[vk.A_RD] = (mz + x * fyb - y * fxb).sum() / vp[vk.VP_IZZ]
    # suspension
    m_u = np.where(FRONT, vp[vk.VP_MUF], vp[vk.VP_MUR])
    k = np.where(FRONT, vp[vk.VP_KF], vp[vk.VP_KR])
    c = np.where(FRONT, vp[vk.VP_CF], vp[vk.VP_CR])
    hrc = np.where(FRONT, vp[vk.VP_HRCF], vp[vk.VP_HRCR])
    kbar = np.where(FRONT, vp[vk.VP_KBF], vp[vk.VP_KBR])
    partner = np.array([1, 0, 3, 2])
    bar = kbar * (comp - comp[partner])
    rate = zwd - (state[vk.S_W] + y * state[vk.S_P] - x * state[vk.S_Q])
    fyp = fyb - m_u * ay
    fxp = fxb - m_u * ax
    fv = k * comp + c * rate + bar - fyp * hrc / y
    wheelbase = vp[vk.VP_A] + vp[vk.VP_B]
    direct = -m_u * ay * vp[vk.VP_RL] / y + np.where(FRONT, -1.0, 1.0) * m_u.sum() * ax \
        * vp[vk.VP_RL] / (2.0 * wheelbase)
    acc[vk.A_ZWDD:vk.A_ZWDD + 4] = (fz - vp[vk.VP_FZ0:vk.VP_FZ0 + 4] - fv - direct) / m_u
    # downforce on the body at the axle lines
    lift = 0.5 * vp[vk.VP_RHO] * state[vk.S_U] ** 2 * np.array([vp[vk.VP_LIFT_F],
                                                               vp[vk.VP_LIFT_R]])
    acc[vk.A_ZDD] = (fv.sum() - lift.sum()) / vp[vk.VP_MS]
    acc[vk.A_PDD] = ((y * fv).sum() + vp[vk.VP_HS] * fyp.sum() + vp[vk.VP_MS] * vp[vk.VP_G]
                    * (vp[vk.VP_HS] - vp[vk.VP_HRA]) * state[vk.S_PHI]) / vp[vk.VP_IXX]
    acc[vk.A_QDD] = (-(x * fv).sum() + vp[vk.VP_A] * lift[0] - vp[vk.VP_B] * lift[1]
                     - vp[vk.VP_HS] * fxp.sum()) / vp[vk.VP_IYY]
    return wq, acc


def advance(state, wq, acc, vp, dt):
    """Semi-implicit Euler step; returns the new state."""
    s = state.copy()
    for idx, a in ((vk.S_U, vk.A_UD), (vk.S_V, vk.A_VD), (vk.S_R, vk.A_RD), (vk.S_W, vk.A_ZDD),
                   (vk.S_P, vk.A_PDD), (vk.S_Q, vk.A_QDD)):
        s[idx] += dt * acc[a]
    s[vk.S_ZWD:vk.S_ZWD + 4] += dt * acc[vk.A_ZWDD:vk.A_ZWDD + 4]
    # linearly implicit in the tyre's Fx: the spin sees I + dt r_l dFx/d omega
    inertia = np.where(FRONT, vp[vk.VP_IWF], vp[vk.VP_IWR]) + dt * vp[vk.VP_RL] * wq[:, vk.W_DFXDOM]
    torque = wq[:, vk.W_TDRIVE] - wq[:, vk.W_FX] * vp[vk.VP_RL]
    om = s[vk.S_OM:vk.S_OM + 4] + dt * torque / inertia
    rolling = vp[vk.VP_FR] * (1.0 + vp[vk.VP_RR_SPEED] * np.abs(wq[:, vk.W_VXW]))
    stop = dt * (wq[:, vk.W_TBRAKE] + rolling * wq[:, vk.W_FZ] * vp[vk.VP_RL]) / inertia
    s[vk.S_OM:vk.S_OM + 4] = np.where(np.abs(om) <= stop, 0.0, om - np.sign(om) * stop)
    psi = s[vk.S_PSI]
    s[vk.S_X] += dt * (s[vk.S_U] * np.cos(psi) - s[vk.S_V] * np.sin(psi))
    s[vk.S_Y] += dt * (s[vk.S_U] * np.sin(psi) + s[vk.S_V] * np.cos(psi))
    s[vk.S_PSI] += dt * s[vk.S_R]
    s[vk.S_Z] += dt * s[vk.S_W]
    s[vk.S_PHI] += dt * s[vk.S_P]
    s[vk.S_TH] += dt * s[vk.S_Q]
    s[vk.S_ZW:vk.S_ZW + 4] += dt * s[vk.S_ZWD:vk.S_ZWD + 4]
    x, y = geometry(vp)
    vxw, vyw = contact_velocity(s, x, y, wq[:, vk.W_DELTA])
    slip_x = vxw - s[vk.S_OM:vk.S_OM + 4] * rolling_radius(vp, s[vk.S_OM:vk.S_OM + 4])
    s[vk.S_XIX:vk.S_XIX + 4] = (s[vk.S_XIX:vk.S_XIX + 4] - dt * slip_x) / (
        1.0 + dt * np.abs(vxw) / wq[:, vk.W_SIGX])
    s[vk.S_XIY:vk.S_XIY + 4] = (s[vk.S_XIY:vk.S_XIY + 4] - dt * vyw) / (
        1.0 + dt * np.abs(vxw) / wq[:, vk.W_SIGY])
    return s


def project(ps, px, py, x, y):
    """Nearest point on the polyline (global search): arc length and left offset."""
    dx, dy = np.diff(px), np.diff(py)
    t = np.clip(((x - px[:-1]) * dx + (y - py[:-1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
    qx, qy = px[:-1] + t * dx, py[:-1] + t * dy
    j = int(np.argmin((qx - x) ** 2 + (qy - y) ** 2))
    seg = np.hypot(dx[j], dy[j])
    offset = (dx[j] * (y - py[j]) - dy[j] * (x - px[j])) / seg
    return j, ps[j] + t[j] * (ps[j + 1] - ps[j]), offset


def driver(state, path, ff_ay, ff_u, dp, vp):
    """Steer demand [rad] and force demand [N] (the kernel's driver law, global projection)."""
    ps, px, py, ph, pk, pv2, pa = path
    u = state[vk.S_U]
    j, s, _ = project(ps, px, py, state[vk.S_X], state[vk.S_Y])
    heading = np.interp(s, ps, ph)
    course = state[vk.S_PSI] + np.arctan2(state[vk.S_V], max(u, 1.0))
    sp = s + dp[vk.DP_PREVIEW_MIN] + dp[vk.DP_PREVIEW_TIME] * max(u, 0.0)
    xp, yp = np.interp(sp, ps, px), np.interp(sp, ps, py)
    rel = np.array([xp - state[vk.S_X], yp - state[vk.S_Y]])
    dx = np.cos(course) * rel[0] + np.sin(course) * rel[1]
    dy = -np.sin(course) * rel[0] + np.cos(course) * rel[1]
    kappa = 2.0 * dy / (dx * dx + dy * dy)
    if dp[vk.DP_FF_TIME] > 0.0:
        rel0 = np.array([xp - np.interp(s, ps, px), yp - np.interp(s, ps, py)])
        dx0 = np.cos(heading) * rel0[0] + np.sin(heading) * rel0[1]
        dy0 = -np.sin(heading) * rel0[0] + np.cos(heading) * rel0[1]
        ahead = np.interp(s + dp[vk.DP_FF_TIME] * max(u, 0.0), ps, pk)
        kappa = ahead + kappa - 2.0 * dy0 / (dx0 * dx0 + dy0 * dy0)
    a_cmd = u * u * kappa
    steer = (vp[vk.VP_A] + vp[vk.VP_B]) * kappa + dp[vk.DP_HANDLING] * np.sign(a_cmd) * np.interp(
        abs(a_cmd), ff_ay, ff_u) - dp[vk.DP_PATH_INT_GAIN] * state[vk.S_IY] \
        + dp[vk.DP_YAW_DAMPING] * (max(u, 0.0) * kappa - state[vk.S_R])
    steer = float(np.clip(steer, -dp[vk.DP_MAX_STEER], dp[vk.DP_MAX_STEER]))
    sv = s + dp[vk.DP_SPEED_PREVIEW] * max(u, 0.0)
    i = int(np.clip(np.searchsorted(ps, sv, side="right") - 1, 0, ps.size - 2))
    vt = np.sqrt(max(np.interp(sv, ps, pv2), 0.0)) if sv < ps[-1] else 0.0
    at = pa[i] if sv < ps[-1] else 0.0
    resist = 0.5 * vp[vk.VP_RHO] * vp[vk.VP_CDA] * u * abs(u) + vp[vk.VP_FR] * vp[vk.VP_M] \
        * vp[vk.VP_G] * min(max(u / 0.5, 0.0), 1.0)
    force = vp[vk.VP_M] * (at + dp[vk.DP_SPEED_GAIN] * (vt - u)
                          + dp[vk.DP_SPEED_INT_GAIN] * state[vk.S_IV]) + resist
    return steer, force, s, vt, at
