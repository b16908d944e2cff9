/* The compiled residual and exact banded Jacobian of the single-species 1-D model
 * (granulex.models.single_1d.SingleSpecies1D), and a banded LU solver.
 *
 * The layout is that of granulex.models.fv1d / single_1d (vertex-centred finite volumes of
 * (3.25)-(3.35), half cells at the walls, the annulus metric, the constraint rows); the
 * node-local physics — closures, walls, effects — are the generated kernels of
 * ../_generated/fv1d_kernels.h (granulex.symbolic.fused), which return values and exact
 * derivatives. Each row's derivatives follow by the chain rule, so the Jacobian is exact, as
 * the complex-step one it replaces (tests/unit/test_compiled.py compares the two).
 *
 * Unknowns per node j: u, l = ln T, pi = ln P, I; rows per node: the scaled momentum and
 * energy balances, the pressure row, the volume-fraction integral row. The Jacobian is
 * written in the band storage of scipy.linalg.solve_banded: ab[band + i - j, j] = J[i, j].
 * No numpy C API: arrays are passed through the buffer protocol.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../_generated/fv1d_kernels.h"

#define NF 4
#define MAX_EFFECTS 32
#define NWP 6 /* wall parameters */

enum { S_U, S_T, S_W, S_P, S_NU, S_G, S_ETA, S_KAPPA, S_R, S_S0, S_Q0, S_S1, S_Q1 };

typedef struct {
    int n, closure, n_side, n_eff;
    int wall_kind[2], side_kind[2], eff[MAX_EFFECTS];
    double nu_bar, inv_RH, U[2], par[NPAR], pi_coef;
    double wall_par[2][NWP], side_par[2][NWP];
    double *r, *rf, *V, *h; /* h[f]: the width of interval f (a grid fitted to kinks is not uniform) */
    /* work, per node: T, w, P, nu, nu_l, nu_pi, eta, eta_l, eta_pi, kap, kap_l, kap_pi,
       force[4], eb[4], dP[4] */
    double *node;
} Plan;

#define NODE_K 24
enum { N_T, N_W, N_P, N_NU, N_NUL, N_NUP, N_ETA, N_ETAL, N_ETAP, N_KAP, N_KAPL, N_KAPP, N_F, N_EB = 16, N_DP = 20 };

static void plan_free(PyObject *capsule)
{
    Plan *p = (Plan *)PyCapsule_GetPointer(capsule, "fv1d_plan");
    if (p) {
        free(p->r);
        free(p->rf);
        free(p->V);
        free(p->h);
        free(p->node);
        free(p);
    }
}

/* ν from P/(ρ_s T) by the safeguarded Newton iteration of granulex.physics.eos */
static double invert_eos(const Plan *p, double target)
{
    const double nu_max = NU_MAX[p->closure];
    double nu = SEEDS[p->closure](target);
    if (!(nu >= 1e-14)) nu = 1e-14;
    if (nu > 0.999 * nu_max) nu = 0.999 * nu_max;
    double lo = 0.0, hi = nu_max;
    for (int it = 0; it < 80; it++) {
        double val, slope;
        EOS[p->closure](nu, &val, &slope);
        const double f = val - target;
        if (!(fabs(f) > 1e-14 * target)) break;
        if (f > 0) hi = nu; else lo = nu;
        const double trial = nu - f / slope;
        nu = (!isfinite(trial) || trial < lo || trial > hi) ? 0.5 * (lo + hi) : trial;
    }
    return nu;
}

/* S/N, its v- and w-derivatives, Q/(N√T) and its derivatives of a wall at slip v */
static void wall_eval(int kind, const double *par, double v, double w, double *o)
{
    WALLS[kind](v, w, par, o);
}

/* The state the effect kernels read at node j (its node quantities already in p->node):
   values v[] and derivatives d[3 * symbol + direction] along (u, l, pi). c: the closure's
   G, G', Pt, Pt', η̃, η̃', κ̃, κ̃' at the node. */
