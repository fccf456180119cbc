/* GEBT's point derivatives, compiled: the same closed forms as models/beams/gebt.py's numpy path
 * (wm_derivatives, strain_derivatives, _sectional_energy_derivatives, _centrifugal_closed), one point
 * at a time instead of one numpy call per operation over all points.  Plain C99, no Python headers:
 * models/beams/compiled.py builds it with the system's C compiler (the one dolfinx's JIT uses) and
 * loads it with ctypes.  The numpy closed forms are its oracle (tests/test_gebt_oracle.py).
 *
 * Index conventions (row-major, as the numpy arrays): a 3x3 matrix A_ij at [3i + j]; a derivative
 * dA[k][i][j] = dA_ij/dc_k at [9k + 3i + j]; a second derivative d2A[k][l][i][j] at [27k + 9l + 3i + j].
 */
#include <string.h>

static double levi(int i, int j, int k)
{
    if (i == j || j == k || i == k) return 0.0;
    return ((i == 0 && j == 1) || (i == 1 && j == 2) || (i == 2 && j == 0)) ? 1.0 : -1.0;
}

/* e~_k,ij = d(c~)_ij/dc_k = -eps_ijk */
static double skew_basis(int k, int i, int j) { return -levi(i, j, k); }

static double kd(int a, int b) { return a == b ? 1.0 : 0.0; }

/* Wiener-Milenkovic: with c0 = 2 - c.c/8, d = 4 - c0, f = 1/d^2:  D = R - 1 = f N, N = 2 c0 c~ + 2 c~c~,
 * H = 2 f A, A = c0 1 - c~ + c c^T/4, and their first (order >= 1) and second (order 2) derivatives. */
typedef struct {
    double D[9], R[9], H[9], dR[27], dH[27], d2R[81], d2H[81];
} wm_t;

/* with_h = 0: R's only (H, dH, d2H left unset) */
static void wm_derivatives(const double *c, int order, int with_h, wm_t *k)
{
    double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    double c0 = 2.0 - cc / 8.0, d = 4.0 - c0, f = 1.0 / (d * d);
    double C[9] = {0.0, -c[2], c[1], c[2], 0.0, -c[0], -c[1], c[0], 0.0};
    double N[9], A[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double CC = 0.0;
            for (int m = 0; m < 3; m++) CC += C[3 * i + m] * C[3 * m + j];
            N[3 * i + j] = 2.0 * c0 * C[3 * i + j] + 2.0 * CC;
            k->D[3 * i + j] = f * N[3 * i + j];
            k->R[3 * i + j] = k->D[3 * i + j] + kd(i, j);
            A[3 * i + j] = c0 * kd(i, j) - C[3 * i + j] + 0.25 * c[i] * c[j];
            k->H[3 * i + j] = 2.0 * f * A[3 * i + j];
        }
    if (order < 1) return;
    double d3 = f / d, df[3], dN[27], dA[27];
    for (int m = 0; m < 3; m++) df[m] = -0.5 * d3 * c[m];
    for (int m = 0; m < 3; m++)
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double dCC = kd(i, m) * c[j] + c[i] * kd(j, m) - 2.0 * c[m] * kd(i, j);
                dN[9 * m + 3 * i + j] = -0.5 * c[m] * C[3 * i + j] + 2.0 * c0 * skew_basis(m, i, j) + 2.0 * dCC;
                dA[9 * m + 3 * i + j] = -0.25 * c[m] * kd(i, j) + 0.25 * (kd(i, m) * c[j] + c[i] * kd(j, m))
                                        - skew_basis(m, i, j);
                k->dR[9 * m + 3 * i + j] = df[m] * N[3 * i + j] + f * dN[9 * m + 3 * i + j];
                if (with_h) k->dH[9 * m + 3 * i + j] = 2.0 * (df[m] * A[3 * i + j] + f * dA[9 * m + 3 * i + j]);
            }
    if (order < 2) return;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            double d2f = -0.5 * d3 * kd(a, b) + 0.375 * (d3 / d) * c[a] * c[b];
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double d2N = -0.5 * kd(a, b) * C[3 * i + j] - 0.5 * c[a] * skew_basis(b, i, j)
                                 - 0.5 * c[b] * skew_basis(a, i, j)
                                 + 2.0 * (kd(i, a) * kd(j, b) + kd(i, b) * kd(j, a) - 2.0 * kd(a, b) * kd(i, j));
                    double d2A = -0.25 * kd(a, b) * kd(i, j) + 0.25 * (kd(i, a) * kd(j, b) + kd(i, b) * kd(j, a));
                    int at = 27 * a + 9 * b + 3 * i + j;
                    k->d2R[at] = d2f * N[3 * i + j] + df[a] * dN[9 * b + 3 * i + j] + df[b] * dN[9 * a + 3 * i + j]
                                 + f * d2N;
                    if (with_h)
                        k->d2H[at] = 2.0 * (d2f * A[3 * i + j] + df[a] * dA[9 * b + 3 * i + j]
                                            + df[b] * dA[9 * a + 3 * i + j] + f * d2A);
                }
        }
}

