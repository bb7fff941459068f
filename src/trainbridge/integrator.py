"""Newmark integration of the coupled bridge-vehicle system; the hot loop lives here only.

Unknowns: bridge modal coordinates q (n modes) and unit DOFs z. Wheelset w at
x_w = v t - offset_w follows the bridge, V_w = phi(x_w) . q, with moving-contact terms

    V_w'  = phi . q' + v phi' . q,
    V_w'' = phi . q'' + 2 v phi' . q' + v^2 phi'' . q,

(dropped when ``convective`` is False: V_w' = phi . q', V_w'' = phi . q''). Substituting
eq. (9) into eq. (2) and the units' equations gives, per wheelset on the span,

  bridge: M += m_w phi phi^T;  C += 2 v m_w phi phi'^T + c_w phi phi^T;
          K += v^2 m_w phi phi''^T + k_w phi phi^T + v c_w phi phi'^T;
          coupling to z: C_bz = -c_w phi l^T, K_bz = -k_w phi l^T;  load F_G phi;
  unit:   C_zb = -c_w l phi^T,  K_zb = -k_w l phi^T - v c_w l phi'^T.

Each step solves the Newmark effective system (beta, gamma) by condensing the unit DOFs
onto q (Schur complement): unit blocks are constant and inverted once; only the units with a
wheelset on the deck couple, so the condensed system is n x n. The mode shapes at the
wheelsets come from the bridge's modal basis, evaluated once for the whole passage before
the loop (`contact_table`): the kernel knows nothing of sines, elements or splines.

The time loop itself exists twice, line for line: compiled from C at install time
(`_ckernel.c`, called through ctypes; loads in milliseconds) and in numba
(`_numba_kernel.py`, the reference and the fallback where no C compiler was available).
Both give the same numbers (tested to 1e-12); TRAINBRIDGE_KERNEL=c|numba picks one.
"""

from __future__ import annotations

import ctypes
import os
from dataclasses import dataclass
from functools import cache
from importlib.util import find_spec
from typing import TYPE_CHECKING

import numpy as np

from trainbridge.errors import InputError, SimulationError
from trainbridge.loadmodels import CouplingSystem
from trainbridge.modal import ModalBasis

if TYPE_CHECKING:
    from trainbridge.irregularity import Irregularity
    from trainbridge.track import LoadDistribution

#: A modal amplitude this many times the static one means the integration has diverged
#: (physical dynamic amplification stays below ~10).
GROWTH_LIMIT = 1.0e4
#: Environment variable that picks the kernel: 'c', 'numba', or 'auto' (the default: C
#: where it was built at install time, else numba).
KERNEL_ENV = "TRAINBRIDGE_KERNEL"
KERNELS = ("auto", "c", "numba")
_F8 = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")
_F4 = np.ctypeslib.ndpointer(np.float32, flags="C_CONTIGUOUS")
_I8 = np.ctypeslib.ndpointer(np.int64, flags="C_CONTIGUOUS")


@dataclass(frozen=True)
class NewmarkResult:
    """Time histories at the output points (downward positive, SI units)."""

    time: np.ndarray  # (n_t,) s
    displacement: np.ndarray  # (n_t, n_out) m
    acceleration: np.ndarray  # (n_t, n_out) m s-2
    modal_displacement: np.ndarray  # (n_t, n) q
    modal_acceleration: np.ndarray  # (n_t, n) q''
    contact_force: np.ndarray | None  # (n_t, n_w) N, wheel on rail or bridge, downward
    unit_displacement: np.ndarray | None  # (n_t, n_z) m
    modal_displacement_end: np.ndarray  # (n,) q at the last step
    modal_velocity_end: np.ndarray  # (n,) q' at the last step


@dataclass(frozen=True)
class ContactTable:
    """Mode shapes at every wheelset on the deck, step by step (built once, outside the loop).

    Pairs p in ptr[k]:ptr[k + 1] are the wheelsets on the deck at t = (k + 1) dt, in wheel
    order; phi, dphi, ddphi hold phi(x), phi'(x), phi''(x) there, shape (n_pairs, n).
    """

    ptr: np.ndarray
    wheel: np.ndarray
    phi: np.ndarray
    dphi: np.ndarray
    ddphi: np.ndarray