static void effect_state(const Plan *p, const double *z, int j, const double *c, double *v, double *d)
{
    const double *nd = p->node + (size_t)j * NODE_K;
    const double u = z[NF * j], T = nd[N_T], w = nd[N_W], P = nd[N_P], nu = nd[N_NU];
    const double nu_l = nd[N_NUL], nu_p = nd[N_NUP];
    memset(d, 0, sizeof(double) * 3 * NSYM);
    v[S_U] = u; d[3 * S_U] = 1.0;
    v[S_T] = T; d[3 * S_T + 1] = T;
    v[S_W] = w; d[3 * S_W + 1] = 0.5 * w;
    v[S_P] = P; d[3 * S_P + 2] = P;
    v[S_NU] = nu; d[3 * S_NU + 1] = nu_l; d[3 * S_NU + 2] = nu_p;
    v[S_G] = c[0]; d[3 * S_G + 1] = c[1] * nu_l; d[3 * S_G + 2] = c[1] * nu_p;
    v[S_ETA] = nd[N_ETA]; d[3 * S_ETA + 1] = nd[N_ETAL]; d[3 * S_ETA + 2] = nd[N_ETAP];
    v[S_KAPPA] = nd[N_KAP]; d[3 * S_KAPPA + 1] = nd[N_KAPL]; d[3 * S_KAPPA + 2] = nd[N_KAPP];
    v[S_R] = p->r[j];
    for (int k = 0; k < 2; k++) {
        const int si = S_S0 + 2 * k, qi = S_Q0 + 2 * k;
        v[si] = v[qi] = 0.0;
        if (k >= p->n_side) continue;
        /* side wall k at rest on the flow: slip −u, N = P (3.27)-(3.28) */
        double o[6];
        WALLS[p->side_kind[k]](-u, w, p->side_par[k], o);
        v[si] = o[0] * P;
        d[3 * si] = -o[1] * P; d[3 * si + 1] = o[2] * 0.5 * w * P; d[3 * si + 2] = o[0] * P;
        v[qi] = o[3] * P * w;
        d[3 * qi] = -o[4] * P * w; d[3 * qi + 1] = (o[5] * 0.5 * w + 0.5 * o[3]) * P * w; d[3 * qi + 2] = v[qi];
    }
}

/* node-local quantities of node j into p->node; the closure's outputs into c */
static void node_quantities(Plan *p, const double *z, int j, double *c)
{
    double *nd = p->node + (size_t)j * NODE_K;
    const double l = z[NF * j + 1], pi = z[NF * j + 2];
    const double T = exp(l), w = exp(0.5 * l), P = exp(pi), pt = P / T;
    const double nu = invert_eos(p, pt);
    CLOSURES[p->closure](nu, c); /* G, G', Pt, Pt', eta~, eta~', kappa~, kappa~' */
    const double nu_l = -pt / c[3], nu_p = pt / c[3];
    nd[N_T] = T; nd[N_W] = w; nd[N_P] = P; nd[N_NU] = nu; nd[N_NUL] = nu_l; nd[N_NUP] = nu_p;
    nd[N_ETA] = c[4] * w; nd[N_ETAL] = c[5] * nu_l * w + 0.5 * c[4] * w; nd[N_ETAP] = c[5] * nu_p * w;
    nd[N_KAP] = c[6] * w; nd[N_KAPL] = c[7] * nu_l * w + 0.5 * c[6] * w; nd[N_KAPP] = c[7] * nu_p * w;
    for (int k = 0; k < 12; k++) nd[N_F + k] = 0.0;
}

/* the Jacobian entry J[row, col], band storage of solve_banded */
#define AB(row, col) ab[(size_t)(band + (row) - (col)) * N + (col)]