/* Gradient (6) and Hessian (36) of sum_t K_t prod_i x_i^p_ti (the St Venant-Kirchhoff fibre excess as a
 * polynomial in the strains in the section's principal axes); P: nmono x 6 exponents (each <= 4). */
static void polynomial(int nmono, const int *P, const double *K, const double *x, int hessian,
                       double *g, double *h)
{
    double pw[6][5];
    for (int i = 0; i < 6; i++) {
        pw[i][0] = 1.0;
        for (int e = 1; e < 5; e++) pw[i][e] = pw[i][e - 1] * x[i];
    }
    memset(g, 0, 6 * sizeof(double));
    if (hessian) memset(h, 0, 36 * sizeof(double));
    for (int t = 0; t < nmono; t++) {
        const int *p = P + 6 * t;
        if (K[t] == 0.0) continue;
        for (int j = 0; j < 6; j++) {
            if (p[j] == 0) continue;
            double v = K[t] * p[j];
            for (int i = 0; i < 6; i++) v *= pw[i][i == j ? p[i] - 1 : p[i]];
            g[j] += v;
            if (!hessian) continue;
            for (int l = 0; l < 6; l++) {
                int el = (l == j) ? p[l] - 1 : p[l];
                if (el == 0) continue;
                double w = K[t] * p[j] * el;
                for (int i = 0; i < 6; i++) {
                    int e = p[i] - (i == j) - (i == l);
                    w *= pw[i][e];
                }
                h[6 * j + l] += w;
            }
        }
    }
}

/* eps = [Gamma; kappa] at z = [u', c, c'] from R - 1 = k->D and H = k->H at c:
 * Gamma = u' + (R - 1)^T (E1 + u'), kappa = H c'. */
static void sectional_strains(const double *z, const wm_t *k, double *eps)
{
    const double *up = z, *cp = z + 6;
    double a[3] = {up[0] + 1.0, up[1], up[2]};
    for (int i = 0; i < 3; i++) {
        double s = 0.0, t = 0.0;
        for (int j = 0; j < 3; j++) {
            s += a[j] * k->D[3 * j + i];
            t += k->H[3 * i + j] * cp[j];
        }
        eps[i] = up[i] + s;
        eps[3 + i] = t;
    }
}

/* out (n x n) = A^T h A (add = 0) or out += A^T h A (add = 1), A (m x n), h (m x m), m n <= 54. */
static void congruence(int m, int n, const double *A, const double *h, int add, double *out)
{
    double hA[54];
    for (int i = 0; i < m; i++)
        for (int v = 0; v < n; v++) {
            double s = 0.0;
            for (int j = 0; j < m; j++) s += h[m * i + j] * A[n * j + v];
            hA[n * i + v] = s;
        }
    for (int u = 0; u < n; u++)
        for (int v = 0; v < n; v++) {
            double s = 0.0;
            for (int i = 0; i < m; i++) s += A[n * i + u] * hA[n * i + v];
            out[n * u + v] = add ? out[n * u + v] + s : s;
        }
}

/* Per point z = [u', c, c'] (9): gradient (9) and Hessian (81) of W(eps) = 1/2 eps^T C eps (+ the fibre
 * excess, K != NULL: its nmono coefficients per point, and cs the section's (cos, sin) of theta), by the
 * chain rule grad = J^T W_eps, hess = J^T W_epsps J + sum_i (W_eps)_i d2eps_i. */
