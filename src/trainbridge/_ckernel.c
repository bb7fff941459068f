/* The Newmark time loop of trainbridge.integrator, compiled at install time.
 *
 * A line-by-line port of trainbridge.integrator._newmark_kernel (the numba version, which
 * stays the reference and the fallback): same operations in the same order, so the two give
 * the same numbers (tested to 1e-12). Called through ctypes with C-contiguous float64 and
 * int64 arrays; no Python API is used in the loop. The module init below only makes the
 * shared object importable, so setuptools can build and find it.
 *
 * Arguments: see integrator._newmark_kernel; has_exc, exc_bridge and exc_unit ((n_steps + 1)
 * x n_w each), z0 and zdd0 (n_u n_d): the rail irregularity's known forces on the bridge and
 * the units, and the units' start in static equilibrium on it (see integrator.newmark).
 * Outputs (allocated by the caller, zeroed):
 * q_out, qdd_out (n_steps + 1, n); f_out (n_steps + 1 or 1, n_w); z_out (n_steps + 1 or 1,
 * n_u n_d); q_end, qd_end (n). Returns 0, or 1 if the effective matrix was singular.
 */
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static int solve(int n, double *a, double *b, double *x) {
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(a[i * n + k]) > fabs(a[p * n + k])) p = i;
        if (p != k) {
            for (int j = 0; j < n; j++) {
                double t = a[k * n + j];
                a[k * n + j] = a[p * n + j];
                a[p * n + j] = t;
            }
            double t = b[k];
            b[k] = b[p];
            b[p] = t;
        }
        if (a[k * n + k] == 0.0) return 1;
        for (int i = k + 1; i < n; i++) {
            double f = a[i * n + k] / a[k * n + k];
            for (int j = k; j < n; j++) a[i * n + j] -= f * a[k * n + j];
            b[i] -= f * b[k];
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (int j = i + 1; j < n; j++) s -= a[i * n + j] * x[j];
        x[i] = s / a[i * n + i];
    }
    return 0;
}