static void evaluate(Plan *p, const double *z, double *R, double *ab)
{
    const int n = p->n, N = (n + 1) * NF, band = 2 * NF - 1;
    const double *h = p->h;
    const double *r = p->r, *rf = p->rf, *V = p->V;
    double *q = p->node;

    /* ---- node-local quantities and their derivatives along (u, l, pi) ---- */
    for (int j = 0; j <= n; j++) {
        double *nd = q + (size_t)j * NODE_K;
        double c[8];
        node_quantities(p, z, j, c);
        if (p->n_eff == 0) continue;
        double v[NSYM], d[3 * NSYM];
        effect_state(p, z, j, c, v, d);
        for (int e = 0; e < p->n_eff; e++) EFFECTS[p->eff[e]](v, d, p->par, nd + N_F);
    }

    /* ---- bounding walls: slip v = U − u at the end nodes; τ and Q with derivatives ---- */
    double tau[2][4], Qw[2][4]; /* value, d/du, d/dl, d/dpi at the wall node */
    for (int k = 0; k < 2; k++) {
        const int j = k ? n : 0;
        const double *nd = q + (size_t)j * NODE_K;
        const double P = nd[N_P], w = nd[N_W], s = k ? 1.0 : -1.0;
        double o[6];
        wall_eval(p->wall_kind[k], p->wall_par[k], p->U[k] - z[NF * j], w, o);
        /* τ_0 = −(S/N) P, τ_H = (S/N) P (3.22); Q = (Q/(N√T)) P √T */
        tau[k][0] = s * o[0] * P;
        tau[k][1] = -s * o[1] * P;
        tau[k][2] = s * o[2] * 0.5 * w * P;
        tau[k][3] = tau[k][0];
        Qw[k][0] = o[3] * P * w;
        Qw[k][1] = -o[4] * P * w;
        Qw[k][2] = (o[5] * 0.5 * w + 0.5 * o[3]) * P * w;
        Qw[k][3] = Qw[k][0];
    }

    if (ab) memset(ab, 0, sizeof(double) * (size_t)(2 * band + 1) * N);

    /* face f between nodes f and f+1: momentum flux M = rf² η_f γ̇, heat flux H = rf κ_f ΔT/h_f and
       the production η_f γ̇², each with derivatives along (u, l, pi) of the left and right node */
#define FACE(f, M, H, PR)                                                                         \
    double M[7], H[7], PR[7];                                                                     \
    {                                                                                             \
        const double *L = q + (size_t)(f) * NODE_K, *Rr = q + (size_t)((f) + 1) * NODE_K;         \
        const double hw = h[f];                                                                   \
        const double g = rf[f] * (z[NF * ((f) + 1)] / r[(f) + 1] - z[NF * (f)] / r[f]) / hw;      \
        const double gL = -rf[f] / (hw * r[f]), gR = rf[f] / (hw * r[(f) + 1]);                    \
        const double ef = 0.5 * (L[N_ETA] + Rr[N_ETA]), kf = 0.5 * (L[N_KAP] + Rr[N_KAP]);        \
        const double dT = Rr[N_T] - L[N_T], r2 = rf[f] * rf[f];                                   \
        M[0] = r2 * ef * g;                                                                       \
        M[1] = r2 * ef * gL; M[2] = r2 * 0.5 * L[N_ETAL] * g; M[3] = r2 * 0.5 * L[N_ETAP] * g;    \
        M[4] = r2 * ef * gR; M[5] = r2 * 0.5 * Rr[N_ETAL] * g; M[6] = r2 * 0.5 * Rr[N_ETAP] * g;  \
        H[0] = rf[f] * kf * dT / hw;                                                              \
        H[1] = 0.0; H[2] = rf[f] * (0.5 * L[N_KAPL] * dT - kf * L[N_T]) / hw;                     \
        H[3] = rf[f] * 0.5 * L[N_KAPP] * dT / hw;                                                 \
        H[4] = 0.0; H[5] = rf[f] * (0.5 * Rr[N_KAPL] * dT + kf * Rr[N_T]) / hw;                   \
        H[6] = rf[f] * 0.5 * Rr[N_KAPP] * dT / hw;                                                \
        PR[0] = ef * g * g;                                                                       \
        PR[1] = 2.0 * ef * g * gL; PR[2] = 0.5 * L[N_ETAL] * g * g; PR[3] = 0.5 * L[N_ETAP] * g * g; \
        PR[4] = 2.0 * ef * g * gR; PR[5] = 0.5 * Rr[N_ETAL] * g * g; PR[6] = 0.5 * Rr[N_ETAP] * g * g; \
    }

    for (int j = 0; j <= n; j++) {
        const double *nd = q + (size_t)j * NODE_K;
        const double P = nd[N_P], w = nd[N_W];
        /* Du[a][b], DT[a][b]: derivatives of R_u, R_T along unknown b of node j − 1 + a */
        double Du[3][3] = {{0}}, DT[3][3] = {{0}};
        double Ru = 0.0, RT = 0.0, Pi = 0.0, DPi[3][3] = {{0}};
        if (j < n) { /* the face j + ½ on the right */
            FACE(j, M, H, PR)
            Ru += M[0]; RT += H[0]; Pi += 0.5 * PR[0];
            for (int b = 0; b < 3; b++) {
                Du[1][b] += M[1 + b]; Du[2][b] += M[4 + b];
                DT[1][b] += H[1 + b]; DT[2][b] += H[4 + b];
                DPi[1][b] += 0.5 * PR[1 + b]; DPi[2][b] += 0.5 * PR[4 + b];
            }
        } else { /* the wall at x = H: r_H² τ_H and r_H Q_H */
            const double r2 = r[n] * r[n];
            Ru += r2 * tau[1][0]; RT += r[n] * Qw[1][0];
            const double eta = nd[N_ETA], t = tau[1][0];
            Pi += 0.5 * t * t / eta;
            const double deta[3] = {0.0, nd[N_ETAL], nd[N_ETAP]};
            for (int b = 0; b < 3; b++) {
                Du[1][b] += r2 * tau[1][1 + b]; DT[1][b] += r[n] * Qw[1][1 + b];
                DPi[1][b] += 0.5 * (2.0 * t * tau[1][1 + b] / eta - t * t * deta[b] / (eta * eta));
            }
        }
        if (j > 0) { /* the face j − ½ on the left */
            FACE(j - 1, M, H, PR)
            Ru -= M[0]; RT -= H[0]; Pi += 0.5 * PR[0];
            for (int b = 0; b < 3; b++) {
                Du[0][b] -= M[1 + b]; Du[1][b] -= M[4 + b];
                DT[0][b] -= H[1 + b]; DT[1][b] -= H[4 + b];
                DPi[0][b] += 0.5 * PR[1 + b]; DPi[1][b] += 0.5 * PR[4 + b];
            }
        } else { /* the wall at x = 0: − r_0² τ_0 and + r_0 Q_0 */
            const double r2 = r[0] * r[0];
            Ru -= r2 * tau[0][0]; RT += r[0] * Qw[0][0];
            const double eta = nd[N_ETA], t = tau[0][0];
            Pi += 0.5 * t * t / eta;
            const double deta[3] = {0.0, nd[N_ETAL], nd[N_ETAP]};
            for (int b = 0; b < 3; b++) {
                Du[1][b] -= r2 * tau[0][1 + b]; DT[1][b] += r[0] * Qw[0][1 + b];
                DPi[1][b] += 0.5 * (2.0 * t * tau[0][1 + b] / eta - t * t * deta[b] / (eta * eta));
            }
        }
        /* volumetric terms of the effects: V r² force, V r (a Π + b) */
        const double vr2 = V[j] * r[j] * r[j], vr = V[j] * r[j];
        Ru += vr2 * nd[N_F];
        RT += vr * (p->pi_coef * Pi + nd[N_EB]);
        for (int b = 0; b < 3; b++) {
            Du[1][b] += vr2 * nd[N_F + 1 + b];
            DT[1][b] += vr * nd[N_EB + 1 + b];
            for (int a = 0; a < 3; a++) DT[a][b] += vr * p->pi_coef * DPi[a][b];
        }
        /* scaled rows: R_u/(P r²), R_T/(P √T r) (the (3.26) normalisation) */
        const double su = 1.0 / (P * r[j] * r[j]), sT = 1.0 / (P * w * r[j]);
        const double ru = Ru * su, rT = RT * sT;
        R[NF * j] = ru;
        R[NF * j + 1] = rT;

        /* pressure row: π_{j+1} − π_j − ½h_j(dlnP_j + dlnP_{j+1}); the last row I_n − ν̄ */
        if (j < n) {
            const double *nx = q + (size_t)(j + 1) * NODE_K;
            const double g0 = nd[N_DP] / P, g1 = nx[N_DP] / nx[N_P];
            R[NF * j + 2] = z[NF * (j + 1) + 2] - z[NF * j + 2] - 0.5 * h[j] * (g0 + g1);
        } else {
            R[NF * j + 2] = z[NF * j + 3] - p->nu_bar;
        }
        /* volume-fraction integral: I_0 = 0; I_j − I_{j−1} − ½h_{j−1}(w_j + w_{j−1}), w = ν r/(R̄H) */
        if (j == 0) {
            R[3] = z[3];
        } else {
            const double *pv = q + (size_t)(j - 1) * NODE_K;
            R[NF * j + 3] = z[NF * j + 3] - z[NF * (j - 1) + 3]
                            - 0.5 * h[j - 1] * p->inv_RH * (nd[N_NU] * r[j] + pv[N_NU] * r[j - 1]);
        }

        if (!ab) continue;
        for (int a = 0; a < 3; a++) {
            const int k = j - 1 + a;
            if (k < 0 || k > n) continue;
            for (int b = 0; b < 3; b++) {
                double du = Du[a][b] * su, dt = DT[a][b] * sT;
                if (a == 1 && b == 2) { du -= ru; dt -= rT; } /* the scale's P */
                if (a == 1 && b == 1) dt -= 0.5 * rT;          /* the scale's √T */
                if (du != 0.0) AB(NF * j, NF * k + b) += du;
                if (dt != 0.0) AB(NF * j + 1, NF * k + b) += dt;
            }
        }
        if (j < n) {
            const double *nx = q + (size_t)(j + 1) * NODE_K;
            const int row = NF * j + 2;
            for (int a = 0; a < 2; a++) {
                const double *m = a ? nx : nd;
                const int k = j + a;
                const double g = m[N_DP] / m[N_P];
                AB(row, NF * k + 2) += a ? 1.0 : -1.0;
                for (int b = 0; b < 3; b++) {
                    double dg = m[N_DP + 1 + b] / m[N_P] - (b == 2 ? g : 0.0);
                    if (dg != 0.0) AB(row, NF * k + b) -= 0.5 * h[j] * dg;
                }
            }
        } else {
            AB(NF * j + 2, NF * j + 3) += 1.0;
        }
        AB(NF * j + 3, NF * j + 3) += 1.0;
        if (j > 0) {
            const double *pv = q + (size_t)(j - 1) * NODE_K;
            const int row = NF * j + 3;
            AB(row, NF * (j - 1) + 3) -= 1.0;
            const double c = 0.5 * h[j - 1] * p->inv_RH;
            AB(row, NF * j + 1) -= c * r[j] * nd[N_NUL];
            AB(row, NF * j + 2) -= c * r[j] * nd[N_NUP];
            AB(row, NF * (j - 1) + 1) -= c * r[j - 1] * pv[N_NUL];
            AB(row, NF * (j - 1) + 2) -= c * r[j - 1] * pv[N_NUP];
        }
    }
#undef FACE
}