static void strain_point(const double *z, const double *C, int nmono, const int *P, const double *Kq,
                         const double *csq, int hessian, double *gr, double *hs)
{
    wm_t k;
    {
        const double *up = z, *c = up + 3, *cp = up + 6;
        wm_derivatives(c, hessian ? 2 : 1, 1, &k);
        double a[3] = {up[0] + 1.0, up[1], up[2]}, eps[6], J[54];
        sectional_strains(z, &k, eps);
        memset(J, 0, sizeof J);
        for (int i = 0; i < 3; i++)
            for (int m = 0; m < 3; m++) {
                double s = 0.0, t = 0.0;
                for (int j = 0; j < 3; j++) {
                    s += a[j] * k.dR[9 * m + 3 * j + i];
                    t += k.dH[9 * m + 3 * i + j] * cp[j];
                }
                J[9 * i + m] = k.R[3 * m + i];
                J[9 * i + 3 + m] = s;
                J[9 * (3 + i) + 3 + m] = t;
                J[9 * (3 + i) + 6 + m] = k.H[3 * i + m];
            }
        double g[6], h[36];
        for (int i = 0; i < 6; i++) {
            double s = 0.0;
            for (int j = 0; j < 6; j++) {
                s += C[6 * i + j] * eps[j];
                h[6 * i + j] = C[6 * i + j];
            }
            g[i] = s;
        }
        if (Kq != NULL) {
            /* x = T eps, T turns (1, 2) and (4, 5) by theta: g += T^T g_x, h += T^T h_x T */
            double co = csq[0], si = csq[1], T[36], x[6], gx[6], hx[36];
            memset(T, 0, sizeof T);
            for (int i = 0; i < 6; i++) T[7 * i] = 1.0;
            for (int b = 1; b < 5; b += 3) {
                T[6 * b + b] = co; T[6 * b + b + 1] = si; T[6 * (b + 1) + b] = -si; T[6 * (b + 1) + b + 1] = co;
            }
            for (int i = 0; i < 6; i++) {
                double s = 0.0;
                for (int j = 0; j < 6; j++) s += T[6 * i + j] * eps[j];
                x[i] = s;
            }
            polynomial(nmono, P, Kq, x, hessian, gx, hx);
            for (int b = 0; b < 6; b++) {
                double s = 0.0;
                for (int i = 0; i < 6; i++) s += T[6 * i + b] * gx[i];
                g[b] += s;
            }
            if (hessian) congruence(6, 6, T, hx, 1, h);
        }
        for (int v = 0; v < 9; v++) {
            double s = 0.0;
            for (int i = 0; i < 6; i++) s += g[i] * J[9 * i + v];
            gr[v] = s;
        }
        if (!hessian) return;
        congruence(6, 9, J, h, 0, hs);
        /* the curvature of the strains, weighted by sigma = W_eps: sG = g[0:3], sK = g[3:6] */
        const double *sG = g, *sK = g + 3;
        for (int j = 0; j < 3; j++)
            for (int m = 0; m < 3; m++) {
                double uc = 0.0, ccp = 0.0;
                for (int i = 0; i < 3; i++) {
                    uc += k.dR[9 * m + 3 * j + i] * sG[i];     /* d2(sigma.Gamma)/du'_j dc_m */
                    ccp += sK[i] * k.dH[9 * m + 3 * i + j];    /* d2(sigma.kappa)/dc_m dc'_j */
                }
                hs[9 * j + 3 + m] += uc;
                hs[9 * (3 + m) + j] += uc;
                hs[9 * (3 + m) + 6 + j] += ccp;
                hs[9 * (6 + j) + 3 + m] += ccp;
            }
        for (int m = 0; m < 3; m++)
            for (int l = 0; l < 3; l++) {
                double s = 0.0;
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++) {
                        int at = 27 * m + 9 * l;
                        s += a[j] * k.d2R[at + 3 * j + i] * sG[i] + k.d2H[at + 3 * i + j] * cp[j] * sK[i];
                    }
                hs[9 * (3 + m) + 3 + l] += s;
            }
    }
}

