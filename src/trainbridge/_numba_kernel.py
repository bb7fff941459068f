"""The Newmark time loop in numba: the reference implementation, and the fallback where
the compiled C kernel (`_ckernel.c`, a line-by-line port) could not be built.

Imported only when it is used (numba and its cached kernel take ~0.4 s to load); see
`trainbridge.integrator.kernel_name`. Arguments as in `integrator.newmark`.
"""

import numba
import numpy as np

#: steps per block of the deck maximum's best-first search (moving_sweep in _ckernel.c)
DECK_BLOCK = 64


@numba.njit(cache=True)
def _solve(a, b):
    """Solve a x = b for small dense a (partial pivoting); a and b are overwritten."""
    n = b.size
    for k in range(n):
        p = k
        for i in range(k + 1, n):
            if abs(a[i, k]) > abs(a[p, k]):
                p = i
        if p != k:
            for j in range(n):
                a[k, j], a[p, j] = a[p, j], a[k, j]
            b[k], b[p] = b[p], b[k]
        for i in range(k + 1, n):
            f = a[i, k] / a[k, k]
            for j in range(k, n):
                a[i, j] -= f * a[k, j]
            b[i] -= f * b[k]
    x = np.empty(n)
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= a[i, j] * x[j]
        x[i] = s / a[i, i]
    return x