/* ------------------------------------------------------------------ Python interface */
static int get_buffer(PyObject *obj, Py_buffer *view, int writable, Py_ssize_t items, Py_ssize_t itemsize,
                      const char *what)
{
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS | (writable ? PyBUF_WRITABLE : 0)) < 0) return -1;
    if (view->len != items * itemsize) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd items of %zd bytes, got %zd bytes", what, items, itemsize,
                     view->len);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

static PyObject *py_plan(PyObject *self, PyObject *args)
{
    PyObject *io, *dobj, *ro, *rfo, *vo, *ho;
    if (!PyArg_ParseTuple(args, "OOOOOO", &io, &dobj, &ro, &rfo, &vo, &ho)) return NULL;
    Py_buffer ib, db;
    if (PyObject_GetBuffer(io, &ib, PyBUF_C_CONTIGUOUS) < 0) return NULL;
    if (PyObject_GetBuffer(dobj, &db, PyBUF_C_CONTIGUOUS) < 0) { PyBuffer_Release(&ib); return NULL; }
    const int *iv = (const int *)ib.buf;
    const double *dv = (const double *)db.buf;
    const Py_ssize_t ni = ib.len / (Py_ssize_t)sizeof(int), nd = db.len / (Py_ssize_t)sizeof(double);
    Plan *p = NULL;
    if (ni < 8 || nd < 7 + 4 * NWP) {
        PyErr_SetString(PyExc_ValueError, "plan: parameter arrays too short");
        goto fail;
    }
    p = (Plan *)calloc(1, sizeof(Plan));
    p->n = iv[0]; p->closure = iv[1]; p->wall_kind[0] = iv[2]; p->wall_kind[1] = iv[3];
    p->n_side = iv[4]; p->side_kind[0] = iv[5]; p->side_kind[1] = iv[6]; p->n_eff = iv[7];
    if (p->n < 2 || p->closure < 0 || p->closure >= N_CLOSURES || p->n_side < 0 || p->n_side > 2 ||
        p->n_eff < 0 || p->n_eff > MAX_EFFECTS || ni < 8 + p->n_eff) {
        PyErr_SetString(PyExc_ValueError, "plan: bad integer parameters");
        goto fail;
    }
    for (int k = 0; k < 2; k++) {
        if (p->wall_kind[k] < 0 || p->wall_kind[k] >= N_WALLS ||
            (k < p->n_side && (p->side_kind[k] < 0 || p->side_kind[k] >= N_WALLS))) {
            PyErr_SetString(PyExc_ValueError, "plan: bad wall kind");
            goto fail;
        }
    }
    p->pi_coef = 0.0;
    for (int e = 0; e < p->n_eff; e++) {
        p->eff[e] = iv[8 + e];
        if (p->eff[e] < 0 || p->eff[e] >= N_EFFECTS) {
            PyErr_SetString(PyExc_ValueError, "plan: bad effect index");
            goto fail;
        }
        p->pi_coef += EFFECT_PI_COEF[p->eff[e]];
    }
    p->nu_bar = dv[0]; p->inv_RH = dv[1]; p->U[0] = dv[2]; p->U[1] = dv[3];
    for (int k = 0; k < NPAR; k++) p->par[k] = dv[4 + k];
    for (int k = 0; k < NWP; k++) {
        p->wall_par[0][k] = dv[7 + k]; p->wall_par[1][k] = dv[7 + NWP + k];
        p->side_par[0][k] = dv[7 + 2 * NWP + k]; p->side_par[1][k] = dv[7 + 3 * NWP + k];
    }
    const int n = p->n;
    Py_buffer rb, rfb, vb, hb;
    if (get_buffer(ro, &rb, 0, n + 1, sizeof(double), "r") < 0) goto fail;
    if (get_buffer(rfo, &rfb, 0, n, sizeof(double), "rf") < 0) { PyBuffer_Release(&rb); goto fail; }
    if (get_buffer(vo, &vb, 0, n + 1, sizeof(double), "V") < 0) {
        PyBuffer_Release(&rb); PyBuffer_Release(&rfb); goto fail;
    }
    if (get_buffer(ho, &hb, 0, n, sizeof(double), "h") < 0) {
        PyBuffer_Release(&rb); PyBuffer_Release(&rfb); PyBuffer_Release(&vb); goto fail;
    }
    p->r = (double *)malloc(sizeof(double) * (n + 1));
    p->rf = (double *)malloc(sizeof(double) * n);
    p->V = (double *)malloc(sizeof(double) * (n + 1));
    p->h = (double *)malloc(sizeof(double) * n);
    p->node = (double *)malloc(sizeof(double) * (size_t)(n + 1) * NODE_K);
    memcpy(p->r, rb.buf, sizeof(double) * (n + 1));
    memcpy(p->rf, rfb.buf, sizeof(double) * n);
    memcpy(p->V, vb.buf, sizeof(double) * (n + 1));
    memcpy(p->h, hb.buf, sizeof(double) * n);
    PyBuffer_Release(&rb); PyBuffer_Release(&rfb); PyBuffer_Release(&vb); PyBuffer_Release(&hb);
    PyBuffer_Release(&ib); PyBuffer_Release(&db);
    return PyCapsule_New(p, "fv1d_plan", plan_free);
fail:
    if (p) { free(p->r); free(p->rf); free(p->V); free(p->h); free(p->node); free(p); }
    PyBuffer_Release(&ib); PyBuffer_Release(&db);
    return NULL;
}