/* Per point z = [u, c] (6): gradient (6) and Hessian (36) of the centrifugal energy density
 *   T0 = m X^T P u + tr(P D J_A) + m (X^T P D eta + eta^T P u) + [1/2 m u^T P u + 1/2 tr(P D J_A D^T) + m u^T P D eta]
 * (the bracket with spin softening; the eta terms where eta != NULL), D = R - 1, P = |Om|^2 1 - Om Om^T. */
static void centrifugal_point(const double *z, double mq, const double *J, const double *e, const double *x,
                              const double *P, int spin, int hessian, double *g, double *H)
{
    wm_t k;
    {
        const double *u = z, *c = u + 3;
        double PdR[27], PdR2[81], DJ[9];
        wm_derivatives(c, hessian ? 2 : 1, 0, &k);
        for (int t = 0; t < 3; t++)
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double s = 0.0;
                    for (int l = 0; l < 3; l++) s += P[3 * i + l] * k.dR[9 * t + 3 * l + j];
                    PdR[9 * t + 3 * i + j] = s;
                    if (hessian)
                        for (int b = 0; b < 3; b++) {
                            double s2 = 0.0;
                            for (int l = 0; l < 3; l++) s2 += P[3 * i + l] * k.d2R[27 * t + 9 * b + 3 * l + j];
                            PdR2[27 * t + 9 * b + 3 * i + j] = s2;
                        }
                }
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double s = 0.0;
                for (int l = 0; l < 3; l++) s += k.D[3 * i + l] * J[3 * l + j];
                DJ[3 * i + j] = s;
            }
        if (hessian) memset(H, 0, 36 * sizeof(double));
        for (int j = 0; j < 3; j++) {
            double s = 0.0;
            for (int i = 0; i < 3; i++) {
                s += mq * x[i] * P[3 * i + j];
                if (e) s += mq * e[i] * P[3 * i + j];
                if (spin) s += mq * u[i] * P[3 * i + j];
                if (e && spin)
                    for (int l = 0; l < 3; l++) s += mq * P[3 * j + i] * k.D[3 * i + l] * e[l];
            }
            g[j] = s;
        }
        for (int t = 0; t < 3; t++) {
            double s = 0.0;
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double p = PdR[9 * t + 3 * i + j];
                    s += p * J[3 * j + i];
                    if (e) s += mq * x[i] * p * e[j];
                    if (e && spin) s += mq * u[i] * p * e[j];
                    if (spin) s += p * DJ[3 * i + j];
                }
            g[3 + t] = s;
        }
        if (!hessian) return;
        for (int t = 0; t < 3; t++)
            for (int b = 0; b < 3; b++) {
                double s = 0.0;
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++) {
                        double p = PdR2[27 * t + 9 * b + 3 * i + j];
                        s += p * J[3 * j + i];
                        if (e) s += mq * x[i] * p * e[j];
                        if (e && spin) s += mq * u[i] * p * e[j];
                        if (spin) {
                            double PdRJ = 0.0;
                            for (int l = 0; l < 3; l++) PdRJ += PdR[9 * t + 3 * i + l] * J[3 * l + j];
                            s += p * DJ[3 * i + j] + PdRJ * k.dR[9 * b + 3 * i + j];
                        }
                    }
                H[6 * (3 + t) + 3 + b] = s;
            }
        if (spin)
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) H[6 * i + j] += mq * P[3 * i + j];
        if (e && spin)
            for (int i = 0; i < 3; i++)
                for (int t = 0; t < 3; t++) {
                    double s = 0.0;
                    for (int l = 0; l < 3; l++) s += PdR[9 * t + 3 * i + l] * e[l];
                    H[6 * i + 3 + t] += mq * s;
                    H[6 * (3 + t) + i] += mq * s;
                }
    }
}

/* The element loops.  An element's DOFs are its nn nodes' [u, c] (6 each); at a point with shape values
 * N_a and derivatives dN_a (the span derivative), z = [u', c, c'] = sum_a [dN_a u_a, N_a c_a, dN_a c_a] at a
 * strain point and [u, c] = sum_a N_a [u_a, c_a] at an inertia point; the element gradient and Hessian are
 * sum_q w_q B^T g and sum_q w_q B^T h B with that B (GEBT._pull_back, here with B's sparsity). */

/* re (E, 6nn), ke (E, 6nn, 6nn) = the strain energy's element gradient and Hessian (overwritten). Per
 * point (E x Q of them) C* (36), and with the fibre excess (K != NULL) its nmono coefficients and (cos, sin) of
 * theta. */