def contact_table(
    basis: ModalBasis,
    axle_offset: np.ndarray,
    speed: float,
    dt: float,
    n_steps: int,
    distribution: LoadDistribution | None = None,
) -> ContactTable:
    """Where every wheelset is (x = v t - offset, m; offsets as `wheel_offsets` gives them)
    at each step, and the shapes there; with a load distribution (trainbridge.track) the
    shapes its kernel sees, wherever some of its points are on the deck."""
    t = np.arange(1, n_steps + 1) * dt
    behind, ahead = distribution.reach if distribution is not None else (0.0, 0.0)
    x = speed * t[:, None] - axle_offset[None, :]
    on = (x >= -ahead) & (x <= basis.length + behind)
    step, wheel = np.nonzero(on)
    ptr = np.searchsorted(step, np.arange(n_steps + 1)).astype(np.int64)
    if distribution is None:
        phi, dphi, ddphi = basis.shapes(x[step, wheel])
    else:
        phi, dphi, ddphi = distribution.shapes(basis, x[step, wheel])
    return ContactTable(ptr, wheel.astype(np.int64), *(np.ascontiguousarray(a)
                                                        for a in (phi, dphi, ddphi)))  # fmt: skip


def wheel_offsets(
    system: CouplingSystem, distribution: LoadDistribution | None = None, run_in: float = 0.0
) -> np.ndarray:
    """Each wheelset's distance (m) behind the deck's start at t = 0, so that it is at
    x = v t - offset: its axle offset, plus the run-in, plus (with a load distribution) the
    kernel's reach ahead, so that the kernel's first point enters the deck at t = 0 as a
    moving load's first sub-axle does. The one place of the passage's kinematics: the
    contact table, the irregularity under the wheels and the section forces use it."""
    ahead = distribution.reach[1] if distribution is not None else 0.0
    return system.axle_offset.astype(float) + (run_in + ahead)


def _excitation(system: CouplingSystem, irregularity: Irregularity | None, offsets: np.ndarray,
                speed: float, dt: float, n_steps: int) -> tuple:  # fmt: skip
    """The kernel's irregularity inputs: (has_exc, exc_bridge, exc_unit, z0, zdd0)."""
    n_w, nz = offsets.size, system.wheel_lever.shape[1] * system.unit_mass.shape[0]
    if irregularity is None:
        none = np.zeros((1, max(n_w, 1)))
        return False, none, none, np.zeros(max(nz, 1)), np.zeros(max(nz, 1))
    x = speed * (np.arange(n_steps + 1) * dt)[:, None] - offsets[None, :]
    r, r_x, r_xx = irregularity.profile(x)
    k, c, m = system.wheel_stiffness, system.wheel_damping, system.wheel_mass
    rd, rdd = speed * r_x, speed * speed * r_xx
    exc_unit = k[None, :] * r + c[None, :] * rd
    exc_bridge = -(m[None, :] * rdd + exc_unit)
    # at rest in static equilibrium at t = 0: K z0 = sum_w l_w k_w r_w; M zdd0 = sum l c r'
    n_u, n_d = system.unit_mass.shape[0], system.wheel_lever.shape[1]
    static, damped = np.zeros((n_u, n_d)), np.zeros((n_u, n_d))
    for w in np.flatnonzero(system.wheel_unit >= 0):
        u = system.wheel_unit[w]
        static[u] += system.wheel_lever[w] * k[w] * r[0, w]
        damped[u] += system.wheel_lever[w] * c[w] * rd[0, w]
    z0 = np.array([np.linalg.solve(system.unit_stiffness[u], static[u]) for u in range(n_u)])
    zdd0 = np.array([np.linalg.solve(system.unit_mass[u], damped[u]) for u in range(n_u)])
    flat = (np.ascontiguousarray(a.reshape(-1)) for a in (z0, zdd0))
    return (True, np.ascontiguousarray(exc_bridge), np.ascontiguousarray(exc_unit), *flat)