static PyObject *py_evaluate(PyObject *self, PyObject *args)
{
    PyObject *cap, *zo, *Ro, *abo;
    if (!PyArg_ParseTuple(args, "OOOO", &cap, &zo, &Ro, &abo)) return NULL;
    Plan *p = (Plan *)PyCapsule_GetPointer(cap, "fv1d_plan");
    if (!p) return NULL;
    const Py_ssize_t N = (Py_ssize_t)(p->n + 1) * NF, band = 2 * NF - 1;
    Py_buffer zb, Rb, ab;
    if (get_buffer(zo, &zb, 0, N, sizeof(double), "z") < 0) return NULL;
    if (get_buffer(Ro, &Rb, 1, N, sizeof(double), "R") < 0) { PyBuffer_Release(&zb); return NULL; }
    int with_ab = abo != Py_None;
    if (with_ab && get_buffer(abo, &ab, 1, (2 * band + 1) * N, sizeof(double), "ab") < 0) {
        PyBuffer_Release(&zb); PyBuffer_Release(&Rb); return NULL;
    }
    Py_BEGIN_ALLOW_THREADS
    evaluate(p, (const double *)zb.buf, (double *)Rb.buf, with_ab ? (double *)ab.buf : NULL);
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&zb); PyBuffer_Release(&Rb);
    if (with_ab) PyBuffer_Release(&ab);
    Py_RETURN_NONE;
}