void gebt_strain_elements(int E, int nn, int Q, const double *N, const double *dN, const double *w,
                          const double *Cs, int nmono, const int *P, const double *K, const double *cs,
                          const double *xe, int hessian, double *re, double *ke)
{
    int nl = 6 * nn;
    memset(re, 0, (size_t)E * nl * sizeof(double));
    if (hessian) memset(ke, 0, (size_t)E * nl * nl * sizeof(double));
    for (int e = 0; e < E; e++) {
        const double *x = xe + (size_t)e * nl;
        double *r = re + (size_t)e * nl, *kk = hessian ? ke + (size_t)e * nl * nl : NULL;
        for (int q = 0; q < Q; q++) {
            const double *Nq = N + q * nn, *dNq = dN + q * nn;
            double z[9] = {0}, g[9], h[81];
            for (int a = 0; a < nn; a++)
                for (int i = 0; i < 3; i++) {
                    z[i] += dNq[a] * x[6 * a + i];
                    z[3 + i] += Nq[a] * x[6 * a + 3 + i];
                    z[6 + i] += dNq[a] * x[6 * a + 3 + i];
                }
            int pt = e * Q + q;
            strain_point(z, Cs + 36 * pt, nmono, P, K ? K + nmono * pt : NULL, cs ? cs + 2 * pt : NULL,
                         hessian, g, h);
            double wq = w[q];
            for (int a = 0; a < nn; a++)
                for (int i = 0; i < 3; i++) {
                    r[6 * a + i] += wq * dNq[a] * g[i];
                    r[6 * a + 3 + i] += wq * (Nq[a] * g[3 + i] + dNq[a] * g[6 + i]);
                }
            if (!hessian) continue;
            /* dof (a, I): u_I (I < 3) is u'_I with dN_a; c_i (I = 3 + i) is c_i with N_a and c'_i with dN_a */
            for (int a = 0; a < nn; a++)
                for (int b = 0; b < nn; b++) {
                    double NN = wq * Nq[a] * Nq[b], ND = wq * Nq[a] * dNq[b], DN = wq * dNq[a] * Nq[b],
                           DD = wq * dNq[a] * dNq[b];
                    for (int I = 0; I < 6; I++)
                        for (int J = 0; J < 6; J++) {
                            double s;
                            if (I < 3 && J < 3)
                                s = DD * h[9 * I + J];
                            else if (I < 3)
                                s = DN * h[9 * I + J] + DD * h[9 * I + J + 3];
                            else if (J < 3)
                                s = ND * h[9 * I + J] + DD * h[9 * (I + 3) + J];
                            else
                                s = NN * h[9 * I + J] + ND * h[9 * I + J + 3] + DN * h[9 * (I + 3) + J]
                                    + DD * h[9 * (I + 3) + J + 3];
                            kk[(6 * a + I) * nl + 6 * b + J] += s;
                        }
                }
        }
    }
}

/* re, ke += sign x the centrifugal energy's element gradient and Hessian over the Ep elements `elements`
 * (the set's e-th at elements[e]).  Per point (Ep x Q): m, J_A (9), eta (3, or NULL: none), X = x0 - p (3);
 * Om (3) the angular velocity (P = Om~^T Om~ = |Om|^2 1 - Om Om^T). */
void gebt_centrifugal_elements(int Ep, const int *elements, int Q, const double *N, const double *w,
                               const double *m, const double *JA, const double *eta, const double *X, int nn,
                               const double *xe, const double *Om, int spin, int hessian, double sign,
                               double *re, double *ke)
{
    int nl = 6 * nn;
    double P[9], oo = Om[0] * Om[0] + Om[1] * Om[1] + Om[2] * Om[2];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) P[3 * i + j] = oo * kd(i, j) - Om[i] * Om[j];
    for (int e = 0; e < Ep; e++) {
        const double *x = xe + (size_t)elements[e] * nl;
        double *r = re + (size_t)elements[e] * nl, *kk = hessian ? ke + (size_t)elements[e] * nl * nl : NULL;
        for (int q = 0; q < Q; q++) {
            const double *Nq = N + q * nn;
            double z[6] = {0}, g[6], h[36];
            for (int a = 0; a < nn; a++)
                for (int i = 0; i < 6; i++) z[i] += Nq[a] * x[6 * a + i];
            int pt = e * Q + q;
            centrifugal_point(z, m[pt], JA + 9 * pt, eta ? eta + 3 * pt : NULL, X + 3 * pt, P, spin, hessian,
                              g, h);
            double wq = sign * w[q];
            for (int a = 0; a < nn; a++)
                for (int i = 0; i < 6; i++) r[6 * a + i] += wq * Nq[a] * g[i];
            if (!hessian) continue;
            for (int a = 0; a < nn; a++)
                for (int b = 0; b < nn; b++) {
                    double NN = wq * Nq[a] * Nq[b];
                    for (int I = 0; I < 6; I++)
                        for (int J = 0; J < 6; J++) kk[(6 * a + I) * nl + 6 * b + J] += NN * h[6 * I + J];
                }
        }
    }
}

