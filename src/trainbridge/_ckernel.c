/* The Newmark time loop of trainbridge.integrator, compiled at install time.
 *
 * A line-by-line port of trainbridge.integrator._newmark_kernel (the numba version, which
 * stays the reference and the fallback): same operations in the same order, so the two give
 * the same numbers (tested to 1e-12). Called through ctypes with C-contiguous float64 and
 * int64 arrays; no Python API is used in the loop. The module init below only makes the
 * shared object importable, so setuptools can build and find it.
 *
 * Arguments: see integrator._newmark_kernel. Outputs (allocated by the caller, zeroed):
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
    double *qd_end) {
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
    if (record_forces)
        for (int64_t w = 0; w < n_w; w++) f_out[w] = load[w];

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
            for (int64_t i = 0; i < n; i++) {
                rb[i] += load[w] * phi[i];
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
                double fw = load[w];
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

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_ckernel",
                                    "Compiled Newmark kernel (called through ctypes).", -1,
                                    NULL};

PyMODINIT_FUNC PyInit__ckernel(void) { return PyModule_Create(&module); }