/* The signed terms of the fluctuation-energy budget: r Q through each bounding wall, then the
   r-weighted volume integral of each effect's energy sources (out: 2 + number of effects). */
static PyObject *py_budget(PyObject *self, PyObject *args)
{
    PyObject *cap, *zo, *oo;
    if (!PyArg_ParseTuple(args, "OOO", &cap, &zo, &oo)) return NULL;
    Plan *p = (Plan *)PyCapsule_GetPointer(cap, "fv1d_plan");
    if (!p) return NULL;
    const int n = p->n;
    Py_buffer zb, ob;
    if (get_buffer(zo, &zb, 0, (Py_ssize_t)(n + 1) * NF, sizeof(double), "z") < 0) return NULL;
    if (get_buffer(oo, &ob, 1, 2 + p->n_eff, sizeof(double), "out") < 0) { PyBuffer_Release(&zb); return NULL; }
    const double *z = (const double *)zb.buf;
    double *out = (double *)ob.buf;
    double *C = (double *)malloc(sizeof(double) * 8 * (size_t)(n + 1));
    for (int j = 0; j <= n; j++) node_quantities(p, z, j, C + 8 * j);
    double tau[2], Q[2];
    for (int k = 0; k < 2; k++) {
        const int j = k ? n : 0;
        const double *nd = p->node + (size_t)j * NODE_K;
        double o[6];
        WALLS[p->wall_kind[k]](p->U[k] - z[NF * j], nd[N_W], p->wall_par[k], o);
        tau[k] = (k ? 1.0 : -1.0) * o[0] * nd[N_P];
        Q[k] = o[3] * nd[N_P] * nd[N_W];
    }
    out[0] = p->r[0] * Q[0];
    out[1] = p->r[n] * Q[1];
    for (int e = 0; e < p->n_eff; e++) out[2 + e] = 0.0;
    for (int j = 0; j <= n; j++) {
        /* the nodal shear production: the mean of the two faces' η γ̇², at a wall τ²/η for one */
        double Pi = 0.0;
        for (int f = j - 1; f <= j; f++) {
            if (f < 0 || f >= n) {
                const int k = f < 0 ? 0 : 1;
                Pi += 0.5 * tau[k] * tau[k] / p->node[(size_t)j * NODE_K + N_ETA];
                continue;
            }
            const double g = p->rf[f] * (z[NF * (f + 1)] / p->r[f + 1] - z[NF * f] / p->r[f]) / p->h[f];
            Pi += 0.5 * 0.5 * (p->node[(size_t)f * NODE_K + N_ETA] + p->node[(size_t)(f + 1) * NODE_K + N_ETA]) * g * g;
        }
        double v[NSYM], d[3 * NSYM];
        effect_state(p, z, j, C + 8 * j, v, d);
        for (int e = 0; e < p->n_eff; e++) {
            double o[12] = {0};
            EFFECTS[p->eff[e]](v, d, p->par, o);
            out[2 + e] += p->V[j] * p->r[j] * (o[4] + EFFECT_PI_COEF[p->eff[e]] * Pi);
        }
    }
    free(C);
    PyBuffer_Release(&zb); PyBuffer_Release(&ob);
    Py_RETURN_NONE;
}