@numba.njit(cache=True)
def _newmark_kernel(
    dt, n_steps, omega, zeta, ptr, pair_wheel, pair_phi, pair_dphi, pair_ddphi,
    load, mw, kw, cw, unit, lever, um, uc, uinv,
    beta, gam, vc, record_forces, record_units,
    has_exc, exc_bridge, exc_unit, z0, zdd0,
):  # fmt: skip
    n = omega.size
    n_u, n_d = uinv.shape[0], uinv.shape[1]
    n_w = load.size
    a0 = 1.0 / (beta * dt * dt)
    a1 = gam / (beta * dt)
    a2 = 1.0 / (beta * dt)
    a3 = 1.0 / (2.0 * beta) - 1.0
    a4 = gam / beta - 1.0
    a5 = dt * (gam / (2.0 * beta) - 1.0)
    c_modal = 2.0 * zeta * omega
    k_modal = omega * omega

    q = np.zeros(n)
    qd = np.zeros(n)
    qdd = np.zeros(n)
    z = np.zeros((n_u, n_d))
    zd = np.zeros((n_u, n_d))
    zdd = np.zeros((n_u, n_d))
    if has_exc:  # the units start in static equilibrium on the rail irregularity
        for u in range(n_u):
            for d in range(n_d):
                z[u, d] = z0[u * n_d + d]
                zdd[u, d] = zdd0[u * n_d + d]

    q_out = np.zeros((n_steps + 1, n))
    qdd_out = np.zeros((n_steps + 1, n))
    f_out = np.zeros((n_steps + 1 if record_forces else 1, n_w))
    z_out = np.zeros((n_steps + 1 if record_units else 1, n_u * n_d))
    if record_forces:
        f_out[0, :] = load
        if has_exc:
            for w in range(n_w):
                f_out[0, w] = load[w] + exc_bridge[0, w]
    if record_units and has_exc:
        for ud in range(n_u * n_d):
            z_out[0, ud] = z0[ud]

    pq = np.empty(n)
    pc = np.empty(n)
    pz = np.empty((n_u, n_d))
    pcz = np.empty((n_u, n_d))
    s_mat = np.empty((n, n))
    rb = np.empty(n)
    rz = np.empty((n_u, n_d))
    avb = np.zeros((n_u, n_d, n))
    abv = np.zeros((n_u, n, n_d))
    active = np.zeros(n_u, dtype=np.bool_)
    phi = np.empty(n)
    dphi = np.empty(n)
    ddphi = np.empty(n)

    for step in range(n_steps):
        for i in range(n):
            pq[i] = a0 * q[i] + a2 * qd[i] + a3 * qdd[i]
            pc[i] = a1 * q[i] + a4 * qd[i] + a5 * qdd[i]
        for u in range(n_u):
            for d in range(n_d):
                pz[u, d] = a0 * z[u, d] + a2 * zd[u, d] + a3 * zdd[u, d]
                pcz[u, d] = a1 * z[u, d] + a4 * zd[u, d] + a5 * zdd[u, d]
            for d in range(n_d):
                s = 0.0
                for e in range(n_d):
                    s += um[u, d, e] * pz[u, e] + uc[u, d, e] * pcz[u, e]
                rz[u, d] = s
            if active[u]:
                avb[u, :, :] = 0.0
                abv[u, :, :] = 0.0
                active[u] = False
        if has_exc:  # the rail irregularity under every wheel, on the deck or off it
            for w in range(n_w):
                u = unit[w]
                if u < 0:
                    continue
                e = exc_unit[step + 1, w]
                for d in range(n_d):
                    rz[u, d] += lever[w, d] * e
        for i in range(n):
            for j in range(n):
                s_mat[i, j] = 0.0
            s_mat[i, i] = k_modal[i] + a0 + a1 * c_modal[i]
            rb[i] = pq[i] + c_modal[i] * pc[i]

        for p in range(ptr[step], ptr[step + 1]):  # the wheelsets on the deck at t + dt
            w = pair_wheel[p]
            for i in range(n):
                phi[i] = pair_phi[p, i]
                dphi[i] = pair_dphi[p, i]
                ddphi[i] = pair_ddphi[p, i]
            phi_pq = 0.0
            phi_pc = 0.0
            dphi_pc = 0.0
            for i in range(n):
                phi_pq += phi[i] * pq[i]
                phi_pc += phi[i] * pc[i]
                dphi_pc += dphi[i] * pc[i]
            m, k, c = mw[w], kw[w], cw[w]
            fw = load[w] + exc_bridge[step + 1, w] if has_exc else load[w]
            for i in range(n):
                rb[i] += fw * phi[i]
                rb[i] += m * phi[i] * (phi_pq + 2.0 * vc * dphi_pc) + c * phi[i] * phi_pc
                for j in range(n):
                    s_mat[i, j] += phi[i] * (
                        (a0 * m + a1 * c + k) * phi[j]
                        + (2.0 * a1 * vc * m + vc * c) * dphi[j]
                        + vc * vc * m * ddphi[j]
                    )
            u = unit[w]
            if u < 0:
                continue
            active[u] = True
            l_pcz = 0.0
            for d in range(n_d):
                l_pcz += lever[w, d] * pcz[u, d]
            kc = k + a1 * c
            for i in range(n):
                rb[i] -= c * phi[i] * l_pcz
            for d in range(n_d):
                ld = lever[w, d]
                if ld == 0.0:
                    continue
                rz[u, d] -= c * ld * phi_pc
                for i in range(n):
                    avb[u, d, i] -= ld * (kc * phi[i] + vc * c * dphi[i])
                    abv[u, i, d] -= kc * phi[i] * ld

        # condense the active units onto q: S -= A_bz A_zz^-1 A_zb, r -= A_bz A_zz^-1 r_z
        for u in range(n_u):
            if not active[u]:
                continue
            for d in range(n_d):
                y = 0.0
                for e in range(n_d):
                    y += uinv[u, d, e] * rz[u, e]
                for i in range(n):
                    rb[i] -= abv[u, i, d] * y
                for j in range(n):
                    yj = 0.0
                    for e in range(n_d):
                        yj += uinv[u, d, e] * avb[u, e, j]
                    for i in range(n):
                        s_mat[i, j] -= abv[u, i, d] * yj
        q1 = _solve(s_mat, rb)

        for i in range(n):
            acc = a0 * (q1[i] - q[i]) - a2 * qd[i] - a3 * qdd[i]
            qd[i] += dt * ((1.0 - gam) * qdd[i] + gam * acc)
            qdd[i] = acc
            q[i] = q1[i]
        for u in range(n_u):
            for d in range(n_d):
                r = rz[u, d]
                if active[u]:
                    for i in range(n):
                        r -= avb[u, d, i] * q[i]
                rz[u, d] = r
            for d in range(n_d):
                z1 = 0.0
                for e in range(n_d):
                    z1 += uinv[u, d, e] * rz[u, e]
                acc = a0 * (z1 - z[u, d]) - a2 * zd[u, d] - a3 * zdd[u, d]
                zd[u, d] += dt * ((1.0 - gam) * zdd[u, d] + gam * acc)
                zdd[u, d] = acc
                z[u, d] = z1

        for i in range(n):
            q_out[step + 1, i] = q[i]
            qdd_out[step + 1, i] = qdd[i]
        if record_units:
            for u in range(n_u):
                for d in range(n_d):
                    z_out[step + 1, u * n_d + d] = z[u, d]
        if record_forces:
            # F_w = F_G - M_w V'' + k_w (l . z - V) + c_w (l . z' - V'); V = 0 off the deck
            for w in range(n_w):
                f = load[w] + exc_bridge[step + 1, w] if has_exc else load[w]
                u = unit[w]
                if u >= 0:
                    for d in range(n_d):
                        f += kw[w] * lever[w, d] * z[u, d] + cw[w] * lever[w, d] * zd[u, d]
                f_out[step + 1, w] = f
            for p in range(ptr[step], ptr[step + 1]):
                w = pair_wheel[p]
                vw = 0.0
                vwd = 0.0
                vwdd = 0.0
                for i in range(n):
                    ph = pair_phi[p, i]
                    dph = pair_dphi[p, i]
                    vw += ph * q[i]
                    vwd += ph * qd[i] + vc * dph * q[i]
                    vwdd += ph * qdd[i] + 2.0 * vc * dph * qd[i] + vc * vc * pair_ddphi[p, i] * q[i]
                f_out[step + 1, w] -= mw[w] * vwdd + kw[w] * vw + cw[w] * vwd
    return q_out, qdd_out, f_out, z_out, q, qd