int newmark_kernel(
    double dt, int64_t n_steps, int64_t n, const double *omega, const double *zeta,
    const int64_t *ptr, const int64_t *pair_wheel, const double *pair_phi,
    const double *pair_dphi, const double *pair_ddphi,
    int64_t n_w, const double *load, const double *mw, const double *kw, const double *cw,
    const int64_t *unit, const double *lever, int64_t n_u, int64_t n_d,
    const double *um, const double *uc, const double *uinv,
    double beta, double gam, double vc, int record_forces, int record_units,
    double *q_out, double *qdd_out, double *f_out, double *z_out, double *q_end,
    double *qd_end, int has_exc, const double *exc_bridge, const double *exc_unit,
    const double *z0, const double *zdd0) {
    const double a0 = 1.0 / (beta * dt * dt);
    const double a1 = gam / (beta * dt);
    const double a2 = 1.0 / (beta * dt);
    const double a3 = 1.0 / (2.0 * beta) - 1.0;
    const double a4 = gam / beta - 1.0;
    const double a5 = dt * (gam / (2.0 * beta) - 1.0);
    const int64_t nz = n_u * n_d;
    int status = 0;

    /* one block of scratch memory: 12 vectors of n, s_mat (n x n), 6 unit arrays of nz,
       avb and abv (nz x n each) */
    size_t doubles = 12 * (size_t)n + (size_t)n * n + 6 * (size_t)nz + 2 * (size_t)nz * n;
    double *mem = calloc(doubles > 0 ? doubles : 1, sizeof(double));
    char *active = calloc(n_u > 0 ? (size_t)n_u : 1, 1);
    if (!mem || !active) {
        free(mem);
        free(active);
        return 2;
    }
    double *q = mem, *qd = q + n, *qdd = qd + n, *pq = qdd + n, *pc = pq + n, *rb = pc + n;
    double *c_modal = rb + n, *k_modal = c_modal + n;
    double *phi = k_modal + n, *dphi = phi + n, *ddphi = dphi + n, *q1 = ddphi + n;
    double *s_mat = q1 + n;
    double *z = s_mat + n * n, *zd = z + nz, *zdd = zd + nz, *pz = zdd + nz, *pcz = pz + nz;
    double *rz = pcz + nz;
    double *avb = rz + nz;      /* (n_u, n_d, n) */
    double *abv = avb + nz * n; /* (n_u, n, n_d) */

    for (int64_t i = 0; i < n; i++) {
        c_modal[i] = 2.0 * zeta[i] * omega[i];
        k_modal[i] = omega[i] * omega[i];
    }
    if (has_exc) /* the units start in static equilibrium on the rail irregularity */
        for (int64_t ud = 0; ud < nz; ud++) {
            z[ud] = z0[ud];
            zdd[ud] = zdd0[ud];
        }
    if (record_forces)
        for (int64_t w = 0; w < n_w; w++)
            f_out[w] = has_exc ? load[w] + exc_bridge[w] : load[w];
    if (record_units && has_exc)
        for (int64_t ud = 0; ud < nz; ud++) z_out[ud] = z0[ud];

    for (int64_t step = 0; step < n_steps; step++) {
        for (int64_t i = 0; i < n; i++) {
            pq[i] = a0 * q[i] + a2 * qd[i] + a3 * qdd[i];
            pc[i] = a1 * q[i] + a4 * qd[i] + a5 * qdd[i];
        }
        for (int64_t u = 0; u < n_u; u++) {
            for (int64_t d = 0; d < n_d; d++) {
                int64_t ud = u * n_d + d;
                pz[ud] = a0 * z[ud] + a2 * zd[ud] + a3 * zdd[ud];
                pcz[ud] = a1 * z[ud] + a4 * zd[ud] + a5 * zdd[ud];
            }
            for (int64_t d = 0; d < n_d; d++) {
                double s = 0.0;
                for (int64_t e = 0; e < n_d; e++) {
                    int64_t ude = (u * n_d + d) * n_d + e;
                    s += um[ude] * pz[u * n_d + e] + uc[ude] * pcz[u * n_d + e];
                }
                rz[u * n_d + d] = s;
            }
            if (active[u]) {
                memset(avb + u * n_d * n, 0, sizeof(double) * n_d * n);
                memset(abv + u * n * n_d, 0, sizeof(double) * n * n_d);
                active[u] = 0;
            }
        }
        if (has_exc) /* the rail irregularity under every wheel, on the deck or off it */
            for (int64_t w = 0; w < n_w; w++) {
                int64_t u = unit[w];
                if (u < 0) continue;
                double e = exc_unit[(step + 1) * n_w + w];
                for (int64_t d = 0; d < n_d; d++) rz[u * n_d + d] += lever[w * n_d + d] * e;
            }
        for (int64_t i = 0; i < n; i++) {
            for (int64_t j = 0; j < n; j++) s_mat[i * n + j] = 0.0;
            s_mat[i * n + i] = k_modal[i] + a0 + a1 * c_modal[i];
            rb[i] = pq[i] + c_modal[i] * pc[i];
        }

        for (int64_t p = ptr[step]; p < ptr[step + 1]; p++) {
            int64_t w = pair_wheel[p];
            for (int64_t i = 0; i < n; i++) {
                phi[i] = pair_phi[p * n + i];
                dphi[i] = pair_dphi[p * n + i];
                ddphi[i] = pair_ddphi[p * n + i];
            }
            double phi_pq = 0.0, phi_pc = 0.0, dphi_pc = 0.0;
            for (int64_t i = 0; i < n; i++) {
                phi_pq += phi[i] * pq[i];
                phi_pc += phi[i] * pc[i];
                dphi_pc += dphi[i] * pc[i];
            }
            double m = mw[w], k = kw[w], c = cw[w];
            double fw = has_exc ? load[w] + exc_bridge[(step + 1) * n_w + w] : load[w];
            for (int64_t i = 0; i < n; i++) {
                rb[i] += fw * phi[i];
                rb[i] += m * phi[i] * (phi_pq + 2.0 * vc * dphi_pc) + c * phi[i] * phi_pc;
                for (int64_t j = 0; j < n; j++)
                    s_mat[i * n + j] += phi[i] * ((a0 * m + a1 * c + k) * phi[j]
                                                  + (2.0 * a1 * vc * m + vc * c) * dphi[j]
                                                  + vc * vc * m * ddphi[j]);
            }
            int64_t u = unit[w];
            if (u < 0) continue;
            active[u] = 1;
            double l_pcz = 0.0;
            for (int64_t d = 0; d < n_d; d++) l_pcz += lever[w * n_d + d] * pcz[u * n_d + d];
            double kc = k + a1 * c;
            for (int64_t i = 0; i < n; i++) rb[i] -= c * phi[i] * l_pcz;
            for (int64_t d = 0; d < n_d; d++) {
                double ld = lever[w * n_d + d];
                if (ld == 0.0) continue;
                rz[u * n_d + d] -= c * ld * phi_pc;
                for (int64_t i = 0; i < n; i++) {
                    avb[(u * n_d + d) * n + i] -= ld * (kc * phi[i] + vc * c * dphi[i]);
                    abv[(u * n + i) * n_d + d] -= kc * phi[i] * ld;
                }
            }
        }

        /* condense the active units onto q */
        for (int64_t u = 0; u < n_u; u++) {
            if (!active[u]) continue;
            for (int64_t d = 0; d < n_d; d++) {
                double y = 0.0;
                for (int64_t e = 0; e < n_d; e++)
                    y += uinv[(u * n_d + d) * n_d + e] * rz[u * n_d + e];
                for (int64_t i = 0; i < n; i++) rb[i] -= abv[(u * n + i) * n_d + d] * y;
                for (int64_t j = 0; j < n; j++) {
                    double yj = 0.0;
                    for (int64_t e = 0; e < n_d; e++)
                        yj += uinv[(u * n_d + d) * n_d + e] * avb[(u * n_d + e) * n + j];
                    for (int64_t i = 0; i < n; i++)
                        s_mat[i * n + j] -= abv[(u * n + i) * n_d + d] * yj;
                }
            }
        }
        if (solve((int)n, s_mat, rb, q1)) {
            status = 1;
            break;
        }

        for (int64_t i = 0; i < n; i++) {
            double acc = a0 * (q1[i] - q[i]) - a2 * qd[i] - a3 * qdd[i];
            qd[i] += dt * ((1.0 - gam) * qdd[i] + gam * acc);
            qdd[i] = acc;
            q[i] = q1[i];
        }
        for (int64_t u = 0; u < n_u; u++) {
            for (int64_t d = 0; d < n_d; d++) {
                double r = rz[u * n_d + d];
                if (active[u])
                    for (int64_t i = 0; i < n; i++) r -= avb[(u * n_d + d) * n + i] * q[i];
                rz[u * n_d + d] = r;
            }
            for (int64_t d = 0; d < n_d; d++) {
                int64_t ud = u * n_d + d;
                double z1 = 0.0;
                for (int64_t e = 0; e < n_d; e++) z1 += uinv[ud * n_d + e] * rz[u * n_d + e];
                double acc = a0 * (z1 - z[ud]) - a2 * zd[ud] - a3 * zdd[ud];
                zd[ud] += dt * ((1.0 - gam) * zdd[ud] + gam * acc);
                zdd[ud] = acc;
                z[ud] = z1;
            }
        }

        for (int64_t i = 0; i < n; i++) {
            q_out[(step + 1) * n + i] = q[i];
            qdd_out[(step + 1) * n + i] = qdd[i];
        }
        if (record_units)
            for (int64_t ud = 0; ud < nz; ud++) z_out[(step + 1) * nz + ud] = z[ud];
        if (record_forces) {
            double *f = f_out + (step + 1) * n_w;
            for (int64_t w = 0; w < n_w; w++) {
                double fw = has_exc ? load[w] + exc_bridge[(step + 1) * n_w + w] : load[w];
                int64_t u = unit[w];
                if (u >= 0)
                    for (int64_t d = 0; d < n_d; d++)
                        fw += kw[w] * lever[w * n_d + d] * z[u * n_d + d]
                              + cw[w] * lever[w * n_d + d] * zd[u * n_d + d];
                f[w] = fw;
            }
            for (int64_t p = ptr[step]; p < ptr[step + 1]; p++) {
                int64_t w = pair_wheel[p];
                double vw = 0.0, vwd = 0.0, vwdd = 0.0;
                for (int64_t i = 0; i < n; i++) {
                    double ph = pair_phi[p * n + i], dph = pair_dphi[p * n + i];
                    vw += ph * q[i];
                    vwd += ph * qd[i] + vc * dph * q[i];
                    vwdd += ph * qdd[i] + 2.0 * vc * dph * qd[i]
                            + vc * vc * pair_ddphi[p * n + i] * q[i];
                }
                f[w] -= mw[w] * vwdd + kw[w] * vw + cw[w] * vwd;
            }
        }
    }
    for (int64_t i = 0; i < n; i++) {
        q_end[i] = q[i];
        qd_end[i] = qd[i];
    }
    free(mem);
    free(active);
    return status;
}