def _check_bounded(q, table, system, basis, dt, label) -> None:
    """SimulationError at the first step where q is non-finite or unbounded."""
    finite = np.isfinite(q).all(axis=1)
    peak_phi = float(np.abs(table.phi).max()) if table.phi.size else 0.0
    static = float(np.abs(system.axle_load).sum()) * peak_phi / float(np.min(basis.omega) ** 2)
    bound = GROWTH_LIMIT * max(static, 1e-300)
    bad = ~finite | (np.abs(np.where(finite[:, None], q, 0.0)).max(axis=1) > bound)
    if bad.any():
        step = int(np.argmax(bad))
        what = "non-finite" if not finite[step] else f"unbounded (over {GROWTH_LIMIT:g} x static)"
        raise SimulationError(f"{label}: the bridge response became {what} at step {step} "
                              f"(t = {step * dt:.6g} s, dt = {dt:g} s); nothing was "
                              "written")  # fmt: skip


@cache
def _c_library():
    """The compiled kernels (ctypes), or None where they were not built."""
    spec = find_spec("trainbridge._ckernel")
    if spec is None or spec.origin is None:
        return None
    lib = ctypes.CDLL(spec.origin)
    i8, f8 = ctypes.c_int64, ctypes.c_double
    lib.newmark_kernel.argtypes = [
        f8, i8, i8, _F8, _F8, _I8, _I8, _F8, _F8, _F8, i8, _F8, _F8, _F8, _F8, _I8, _F8, i8,
        i8, _F8, _F8, _F8, f8, f8, f8, ctypes.c_int, ctypes.c_int, _F8, _F8, _F8, _F8, _F8, _F8,
        ctypes.c_int, _F8, _F8, _F8, _F8,
    ]  # fmt: skip
    lib.moving_sweep.argtypes = [f8, i8, _F8, i8, f8, _F8, i8, _F8, _I8, i8, _F8, i8, i8,
                                 _F8, _F8, _F8, i8, _F8, _F8, _F8, _F8, i8, _F4, _F8, _F8,
                                 _F8, _I8, _I8, i8, _I8, _I8]  # fmt: skip
    lib.static_table.argtypes = [i8, i8, _F8, _F8, i8, _I8, _F8, _F8, i8, _F4, _F8, _F8]
    for fn in (lib.newmark_kernel, lib.moving_sweep, lib.static_table):
        fn.restype = ctypes.c_int
    return lib


def _moving_sweep_c(dt, coef, dx, table, speeds, steps, n_tail, phi_out, phi_grid,
                    bound, peak, sos, scratch, e_table, e_modal_t, block_ptr, block_mode,
                    ev_row, ev_eff):  # fmt: skip
    """The compiled moving-load sweep (arguments as _numba_kernel._moving_sweep, but for
    `scratch`: the compiled loop keeps its own rows, several speeds at once): `table` holds
    G and then the static part of the e_modal_t.shape[1] section forces, per row."""
    n_s, n_e, n_l = speeds.size, e_modal_t.shape[1], bound.size
    u_max, a_max, a_deck = np.zeros(n_s), np.zeros(n_s), np.zeros((n_s, n_l))
    e_max, e_min = np.zeros((n_s, n_e)), np.zeros((n_s, n_e))
    status = _c_library().moving_sweep(
        dt, coef.shape[0], np.ascontiguousarray(coef), table.shape[0], dx,
        np.ascontiguousarray(table), n_s,
        np.ascontiguousarray(speeds), np.ascontiguousarray(steps), n_tail, phi_out, n_l,
        phi_grid.shape[0] // n_l, np.ascontiguousarray(phi_grid), np.ascontiguousarray(bound),
        np.ascontiguousarray(peak), sos.shape[0], np.ascontiguousarray(sos), u_max, a_max,
        a_deck, n_e,
        np.ascontiguousarray(e_table, dtype=np.float32), np.ascontiguousarray(e_modal_t), e_max,
        e_min, np.ascontiguousarray(block_ptr, dtype=np.int64),
        np.ascontiguousarray(block_mode, dtype=np.int64), ev_row.size,
        np.ascontiguousarray(ev_row, dtype=np.int64),
        np.ascontiguousarray(ev_eff, dtype=np.int64),
    )  # fmt: skip
    if status:
        raise MemoryError("the C kernel could not allocate its scratch memory")
    return u_max, a_max, a_deck, e_max, e_min