/* y = A x (trans = 0) or A^T x (trans = 1), A 3 x 3 row-major. */
static void mv3(const double *A, int trans, const double *x, double *y)
{
    for (int i = 0; i < 3; i++) {
        double s = 0.0;
        for (int j = 0; j < 3; j++) s += (trans ? A[3 * j + i] : A[3 * i + j]) * x[j];
        y[i] = s;
    }
}

/* The kinetic energy's matrices per point z = [u, c]: with_gyro = 0, the mass block M = d2T/dq.dq.
 *   M_uu = m 1,  M_cc = H^T I0 H,  M_uc = -m R eta~ H (and its transpose);
 * with_gyro = 1, B = dg/dq of g = dT/dq. at q. = 0 (G = B - B^T once assembled):
 *   g_u = m Om~(x0 - p + u + R eta),  g_c = H^T [I0 R^T Om + m eta x R^T(Om x (x0 - p + u))],
 *   B_uu = m Om~,  B_cc[:, k] = dH_k^T w + H^T I0 dR_k^T Om  (w = I0 R^T Om), and with eta:
 *   B_uc[:, k] += m Om~ dR_k eta,  B_cu += m H^T eta~ R^T Om~,  B_cc[:, k] += dH_k^T v + m H^T eta~ dR_k^T (Om x X)
 *   (v = m eta~ R^T (Om x X), X = x0 - p + u).  Om~ is the skew matrix of Om. */
static void inertia_point(const double *z, double mq, const double *I0, const double *e, const double *x0,
                          const double *Om, int with_gyro, double *B)
{
    wm_t k;
    const double *u = z, *c = z + 3;
    wm_derivatives(c, with_gyro ? 1 : 0, 1, &k);
    memset(B, 0, 36 * sizeof(double));
    double Ot[9] = {0.0, -Om[2], Om[1], Om[2], 0.0, -Om[0], -Om[1], Om[0], 0.0};
    double et[9] = {0};
    if (e) {
        et[1] = -e[2]; et[2] = e[1]; et[3] = e[2]; et[5] = -e[0]; et[6] = -e[1]; et[7] = e[0];
    }
    if (!with_gyro) {
        for (int i = 0; i < 3; i++) B[6 * i + i] = mq;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double s = 0.0;
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++) s += k.H[3 * a + i] * I0[3 * a + b] * k.H[3 * b + j];
                B[6 * (3 + i) + 3 + j] = s;
            }
        if (e)
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double s = 0.0;
                    for (int a = 0; a < 3; a++)
                        for (int b = 0; b < 3; b++) s += k.R[3 * i + a] * et[3 * a + b] * k.H[3 * b + j];
                    B[6 * i + 3 + j] = -mq * s;
                    B[6 * (3 + j) + i] = -mq * s;
                }
        return;
    }
    double RtO[3], w[3];
    mv3(k.R, 1, Om, RtO);
    mv3(I0, 0, RtO, w);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) B[6 * i + j] = mq * Ot[3 * i + j];
    for (int t = 0; t < 3; t++) {
        double dRtO[3], IdRtO[3];
        mv3(k.dR + 9 * t, 1, Om, dRtO);
        mv3(I0, 0, dRtO, IdRtO);
        for (int i = 0; i < 3; i++) {
            double s = 0.0;
            for (int a = 0; a < 3; a++) s += w[a] * k.dH[9 * t + 3 * a + i] + k.H[3 * a + i] * IdRtO[a];
            B[6 * (3 + i) + 3 + t] = s;
        }
    }
    if (!e) return;
    double X[3] = {x0[0] + u[0], x0[1] + u[1], x0[2] + u[2]}, OX[3], y[3], v[3];
    mv3(Ot, 0, X, OX);
    mv3(k.R, 1, OX, y);
    mv3(et, 0, y, v);
    for (int a = 0; a < 3; a++) v[a] *= mq;
    for (int t = 0; t < 3; t++)
        for (int i = 0; i < 3; i++) {
            double s = 0.0;
            for (int j = 0; j < 3; j++)
                for (int l = 0; l < 3; l++) s += Ot[3 * i + j] * k.dR[9 * t + 3 * j + l] * e[l];
            B[6 * i + 3 + t] += mq * s;
        }
    for (int i = 0; i < 3; i++)
        for (int l = 0; l < 3; l++) {
            double s = 0.0;
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++)
                    for (int j = 0; j < 3; j++) s += k.H[3 * a + i] * et[3 * a + b] * k.R[3 * j + b] * Ot[3 * j + l];
            B[6 * (3 + i) + l] += mq * s;
        }
    for (int t = 0; t < 3; t++)
        for (int i = 0; i < 3; i++) {
            double s = 0.0;
            for (int a = 0; a < 3; a++) {
                s += k.dH[9 * t + 3 * a + i] * v[a];
                for (int b = 0; b < 3; b++)
                    for (int j = 0; j < 3; j++) s += mq * k.H[3 * a + i] * et[3 * a + b] * k.dR[9 * t + 3 * j + b] * OX[j];
            }
            B[6 * (3 + i) + 3 + t] += s;
        }
}