/* T, √T, P and ν at the nodes (out: 4 × (n + 1), by quantity) */
static PyObject *py_nodes(PyObject *self, PyObject *args)
{
    PyObject *cap, *zo, *oo;
    if (!PyArg_ParseTuple(args, "OOO", &cap, &zo, &oo)) return NULL;
    Plan *p = (Plan *)PyCapsule_GetPointer(cap, "fv1d_plan");
    if (!p) return NULL;
    const Py_ssize_t n1 = p->n + 1;
    Py_buffer zb, ob;
    if (get_buffer(zo, &zb, 0, n1 * NF, sizeof(double), "z") < 0) return NULL;
    if (get_buffer(oo, &ob, 1, 4 * n1, sizeof(double), "out") < 0) { PyBuffer_Release(&zb); return NULL; }
    const double *z = (const double *)zb.buf;
    double *o = (double *)ob.buf;
    for (Py_ssize_t j = 0; j < n1; j++) {
        const double l = z[NF * j + 1], T = exp(l), P = exp(z[NF * j + 2]);
        o[j] = T; o[n1 + j] = exp(0.5 * l); o[2 * n1 + j] = P; o[3 * n1 + j] = invert_eos(p, P / T);
    }
    PyBuffer_Release(&zb); PyBuffer_Release(&ob);
    Py_RETURN_NONE;
}

/* LU with partial pivoting of a band matrix (LAPACK dgbtf2/dgbtrs), in a work array of
   2kl + ku + 1 rows, column-major: W[kl + ku + i − j + j·ldw] = A[i, j]. */
static int band_lu_solve(const double *ab, int N, int kl, int ku, double *b)
{
    const int ldw = 2 * kl + ku + 1, kv = kl + ku;
    double *W = (double *)calloc((size_t)ldw * N, sizeof(double));
    int *piv = (int *)malloc(sizeof(int) * N);
    if (!W || !piv) { free(W); free(piv); return -1; }
#define A(i, j) W[(size_t)(kv + (i) - (j)) + (size_t)(j) * ldw]
    for (int j = 0; j < N; j++) {
        const int i0 = j - ku < 0 ? 0 : j - ku, i1 = j + kl > N - 1 ? N - 1 : j + kl;
        for (int i = i0; i <= i1; i++) A(i, j) = ab[(size_t)(ku + i - j) * N + j];
    }
    int info = 0, ju = 0;
    for (int j = 0; j < N; j++) {
        const int km = kl < N - 1 - j ? kl : N - 1 - j;
        int jp = 0;
        double big = fabs(A(j, j));
        for (int i = 1; i <= km; i++)
            if (fabs(A(j + i, j)) > big) { big = fabs(A(j + i, j)); jp = i; }
        piv[j] = j + jp;
        if (A(j + jp, j) == 0.0) { info = j + 1; break; }
        const int last = j + ku + jp < N - 1 ? j + ku + jp : N - 1;
        if (last > ju) ju = last;
        if (jp) for (int c = j; c <= ju; c++) { double t = A(j, c); A(j, c) = A(j + jp, c); A(j + jp, c) = t; }
        const double inv = 1.0 / A(j, j);
        for (int i = 1; i <= km; i++) A(j + i, j) *= inv;
        for (int c = j + 1; c <= ju; c++) {
            const double t = A(j, c);
            if (t != 0.0) for (int i = 1; i <= km; i++) A(j + i, c) -= A(j + i, j) * t;
        }
    }
    if (!info) {
        for (int j = 0; j < N; j++) {
            const int km = kl < N - 1 - j ? kl : N - 1 - j;
            if (piv[j] != j) { double t = b[j]; b[j] = b[piv[j]]; b[piv[j]] = t; }
            for (int i = 1; i <= km; i++) b[j + i] -= A(j + i, j) * b[j];
        }
        for (int j = N - 1; j >= 0; j--) {
            b[j] /= A(j, j);
            const int i0 = j - kv < 0 ? 0 : j - kv;
            for (int i = i0; i < j; i++) b[i] -= A(i, j) * b[j];
        }
    }
#undef A
    free(W);
    free(piv);
    return info;
}

static PyObject *py_band_solve(PyObject *self, PyObject *args)
{
    PyObject *abo, *bo;
    int band;
    if (!PyArg_ParseTuple(args, "OiO", &abo, &band, &bo)) return NULL;
    Py_buffer ab, bb;
    if (PyObject_GetBuffer(bo, &bb, PyBUF_C_CONTIGUOUS | PyBUF_WRITABLE) < 0) return NULL;
    const int N = (int)(bb.len / (Py_ssize_t)sizeof(double));
    if (get_buffer(abo, &ab, 0, (Py_ssize_t)(2 * band + 1) * N, sizeof(double), "ab") < 0) {
        PyBuffer_Release(&bb); return NULL;
    }
    int info;
    Py_BEGIN_ALLOW_THREADS
    info = band_lu_solve((const double *)ab.buf, N, band, band, (double *)bb.buf);
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&ab); PyBuffer_Release(&bb);
    return PyLong_FromLong(info);
}