/* The moving-load speed sweep of trainbridge.envelope (numba twin: _numba_kernel._moving_sweep).
 *
 * A train of constant loads over a linear modal bridge: each mode is an independent
 * oscillator q'' + 2 zeta w q' + w^2 q = G(x), with G(x) = sum_w P_w phi(x - o_w) the modal
 * load as a function of the front axle's position x, tabulated once per train on the grid
 * x_j = j dx (g_table, (n_x, n)); the speed only sets where x = v k dt is sampled.
 *
 * Each mode advances by two recursions whose coefficients coef (n x 8, per mode
 * b0 b1 b2 d0 d1 d2 c1 c2; trainbridge.integrator.modal_recursion) the caller chooses,
 *     q_k = b0 f_k + b1 f_k-1 + b2 f_k-2 - c1 q_k-1 - c2 q_k-2,
 *     a_k = d0 f_k + d1 f_k-1 + d2 f_k-2 - c1 a_k-1 - c2 a_k-2,
 * from rest (f_0 = 0, as in the coupled kernel): Newmark's average-acceleration rule (the
 * bilinear map of each mode's transfer function: the coupled kernel's sequence, with its
 * period error) or the exact response to a load linear between steps (no period error).
 * Far shorter
 * dependency chains. Per speed, over n_steps[s] + n_tail steps (the tail is free vibration,
 * so that the filter sees no edge): the accelerations filtered forward and backward by the
 * second-order sections `sos` (n_sec x 6, zero phase), then the maxima over steps
 * 0..n_steps: u_max (downward), a_max (|filtered a| at the output point), a_deck (n_s, n_l:
 * the larger of a_max and the largest |filtered a| on each of n_l lines of n_g points, the
 * grid phi_grid (n_l n_g, n); a 2-D deck has one line, the deck grid). The deck maximum is
 * searched best first: a step's bound on line l, min(grid_bound_l |a|, sum_i grid_peak_li
 * |a_i|) with grid_bound_l >= max_g |phi_g| and grid_peak_li >= max_g |phi_gi| on the line,
 * is never below |a| at any of its points, and blocks of DECK_BLOCK steps are visited by their
 * largest bound: the search stops at the first block no line can gain from, and within a
 * block a line's points are visited only where its bound beats its maximum so far. Only
 * points that cannot beat the maximum are skipped, so the result is the maximum over every
 * step and point, bitwise (the same |a| values; a maximum does not depend on the order).
 * The speeds run LANES at a time (sweep_pack): their recursions, low-pass, output-point
 * maxima, deck bounds and section forces in the lanes of a vector, each lane the operations
 * of one speed in the order of the numba twin's scalar loop (so the same values, bitwise:
 * tested); the crossings and the deck search speed by speed.
 * Section forces (n_e effects): at every step up to n_steps, e_table (2 n_x, 2 n_e, float, on the grid of step dx / 2, which holds every
 * HSLM-A axle: the train's static effects less the modes' quasi-static share
 * sum_i r_ei G_i / w_i^2, just right of x_j and just left of x_j+1, interpolated
 * between the two) plus sum_i r_ei q_i with
 * r_ei = e_modal_t[i, e]: the static correction of trainbridge.sections, the same sum
 * regrouped (n_e a multiple of 4, padded with zeros by the caller); their largest and smallest values go to e_max and e_min (n_s, n_e; both
 * start at 0). Effects e0 .. e0 + 3 sum the modes block_mode[block_ptr[e0 / 4] ..
 * block_ptr[e0 / 4 + 1]) only, ascending: those with a coefficient other than an exact
 * zero in the block (a bending effect has none on a torsional mode of an uncoupled deck,
 * a twist none on a bending mode), which leaves every sum bitwise the same. The n_ev
 * crossings (ev_row, sorted, and ev_eff: the e_table row where effect ev_eff breaks, an
 * axle crossing a jump or a kink of its influence line; none: only the steps are read)
 * are read too, at the crossing itself: both sides of it, the modes' share interpolated
 * linearly in time between the two steps around it, so that an extreme right at the
 * crossing is not missed by up to a step's travel. Returns 0, or 2 if memory ran out.
 */