/* ke += sum_q w_q B^T A B over the Ep elements `elements` of an inertia set, A the mass block (with_gyro = 0)
 * or the gyroscopic B block (with_gyro = 1) of inertia_point.  Per point: m, I0 (9), eta (3, or NULL),
 * X = x0 - p (3); Om (3) the angular velocity. */
void gebt_inertia_elements(int Ep, const int *elements, int Q, const double *N, const double *w,
                           const double *m, const double *I0, const double *eta, const double *X, int nn,
                           const double *xe, const double *Om, int with_gyro, double *ke)
{
    int nl = 6 * nn;
    for (int e = 0; e < Ep; e++) {
        const double *x = xe + (size_t)elements[e] * nl;
        double *kk = ke + (size_t)elements[e] * nl * nl;
        for (int q = 0; q < Q; q++) {
            const double *Nq = N + q * nn;
            double z[6] = {0}, A[36];
            for (int a = 0; a < nn; a++)
                for (int i = 0; i < 6; i++) z[i] += Nq[a] * x[6 * a + i];
            int pt = e * Q + q;
            inertia_point(z, m[pt], I0 + 9 * pt, eta ? eta + 3 * pt : NULL, X + 3 * pt, Om, with_gyro, A);
            for (int a = 0; a < nn; a++)
                for (int b = 0; b < nn; b++) {
                    double NN = w[q] * Nq[a] * Nq[b];
                    for (int I = 0; I < 6; I++)
                        for (int J = 0; J < 6; J++) kk[(6 * a + I) * nl + 6 * b + J] += NN * A[6 * I + J];
                }
        }
    }
}

/* H(c) (the material tangent, omega* = H c.) at n points c (n x 3): H (n x 9). */
void gebt_material_tangent(int n, const double *c, double *H)
{
    wm_t k;
    for (int q = 0; q < n; q++) {
        wm_derivatives(c + 3 * q, 0, 1, &k);
        memcpy(H + 9 * q, k.H, 9 * sizeof(double));
    }
}

/* The sectional strains eps = [Gamma; kappa] (6) at n points z = [u', c, c'] (n x 9):
 * Gamma = u' + (R - 1)^T (E1 + u'), kappa = H(c) c'. */
void gebt_strains(int n, const double *z, double *eps)
{
    wm_t k;
    for (int q = 0; q < n; q++) {
        wm_derivatives(z + 9 * q + 3, 0, 1, &k);
        sectional_strains(z + 9 * q, &k, eps + 6 * q);
    }
}