def _static_table_c(raw, corr, jw, w0, w1, n_rows):
    """The compiled static section-force table (arguments as _numba_kernel._static_table)."""
    n_c = raw.shape[1]
    out = np.zeros((n_rows, n_c), dtype=np.float32)
    hi, lo = np.zeros(n_c), np.zeros(n_c)
    status = _c_library().static_table(
        raw.shape[0], n_c, np.ascontiguousarray(raw), np.ascontiguousarray(corr), jw.size,
        np.ascontiguousarray(jw), np.ascontiguousarray(w0), np.ascontiguousarray(w1), n_rows,
        out, hi, lo,
    )  # fmt: skip
    if status:
        raise MemoryError("the C kernel could not allocate its scratch memory")
    return out, hi, lo


def static_table(raw: np.ndarray, corr: np.ndarray, axle_offset: np.ndarray,
                 axle_load: np.ndarray, dx: float,
                 n_rows: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """A train's static table on the grid x_j = j dx by the compiled builder (C or its numba
    twin): each axle (offset m, load N) split linearly between the two grid points around it;
    returns the table (n_rows, columns, float32) and the largest and smallest raw value of
    each column."""
    pos = axle_offset / dx  # non-decreasing (AxleTrain checks it)
    jw = np.floor(pos + 1e-9).astype(np.int64)
    frac = np.maximum(pos - jw, 0.0)
    w0 = axle_load * (1.0 - frac)
    w1 = np.where(frac > 1e-9, axle_load * frac, 0.0)
    if kernel_name() == "c":
        return _static_table_c(raw, corr, jw, w0, w1, n_rows)
    from trainbridge._numba_kernel import _static_table

    return _static_table(raw, corr, jw, w0, w1, n_rows)


def kernel_name() -> str:
    """'c' or 'numba': the kernel that runs, by TRAINBRIDGE_KERNEL (default 'auto')."""
    choice = os.environ.get(KERNEL_ENV, "auto")
    if choice not in KERNELS:
        raise InputError(f"{KERNEL_ENV} must be one of {', '.join(KERNELS)}, got '{choice}'")
    if choice == "numba":
        return "numba"
    if _c_library() is None:
        if choice == "c":
            raise InputError(f"{KERNEL_ENV}=c, but the compiled kernel was not built (install "
                             "with a C compiler and the Python headers)")  # fmt: skip
        return "numba"
    return "c"


def _run_c(dt, n_steps, omega, zeta, ptr, wheel, phi, dphi, ddphi, load, mw, kw, cw, unit,
           lever, um, uc, uinv, beta, gam, vc, record_forces, record_units, has_exc,
           exc_bridge, exc_unit, z0, zdd0):  # fmt: skip
    n, n_w = omega.size, load.size
    n_u, n_d = uinv.shape[0], uinv.shape[1]
    q = np.zeros((n_steps + 1, n))
    qdd = np.zeros((n_steps + 1, n))
    f = np.zeros((n_steps + 1 if record_forces else 1, n_w))
    z = np.zeros((n_steps + 1 if record_units else 1, n_u * n_d))
    q_end, qd_end = np.zeros(n), np.zeros(n)
    status = _c_library().newmark_kernel(
        dt, n_steps, n, omega, zeta, ptr, wheel, phi, dphi, ddphi, n_w, load, mw, kw, cw,
        unit, lever.reshape(-1), n_u, n_d, um.reshape(-1), uc.reshape(-1), uinv.reshape(-1),
        beta, gam, vc, int(record_forces), int(record_units), q, qdd, f, z, q_end, qd_end,
        int(has_exc), np.ascontiguousarray(exc_bridge).reshape(-1),
        np.ascontiguousarray(exc_unit).reshape(-1), np.ascontiguousarray(z0),
        np.ascontiguousarray(zdd0),
    )  # fmt: skip
    if status == 2:
        raise MemoryError("the C kernel could not allocate its scratch memory")
    if status:
        q[:] = np.nan  # a singular effective matrix: reported by _check_bounded
    return q, qdd, f, z, q_end, qd_end


def newmark(
    system: CouplingSystem,
    *,
    basis: ModalBasis,
    phi_out: np.ndarray,
    speed: float,
    dt: float,
    n_steps: int,
    convective: bool = True,
    beta: float = 0.25,
    gamma: float = 0.5,
    record_forces: bool = False,
    record_units: bool = False,
    label: str = "simulation",
    distribution: LoadDistribution | None = None,
    irregularity: Irregularity | None = None,
    run_in: float = 0.0,
) -> NewmarkResult:
    """Integrate one passage from t = 0 (first axle at x = -run_in) over n_steps steps of
    dt (s).

    basis: the bridge's modes (frequencies, damping per mode, shapes along the deck);
    phi_out: (n_out, n) mode values at the output points; speed in m/s. Bridge and vehicles
    start at rest in static equilibrium. A state that becomes non-finite or grows past
    GROWTH_LIMIT times the static response raises SimulationError naming `label` (the load
    model), the step and the time. `irregularity` (trainbridge.irregularity): the rail
    profile r(x) (m, downward) under every wheel, on the deck and on the rigid approach
    alike: the wheel's vertical position is the deck's deflection plus r, so the units feel
    k_w r + c_w r' and the deck -(M_w r'' + k_w r + c_w r') (r' and r'' along time: v r_x
    and v^2 r_xx), the units starting at rest in static equilibrium on the profile.
    """
    eff = system.unit_stiffness + (gamma / (beta * dt)) * system.unit_damping
    eff = eff + system.unit_mass / (beta * dt * dt)
    uinv = np.linalg.inv(eff) if eff.shape[0] else np.zeros_like(eff)
    offsets = wheel_offsets(system, distribution, run_in)
    table = contact_table(basis, offsets, float(speed), float(dt), int(n_steps), distribution)
    exc = _excitation(system, irregularity, offsets, float(speed), float(dt), int(n_steps))
    if kernel_name() == "c":
        run = _run_c
    else:
        from trainbridge._numba_kernel import _newmark_kernel as run
    q, qdd, f, z, q_end, qd_end = run(
        float(dt), int(n_steps), np.ascontiguousarray(basis.omega, dtype=float),
        np.ascontiguousarray(basis.zeta, dtype=float),
        table.ptr, table.wheel, table.phi, table.dphi, table.ddphi,
        system.axle_load.astype(float),
        system.wheel_mass.astype(float), system.wheel_stiffness.astype(float),
        system.wheel_damping.astype(float), system.wheel_unit.astype(np.int64),
        np.ascontiguousarray(system.wheel_lever, dtype=float),
        np.ascontiguousarray(system.unit_mass, dtype=float),
        np.ascontiguousarray(system.unit_damping, dtype=float),
        np.ascontiguousarray(uinv, dtype=float),
        float(beta), float(gamma), float(speed) if convective else 0.0,
        bool(record_forces), bool(record_units), *exc,
    )  # fmt: skip
    _check_bounded(q, table, system, basis, dt, label)
    time = np.arange(n_steps + 1) * dt
    phi_out = np.atleast_2d(phi_out)
    return NewmarkResult(
        time=time,
        displacement=q @ phi_out.T,
        acceleration=qdd @ phi_out.T,
        modal_displacement=q,
        modal_acceleration=qdd,
        contact_force=f if record_forces else None,
        unit_displacement=z if record_units else None,
        modal_displacement_end=q_end,
        modal_velocity_end=qd_end,
    )


#: The fast path's recursions of each mode's q'' + 2 zeta omega q' + omega^2 q = f(t):
#: 'newmark' (the average-acceleration rule of the coupled kernel: the same sequence, its
#: period error included) and 'exact' (exact for a load linear between steps).
RECURSIONS = ("newmark", "exact")


def _exp_minus_1_minus_x(x: np.ndarray) -> np.ndarray:
    """e^x - 1 - x for complex x, by its series where |x| is small (no cancellation)."""
    x = np.asarray(x, complex)
    small = np.abs(x) < 0.5
    series = np.zeros_like(x)
    term = x * x / 2.0
    for k in range(3, 24):  # 0.5^23 / 23! is far below the last bit
        series += term
        term = term * x / k
    return np.where(small, series, np.exp(x) - 1.0 - x)


def check_recursion(kind: str) -> None:
    """One clear line for a recursion the fast path does not know (RECURSIONS)."""
    if kind not in RECURSIONS:
        raise InputError(f"'recursion' must be one of {', '.join(RECURSIONS)}, got {kind!r}")


def modal_recursion(omega: np.ndarray, zeta: np.ndarray, dt: float,
                    kind: str = "newmark") -> np.ndarray:  # fmt: skip
    """The coefficients (n, 8) of each mode's two recursions over a step dt (s), for unit
    modal mass, omega (rad/s) and zeta:

        q_k  = b0 f_k + b1 f_k-1 + b2 f_k-2 - c1 q_k-1  - c2 q_k-2,
        q''_k = d0 f_k + d1 f_k-1 + d2 f_k-2 - c1 q''_k-1 - c2 q''_k-2,

    as rows (b0, b1, b2, d0, d1, d2, c1, c2). 'newmark': the average-acceleration rule (its
    bilinear map, period error (omega dt)^2 / 12). 'exact': the load taken linear between
    steps (a first-order hold), each mode's response then exact at the steps: the poles
    e^(lambda dt) of the roots lambda of s^2 + 2 zeta omega s + omega^2, the zeros from
    the hold (the Nigam-Jennings scheme written as a recursion; no period error, no
    stability limit). Underdamped and overdamped modes alike (not zeta = 1 exactly)."""
    omega = np.asarray(omega, float)
    zeta = np.asarray(zeta, float)
    check_recursion(kind)
    coef = np.zeros((omega.size, 8))
    if kind == "newmark":
        a, b, c = 4.0 / (dt * dt), 4.0 * zeta * omega / dt, omega * omega
        d = a + b + c
        coef[:, 0], coef[:, 1], coef[:, 2] = 1.0 / d, 2.0 / d, 1.0 / d
        coef[:, 3], coef[:, 4], coef[:, 5] = a / d, -2.0 * a / d, a / d
        coef[:, 6], coef[:, 7] = 2.0 * (c - a) / d, (a - b + c) / d
        return coef
    if np.any(np.abs(zeta - 1.0) < 1e-6):
        raise InputError("the exact recursion needs a damping ratio other than 1 (critical)")
    root = np.sqrt((zeta * zeta - 1.0).astype(complex))
    lam1, lam2 = omega * (-zeta + root), omega * (-zeta - root)
    parts = []
    for lam in (lam1, lam2):
        x = lam * dt
        e, rest = np.exp(x), _exp_minus_1_minus_x(x)
        q_ = rest / (lam * x)  # the weight of f_k+1 over the step
        p_ = (x + rest) / lam - q_  # that of f_k
        parts.append((e, p_, q_))
    (e1, p1, q1), (e2, p2, q2) = parts
    gap = lam1 - lam2
    # q: [ (P1 + z Q1) / (z - E1) - (P2 + z Q2) / (z - E2) ] / (lambda1 - lambda2)
    coef[:, 0] = ((q1 - q2) / gap).real
    coef[:, 1] = ((p1 - q1 * e2 - p2 + q2 * e1) / gap).real
    coef[:, 2] = ((p2 * e1 - p1 * e2) / gap).real
    # q'' = f + [ lambda1^2 y1 - lambda2^2 y2 ] / (lambda1 - lambda2)
    l1, l2 = lam1 * lam1, lam2 * lam2
    coef[:, 3] = ((l1 * q1 - l2 * q2) / gap).real + 1.0
    coef[:, 4] = ((l1 * (p1 - q1 * e2) - l2 * (p2 - q2 * e1)) / gap - (e1 + e2)).real
    coef[:, 5] = ((l2 * p2 * e1 - l1 * p1 * e2) / gap + e1 * e2).real
    coef[:, 6] = (-(e1 + e2)).real
    coef[:, 7] = (e1 * e2).real
    return coef