/* Steps ahead whose section-force table row moving_sweep prefetches (a tuning constant). */
#define PREFETCH_STEPS 8
/* Steps per block of moving_sweep's best-first search of the deck maximum (a tuning constant:
   no effect on any value). */
#define DECK_BLOCK 64

typedef struct {
    double key; /* the largest bound of the block's steps over the lines */
    int64_t block;
} DeckBlock;

static int by_key_descending(const void *a, const void *b) {
    const double x = ((const DeckBlock *)a)->key, y = ((const DeckBlock *)b)->key;
    return (x < y) - (x > y);
}

/* Speeds advanced together, one per lane of a vector (a tuning constant: no effect on any
   value; every lane runs the scalar operations of one speed, in the same order). */
#define LANES 4
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi" /* the vectors never cross a library boundary */
#endif
typedef double vd __attribute__((vector_size(8 * LANES)));
typedef int64_t vi __attribute__((vector_size(8 * LANES)));

static inline vi splat_i(int64_t x) {
    vi v;
    for (int l = 0; l < LANES; l++) v[l] = x;
    return v;
}

static inline vd splat(double x) {
    vd v;
    for (int l = 0; l < LANES; l++) v[l] = x;
    return v;
}

/* a where mask (all bits set), else b; |a| (macros: no vector crosses a call) */
#define pick(mask, a, b) ((vd)(((vi)(a) & (mask)) | ((vi)(b) & ~(mask))))
#define vabs(a) ((vd)((vi)(a) & splat_i(INT64_MAX)))

/* One pack of up to LANES speeds (speeds[p0 .. p0 + n_p)) through moving_sweep's passage:
 * see moving_sweep. The speeds' recursions, low-pass, bounds and section forces run in the
 * lanes of vd (the last pack's unused lanes repeat its last speed, and are dropped; a lane
 * past its passage keeps its extremes); the crossings and the deck search per speed. */