/* ν from P/(ρ_s T) at every entry of a buffer (the closure pair ``index``), with P/(ρ_s T)(ν)
   and its slope there (for the complex-step correction of a perturbed argument) */
static PyObject *py_invert(PyObject *self, PyObject *args)
{
    int index;
    PyObject *to, *no, *vo, *so;
    if (!PyArg_ParseTuple(args, "iOOOO", &index, &to, &no, &vo, &so)) return NULL;
    if (index < 0 || index >= N_CLOSURES) { PyErr_SetString(PyExc_ValueError, "bad closure"); return NULL; }
    Py_buffer tb, nb, vb, sb;
    if (PyObject_GetBuffer(to, &tb, PyBUF_C_CONTIGUOUS) < 0) return NULL;
    const Py_ssize_t m = tb.len / (Py_ssize_t)sizeof(double);
    if (get_buffer(no, &nb, 1, m, sizeof(double), "nu") < 0) { PyBuffer_Release(&tb); return NULL; }
    if (get_buffer(vo, &vb, 1, m, sizeof(double), "value") < 0) { PyBuffer_Release(&tb); PyBuffer_Release(&nb); return NULL; }
    if (get_buffer(so, &sb, 1, m, sizeof(double), "slope") < 0) {
        PyBuffer_Release(&tb); PyBuffer_Release(&nb); PyBuffer_Release(&vb); return NULL;
    }
    Plan p;
    p.closure = index;
    const double *t = (const double *)tb.buf;
    double *nu = (double *)nb.buf, *val = (double *)vb.buf, *slope = (double *)sb.buf;
    for (Py_ssize_t k = 0; k < m; k++) {
        nu[k] = invert_eos(&p, t[k]);
        EOS[index](nu[k], val + k, slope + k);
    }
    PyBuffer_Release(&tb); PyBuffer_Release(&nb); PyBuffer_Release(&vb); PyBuffer_Release(&sb);
    Py_RETURN_NONE;
}

static PyObject *py_wall(PyObject *self, PyObject *args)
{
    int kind;
    double v, w;
    PyObject *po;
    if (!PyArg_ParseTuple(args, "iddO", &kind, &v, &w, &po)) return NULL;
    if (kind < 0 || kind >= N_WALLS) { PyErr_SetString(PyExc_ValueError, "bad wall kind"); return NULL; }
    Py_buffer pb;
    if (get_buffer(po, &pb, 0, NWP, sizeof(double), "parameters") < 0) return NULL;
    double o[6];
    wall_eval(kind, (const double *)pb.buf, v, w, o);
    PyBuffer_Release(&pb);
    return Py_BuildValue("(dddddd)", o[0], o[1], o[2], o[3], o[4], o[5]);
}

static PyObject *py_closure(PyObject *self, PyObject *args)
{
    int index;
    double nu;
    if (!PyArg_ParseTuple(args, "id", &index, &nu)) return NULL;
    if (index < 0 || index >= N_CLOSURES) { PyErr_SetString(PyExc_ValueError, "bad closure"); return NULL; }
    double c[8];
    CLOSURES[index](nu, c);
    Plan p;
    p.closure = index;
    const double inv = invert_eos(&p, c[2]);
    return Py_BuildValue("(ddddddddd)", c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], inv);
}

static PyMethodDef methods[] = {
    {"plan", py_plan, METH_VARARGS, "plan(ints, doubles, r, rf, V, h): the fixed data of one model on one grid"},
    {"evaluate", py_evaluate, METH_VARARGS, "evaluate(plan, z, R, ab or None): residual into R, Jacobian into ab"},
    {"budget", py_budget, METH_VARARGS, "budget(plan, z, out): r Q at the two walls, then each effect's energy integral"},
    {"nodes", py_nodes, METH_VARARGS, "nodes(plan, z, out): T, sqrt T, P and nu at the nodes into out (4 x (n+1))"},
    {"band_solve", py_band_solve, METH_VARARGS, "band_solve(ab, band, b): b <- A^-1 b (band LU); 0 or the singular pivot"},
    {"invert", py_invert, METH_VARARGS, "invert(index, p_over_T, nu, value, slope): the equation of state inverted"},
    {"wall", py_wall, METH_VARARGS, "wall(kind, v, w, parameters): S/N, d/dv, d/dw, Q/(N sqrt T), d/dv, d/dw"},
    {"closure", py_closure, METH_VARARGS, "closure(index, nu): G, G', Pt, Pt', eta, eta', kappa, kappa', nu(Pt)"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_fv1d_native",
                                    "Compiled residual and Jacobian of the 1-D single-species model.", -1, methods};

#ifndef SOURCES_SHA256
#define SOURCES_SHA256 "unknown"
#endif

PyMODINIT_FUNC PyInit__fv1d_native(void)
{
    PyObject *m = PyModule_Create(&module);
    /* the SHA-256 of this file and the generated header it was built from (setup.py) */
    if (m && PyModule_AddStringConstant(m, "SOURCES_SHA256", SOURCES_SHA256) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