@numba.njit(cache=True, nogil=True)
def _moving_sweep(dt, coef, dx, g_table, speeds, n_steps, n_tail, phi_out, phi_grid,
                  grid_bound, grid_peak, sos, scratch, e_table, e_modal_t, block_ptr,
                  block_mode, ev_row, ev_eff):  # fmt: skip
    """The moving-load speed sweep (see moving_sweep in _ckernel.c; its twin speed by speed,
    the same operations in the same order, where the C loop runs several speeds in the lanes
    of a vector; scratch: (n_steps.max() + n_tail + 1, n), this loop's rows): each mode's
    two recursions with the coefficients coef (n, 8) of
    integrator.modal_recursion; the deck maximum on each of the grid_bound.size lines of
    phi_grid searched best first; the crossings ev_row, ev_eff read at the crossing)."""
    n = coef.shape[0]
    n_ev = ev_row.size
    n_x = g_table.shape[0]
    n_sec = sos.shape[0]
    b0, b1, b2 = coef[:, 0].copy(), coef[:, 1].copy(), coef[:, 2].copy()
    d0, d1, d2 = coef[:, 3].copy(), coef[:, 4].copy(), coef[:, 5].copy()
    c1, c2 = coef[:, 6].copy(), coef[:, 7].copy()
    q1 = np.zeros(n)
    q2 = np.zeros(n)
    w1 = np.zeros(n)
    w2 = np.zeros(n)
    f1 = np.zeros(n)
    f2 = np.zeros(n)
    n_s = speeds.size
    u_max = np.zeros(n_s)
    a_max = np.zeros(n_s)
    n_l = grid_bound.size
    n_g = phi_grid.shape[0] // n_l
    a_deck = np.zeros((n_s, n_l))
    best = np.zeros(n_l)
    n_e = e_modal_t.shape[1]
    e_max = np.zeros((n_s, n_e))
    e_min = np.zeros((n_s, n_e))
    ev = np.zeros(n_e)
    hi = np.zeros(n_e)
    lo = np.zeros(n_e)
    for s in range(n_s):
        total = n_steps[s] + n_tail
        step_x = speeds[s] * dt / dx
        u_best = 0.0
        for i in range(n):
            q1[i] = q2[i] = w1[i] = w2[i] = f1[i] = f2[i] = 0.0
            scratch[0, i] = 0.0
        for e in range(n_e):
            hi[e] = lo[e] = 0.0
        p_ev = 0  # the next crossing
        for k in range(1, total + 1):
            x = k * step_x
            j = int(x + 1e-9)  # a point of the grid, to rounding, is on it
            frac = max(0.0, x - j)
            u = 0.0
            for i in range(n):
                f = 0.0
                if j + 1 < n_x:
                    f = (1.0 - frac) * g_table[j, i] + frac * g_table[j + 1, i]
                q = b0[i] * f + b1[i] * f1[i] + b2[i] * f2[i] - c1[i] * q1[i] - c2[i] * q2[i]
                a = d0[i] * f + d1[i] * f1[i] + d2[i] * f2[i] - c1[i] * w1[i] - c2[i] * w2[i]
                f2[i] = f1[i]
                f1[i] = f
                q2[i] = q1[i]
                q1[i] = q
                w2[i] = w1[i]
                w1[i] = a
                u += phi_out[i] * q
                scratch[k, i] = a
            if k <= n_steps[s] and u > u_best:
                u_best = u
            # section forces: the table's static part (the modes' quasi-static share
            # already taken out) plus the modal sum of q; every effect at once
            if n_e and k <= n_steps[s]:
                xe = 2.0 * x  # e_table's step is dx / 2
                je = int(xe + 1e-9)
                fe = max(0.0, xe - je)
                for e in range(n_e):
                    ev[e] = 0.0
                    if je + 1 < 2 * n_x:
                        ev[e] = (1.0 - fe) * e_table[je, e] + fe * e_table[je, n_e + e]
                for blk in range(n_e // 4):  # each block's modes only (exact zeros skipped)
                    for m in range(block_ptr[blk], block_ptr[blk + 1]):
                        i = block_mode[m]
                        qi = q1[i]
                        for e in range(4 * blk, 4 * blk + 4):
                            ev[e] += e_modal_t[i, e] * qi
                for e in range(n_e):
                    hi[e] = max(hi[e], ev[e])
                    lo[e] = min(lo[e], ev[e])
                # the crossings in this step: both sides of the break, the modes' share
                # interpolated linearly in time to the crossing
                xe_prev = 2.0 * (k - 1) * step_x
                while p_ev < n_ev and ev_row[p_ev] <= xe + 1e-9:
                    r = ev_row[p_ev]
                    e = ev_eff[p_ev]
                    p_ev += 1
                    w = (r - xe_prev) / (xe - xe_prev) if xe > xe_prev else 1.0
                    w = min(max(w, 0.0), 1.0)
                    m = 0.0
                    for i in range(n):
                        m += e_modal_t[i, e] * (q2[i] + w * (q1[i] - q2[i]))
                    right = e_table[r, e] + m
                    left = (e_table[r - 1, n_e + e] if r >= 1 else 0.0) + m
                    hi[e] = max(hi[e], max(right, left))
                    lo[e] = min(lo[e], min(right, left))
        for e in range(n_e):
            e_max[s, e] = hi[e]
            e_min[s, e] = lo[e]
        for rev in range(2):
            for c in range(n_sec):
                s0, s1, s2, e1, e2 = sos[c, 0], sos[c, 1], sos[c, 2], sos[c, 4], sos[c, 5]
                z1 = np.zeros(n)
                z2 = np.zeros(n)
                for kk in range(total + 1):
                    k = kk if rev == 0 else total - kk
                    for i in range(n):
                        y = scratch[k, i]
                        out = s0 * y + z1[i]
                        z1[i] = s1 * y - e1 * out + z2[i]
                        z2[i] = s2 * y - e2 * out
                        scratch[k, i] = out
        a_best = 0.0
        for k in range(n_steps[s] + 1):
            a = 0.0
            for i in range(n):
                a += phi_out[i] * scratch[k, i]
            a_best = max(a_best, abs(a))
        # the deck maximum on each line, best first (blocks of DECK_BLOCK steps by their
        # largest bound; see moving_sweep in _ckernel.c)
        n_k = n_steps[s] + 1
        n_b = (n_k + DECK_BLOCK - 1) // DECK_BLOCK
        best[:] = a_best
        keys = np.zeros(n_b)
        bounds = np.empty((n_k, n_l))
        for k in range(n_k):
            norm = 0.0
            for i in range(n):
                norm += scratch[k, i] * scratch[k, i]
            norm = np.sqrt(norm)
            for line in range(n_l):
                total_peak = 0.0
                for i in range(n):
                    total_peak += grid_peak[line, i] * abs(scratch[k, i])
                bound = min(total_peak, grid_bound[line] * norm)
                bounds[k, line] = bound
                keys[k // DECK_BLOCK] = max(keys[k // DECK_BLOCK], bound)
        for b in np.argsort(-keys):
            if keys[b] <= best.min():
                break  # no later block can beat any line
            for k in range(b * DECK_BLOCK, min((b + 1) * DECK_BLOCK, n_k)):
                for line in range(n_l):
                    if bounds[k, line] <= best[line]:
                        continue
                    for g in range(line * n_g, (line + 1) * n_g):
                        a = 0.0
                        for i in range(n):
                            a += phi_grid[g, i] * scratch[k, i]
                        best[line] = max(best[line], abs(a))
        u_max[s] = u_best
        a_max[s] = a_best
        a_deck[s, :] = best
    return u_max, a_max, a_deck, e_max, e_min


@numba.njit(cache=True, nogil=True)
def _static_table(raw, corr, jw, w0, w1, n_rows):
    """A train's static section-force table (see static_table in _ckernel.c, its
    line-by-line twin): out (n_rows, n_c, float32) from corr, hi and lo (n_c) from raw."""
    n_grid, n_c = raw.shape
    n_w = jw.size
    out = np.zeros((n_rows, n_c), dtype=np.float32)
    hi = np.full(n_c, -np.inf)
    lo = np.full(n_c, np.inf)
    a_raw = np.zeros(n_c)
    a_corr = np.zeros(n_c)
    first = 0
    end = 0
    for j in range(n_rows):
        while end < n_w and jw[end] <= j:
            end += 1
        while first < end and jw[first] < j - n_grid:
            first += 1
        for c in range(n_c):
            a_raw[c] = 0.0
            a_corr[c] = 0.0
        for w in range(first, end):
            i = j - jw[w]
            if i < n_grid:
                for c in range(n_c):
                    a_raw[c] += w0[w] * raw[i, c]
                    a_corr[c] += w0[w] * corr[i, c]
            if w1[w] != 0.0 and i >= 1:
                for c in range(n_c):
                    a_raw[c] += w1[w] * raw[i - 1, c]
                    a_corr[c] += w1[w] * corr[i - 1, c]
        for c in range(n_c):
            out[j, c] = a_corr[c]
            hi[c] = max(hi[c], a_raw[c])
            lo[c] = min(lo[c], a_raw[c])
    return out, hi, lo