/* Built twice where the compiler can: for AVX2 (four lanes in one instruction) and for any
   x86-64 (two), the one the processor supports chosen when the library loads (GCC's ifunc,
   with glibc; elsewhere the portable one only); the same operations in both, so the same
   values. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__)
#define PACK_TARGETS __attribute__((target_clones("avx2", "default")))
#else
#define PACK_TARGETS
#endif

PACK_TARGETS static void sweep_pack(
    double dt, int64_t n, const vd *restrict cb, int64_t n_x, double dx,
    const double *restrict g_table, int64_t p0, int64_t n_p, const double *speeds,
    const int64_t *n_steps, int64_t n_tail, const double *restrict phi_out, int64_t n_l,
    int64_t n_g, const double *restrict phi_grid, const double *restrict grid_bound,
    const vd *restrict peak_v, int64_t n_sec, const double *sos, vd *restrict rows,
    double *u_max, double *a_max, double *a_deck, int64_t n_e, const float *restrict e_table,
    const double *restrict e_modal_t, double *restrict e_max, double *restrict e_min,
    const int64_t *restrict block_ptr, const int64_t *restrict block_mode, int64_t n_ev,
    const int64_t *restrict ev_row, const int64_t *restrict ev_eff, vd *restrict state,
    vd *restrict hi, vd *restrict lo, double *restrict bounds, double *restrict best,
    double *restrict acc_l, DeckBlock *restrict order, int64_t max_b) {
    const vd *b0 = cb, *b1 = b0 + n, *b2 = b1 + n, *d0 = b2 + n, *d1 = d0 + n, *d2 = d1 + n;
    const vd *c1 = d2 + n, *c2 = c1 + n;
    vd *restrict q1 = state, *restrict q2 = q1 + n, *restrict w1 = q2 + n, *restrict w2 = w1 + n;
    vd *restrict f1 = w2 + n, *restrict f2 = f1 + n, *restrict zi = f2 + n; /* (n_sec, 2, n) */
    int64_t sp[LANES], total[LANES], p_ev[LANES], k_max = 0;
    double step_x[LANES], xs[LANES]; /* each lane's step and its front axle at step k */
    vi steps_v, total_v;
    vd u_best = splat(0.0), a_best = splat(0.0);
    for (int l = 0; l < LANES; l++) {
        sp[l] = p0 + (l < n_p ? l : n_p - 1);
        total[l] = n_steps[sp[l]] + n_tail;
        step_x[l] = speeds[sp[l]] * dt / dx;
        steps_v[l] = n_steps[sp[l]];
        total_v[l] = total[l];
        p_ev[l] = 0; /* the next crossing */
        if (total[l] > k_max) k_max = total[l];
    }
    for (int64_t i = 0; i < n; i++) {
        q1[i] = q2[i] = w1[i] = w2[i] = f1[i] = f2[i] = splat(0.0);
        rows[i] = splat(0.0);
    }
    for (int64_t e = 0; e < n_e; e++) hi[e] = lo[e] = splat(0.0);
    for (int64_t k = 1; k <= k_max; k++) {
        vd frac;
        vi on_v; /* the lanes whose load is on the table */
        int64_t j[LANES];
        for (int l = 0; l < LANES; l++) {
            const double x = xs[l] = k * step_x[l];
            j[l] = (int64_t)(x + 1e-9); /* a point of the grid, to rounding, is on it */
            const double fr = x - (double)j[l];
            frac[l] = fr < 0.0 ? 0.0 : fr;
            /* past the table: no load (frac, g0 and g1 of row 0 are then unused) */
            const int on = j[l] + 1 < n_x;
            on_v[l] = on ? -1 : 0;
            if (!on) j[l] = 0;
            /* the modal load's row PREFETCH_STEPS ahead (no effect on any value) */
            const int64_t ja = (int64_t)((k + PREFETCH_STEPS) * step_x[l] + 1e-9);
            if (ja + 1 < n_x) __builtin_prefetch(g_table + ja * n, 0, 1);
        }
        const vd one_minus = splat(1.0) - frac;
        vd u = splat(0.0);
        vd *row = rows + k * n;
        for (int64_t i = 0; i < n; i++) {
            vd g0, g1;
            for (int l = 0; l < LANES; l++) {
                g0[l] = g_table[j[l] * n + i];
                g1[l] = g_table[(j[l] + 1) * n + i];
            }
            const vd f = pick(on_v, one_minus * g0 + frac * g1, splat(0.0));
            const vd q = b0[i] * f + b1[i] * f1[i] + b2[i] * f2[i] - c1[i] * q1[i] -
                         c2[i] * q2[i];
            const vd a = d0[i] * f + d1[i] * f1[i] + d2[i] * f2[i] - c1[i] * w1[i] -
                         c2[i] * w2[i];
            f2[i] = f1[i];
            f1[i] = f;
            q2[i] = q1[i];
            q1[i] = q;
            w2[i] = w1[i];
            w1[i] = a;
            u += splat(phi_out[i]) * q;
            row[i] = a;
        }
        const vi counted = (vi)(splat_i(k) <= steps_v);
        u_best = pick(counted & (vi)(u > u_best), u, u_best);
        if (!n_e) continue;
        /* section forces, every lane at once: the table's static part (the modes'
           quasi-static share already taken out) plus the modal sum of q, each lane the
           scalar operations of its speed in their order; a lane past its passage, or a
           repeated speed's, keeps its extremes */
        vd fe_v;
        vi live_e, on_ev;
        const float *t0[LANES], *t1[LANES];
        double xes[LANES]; /* each lane's front axle in e_table's rows (its step is dx / 2) */
        for (int l = 0; l < LANES; l++) {
            /* row j: the static part just right of x_j (A) and just left of x_j+1 (B), so
               that a jump on the grid (an axle crossing a section, entering or leaving) is
               not spread over the interval */
            const double xe = xes[l] = 2.0 * xs[l];
            const int64_t je = (int64_t)(xe + 1e-9);
            /* the row PREFETCH_STEPS steps ahead, from memory into the cache while this step
               computes (the table is larger than the cache; no effect on any value) */
            const int64_t ahead = (int64_t)(2.0 * (k + PREFETCH_STEPS) * step_x[l] + 1e-9);
            if (l < n_p && ahead + 1 < 2 * n_x) {
                const char *row_ahead = (const char *)(e_table + ahead * 2 * n_e);
                for (int64_t byte = 0; byte < 2 * n_e * (int64_t)sizeof(float); byte += 64)
                    __builtin_prefetch(row_ahead + byte, 0, 1);
            }
            const double fe = xe - (double)je > 0.0 ? xe - (double)je : 0.0;
            const int on_e = je + 1 < 2 * n_x;
            t0[l] = on_e ? e_table + je * 2 * n_e : e_table;
            t1[l] = t0[l] + n_e;
            fe_v[l] = fe;
            on_ev[l] = on_e ? -1 : 0;
            live_e[l] = l < n_p && k <= n_steps[sp[l]] ? -1 : 0;
        }
        const vd one_minus_fe = splat(1.0) - fe_v;
        for (int64_t e0 = 0; e0 < n_e; e0 += 4) {
            vd v[4];
            for (int b = 0; b < 4; b++) {
                vd a0, a1;
                for (int l = 0; l < LANES; l++) {
                    a0[l] = (double)t0[l][e0 + b];
                    a1[l] = (double)t1[l][e0 + b];
                }
                v[b] = pick(on_ev, one_minus_fe * a0 + fe_v * a1, splat(0.0));
            }
            /* the modes of this block's effects: an exact zero adds nothing */
            for (int64_t m = block_ptr[e0 / 4]; m < block_ptr[e0 / 4 + 1]; m++) {
                const int64_t i = block_mode[m];
                const double *r = e_modal_t + i * n_e + e0;
                const vd qi = q1[i];
                for (int b = 0; b < 4; b++) v[b] += splat(r[b]) * qi;
            }
            for (int b = 0; b < 4; b++) { /* not fmax: a libm call without -ffast-math */
                vd *h = hi + e0 + b, *w = lo + e0 + b;
                *h = pick(live_e & (vi)(v[b] > *h), v[b], *h);
                *w = pick(live_e & (vi)(v[b] < *w), v[b], *w);
            }
        }
        for (int l = 0; l < n_p; l++) { /* a repeated speed's lanes: no crossings */
            if (k > n_steps[sp[l]]) continue;
            /* the crossings in this step (rows of e_table, sorted): where an axle crosses a
               break of an effect (a jump, a kink), both sides, with the modes' share
               interpolated linearly in time to the crossing */
            const double xe = xes[l];
            const double xe_prev = 2.0 * (double)(k - 1) * step_x[l];
            while (p_ev[l] < n_ev && (double)ev_row[p_ev[l]] <= xe + 1e-9) {
                const int64_t r = ev_row[p_ev[l]], e = ev_eff[p_ev[l]];
                p_ev[l]++;
                double t = xe > xe_prev ? ((double)r - xe_prev) / (xe - xe_prev) : 1.0;
                t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
                double m = 0.0;
                for (int64_t i = 0; i < n; i++)
                    m += e_modal_t[i * n_e + e] * (q2[i][l] + t * (q1[i][l] - q2[i][l]));
                const double right = e_table[r * 2 * n_e + e] + m;
                const double left = (r >= 1 ? e_table[(r - 1) * 2 * n_e + n_e + e] : 0.0) + m;
                const double top = right > left ? right : left;
                const double bottom = right < left ? right : left;
                hi[e][l] = top > hi[e][l] ? top : hi[e][l];
                lo[e][l] = bottom < lo[e][l] ? bottom : lo[e][l];
            }
        }
    }
    /* zero-phase low-pass: the sections one after the other (transposed direct form II,
       every mode at once), forward over each speed's steps 0..total, then the same
       backward from its total: a lane past its total keeps its filter at rest */
    for (int pass = 0; pass < 2; pass++) {
        for (int64_t c = 0; c < n_sec; c++) {
            const vd s0 = splat(sos[6 * c]), s1 = splat(sos[6 * c + 1]);
            const vd s2 = splat(sos[6 * c + 2]), e1 = splat(sos[6 * c + 4]);
            const vd e2 = splat(sos[6 * c + 5]);
            vd *restrict z1 = zi, *restrict z2 = zi + n;
            for (int64_t i = 0; i < n; i++) z1[i] = z2[i] = splat(0.0);
            for (int64_t kk = 0; kk <= k_max; kk++) {
                const int64_t k = pass == 0 ? kk : k_max - kk;
                const vi live = (vi)(splat_i(k) <= total_v);
                vd *row = rows + k * n;
                for (int64_t i = 0; i < n; i++) {
                    const vd y = row[i];
                    const vd out = s0 * y + z1[i];
                    z1[i] = pick(live, s1 * y - e1 * out + z2[i], splat(0.0));
                    z2[i] = pick(live, s2 * y - e2 * out, splat(0.0));
                    row[i] = pick(live, out, y);
                }
            }
        }
    }
    /* the output point's largest |a|, and each step's bound on each line (see above) */
    int64_t n_k[LANES], n_b[LANES];
    for (int l = 0; l < LANES; l++) {
        n_k[l] = n_steps[sp[l]] + 1;
        n_b[l] = (n_k[l] + DECK_BLOCK - 1) / DECK_BLOCK;
        for (int64_t b = 0; b < n_b[l]; b++) {
            order[l * max_b + b].key = 0.0;
            order[l * max_b + b].block = b;
        }
    }
    const int64_t k_top = k_max - n_tail; /* the largest n_steps of the pack */
    for (int64_t k = 0; k <= k_top; k++) {
        const vd *acc = rows + k * n;
        const vi counted = (vi)(splat_i(k) <= steps_v);
        vd a = splat(0.0), norm = splat(0.0);
        for (int64_t i = 0; i < n; i++) a += splat(phi_out[i]) * acc[i];
        a = vabs(a);
        a_best = pick(counted & (vi)(a > a_best), a, a_best);
        for (int64_t i = 0; i < n; i++) norm += acc[i] * acc[i];
        for (int l = 0; l < LANES; l++) norm[l] = sqrt(norm[l]);
        for (int64_t ln = 0; ln < n_l; ln++) {
            vd sum = splat(0.0);
            for (int64_t i = 0; i < n; i++) sum += peak_v[ln * n + i] * vabs(acc[i]);
            const vd by_norm = splat(grid_bound[ln]) * norm;
            const vd bound = pick((vi)(sum < by_norm), sum, by_norm);
            for (int l = 0; l < LANES; l++) {
                if (k >= n_k[l]) continue;
                bounds[(l * (k_top + 1) + k) * n_l + ln] = bound[l];
                DeckBlock *block = order + l * max_b + k / DECK_BLOCK;
                if (bound[l] > block->key) block->key = bound[l];
            }
        }
    }
    for (int l = 0; l < n_p; l++) {
        const int64_t s = sp[l];
        for (int64_t e = 0; e < n_e; e++) {
            e_max[s * n_e + e] = hi[e][l];
            e_min[s * n_e + e] = lo[e][l];
        }
        /* the deck maximum on each line, best first (see above) */
        DeckBlock *ord = order + l * max_b;
        const double *bnd = bounds + l * (k_top + 1) * n_l;
        for (int64_t ln = 0; ln < n_l; ln++) best[ln] = a_best[l];
        qsort(ord, (size_t)n_b[l], sizeof *ord, by_key_descending);
        for (int64_t b = 0; b < n_b[l]; b++) {
            double least = best[0];
            for (int64_t ln = 1; ln < n_l; ln++)
                if (best[ln] < least) least = best[ln];
            if (ord[b].key <= least) break; /* no later block can beat any line */
            const int64_t k0 = ord[b].block * DECK_BLOCK;
            const int64_t k1 = k0 + DECK_BLOCK < n_k[l] ? k0 + DECK_BLOCK : n_k[l];
            for (int64_t k = k0; k < k1; k++) {
                for (int64_t i = 0; i < n; i++) acc_l[i] = rows[k * n + i][l];
                for (int64_t ln = 0; ln < n_l; ln++) {
                    if (bnd[k * n_l + ln] <= best[ln]) continue;
                    const double *grid = phi_grid + ln * n_g * n;
                    for (int64_t g = 0; g < n_g; g++) {
                        double a = 0.0;
                        for (int64_t i = 0; i < n; i++) a += grid[g * n + i] * acc_l[i];
                        if (fabs(a) > best[ln]) best[ln] = fabs(a);
                    }
                }
            }
        }
        u_max[s] = u_best[l];
        a_max[s] = a_best[l];
        for (int64_t ln = 0; ln < n_l; ln++) a_deck[s * n_l + ln] = best[ln];
    }
}

int moving_sweep(
    double dt, int64_t n, const double *restrict coef, int64_t n_x, double dx,
    const double *restrict g_table, int64_t n_s, const double *speeds, const int64_t *n_steps,
    int64_t n_tail, const double *restrict phi_out, int64_t n_l, int64_t n_g,
    const double *restrict phi_grid, const double *restrict grid_bound,
    const double *restrict grid_peak, int64_t n_sec, const double *sos, double *u_max,
    double *a_max, double *a_deck, int64_t n_e, const float *restrict e_table,
    const double *restrict e_modal_t, double *restrict e_max, double *restrict e_min,
    const int64_t *restrict block_ptr, const int64_t *restrict block_mode, int64_t n_ev,
    const int64_t *restrict ev_row, const int64_t *restrict ev_eff) {
    int64_t max_k = 1;
    for (int64_t s = 0; s < n_s; s++)
        if (n_steps[s] + n_tail + 1 > max_k) max_k = n_steps[s] + n_tail + 1;
    const int64_t max_b = (max_k + DECK_BLOCK - 1) / DECK_BLOCK;
    const size_t n_vd = 8 * (size_t)n + (size_t)n_l * n + 6 * (size_t)n + 2 * (size_t)n_sec * n +
                        (size_t)max_k * n + 2 * (size_t)n_e;
    vd *vmem = aligned_alloc(sizeof(vd), (n_vd + 1) * sizeof(vd));
    double *mem = calloc(LANES * (size_t)max_k * n_l + (size_t)n_l + (size_t)n + 1,
                         sizeof(double));
    DeckBlock *order = malloc(LANES * (size_t)max_b * sizeof(DeckBlock));
    if (!vmem || !mem || !order) {
        free(vmem);
        free(mem);
        free(order);
        return 2;
    }
    vd *cb = vmem, *peak_v = cb + 8 * n, *state = peak_v + n_l * n;
    vd *rows = state + 6 * n + 2 * n_sec * n, *hi = rows + max_k * n, *lo = hi + n_e;
    for (int64_t i = 0; i < n; i++) /* one vector per coefficient and mode, every lane alike */
        for (int c = 0; c < 8; c++) cb[c * n + i] = splat(coef[8 * i + c]);
    for (int64_t c = 0; c < n_l * n; c++) peak_v[c] = splat(grid_peak[c]); /* and per line */
    double *bounds = mem;
    double *best = bounds + LANES * max_k * n_l, *acc_l = best + n_l;
    for (int64_t p0 = 0; p0 < n_s; p0 += LANES) {
        const int64_t n_p = n_s - p0 < LANES ? n_s - p0 : LANES;
        sweep_pack(dt, n, cb, n_x, dx, g_table, p0, n_p, speeds, n_steps, n_tail, phi_out, n_l,
                   n_g, phi_grid, grid_bound, peak_v, n_sec, sos, rows, u_max, a_max, a_deck,
                   n_e, e_table, e_modal_t, e_max, e_min, block_ptr, block_mode, n_ev, ev_row,
                   ev_eff, state, hi, lo, bounds, best, acc_l, order, max_b);
    }
    free(vmem);
    free(mem);
    free(order);
    return 0;
}

/* The static section-force table of one train for moving_sweep (numba twin:
 * _numba_kernel._static_table). From a unit load's tables on the deck grid s_i = i h
 * (raw: the static effects; corr: the same less the modes' quasi-static share; each
 * (n_grid, n_c)), the train's, shifted to every axle: row j (front axle at j h) is
 *     T_j = sum_w w0_w U_(j - j_w) + w1_w U_(j - j_w - 1),
 * axle w at j_w h + frac h (j_w sorted, non-decreasing) with w0 = P (1 - frac) and
 * w1 = P frac (0 on the grid): an axle between grid points is shared between its two
 * neighbours. Each row is gathered from the axles on the deck, in the order (and so with
 * the roundings) of sections.shift_add's scatter. out (n_rows, n_c) = T of corr, in single
 * precision; hi and lo (n_c) = the largest and smallest T of raw over the rows.
 */
PACK_TARGETS int static_table(int64_t n_grid, int64_t n_c, const double *restrict raw,
                 const double *restrict corr, int64_t n_w, const int64_t *jw, const double *w0,
                 const double *w1, int64_t n_rows, float *restrict out, double *restrict hi,
                 double *restrict lo) {
    double *acc = calloc(2 * (size_t)n_c + 1, sizeof(double));
    if (!acc) return 2;
    double *a_raw = acc, *a_corr = acc + n_c;
    for (int64_t c = 0; c < n_c; c++) {
        hi[c] = -INFINITY;
        lo[c] = INFINITY;
    }
    int64_t first = 0, end = 0; /* the axles with j - n_grid <= j_w <= j */
    for (int64_t j = 0; j < n_rows; j++) {
        while (end < n_w && jw[end] <= j) end++;
        while (first < end && jw[first] < j - n_grid) first++;
        for (int64_t c = 0; c < n_c; c++) a_raw[c] = a_corr[c] = 0.0;
        for (int64_t w = first; w < end; w++) {
            int64_t i = j - jw[w];
            if (i < n_grid) {
                const double *r = raw + i * n_c, *k = corr + i * n_c;
                for (int64_t c = 0; c < n_c; c++) {
                    a_raw[c] += w0[w] * r[c];
                    a_corr[c] += w0[w] * k[c];
                }
            }
            if (w1[w] != 0.0 && i >= 1) {
                const double *r = raw + (i - 1) * n_c, *k = corr + (i - 1) * n_c;
                for (int64_t c = 0; c < n_c; c++) {
                    a_raw[c] += w1[w] * r[c];
                    a_corr[c] += w1[w] * k[c];
                }
            }
        }
        for (int64_t c = 0; c < n_c; c++) {
            out[j * n_c + c] = (float)a_corr[c];
            hi[c] = a_raw[c] > hi[c] ? a_raw[c] : hi[c];
            lo[c] = a_raw[c] < lo[c] ? a_raw[c] : lo[c];
        }
    }
    free(acc);
    return 0;
}

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_ckernel",
                                    "Compiled Newmark kernel (called through ctypes).", -1,
                                    NULL};

PyMODINIT_FUNC PyInit__ckernel(void) { return PyModule_Create(&module); }
