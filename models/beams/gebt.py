"""Geometrically exact beam (Sections 2–3 of Maqueda, Bauchau & Shabana 2007).

Kinematics (7): r = x₀ + u(α₁) + R(α₁) ΔX, ΔX = (0, y, z); the section is rigid.
Finite rotations by Wiener–Milenkovic parameters c = 4 tan(φ/4) n (Bauchau's choice):

    c₀ = 2 − cᵀc/8,   R(c) = 1 + [2c₀ c̃ + 2 c̃c̃] / (4 − c₀)²

exact for every rotation below 2π (no small-rotation shortcut), rational, so its
derivatives carry no 0/0 at c = 0.

Strains (16) in the material frame: Γ = Rᵀ(E₁ + u′) − E₁ (= [ē₁₁, 2ē₁₂, 2ē₁₃]) and the
curvature κ with κ̃ = RᵀR′ (straight, untwisted reference: K = 0).
Stored energy  Π = ½ ∫ [Γ; κ]ᵀ C* [Γ; κ] dα₁   with C* of (27) (section.py).

Kinetic energy: with the centroid on the reference line (η* = 0 in (29)) and the
rotating frame of base.py,

    T = ½∫ m |u̇ + Ω×(x₀ − p + u)|² dα₁ + ½∫ (ω + Ω)ᵀ R I₀* Rᵀ (ω + Ω) dα₁,   ω̃ = ṘRᵀ

whose parts are: mass (m, I₀* of (29) with rotary inertia), Coriolis (u̇·Ω×u and
ωᵀ R I₀* Rᵀ Ω), centrifugal load (the X-part m(Ω×(x₀−p))·(Ω×u) + tr(P (R−1) J_A)) and
spin softening (½m|Ω×u|² + ½tr(P (R−1) J_A (R−1)ᵀ)), P = Ω̃ᵀΩ̃, J_A = ∫ρΔXΔXᵀ dA.
The split is exactly that of the 3D solid with u_3D = u + (R − 1)ΔX.

Residual and tangent are the gradient and Hessian of Π − T₀; the energy is written once.  By
default (`GEBT.differentiation = "closed"`) they come from closed-form point derivatives, vectorised over
all points of all elements: R(c), H(c) and their first and second derivatives (wm_derivatives), the
sectional strains' Jacobian and curvature term (strain_derivatives), then the chain rule in the 6 strains
(∇W = Jᵀ W_ε, ∇²W = Jᵀ W_εε J + Σ (W_ε)_i ∇²ε_i; the fibre excess from its monomials); mass and gyroscopic
matrices alike.  The point derivatives of the residual and tangent, the mass and gyroscopic blocks and
H(c) for the labels are compiled where a C compiler is at hand (gebt_points.c through
models/beams/compiled.py; `GEBT.compiled = False` or ROTBLADE_COMPILED=0 keep the numpy forms, which are
its oracle).  `differentiation = "jets"` differentiates the same energy functions by jets (jet.py):
the oracle the closed forms are held to, to round-off (tests/test_gebt_oracle.py).
Elements: Lagrange of order p (default 2) on equispaced nodes, u and c interpolated alike; the
stored energy is integrated with p Gauss points (reduced: standard cure of shear locking for
equal-order interpolation), inertia and centrifugal terms with p + 1.  Paper configuration: 72 DOFs = 12 free nodes × 6,
here 4 cubic elements (rotblade/examples.py PAPER_SETUP; the paper does not say which 72-DOF mesh:
6 quadratic elements also give 72 DOFs, and all 33 cells within 0.16 %).
"""
from dataclasses import dataclass

import numpy as np

from . import compiled as _compiled, jet
from .base import BeamModel, gauss_legendre
from ..labels import MOTIONS, describe_motions, motion_weights
from ..sections import pretwist_stiffness, rotate6, span_rotation
from .section import RectangularSection


def lagrange_1d(order, x):
    """Values and derivatives of equispaced Lagrange polynomials on [0, 1] at points x."""
    nodes = np.linspace(0.0, 1.0, order + 1)
    x = np.asarray(x, dtype=float)
    N = np.ones((x.size, order + 1))
    dN = np.zeros((x.size, order + 1))
    for a in range(order + 1):
        others = [b for b in range(order + 1) if b != a]
        den = np.prod([nodes[a] - nodes[b] for b in others])
        N[:, a] = np.prod([x - nodes[b] for b in others], axis=0) / den if others else 1.0
        for c in others:
            dN[:, a] += np.prod([x - nodes[b] for b in others if b != c], axis=0) / den \
                if len(others) > 1 else 1.0 / den
    return N, dN


# -- Wiener–Milenkovic kinematics (generic: arrays or jets) --------------------
_sp = jet.sum_products


def _wm_parts(c):
    c0 = 2.0 - jet.dot(c, c) / 8.0
    C = jet.skew(c)
    d = 4.0 - c0
    inv = 1.0 / (d * d)
    num = [[_sp(((2.0 * c0, C[i][j]), (2.0, CC_ij))) for j, CC_ij in enumerate(row)]
           for i, row in enumerate(jet.matmul(C, C))]
    return c0, C, d, inv, num


def wm_rotation_minus_identity(c):
    """R(c) − 1 = [2c₀ c̃ + 2 c̃c̃]/(4 − c₀)², evaluated without the cancellation 1 − 1."""
    _, _, _, inv, num = _wm_parts(c)
    return [[_sp(((num[i][j], inv),)) for j in range(3)] for i in range(3)]


def wm_rotation(c):
    """R(c) = 1 + [2c₀ c̃ + 2 c̃c̃]/(4 − c₀)², c₀ = 2 − cᵀc/8."""
    Rm1 = wm_rotation_minus_identity(c)
    return [[(1.0 if i == j else 0.0) + Rm1[i][j] for j in range(3)] for i in range(3)]


def wm_rotation_derivative(c, dc, parts=None):
    """Directional derivative R′ = dR(c)[dc] of wm_rotation (exact: quotient rule)."""
    c0, C, d, inv, num = parts or _wm_parts(c)
    dc0 = -jet.dot(c, dc) / 4.0
    dC = jet.skew(dc)
    dCC = jet.matmul(dC, C)
    CdC = jet.matmul(C, dC)
    dinv = 2.0 * dc0 * inv / d           # d/ds (4 − c₀)^(−2) = 2 c₀′ (4 − c₀)^(−3)
    out = []
    for i in range(3):
        row = []
        for j in range(3):
            dnum = _sp(((2.0 * dc0, C[i][j]), (2.0 * c0, dC[i][j]), (2.0, dCC[i][j]),
                        (2.0, CdC[i][j])))
            row.append(_sp(((dnum, inv), (num[i][j], dinv))))
        out.append(row)
    return out


def material_curvature(c, dc, parts=None):
    """κ with κ̃ = Rᵀ R′ (material frame), eq. (9)/(16)."""
    parts = parts or _wm_parts(c)
    _, _, _, inv, num = parts
    R = [[(1.0 if i == j else 0.0) + _sp(((num[i][j], inv),)) for j in range(3)] for i in range(3)]
    return jet.axial(jet.matmul(jet.transpose(R), wm_rotation_derivative(c, dc, parts)))


def material_tangent(c):
    """H(c) with ω* = H(c) ċ, ω̃* = RᵀṘ (columns: material curvature for unit rates)."""
    parts = _wm_parts(c)
    unit = [[1.0 if k == j else 0.0 for k in range(3)] for j in range(3)]
    cols = [material_curvature(c, unit[j], parts) for j in range(3)]
    return [[cols[j][i] for j in range(3)] for i in range(3)]


def _tangent_array(c):
    """material_tangent evaluated on an array c (..., 3): returns (..., 3, 3)."""
    H = material_tangent([c[..., 0], c[..., 1], c[..., 2]])
    shape = c.shape[:-1]
    return np.stack([np.stack([np.broadcast_to(H[i][j], shape) for j in range(3)], axis=-1)
                     for i in range(3)], axis=-2)


def _rotation_array(c):
    """wm_rotation evaluated on an array c (..., 3): returns (..., 3, 3)."""
    R = wm_rotation([c[..., 0], c[..., 1], c[..., 2]])
    shape = c.shape[:-1]
    return np.stack([np.stack([np.broadcast_to(R[i][j], shape) for j in range(3)], axis=-1)
                     for i in range(3)], axis=-2)


# -- Wiener–Milenkovic kinematics in closed form (arrays over points; the jets above are the oracle) --
_EYE = np.eye(3)
_LEVI_CIVITA = np.zeros((3, 3, 3))
for _i, _j, _k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
    _LEVI_CIVITA[_i, _j, _k], _LEVI_CIVITA[_i, _k, _j] = 1.0, -1.0
_SKEW_BASIS = -np.einsum("ijk->kij", _LEVI_CIVITA)                 # [k] = ẽ_k = ∂c̃/∂c_k
# ∂²(c̃c̃)_ij/∂c_k∂c_l = δ_ik δ_jl + δ_il δ_jk − 2 δ_kl δ_ij   (c̃c̃ = ccᵀ − cᵀc 1), index [k, l, i, j]
_D2CC = (np.einsum("ik,jl->klij", _EYE, _EYE) + np.einsum("il,jk->klij", _EYE, _EYE)
         - 2.0 * np.einsum("kl,ij->klij", _EYE, _EYE))
# ∂²A_ik/∂c_l∂c_m of A = c₀1 − c̃ + ccᵀ/4 (material_tangent's numerator), index [l, m, i, k]
_D2A = (-0.25 * np.einsum("lm,ik->lmik", _EYE, _EYE)
        + 0.25 * (np.einsum("il,km->lmik", _EYE, _EYE) + np.einsum("im,kl->lmik", _EYE, _EYE)))


_SKEW_FLAT = _SKEW_BASIS.reshape(3, 9)                             # c̃ = c · _SKEW_FLAT
# the parts of wm_derivatives linear in c, as c @ _WM_LINEAR (one matrix product), index m (of c_m) then:
#   ∂(c̃c̃)_ij/∂c_k = δ_ik c_j + c_i δ_jk − 2c_k δ_ij                                     [k, i, j]
#   ∂A_ik/∂c_l + ẽ_l,ik = −c_l δ_ik/4 + (δ_il c_k + c_i δ_kl)/4                            [l, i, k]
#   ∂²N_ij/∂c_k∂c_l − 2∂²(c̃c̃) = −c̃_ij δ_kl/2 − c_k ẽ_l,ij/2 − c_l ẽ_k,ij/2                 [k, l, i, j]
_WM_LINEAR = np.concatenate([
    (np.einsum("ik,jm->mkij", _EYE, _EYE) + np.einsum("im,jk->mkij", _EYE, _EYE)
     - 2.0 * np.einsum("km,ij->mkij", _EYE, _EYE)).reshape(3, 27),
    (-0.25 * np.einsum("ml,ik->mlik", _EYE, _EYE)
     + 0.25 * (np.einsum("il,km->mlik", _EYE, _EYE) + np.einsum("im,kl->mlik", _EYE, _EYE))).reshape(3, 27),
    (-0.5 * np.einsum("kl,mij->mklij", _EYE, _SKEW_BASIS) - 0.5 * np.einsum("mk,lij->mklij", _EYE, _SKEW_BASIS)
     - 0.5 * np.einsum("ml,kij->mklij", _EYE, _SKEW_BASIS)).reshape(3, 81)], axis=1)


def wm_derivatives(c, order=2):
    """R(c) − 1, R, H(c) and their first (order ≥ 1) and second (order 2) derivatives in closed form,
    vectorised over c (..., 3).  Keys: "D" = R − 1, "R", "H" (..., 3, 3); "dR"[..., k, i, j] = ∂R_ij/∂c_k,
    "dH"[..., k, i, j] = ∂H_ij/∂c_k; "d2R", "d2H" [..., k, l, i, j].

    With c₀ = 2 − cᵀc/8, d = 4 − c₀, f = d⁻²:  R − 1 = f N, N = 2c₀c̃ + 2c̃c̃ (wm_rotation), and the material
    tangent H = 2f A, A = c₀1 − c̃ + ccᵀ/4 (ω* = Hċ, the closed form of material_tangent); ∂c₀/∂c = −c/4,
    ∂f/∂c = −c/(2d³), ∂²f/∂c∂c = −1/(2d³) + 3ccᵀ/(8d⁴); ∂c̃c̃, ∂A and ∂²N are linear in c (_WM_LINEAR).
    The jets of material_tangent/wm_rotation are the oracle (tests/test_gebt_oracle.py)."""
    c = np.asarray(c, dtype=float)
    shape = c.shape[:-1]
    cc = (c * c).sum(axis=-1)
    c0 = 2.0 - cc / 8.0
    d = 4.0 - c0
    f = 1.0 / (d * d)
    C = (c @ _SKEW_FLAT).reshape(shape + (3, 3))
    N = 2.0 * c0[..., None, None] * C + 2.0 * (C @ C)
    D = f[..., None, None] * N
    ccT = c[..., :, None] * c[..., None, :]
    A = c0[..., None, None] * _EYE - C + 0.25 * ccT
    out = {"D": D, "R": D + _EYE, "H": 2.0 * f[..., None, None] * A}
    if order < 1:
        return out
    lin = (c @ _WM_LINEAR).reshape(shape + (-1,))
    dCC = lin[..., :27].reshape(shape + (3, 3, 3))
    dA = lin[..., 27:54].reshape(shape + (3, 3, 3)) - _SKEW_BASIS
    dN = -0.5 * c[..., :, None, None] * C[..., None, :, :] + 2.0 * c0[..., None, None, None] * _SKEW_BASIS + 2.0 * dCC
    d3 = f / d
    df = -0.5 * d3[..., None] * c
    out["dR"] = df[..., :, None, None] * N[..., None, :, :] + f[..., None, None, None] * dN
    out["dH"] = 2.0 * (df[..., :, None, None] * A[..., None, :, :] + f[..., None, None, None] * dA)
    if order < 2:
        return out
    d2f = -0.5 * d3[..., None, None] * _EYE + 0.375 * (d3 / d)[..., None, None] * ccT
    d2N = lin[..., 54:].reshape(shape + (3, 3, 3, 3)) + 2.0 * _D2CC
    dfdN = df[..., :, None, None, None] * dN[..., None, :, :, :]
    out["d2R"] = (d2f[..., None, None] * N[..., None, None, :, :] + dfdN + np.swapaxes(dfdN, -3, -4)
                  + f[..., None, None, None, None] * d2N)
    dfdA = df[..., :, None, None, None] * dA[..., None, :, :, :]
    out["d2H"] = 2.0 * (d2f[..., None, None] * A[..., None, None, :, :] + dfdA + np.swapaxes(dfdA, -3, -4)
                        + f[..., None, None, None, None] * _D2A)
    return out


def strain_derivatives(z, order=2, rotation=None):
    """Sectional strains ε = [Γ; κ] (..., 6) at point variables z = [u′, c, c′] (..., 9), their Jacobian
    J = ∂ε/∂z (..., 6, 9), and (order 2) a function σ ↦ Σ_i σ_i ∂²ε_i/∂z² (..., 9, 9): the curvature
    term of the chain rule ∇²W = Jᵀ W_εε J + Σ_i (W_ε)_i ∇²ε_i.  Closed form of sectional_strains:
    Γ = u′ + (R − 1)ᵀ(E₁ + u′), κ = H(c) c′."""
    up, c, cp = z[..., 0:3], z[..., 3:6], z[..., 6:9]
    k = wm_derivatives(c, order) if rotation is None else rotation
    a = up + _EYE[0]
    eps = np.concatenate([up + (a[..., None, :] @ k["D"])[..., 0, :], (k["H"] @ cp[..., :, None])[..., 0]],
                         axis=-1)
    if order < 1:
        return eps, None, None
    J = np.zeros(z.shape[:-1] + (6, 9))
    J[..., 0:3, 0:3] = np.swapaxes(k["R"], -1, -2)
    J[..., 0:3, 3:6] = np.swapaxes((a[..., None, None, :] @ k["dR"])[..., 0, :], -1, -2)   # a_j ∂_kR_ji
    J[..., 3:6, 3:6] = np.swapaxes((k["dH"] @ cp[..., None, :, None])[..., 0], -1, -2)   # ∂_kH_ij c′_j
    J[..., 3:6, 6:9] = k["H"]
    if order < 2:
        return eps, J, None
    d2Ra = (a[..., None, None, None, :] @ k["d2R"])[..., 0, :]        # ∂²Γ_i/∂c_k∂c_l  [k, l, i]
    d2Hc = (k["d2H"] @ cp[..., None, None, :, None])[..., 0]          # ∂²κ_i/∂c_k∂c_l  [k, l, i]

    def curvature(sigma):
        sG, sK = sigma[..., 0:3], sigma[..., 3:6]
        out = np.zeros(z.shape[:-1] + (9, 9))
        uc = np.swapaxes((k["dR"] @ sG[..., None, :, None])[..., 0], -1, -2)   # ∂²(σ·Γ)/∂u′_j∂c_k
        ccp = (sK[..., None, None, :] @ k["dH"])[..., 0, :]                   # ∂²(σ·κ)/∂c_k∂c′_j
        out[..., 0:3, 3:6] = uc
        out[..., 3:6, 0:3] = np.swapaxes(uc, -1, -2)
        out[..., 3:6, 6:9] = ccp
        out[..., 6:9, 3:6] = np.swapaxes(ccp, -1, -2)
        out[..., 3:6, 3:6] = (d2Ra @ sG[..., None, :, None] + d2Hc @ sK[..., None, :, None])[..., 0]
        return out
    return eps, J, curvature


# -- the St Venant–Kirchhoff fibre excess as a polynomial: its derivatives in closed form ---------------------
# svk_fibre_excess / E expanded (in the section's principal axes) into 31 monomials Π_i x_i^p_i of
# x = (Γ₁, Γ₂, Γ₃, κ₁, κ₂, κ₃), each coefficient linear in the rectangle's integrals (A, ∫y², ∫z², ∫y⁴, ∫z⁴, ∫y²z²):
# rows (exponents p, coefficients of those six integrals).  The jets of svk_fibre_excess are the oracle.
_SVK_MONOMIALS = (
    ((0, 0, 0, 0, 0, 4), (0, 0, 0, 1/8, 0, 0)),
    ((0, 0, 0, 0, 2, 2), (0, 0, 0, 0, 0, 3/4)),
    ((0, 0, 0, 0, 4, 0), (0, 0, 0, 0, 1/8, 0)),
    ((0, 0, 0, 2, 0, 2), (0, 0, 0, 1/4, 0, 1/4)),
    ((0, 0, 0, 2, 2, 0), (0, 0, 0, 0, 1/4, 1/4)),
    ((0, 0, 0, 4, 0, 0), (0, 0, 0, 1/8, 1/8, 1/4)),
    ((0, 0, 1, 1, 0, 1), (0, -1, 0, 0, 0, 0)),
    ((0, 0, 2, 0, 0, 2), (0, 1/4, 0, 0, 0, 0)),
    ((0, 0, 2, 0, 2, 0), (0, 0, 1/4, 0, 0, 0)),
    ((0, 0, 2, 2, 0, 0), (0, 3/4, 1/4, 0, 0, 0)),
    ((0, 0, 4, 0, 0, 0), (1/8, 0, 0, 0, 0, 0)),
    ((0, 1, 0, 1, 1, 0), (0, 0, -1, 0, 0, 0)),
    ((0, 2, 0, 0, 0, 2), (0, 1/4, 0, 0, 0, 0)),
    ((0, 2, 0, 0, 2, 0), (0, 0, 1/4, 0, 0, 0)),
    ((0, 2, 0, 2, 0, 0), (0, 1/4, 3/4, 0, 0, 0)),
    ((0, 2, 2, 0, 0, 0), (1/4, 0, 0, 0, 0, 0)),
    ((0, 4, 0, 0, 0, 0), (1/8, 0, 0, 0, 0, 0)),
    ((1, 0, 0, 0, 0, 2), (0, 3/2, 0, 0, 0, 0)),
    ((1, 0, 0, 0, 2, 0), (0, 0, 3/2, 0, 0, 0)),
    ((1, 0, 0, 2, 0, 0), (0, 1/2, 1/2, 0, 0, 0)),
    ((1, 0, 1, 1, 0, 1), (0, -1, 0, 0, 0, 0)),
    ((1, 0, 2, 0, 0, 0), (1/2, 0, 0, 0, 0, 0)),
    ((1, 1, 0, 1, 1, 0), (0, 0, -1, 0, 0, 0)),
    ((1, 2, 0, 0, 0, 0), (1/2, 0, 0, 0, 0, 0)),
    ((2, 0, 0, 0, 0, 2), (0, 3/4, 0, 0, 0, 0)),
    ((2, 0, 0, 0, 2, 0), (0, 0, 3/4, 0, 0, 0)),
    ((2, 0, 0, 2, 0, 0), (0, 1/4, 1/4, 0, 0, 0)),
    ((2, 0, 2, 0, 0, 0), (1/4, 0, 0, 0, 0, 0)),
    ((2, 2, 0, 0, 0, 0), (1/4, 0, 0, 0, 0, 0)),
    ((3, 0, 0, 0, 0, 0), (1/2, 0, 0, 0, 0, 0)),
    ((4, 0, 0, 0, 0, 0), (1/8, 0, 0, 0, 0, 0)),
)
_SVK_EXPONENTS = np.array([p for p, _ in _SVK_MONOMIALS])
_SVK_COEFFICIENTS = np.array([c for _, c in _SVK_MONOMIALS], dtype=float)
_SVK_EXPONENTS_C = np.ascontiguousarray(_SVK_EXPONENTS, dtype=np.intc)      # gebt_points.c's table
_B_C_THETA = np.array([-1.0, 1.0, 1.0])        # the section rotations (b, c, θ) from ψ = Hδc reversed: (−ψ₂, ψ₁, ψ₀)


def _monomial_derivative_tables(P):
    """For monomials x^P (T, 6): the nonzero first and second derivatives as (factor, exponents, monomial,
    output index) over flat lists, so that a gather, a product and a matrix product give them all."""
    first, second = [], []
    for t, p in enumerate(P):
        for j in range(6):
            if p[j] > 0:
                e = p - np.eye(6, dtype=int)[j]
                first.append((p[j], e, t, j))
                for k in range(6):
                    f = e[k]
                    if f > 0:
                        second.append((p[j] * f, e - np.eye(6, dtype=int)[k], t, 6 * j + k))

    def pack(rows, nout):
        """(flat indices into the powers table x_i^e at 5i + e (n, 6), the integrals' coefficients of
        each row's monomial (6, n), the scatter of the rows into the outputs with their factors (n, nout))."""
        factor = np.array([r[0] for r in rows], dtype=float)
        scatter = np.zeros((len(rows), nout))
        scatter[np.arange(len(rows)), [r[3] for r in rows]] = factor
        flat = 5 * np.arange(6) + np.array([r[1] for r in rows])
        return flat, _SVK_COEFFICIENTS[[r[2] for r in rows]].T, scatter
    return pack(first, 6), pack(second, 36)


_SVK_FIRST, _SVK_SECOND = _monomial_derivative_tables(_SVK_EXPONENTS)


@dataclass(frozen=True, eq=False)
class InertiaPoints:
    """Points that carry kinetic energy, each a rigid section (or body) attached to the reference line:
    the distributed sections at the inertia quadrature points (per unit length), or the tip body at the
    tip node (weight 1).  Arrays over (elements, points); blade frame, material components.

        m    mass;   eta  its centre from the reference point, (0, y_cg, z_cg) for a section;
        I0   inertia about the reference point, ∫ρ(|ΔX|² 1 − ΔXΔXᵀ);   JA = ∫ρ ΔXΔXᵀ = ½tr(I0) 1 − I0
    """
    B: np.ndarray            # (Q, 6, nloc): element DOFs → [u, c] at the points
    w: np.ndarray            # (Q,) weights
    elements: np.ndarray     # (E',) the elements the points lie in
    s: np.ndarray            # (E', Q) span coordinate of the reference point
    m: np.ndarray            # (E', Q)
    eta: np.ndarray          # (E', Q, 3)
    I0: np.ndarray           # (E', Q, 3, 3)
    JA: np.ndarray           # (E', Q, 3, 3)

    @property
    def offset(self):
        """True if some centre of mass is off the reference line (the η terms of T are then built)."""
        return bool(np.any(self.eta != 0.0))


def tip_body(blade, tip=None):
    """(m, d, I about the tip node, J_A about the tip node) of the blade's tip body (models.spec.TipMass,
    default blade.tip_mass): mass m, centre at `offset` d from the tip section centre, inertia J about its
    own centre (None: the mass spread uniformly over the tip section, w × h turned by the tip twist θ —
    J = tr(S) 1 − S, S = m R diag(0, w², h²) Rᵀ/12, R = span_rotation(θ): the continuum models' default);
    I = J + m(|d|² 1 − d dᵀ) (parallel axes), J_A = ½tr(I) 1 − I."""
    tip = blade.tip_mass if tip is None else tip
    mass = float(tip.mass)
    d = np.asarray(tip.offset, dtype=float).reshape(3)
    if tip.inertia is None:
        w, h, theta = blade.tip_section()
        R = span_rotation(theta)
        S = mass * R @ np.diag([0.0, w * w, h * h]) @ R.T / 12.0
        J = np.trace(S) * np.eye(3) - S
    else:
        J = np.asarray(tip.inertia, dtype=float).reshape(3, 3)
    I = J + mass * (d @ d * np.eye(3) - np.outer(d, d))
    return float(mass), d, I, 0.5 * np.trace(I) * np.eye(3) - I


class GEBT(BeamModel):
    """Geometrically exact (Simo–Reissner/Bauchau) beam, Wiener–Milenkovic rotations.

    The sections come from one of three sources, all evaluated at the quadrature points: the blade's
    uniform rectangle (width × thickness), its profile (a rectangle w(η) × h(η) turned by the twist θ(η)
    about the span), or a SectionTable (`Blade.sections`, read from a BeamDyn/BModes/ElastoDyn file).
    Per point: `C_s` (E, Qs, 6, 6) the stiffness at the strain points, `rect_s` (w, h, θ) there when
    the section is a geometric rectangle (else None), and `inertia` (InertiaPoints) the mass, centre of
    mass, I0 and J_A at the inertia points; `tip` the tip body (InertiaPoints at the tip node) or None.
    `C`, `m`, `I0`, `JA` are the root section's (the uniform blade's); setting `C` replaces C* at every
    strain point (a uniform section: what the tests that swap C* do)."""
    type = "gebt"

    SECTIONAL_LAWS = ("svk", "linear")
    # "closed": residual, tangent, mass and gyroscopic operators from closed-form point derivatives
    # (wm_derivatives, strain_derivatives; the default); "jets": the same energies differentiated by
    # jets (jet.py), kept as the oracle of the closed forms (tests/test_gebt_oracle.py)
    differentiation = "closed"
    #: on the closed path, the residual's, tangent's, mass and gyroscopic point derivatives from gebt_points.c
    #: where it can be built (models/beams/compiled.py), else from the numpy forms below (the same to round-off)
    compiled = True

    def _setup(self, degree=2, sectional_law=None, strain_points=None, inertia_points=None, tip_mass=None,
               pretwist_coupling=True):
        """sectional_law: "svk" — the St Venant–Kirchhoff fibre law of the 3D solid integrated over
        the rigid section (`svk_fibre_excess`), the default for a geometric (rectangular) section;
        "linear" — Bauchau's law, quadratic in Γ, κ, the default and the only law for a SectionTable
        (a file's 6×6 matrices say nothing of the section's shape: "svk" falls back to it, and
        rotblade.limits says so).  tip_mass: models.spec.TipMass, default the blade's (Blade.tip_mass).
        pretwist_coupling: a twisted profile's rectangles carry the extension–twist coupling of their
        warping (sections.pretwist_stiffness; False: the rotated rectangle only, for comparison)."""
        self.degree = int(degree)
        if self.degree < 1:
            raise ValueError("degree must be >= 1")
        if sectional_law not in self.SECTIONAL_LAWS + (None,):
            raise ValueError(f"sectional_law must be one of {self.SECTIONAL_LAWS}, got {sectional_law!r}")
        self.sections = getattr(self.blade, "sections", None)
        self.profile = self.blade.profile if self.sections is None else None
        geometric = self.sections is None
        self.sectional_law = (sectional_law or "svk") if geometric else "linear"
        self.pretwist_coupling = bool(pretwist_coupling)
        p = self.degree
        self.section = RectangularSection(self.width, self.thickness, self.density,
                                          self.youngs_modulus, self.poisson_ratio)
        ne = self.resolution
        self.le = self.length / ne
        self.nnode = ne * p + 1
        self.s_nodes = np.linspace(0.0, self.length, self.nnode)
        self.nloc = 6 * (p + 1)
        nodes_e = np.arange(ne)[:, None] * p + np.arange(p + 1)[None, :]
        self.dofs_e = (6 * nodes_e[:, :, None] + np.arange(6)[None, None, :]).reshape(ne, -1)
        self.nfull = 6 * self.nnode
        self.free = np.arange(6, self.nfull)   # root node clamped: u = 0, c = 0

        def table(npts):
            xi, w = gauss_legendre(npts)
            N, dN = lagrange_1d(p, xi)
            s = (np.arange(ne)[:, None] + xi[None, :]) * self.le       # (E, Q) span coordinate
            return N, dN / self.le, w * self.le, s

        self.Ns, self.dNs, self.ws, self.ss = table(strain_points or p)
        self.Nm, self.dNm, self.wm, self.sm = table(inertia_points or p + 1)
        # maps from element DOFs (a, i) to quadrature variables
        Q = self.Ns.shape[0]
        self.Bs = np.zeros((Q, 9, self.nloc))        # [u′, c, c′]
        for a in range(p + 1):
            for i in range(3):
                self.Bs[:, i, 6 * a + i] = self.dNs[:, a]
                self.Bs[:, 3 + i, 6 * a + 3 + i] = self.Ns[:, a]
                self.Bs[:, 6 + i, 6 * a + 3 + i] = self.dNs[:, a]
        Qm = self.Nm.shape[0]
        self.Bm = np.zeros((Qm, 6, self.nloc))       # [u, c]
        for a in range(p + 1):
            for i in range(6):
                self.Bm[:, i, 6 * a + i] = self.Nm[:, a]
        self._sectional_data()
        self.tip = None
        tip_mass = getattr(self.blade, "tip_mass", None) if tip_mass is None else tip_mass
        if tip_mass is not None and tip_mass.mass > 0.0:
            m, d, I, JA = tip_body(self.blade, tip_mass)
            Bt = np.zeros((1, 6, self.nloc))
            Bt[0, :, 6 * p:] = np.eye(6)                                   # the element's last node: the tip
            one = lambda a: np.asarray(a, dtype=float)[None, None]
            self.tip = InertiaPoints(B=Bt, w=np.ones(1), elements=np.array([ne - 1]),
                                     s=np.full((1, 1), self.length), m=one(m), eta=one(d), I0=one(I), JA=one(JA))

    def _sectional_data(self):
        """C_s at the strain points, rect_s (w, h, θ) where the section is a rectangle, and the
        distributed InertiaPoints, from the blade's rectangle, its profile or its SectionTable."""
        E, L = self.resolution, self.length
        Qs, Qm = self.ss.shape[1], self.sm.shape[1]
        all_elements = np.arange(E)
        if self.sections is not None:
            K = self.sections.stiffness_at(self.ss.ravel() / L).reshape(E, Qs, 6, 6)
            eta = self.sm.ravel() / L
            I0 = self.sections.inertia_tensor(eta).reshape(E, Qm, 3, 3)
            cg = self.sections.centre_of_mass(eta).reshape(E, Qm, 2)
            self.C_s, self.rect_s = K, None
            self.inertia = InertiaPoints(
                B=self.Bm, w=self.wm, elements=all_elements, s=self.sm,
                m=self.sections.mass_per_length(eta).reshape(E, Qm),
                eta=np.concatenate([np.zeros((E, Qm, 1)), cg], axis=-1), I0=I0,
                JA=self.sections.second_moments_of_mass(eta).reshape(E, Qm, 3, 3))
            return

        def rectangles(s):
            """(w, h, θ) at span coordinates s, and C*, J_A there in the blade frame."""
            if self.profile is None:
                w, h, th = (np.full(s.shape, v) for v in (self.width, self.thickness, 0.0))
                rate = np.zeros(s.shape)
            else:
                w, h, th = self.profile.at(s / L)
                rate = self.twist_rate(s)
            C = np.empty(s.shape + (6, 6))
            JA = np.empty(s.shape + (3, 3))
            for idx in np.ndindex(s.shape):
                sec = RectangularSection(float(w[idx]), float(h[idx]), self.density, self.youngs_modulus,
                                         self.poisson_ratio)
                C[idx], JA[idx] = sec.stiffness_matrix(), sec.second_moments_of_mass()
                if rate[idx] != 0.0 and self.pretwist_coupling:   # the warping's extension–twist coupling
                    C[idx] = C[idx] + pretwist_stiffness(sec.width, sec.thickness, self.youngs_modulus, rate[idx])
                if th[idx] != 0.0:                         # principal axes turned by θ about the span
                    R = span_rotation(th[idx])
                    C[idx], JA[idx] = rotate6(C[idx], R), R @ JA[idx] @ R.T
            return (w, h, th), C, JA

        self.rect_s, self.C_s, _ = rectangles(self.ss)
        (w, h, _), _, JA = rectangles(self.sm)
        tr = np.trace(JA, axis1=-2, axis2=-1)[..., None, None]
        self.inertia = InertiaPoints(B=self.Bm, w=self.wm, elements=all_elements, s=self.sm,
                                     m=self.density * (w * h), eta=np.zeros((E, Qm, 3)),
                                     I0=tr * np.eye(3) - JA, JA=JA)

    # the root section's constants (the uniform blade's); assigning C replaces C* at every strain point
    @property
    def C(self):
        return self.C_s[0, 0]

    @C.setter
    def C(self, K):
        self.C_s = np.array(np.broadcast_to(np.asarray(K, dtype=float), self.C_s.shape))

    @property
    def m(self):
        return self.inertia.m[0, 0]

    @property
    def I0(self):
        return self.inertia.I0[0, 0]

    @property
    def JA(self):
        return self.inertia.JA[0, 0]

    def twist_rate(self, s):
        """θ′ [rad/length] of the profile at span coordinates s (piecewise constant: the twist is linear
        between stations; at a station the outboard segment's)."""
        st = np.asarray(self.profile.stations) * self.length
        tw = np.radians(np.asarray(self.profile.twist, dtype=float))
        i = np.clip(np.searchsorted(st, s, side="right") - 1, 0, st.size - 2)
        return (tw[i + 1] - tw[i]) / (st[i + 1] - st[i])

    @property
    def inertia_sets(self):
        """The InertiaPoints of the kinetic energy: the sections, and the tip body if there is one."""
        return (self.inertia,) if self.tip is None else (self.inertia, self.tip)

    # -- assembly helpers ----------------------------------------------------
    def _element_dofs(self, q):
        return self._expand(q)[self.dofs_e]                 # (E, nloc)

    def _assemble_vector(self, re):
        r = np.bincount(self.dofs_e.ravel(), weights=re.ravel(), minlength=self.nfull)
        return r[self.free]

    def _assemble_matrix(self, ke):
        """Σ_e ke into the free DOFs' matrix: one bincount over flat indices computed once (the entries of
        clamped DOFs go to a discarded last bin)."""
        if getattr(self, "_matrix_index", None) is None:
            pos = np.full(self.nfull, -1)
            pos[self.free] = np.arange(self.free.size)
            I, J = pos[self.dofs_e][:, :, None], pos[self.dofs_e][:, None, :]
            n = self.free.size
            self._matrix_index = np.where((I >= 0) & (J >= 0), I * n + J, n * n).ravel()
        n = self.free.size
        return np.bincount(self._matrix_index, weights=ke.ravel(), minlength=n * n + 1)[:-1].reshape(n, n)

    def _assemble_sets(self, q, blocks):
        """Σ over the inertia sets of Σ_q w BᵀAB, A = blocks(points, z) (E', Q, 6, 6) with z = [u, c]
        at the points in state q, assembled."""
        xe = self._element_dofs(q)
        me = np.zeros((self.resolution, self.nloc, self.nloc))
        for pts in self.inertia_sets:
            z = np.einsum("qvn,en->eqv", pts.B, xe[pts.elements])
            _, ke = self._pull_back(pts.B, pts.w, np.zeros(z.shape), blocks(pts, z))
            me[pts.elements] += ke
        return self._assemble_matrix(me)

    # -- energies ------------------------------------------------------------
    @staticmethod
    def sectional_strains(up, c, cp):
        """[Γ; κ], Γ = Rᵀ(E₁ + u′) − E₁, κ̃ = RᵀR′ (16), from u′, c, c′ (arrays or jets)."""
        # Γ = Rᵀ(E₁ + u′) − E₁ = u′ + (R − 1)ᵀ(E₁ + u′): no 1 − 1 cancellation
        Rm1T = jet.transpose(wm_rotation_minus_identity(c))
        dG = jet.matvec(Rm1T, [1.0 + up[0], up[1], up[2]])
        return [up[i] + dG[i] for i in range(3)] + material_curvature(c, cp)

    def strain_energy_density(self, up, c, cp):
        """½ [Γ; κ]ᵀ C* [Γ; κ] with the sectional strains [Γ; κ], eqs. (16), (27); C* = C_s per point."""
        strain = self.sectional_strains(up, c, cp)
        W = 0.0
        C = self.C_s
        for i in range(6):
            for j in range(6):
                if np.any(C[..., i, j] != 0.0):
                    W = W + 0.5 * C[..., i, j] * strain[i] * strain[j]
        if self.sectional_law == "svk":
            W = W + self.svk_fibre_excess(strain)
        return W

    def _probe_rectangles(self, s):
        """(w, h, θ) at span coordinates s: the profile's, else the blade's (for a SectionTable: its
        equivalent rectangle, Blade.width × thickness)."""
        if self.profile is None:
            return tuple(np.full(s.shape, v) for v in (self.width, self.thickness, 0.0))
        return self.profile.at(s / self.length)

    def strain_tensors(self, q):
        """The Green–Lagrange strain of the rigid section's fibres (`svk_fibre_excess`): with
        g = E₁ + Γ + κ × ΔX = (1 + e, Γ₂ − κ₁z, Γ₃ + κ₁y), E₁₁ = ½(g·g − 1) = e + ½e² + ½s²,
        E₁₂ = ½g₂, E₁₃ = ½g₃, the rest 0 — at the section's corners and centre (the rectangle turned
        by its twist), at both ends and the strain points of every element.  (n, 3, 3)."""
        if not hasattr(self, "_strain_probe"):
            p = self.degree
            xi = np.concatenate([[0.0], gauss_legendre(self.Ns.shape[0])[0], [1.0]])
            N, dN = lagrange_1d(p, xi)
            B = np.zeros((xi.size, 9, self.nloc))
            for a in range(p + 1):
                for i in range(3):
                    B[:, i, 6 * a + i] = dN[:, a] / self.le
                    B[:, 3 + i, 6 * a + 3 + i] = N[:, a]
                    B[:, 6 + i, 6 * a + 3 + i] = dN[:, a] / self.le
            s = ((np.arange(self.resolution)[:, None] + xi[None, :]) * self.le).ravel()
            w, h, th = (np.broadcast_to(a, s.shape) for a in self._probe_rectangles(s))
            corners = np.array([(0.0, 0.0), (-1, -1), (-1, 1), (1, -1), (1, 1)]) * 0.5
            yp, zp = corners[:, 0:1] * w, corners[:, 1:2] * h          # (5, points) principal axes
            co, si = np.cos(th), np.sin(th)
            self._strain_probe = (B, co * yp - si * zp, si * yp + co * zp)
        B, y, zz = self._strain_probe
        z = np.einsum("qvn,en->eqv", B, self._element_dofs(np.asarray(q, dtype=float))).reshape(-1, 9)
        lib = self._kernels()
        if self.differentiation == "jets":
            g1, g2, g3, k1, k2, k3 = self.sectional_strains(z[:, 0:3].T, z[:, 3:6].T, z[:, 6:9].T)
        elif lib is not None:
            z = np.ascontiguousarray(z)
            eps = np.empty((z.shape[0], 6))
            lib.gebt_strains(z.shape[0], z.ctypes.data, eps.ctypes.data)
            g1, g2, g3, k1, k2, k3 = eps.T
        else:
            g1, g2, g3, k1, k2, k3 = self.strain_derivatives(z, 0)[0].T
        e = g1 + k2 * zz - k3 * y                                   # (section points, strain points)
        s2, s3 = g2 - k1 * zz, g3 + k1 * y
        E = np.zeros(e.shape + (3, 3))
        E[..., 0, 0] = e + 0.5 * (e * e + s2 * s2 + s3 * s3)
        E[..., 0, 1] = E[..., 1, 0] = 0.5 * s2
        E[..., 0, 2] = E[..., 2, 0] = 0.5 * s3
        return E.reshape(-1, 3, 3)

    def initial_stress_energy_density(self, linear, strain):
        """Π_σ per unit length: the work of the frozen stresses of the linear state (sectional strains
        `linear`, arrays) on the strains of q (`strain`, jets), the rigid section's ∫ S_L : E dA.

        The sectional forces F_L = C*·[Γ; κ]_L act on the sectional strains — all of ∫ S_L : E dA
        the linear law has.  The St Venant–Kirchhoff fibre law (sectional_law = "svk") has the fibre
        stress S₁₁ = E e_L, e_L = Γ₁ + κ₂z − κ₃y of the linear state, on the fibre's quadratic
        strain ½(e² + s²) too (svk_fibre_excess's E₁₁ = e + ½e² + ½s²), over the centred rectangle
        (in its principal axes, a twisted section's strains turned by −θ):
            ½E [Γ₁L (A(Γ₁² + Γ₂² + Γ₃²) + I_flap κ₂² + I_lag κ₃² + I_p κ₁²)
                + 2κ₂L I_flap (Γ₁κ₂ − Γ₂κ₁) + 2κ₃L I_lag (Γ₁κ₃ − Γ₃κ₁)]
        (the axial force on the shear strains, the trapeze term N I_p/A κ₁², and the fibre tension of
        the bending stresses).  Its Hessian at q = 0 is K_σ (docs/effects.md)."""
        C = self.C_s
        forces = [sum(C[..., i, j] * linear[j] for j in range(6) if np.any(C[..., i, j] != 0.0))
                  for i in range(6)]
        W = sum(strain[i] * forces[i] for i in range(6))
        if self.sectional_law == "svk":
            g1, g2, g3, k1, k2, k3 = strain
            a, b, c = linear[0], linear[4], linear[5]
            w, h, theta = self.rect_s
            if np.any(theta != 0.0):
                co, si = np.cos(theta), np.sin(theta)
                g2, g3 = co * g2 + si * g3, co * g3 - si * g2
                k2, k3 = co * k2 + si * k3, co * k3 - si * k2
                b, c = co * b + si * c, co * c - si * b
            A, Y2, Z2 = w * h, h * w ** 3 / 12.0, w * h ** 3 / 12.0
            W = W + 0.5 * self.youngs_modulus * (
                (g1 * g1 + g2 * g2 + g3 * g3) * (A * a) + (k2 * k2) * (Z2 * a) + (k3 * k3) * (Y2 * a)
                + (k1 * k1) * ((Y2 + Z2) * a)
                + (g1 * k2 - g2 * k1) * (2.0 * Z2 * b) + (g1 * k3 - g3 * k1) * (2.0 * Y2 * c))
        return W

    def initial_stress_stiffness(self, dq):
        """K_σ of the linear prestress: the Hessian at q = 0 (the reference) of ∫ Π_σ dα₁
        (initial_stress_energy_density) with the linear sectional strains ε_L = J(0) z_L of dq.  By the
        chain rule at z = 0: ∇²Π_σ = Jᵀ Π_σ,εε J + Σ_i F_i ∇²ε_i, F = Π_σ,ε(0) the sectional forces; Π_σ's
        derivatives in the 6 strains by jets (its quadratic part is constant), `differentiation` = "jets":
        all by jets in the 9 point variables."""
        if self.differentiation == "jets":
            return self._initial_stress_jets(dq)
        zL = np.einsum("qvn,en->eqv", self.Bs, self._element_dofs(np.asarray(dq, dtype=float)))
        J, curvature, G, H = self._initial_stress_basis(zL.shape[:-1])
        linear = np.einsum("...ia,...a->...i", J, zL)
        g, hw = np.einsum("...ij,...j->...i", G, linear), np.einsum("...abj,...j->...ab", H, linear)
        h = np.swapaxes(J, -1, -2) @ (hw @ J) + curvature(g)
        _, ke = self._pull_back(self.Bs, self.ws, np.zeros(h.shape[:-1]), h)
        return self._assemble_matrix(0.5 * (ke + np.swapaxes(ke, 1, 2)))

    def _initial_stress_basis(self, shape):
        """What K_σ needs that does not depend on the linear state, kept: J and the curvature term of the
        strains at z = 0, and Π_σ's gradient G (..., 6, 6) and Hessian H (..., 6, 6, 6) in the 6 strains per
        unit linear strain (Π_σ is linear in ε_L: F_L = C*ε_L, and the svk term's a, b, c are ε_L's), so that
        Π_σ,ε = G ε_L and Π_σ,εε = H ε_L; by jets once, at the first linear prestress."""
        key = (self.sectional_law, self.C_s, self.rect_s)     # the points' shape is the model's own
        kept = getattr(self, "_sigma_basis", None)
        if kept is None or not self._same_key(kept[0], key):
            _, J, curvature = self.strain_derivatives(np.zeros(shape + (9,)))
            v = jet.variables(np.zeros(shape + (6,)))
            grads, hessians = [], []
            for j in range(6):
                W = self.initial_stress_energy_density([np.full(shape, float(i == j)) for i in range(6)], v)
                grads.append(np.broadcast_to(W.g, shape + (6,)))
                hessians.append(np.broadcast_to(W.h, shape + (6, 6)))
            kept = self._sigma_basis = (key, J, curvature, np.stack(grads, axis=-1), np.stack(hessians, axis=-1))
        return kept[1:]

    def _initial_stress_jets(self, dq):
        """initial_stress_stiffness by jets in the 9 point variables (its oracle): the Hessian at q = 0 of
        ∫ Π_σ dα₁ with the linear sectional strains of dq."""
        zL = np.einsum("qvn,en->eqv", self.Bs, self._element_dofs(np.asarray(dq, dtype=float)))
        v = jet.variables(np.zeros_like(zL))
        strain = self.sectional_strains(v[0:3], v[3:6], v[6:9])
        linear = [np.einsum("eqv,eqv->eq", jet.gradient(e, 9, zL.shape[:2]), zL) for e in strain]
        W = self.initial_stress_energy_density(linear, strain)
        _, ke = self._pull_back(self.Bs, self.ws, W.g, W.h)
        return self._assemble_matrix(0.5 * (ke + np.swapaxes(ke, 1, 2)))

    def svk_fibre_excess(self, strain, rect=None):
        """∫ ½E (E₁₁² − e²) dA: what the St Venant–Kirchhoff fibre law adds to the quadratic energy.

        A rigid section (r = x₀ + u + RΔX, ΔX = (0, y, z)) has the fibre Green strain
            E₁₁ = e + ½e² + ½s²,   e = Γ₁ + κ₂z − κ₃y,   s² = (Γ₂ − κ₁z)² + (Γ₃ + κ₁y)²
        (docs/physics.md, "GEBT and the solid under prestress"), and ½E e² integrated is the
        quadratic energy's axial and bending part.  The excess, E∫(e d + ½d²), d = ½(e² + s²), is
        integrated here in closed form over the centred rectangle w × h (`rect` = (w, h, θ) per point,
        default `rect_s`, the strain points'), in its principal axes: a section turned by θ about the
        span takes (Γ₂, Γ₃) and (κ₂, κ₃) turned by −θ.  Its leading term,
        (3/2) E Γ₁ (I_flap κ₂² + I_lag κ₃²), is the bending stiffness of a fibre law that stiffens
        under the prestrain Γ₁ — what the 3D solid's centrifugal stiffening has beyond Bauchau's
        linear law, ≈ −15 (r/L)² in the Southwell coefficient."""
        g1, g2, g3, k1, k2, k3 = strain
        w, h, theta = self.rect_s if rect is None else rect
        if np.any(theta != 0.0):
            co, si = np.cos(theta), np.sin(theta)
            g2, g3 = co * g2 + si * g3, co * g3 - si * g2
            k2, k3 = co * k2 + si * k3, co * k3 - si * k2
        A = w * h
        Y2, Z2 = h * w ** 3 / 12.0, w * h ** 3 / 12.0                   # ∫y², ∫z²
        Y4, Z4, YZ = h * w ** 5 / 80.0, w * h ** 5 / 80.0, w ** 3 * h ** 3 / 144.0   # ∫y⁴, ∫z⁴, ∫y²z²
        b2 = k2 * k2 * Z2 + k3 * k3 * Y2                                   # ∫b², b = κ₂z − κ₃y
        b4 = (k2 * k2) * (k2 * k2) * Z4 + 6.0 * (k2 * k2) * (k3 * k3) * YZ + (k3 * k3) * (k3 * k3) * Y4
        bt = -2.0 * k1 * (g2 * k2 * Z2 + g3 * k3 * Y2)                      # ∫b t, t = 2κ₁(Γ₃y − Γ₂z)
        c0 = g2 * g2 + g3 * g3
        r1 = k1 * k1 * (Y2 + Z2)                                           # ∫r, r = κ₁²(y² + z²)
        g1s = g1 * g1
        e3 = A * g1s * g1 + 3.0 * g1 * b2
        es2 = g1 * (A * c0 + r1) + bt
        e4 = A * g1s * g1s + 6.0 * g1s * b2 + b4
        e2s2 = (g1s * (A * c0 + r1) + 2.0 * g1 * bt + c0 * b2
                + k1 * k1 * (k2 * k2 * (YZ + Z4) + k3 * k3 * (Y4 + YZ)))
        s4 = (A * c0 * c0 + 2.0 * c0 * r1 + (k1 * k1) * (k1 * k1) * (Y4 + 2.0 * YZ + Z4)
              + 4.0 * k1 * k1 * (g2 * g2 * Z2 + g3 * g3 * Y2))
        return self.youngs_modulus * (0.5 * e3 + 0.5 * es2 + 0.125 * (e4 + 2.0 * e2s2 + s4))

    def centrifugal_energy_density(self, u, c, s, omega, points=None):
        """T₀ of the points (default: the sections, per unit length): the velocity-free part of

            T = ½∫ρ|u̇ + Ṙ ΔX + Ω×(x₀ − p + u + RΔX)|²,

        relative to the reference, i.e. with D = R − 1 and X = x₀ − p,
            load:          m(Ω×X)·(Ω×u) + tr(P D J_A) + m[(Ω×X)·(Ω×Dη) + (Ω×η)·(Ω×u)]
            spin softening: ½m|Ω×u|² + ½tr(P D J_A Dᵀ) + m(Ω×u)·(Ω×Dη)      (if on)
        P = Ω̃ᵀΩ̃; the η terms (centre of mass off the reference line) only where η ≠ 0."""
        pts = self.inertia if points is None else points
        m, JA = pts.m, pts.JA
        Om = omega * self.omega_axis
        P = np.dot(Om, Om) * np.eye(3) - np.outer(Om, Om)     # Ω̃ᵀΩ̃
        X = [s - self.axis_point[0], -self.axis_point[1] + 0.0 * s, -self.axis_point[2] + 0.0 * s]
        Rm1 = wm_rotation_minus_identity(c)
        OxX = jet.cross(list(Om), X)
        Oxu = jet.cross(list(Om), u)
        T = m * jet.dot(OxX, Oxu)                                       # load, translation
        T = T + sum(P[i, j] * Rm1[j][k] * JA[..., k, i]
                    for i in range(3) for j in range(3) for k in range(3)
                    if P[i, j] != 0.0 and np.any(JA[..., k, i] != 0.0))  # load, section rotation
        if pts.offset:
            eta = [pts.eta[..., i] for i in range(3)]
            OxDe = jet.cross(list(Om), jet.matvec(Rm1, eta))
            T = T + m * (jet.dot(OxX, OxDe) + jet.dot(jet.cross(list(Om), eta), Oxu))   # load, offset
        if self.effects.spin_softening:
            T = T + 0.5 * m * jet.dot(Oxu, Oxu)
            T = T + 0.5 * sum(P[i, j] * Rm1[j][k] * JA[..., k, l] * Rm1[i][l]
                              for i in range(3) for j in range(3) for k in range(3) for l in range(3)
                              if P[i, j] != 0.0 and np.any(JA[..., k, l] != 0.0))
            if pts.offset:
                T = T + m * jet.dot(Oxu, OxDe)
        return T

    @staticmethod
    def _pull_back(B, w, g, h):
        """Element gradient Σ_q w Bᵀg and Hessian Σ_q w BᵀhB from quadrature-point jets."""
        E, Q, nv = g.shape
        Bw = (B * w[:, None, None]).reshape(Q * nv, -1)                 # (Q·nv, nloc)
        re = g.reshape(E, Q * nv) @ Bw
        if h is None:
            return re, None
        hB = np.matmul(h, B[None])                                     # (E, Q, nv, nloc)
        ke = np.swapaxes(Bw, 0, 1)[None] @ hB.reshape(E, Q * nv, -1)
        return re, ke

    def _potential_jets(self, q, omega, hessian=True):
        """Element gradient and Hessian of Π − T₀ (E, nloc), (E, nloc, nloc)."""
        xe = self._element_dofs(q)
        zs = np.einsum("qvn,en->eqv", self.Bs, xe)
        v = jet.variables(zs, hessian)
        W = self.strain_energy_density(v[0:3], v[3:6], v[6:9])
        re, ke = self._pull_back(self.Bs, self.ws, W.g, W.h)
        if omega != 0.0:
            for pts in self.inertia_sets:
                zm = np.einsum("qvn,en->eqv", pts.B, xe[pts.elements])
                v = jet.variables(zm, hessian)
                T0 = self.centrifugal_energy_density(v[0:3], v[3:6], pts.s, omega, pts)
                rc, kc = self._pull_back(pts.B, pts.w, T0.g, T0.h)
                re[pts.elements] = re[pts.elements] - rc
                if ke is not None:
                    ke[pts.elements] = ke[pts.elements] - kc
        return re, ke

    # -- the closed-form path (default): the same energies, differentiated by hand, checked by the jets --
    def _sectional_energy_derivatives(self, eps, hessian=True):
        """W_ε (..., 6) and W_εε (..., 6, 6) of strain_energy_density's W(ε) = ½εᵀC*ε (+ svk_fibre_excess):
        the quadratic part in closed form, the fibre excess by jets in the 6 strains (a few dozen
        products on arrays of the points, not of the 9 point variables)."""
        C = 0.5 * (self.C_s + np.swapaxes(self.C_s, -1, -2))
        g = (C @ eps[..., :, None])[..., 0]
        h = np.array(np.broadcast_to(C, eps.shape + (6,))) if hessian else None
        if self.sectional_law == "svk":
            gx, hx = self._svk_fibre_excess_derivatives(eps, hessian)
            g = g + gx
            if hessian:
                h = h + hx
        return g, h

    def _svk_fibre_excess_derivatives(self, eps, hessian=True, rect=None):
        """Gradient (..., 6) and Hessian (..., 6, 6) of svk_fibre_excess in the 6 strains, in closed form
        from its monomials (_SVK_MONOMIALS): turned into the principal axes, x = T ε, then Tᵀ ∇f, Tᵀ ∇²f T."""
        w, h, theta = self.rect_s if rect is None else rect
        integrals = np.stack(np.broadcast_arrays(w * h, h * w ** 3 / 12.0, w * h ** 3 / 12.0, h * w ** 5 / 80.0,
                                                 w * h ** 5 / 80.0, w ** 3 * h ** 3 / 144.0), axis=-1)
        integrals = self.youngs_modulus * integrals
        T = None
        if np.any(theta != 0.0):
            co, si = np.cos(theta), np.sin(theta)
            T = np.array(np.broadcast_to(np.eye(6), np.shape(theta) + (6, 6)))
            for a in (1, 4):
                T[..., a, a], T[..., a, a + 1], T[..., a + 1, a], T[..., a + 1, a + 1] = co, si, -si, co
            x = np.einsum("...ij,...j->...i", T, eps)
        else:
            x = eps
        powers = (x[..., :, None] ** np.arange(5)).reshape(x.shape[:-1] + (30,))   # x_i^e at 5i + e
        flat, coef, scatter = _SVK_FIRST
        g = (np.take(powers, flat, axis=-1).prod(axis=-1) * (integrals @ coef)) @ scatter
        hx = None
        if hessian:
            flat, coef, scatter = _SVK_SECOND
            hx = ((np.take(powers, flat, axis=-1).prod(axis=-1) * (integrals @ coef)) @ scatter
                  ).reshape(x.shape + (6,))
        if T is not None:
            g = np.einsum("...ia,...i->...a", T, g)
            if hessian:
                hx = np.einsum("...ia,...ij,...jb->...ab", T, hx, T)
        return g, hx

    def _strain_energy_closed(self, z, hessian=True, rotation=None):
        """Gradient (E, Q, 9) and Hessian (E, Q, 9, 9) of strain_energy_density in the point variables
        z = [u′, c, c′], by the chain rule: ∇W = Jᵀ W_ε, ∇²W = Jᵀ W_εε J + Σ_i (W_ε)_i ∇²ε_i."""
        eps, J, curvature = self.strain_derivatives(z, 2 if hessian else 1, rotation)
        g, h = self._sectional_energy_derivatives(eps, hessian)
        grad = (g[..., None, :] @ J)[..., 0, :]
        if not hessian:
            return grad, None
        return grad, np.swapaxes(J, -1, -2) @ (h @ J) + curvature(g)

    strain_derivatives = staticmethod(strain_derivatives)

    def _centrifugal_closed(self, z, pts, omega, hessian=True, rotation=None):
        """Gradient (E', Q, 6) and Hessian (E', Q, 6, 6) of centrifugal_energy_density in [u, c]: with
        D = R − 1, P = Ω̃ᵀΩ̃, X = x₀ − p,
            T₀ = m XᵀPu + tr(PDJ_A) + m(XᵀPDη + ηᵀPu) + [½m uᵀPu + ½tr(PDJ_ADᵀ) + m uᵀPDη]  (spin softening)
        (the η terms where a centre of mass is off the line); D's derivatives from wm_derivatives."""
        u, c = z[..., 0:3], z[..., 3:6]
        m, JA = pts.m, pts.JA
        Om = omega * self.omega_axis
        P = np.dot(Om, Om) * np.eye(3) - np.outer(Om, Om)
        X = np.stack(np.broadcast_arrays(pts.s - self.axis_point[0], -self.axis_point[1] + 0.0 * pts.s,
                                         -self.axis_point[2] + 0.0 * pts.s), axis=-1)
        k = wm_derivatives(c, 2 if hessian else 1) if rotation is None else rotation
        dR = k["dR"]
        PdR = P @ dR                                                     # P ∂_kD
        JAt = np.swapaxes(JA, -1, -2)[..., None, :, :]
        gu = m[..., None] * (X @ P)
        gc = (PdR * JAt).sum(axis=(-2, -1))                              # tr(P ∂_kD J_A)
        H = np.zeros(z.shape[:-1] + (6, 6)) if hessian else None
        if hessian:
            PdR2 = P @ k["d2R"]
            H[..., 3:, 3:] = (PdR2 * JAt[..., None, :, :]).sum(axis=(-2, -1))
        spin = self.effects.spin_softening
        if pts.offset:
            eta = pts.eta
            mX = m[..., None] * X
            gu = gu + m[..., None] * (eta @ P)
            gc = gc + np.einsum("...i,...kil,...l->...k", mX, PdR, eta)
            if hessian:
                H[..., 3:, 3:] += np.einsum("...i,...klim,...m->...kl", mX, PdR2, eta)
            if spin:
                PDe = np.einsum("ij,...jl,...l->...i", P, k["D"], eta)
                gu = gu + m[..., None] * PDe
                gc = gc + m[..., None] * np.einsum("...i,...kil,...l->...k", u, PdR, eta)
                if hessian:
                    uc = m[..., None, None] * np.einsum("...kil,...l->...ik", PdR, eta)
                    H[..., :3, 3:] += uc
                    H[..., 3:, :3] += np.swapaxes(uc, -1, -2)
                    H[..., 3:, 3:] += m[..., None, None] * np.einsum("...i,...klim,...m->...kl", u, PdR2, eta)
        if spin:
            gu = gu + m[..., None] * (u @ P)
            DJ = k["D"] @ JA                                             # D J_A
            gc = gc + (PdR * DJ[..., None, :, :]).sum(axis=(-2, -1))     # tr(P∂_kD J_A Dᵀ)
            if hessian:
                H[..., :3, :3] += m[..., None, None] * P
                flat = z.shape[:-1] + (3, 9)
                H[..., 3:, 3:] += ((PdR2 * DJ[..., None, None, :, :]).sum(axis=(-2, -1))
                                   + (PdR @ JA[..., None, :, :]).reshape(flat)
                                   @ np.swapaxes(dR.reshape(flat), -1, -2))
        return np.concatenate([gu, gc], axis=-1), H

    def _potential_closed(self, q, omega, hessian=True, elastic=True):
        """Element gradient and Hessian of Π − T₀ (E, nloc), (E, nloc, nloc): _potential_jets' result
        from the closed-form point derivatives (the default path); of −T₀ alone without `elastic`."""
        xe = self._element_dofs(q)
        lib = self._kernels()
        if lib is not None:
            return self._potential_compiled(lib, xe, omega, hessian, elastic)
        zs = np.einsum("qvn,en->eqv", self.Bs, xe)
        order, Qs = 2 if hessian else 1, zs.shape[1]
        zm = np.einsum("qvn,en->eqv", self.inertia.B, xe) if omega != 0.0 else None
        # R, H and derivatives at the strain and the section inertia points in one call (split on axis 1)
        k = wm_derivatives(zs[..., 3:6] if zm is None else np.concatenate([zs[..., 3:6], zm[..., 3:6]], axis=1),
                           order)
        if elastic:
            g, h = self._strain_energy_closed(zs, hessian, {n: a[:, :Qs] for n, a in k.items()})
            re, ke = self._pull_back(self.Bs, self.ws, g, h)
        else:
            re, ke = np.zeros(xe.shape), np.zeros(xe.shape + xe.shape[-1:]) if hessian else None
        if omega != 0.0:
            for pts in self.inertia_sets:
                own = pts is self.inertia and np.array_equal(pts.elements, np.arange(self.resolution))
                z = zm if own else np.einsum("qvn,en->eqv", pts.B, xe[pts.elements])
                gc, hc = self._centrifugal_closed(z, pts, omega, hessian,
                                                  {n: a[:, Qs:] for n, a in k.items()} if own else None)
                rc, kc = self._pull_back(pts.B, pts.w, gc, hc)
                re[pts.elements] = re[pts.elements] - rc
                if ke is not None:
                    ke[pts.elements] = ke[pts.elements] - kc
        return re, ke

    def _kernels(self):
        """The compiled point derivatives (models/beams/compiled.py) where this model uses them: on the
        closed path with `compiled` set and a library built; else None (the numpy or jets forms)."""
        return _compiled.library() if self.compiled and self.differentiation != "jets" else None

    def _potential_compiled(self, lib, xe, omega, hessian=True, elastic=True):
        """_potential_closed's element gradient and Hessian from gebt_points.c: the same point derivatives
        and pull-back, one call for the strain energy and one per inertia set."""
        xe = np.ascontiguousarray(xe, dtype=float)
        E, nl = xe.shape
        re = np.zeros((E, nl))
        ke = np.zeros((E, nl, nl)) if hessian else None
        x, r, k = xe.ctypes.data, re.ctypes.data, None if ke is None else ke.ctypes.data
        if elastic:
            lib.gebt_strain_elements(E, nl // 6, *self._strain_arguments(), x, int(hessian), r, k)
        if omega != 0.0:
            Om = omega * self.omega_axis
            spin = int(self.effects.spin_softening)
            for pts in self.inertia_sets:
                lib.gebt_centrifugal_elements(*self._inertia_arguments(pts)["centrifugal"], nl // 6, x,
                                              Om.ctypes.data, spin, int(hessian), -1.0, r, k)
        return re, ke

    def _strain_arguments(self):
        """gebt_strain_elements' arguments of the model (points, shape tables, C*, the fibre excess's
        coefficients): its data per strain point, contiguous, kept while C_s and rect_s are the same."""
        key = (self.C_s, self.rect_s, self.sectional_law, self.youngs_modulus)
        kept = getattr(self, "_strain_kept", None)
        if kept is not None and self._same_key(kept[0], key):
            return kept[2]
        shape = self.ss.shape
        C = 0.5 * (self.C_s + np.swapaxes(self.C_s, -1, -2))
        arrays = [np.ascontiguousarray(a, dtype=float) for a in (self.Ns, self.dNs, self.ws,
                                                                 np.broadcast_to(C, shape + (6, 6)))]
        K = cs = None
        if self.sectional_law == "svk":
            w, h, theta = (np.broadcast_to(a, shape) for a in self.rect_s)
            integrals = self.youngs_modulus * np.stack(
                [w * h, h * w ** 3 / 12.0, w * h ** 3 / 12.0, h * w ** 5 / 80.0, w * h ** 5 / 80.0,
                 w ** 3 * h ** 3 / 144.0], axis=-1)
            K = np.ascontiguousarray(integrals @ _SVK_COEFFICIENTS.T)
            cs = np.ascontiguousarray(np.stack([np.cos(theta), np.sin(theta)], axis=-1), dtype=float)
        arrays += [_SVK_EXPONENTS_C, K, cs]
        ptr = _compiled.pointer
        args = (self.ws.size,) + tuple(ptr(a) for a in arrays[:4]) + (_SVK_EXPONENTS_C.shape[0],) + tuple(
            ptr(a) for a in arrays[4:])
        self._strain_kept = (key, arrays, args)
        return args

    def _inertia_arguments(self, pts):
        """gebt_points.c's arguments for inertia set `pts`: its elements, points, shape values N (its B maps
        each node's [u, c] by N alone), weights, and per point m, J_A, I₀, η (NULL where all on the line) and
        X = x₀ − p, contiguous, kept: {"centrifugal": the leading arguments of gebt_centrifugal_elements,
        "inertia": those of gebt_inertia_elements}."""
        kept = getattr(self, "_inertia_kept", {})
        key = (id(pts), self.axis_point.tobytes())
        if key in kept and kept[key][0] is pts:
            return kept[key][2]
        N = pts.B[:, 0, 0::6]
        B = np.zeros_like(pts.B)
        for a in range(N.shape[1]):
            B[:, :, 6 * a:6 * a + 6] = N[:, a, None, None] * np.eye(6)
        if not np.array_equal(B, pts.B):
            raise ValueError("an inertia set whose B is not N_a times the identity per node")
        X = np.stack(np.broadcast_arrays(pts.s - self.axis_point[0], -self.axis_point[1] + 0.0 * pts.s,
                                         -self.axis_point[2] + 0.0 * pts.s), axis=-1)
        arrays = {"elements": np.ascontiguousarray(pts.elements, dtype=np.intc), **{
            k: None if a is None else np.ascontiguousarray(a, dtype=float)
            for k, a in (("N", N), ("w", pts.w), ("m", pts.m), ("JA", pts.JA), ("I0", pts.I0),
                         ("eta", pts.eta if pts.offset else None), ("X", X))}}
        ptr = {k: _compiled.pointer(a) for k, a in arrays.items()}
        head = (pts.elements.size, ptr["elements"], pts.w.size, ptr["N"], ptr["w"], ptr["m"])
        args = {"centrifugal": head + (ptr["JA"], ptr["eta"], ptr["X"]),
                "inertia": head + (ptr["I0"], ptr["eta"], ptr["X"])}
        kept[key] = (pts, arrays, args)
        self._inertia_kept = kept
        return args

    def _inertia_compiled(self, lib, q, omega=None):
        """Σ over the inertia sets of the element mass matrices (omega None) or gyroscopic B blocks (the
        angular velocity omega × axis), assembled: mass_matrix's and gyroscopic_matrix's closed forms by
        gebt_inertia_elements (gebt_points.c)."""
        xe = np.ascontiguousarray(self._element_dofs(q), dtype=float)
        me = np.zeros((self.resolution, self.nloc, self.nloc))
        Om = np.zeros(3) if omega is None else float(omega) * self.omega_axis
        for pts in self.inertia_sets:
            lib.gebt_inertia_elements(*self._inertia_arguments(pts)["inertia"], self.nloc // 6, xe.ctypes.data,
                                      Om.ctypes.data, int(omega is not None), me.ctypes.data)
        return self._assemble_matrix(me)

    def _potential(self, q, omega, hessian=True):
        q, omega = np.asarray(q, dtype=float), float(omega)
        if self.differentiation == "jets":
            return self._potential_jets(q, omega, hessian)
        if omega != 0.0 and np.array_equal(q, self.q_ref):
            return self._potential_at_rest(omega, hessian)
        return self._potential_closed(q, omega, hessian)

    def _potential_at_rest(self, omega, hessian=True):
        """_potential_closed at the reference: Π's derivatives there and T₀'s at Ω = 1, kept, combined as
        Π − Ω²T₀(·; 1) (T₀ is Ω² times a function of the state: every term carries P = Ω̃ᵀΩ̃).  The first
        Newton step from rest, and the load norm, then cost no evaluation of the energies."""
        key = self._potential_key(self.q_ref, 1.0)
        kept = getattr(self, "_rest_parts", None)
        if kept is None or not self._same_key(kept[0], key):
            kept = self._rest_parts = (key, self._potential_closed(self.q_ref, 0.0),
                                       self._potential_closed(self.q_ref, 1.0, elastic=False))
        (re, ke), (rc, kc) = kept[1], kept[2]
        w2 = omega * omega
        return re + w2 * rc, (ke + w2 * kc) if hessian else None

    def _potential_key(self, q, omega):
        """What the element potential depends on: the state and speed by value, the model's data by identity."""
        return (np.asarray(q, dtype=float).tobytes(), float(omega), self.differentiation, self.sectional_law,
                self.effects, self.C_s, self.rect_s, self.inertia, self.tip)

    def _same_key(self, a, b):
        return a is not None and len(a) == len(b) and all(x is y or (type(x) in (bytes, float, str) and x == y)
                                                          for x, y in zip(a, b))

    def residual(self, q, omega):
        """R(q) = ∂(Π − T₀)/∂q.  On the closed-form path the element Hessians are computed with it and kept
        for the next `tangent` at the same state and speed (Newton asks J where it has just asked F; the
        converged state's K follows its last F): about 1.5 × a residual alone, instead of 2.5 × for the pair."""
        if self.differentiation == "jets":
            re, _ = self._potential(q, omega, hessian=False)
        else:
            re, ke = self._potential(q, omega)
            self._kept_tangent = (self._potential_key(q, omega), ke)
        return self._assemble_vector(re)

    def tangent(self, q, omega):
        kept = getattr(self, "_kept_tangent", None)
        if (kept is not None and self.differentiation != "jets"
                and self._same_key(kept[0], self._potential_key(q, omega))):
            ke = kept[1]
        else:
            _, ke = self._potential(q, omega)
        return self._assemble_matrix(0.5 * (ke + np.swapaxes(ke, 1, 2)))

    def mass_matrix(self, q=None):
        """M = ∂²T/∂q̇²: m NᵀN for u, Nᵀ Hᵀ I₀* H N for c (rotary inertia, (29)), and with the centre of
        mass at η the coupling −m R η̃ H between u̇ and ċ (T ∋ m u̇·(ω × Rη), ω = R H ċ)."""
        q = self.reference_state() if q is None else np.asarray(q, dtype=float)

        closed = self.differentiation != "jets"
        lib = self._kernels()
        if lib is not None:
            return self._inertia_compiled(lib, q)

        def blocks(pts, z):
            k = wm_derivatives(z[..., 3:6], 0) if closed else None
            H = k["H"] if closed else _tangent_array(z[..., 3:6])      # (E', Q, 3, 3)
            Mq = np.zeros(z.shape[:2] + (6, 6))
            Mq[..., :3, :3] = pts.m[..., None, None] * np.eye(3)
            Mq[..., 3:, 3:] = np.einsum("eqki,eqkl,eqlj->eqij", H, pts.I0, H)
            if pts.offset:
                R = k["R"] if closed else _rotation_array(z[..., 3:6])
                et = np.zeros(z.shape[:2] + (3, 3))
                e = pts.eta
                et[..., 0, 1], et[..., 0, 2], et[..., 1, 2] = -e[..., 2], e[..., 1], -e[..., 0]
                et = et - np.swapaxes(et, -1, -2)                         # η̃
                Muc = -pts.m[..., None, None] * (R @ et @ H)
                Mq[..., :3, 3:] = Muc
                Mq[..., 3:, :3] = np.swapaxes(Muc, -1, -2)
            return Mq
        return self._assemble_sets(q, blocks)

    def gyroscopic_matrix(self, omega, q=None):
        """G = B − Bᵀ with B = ∂g/∂q, g = ∂T/∂q̇ at q̇ = 0:
            g_u = mΩ̃(x₀ − p + u + Rη),   g_c = Hᵀ[I₀* RᵀΩ + m η × Rᵀ(Ω × (x₀ − p + u))]."""
        q = self.reference_state() if q is None else np.asarray(q, dtype=float)
        lib = self._kernels()
        if lib is not None:
            B = self._inertia_compiled(lib, q, omega)
            return B - B.T
        Om = float(omega) * self.omega_axis
        Ot = np.array([[0, -Om[2], Om[1]], [Om[2], 0, -Om[0]], [-Om[1], Om[0], 0]])

        def blocks(pts, z):
            c = jet.variables(z[..., 3:6])
            R, H = wm_rotation(c), material_tangent(c)
            RtO = jet.matvec(jet.transpose(R), list(Om))
            IRtO = [sum(pts.I0[..., i, j] * RtO[j] for j in range(3)) for i in range(3)]
            g = jet.matvec(jet.transpose(H), IRtO)                      # (E', Q) jets in c
            dg = np.stack([jet.gradient(gi, 3, z.shape[:2]) for gi in g], axis=-2)  # (E',Q,3,3)
            Bq = np.zeros(z.shape[:2] + (6, 6))
            Bq[..., :3, :3] = pts.m[..., None, None] * Ot
            Bq[..., 3:, 3:] = dg
            if pts.offset:                                              # the η terms, jets in (u, c)
                v = jet.variables(z, hessian=False)
                u, c = v[0:3], v[3:6]
                R, H = wm_rotation(c), material_tangent(c)
                eta = [pts.eta[..., i] for i in range(3)]
                gu = [pts.m * a for a in jet.cross(list(Om), jet.matvec(R, eta))]
                X = [pts.s - self.axis_point[0] + u[0], u[1] - self.axis_point[1], u[2] - self.axis_point[2]]
                Rw = jet.matvec(jet.transpose(R), jet.cross(list(Om), X))
                gc = jet.matvec(jet.transpose(H), [pts.m * a for a in jet.cross(eta, Rw)])
                Bq += np.stack([jet.gradient(gi, 6, z.shape[:2]) for gi in gu + gc], axis=-2)
            return Bq
        B = self._assemble_sets(q, blocks if self.differentiation == "jets" else self._gyroscopic_blocks(Om, Ot))
        return B - B.T

    def _gyroscopic_blocks(self, Om, Ot):
        """gyroscopic_matrix's B = ∂g/∂q per point in closed form (wm_derivatives):
            ∂g_c/∂c_k = ∂_kHᵀ I₀*RᵀΩ + HᵀI₀* ∂_kRᵀΩ;  η terms: ∂g_u/∂c_k = mΩ̃ ∂_kR η,
            ∂g_c/∂u = m Hᵀη̃RᵀΩ̃,  ∂g_c/∂c_k = ∂_kHᵀ v + m Hᵀ η̃ ∂_kRᵀ Ω̃X,  v = m η × RᵀΩ̃X."""
        def blocks(pts, z):
            k = wm_derivatives(z[..., 3:6], 1)
            R, H, dR, dH = k["R"], k["H"], k["dR"], k["dH"]
            I0 = pts.I0
            w = (I0 @ (Om @ R)[..., :, None])[..., 0]                      # I₀* RᵀΩ
            Bq = np.zeros(z.shape[:2] + (6, 6))
            Bq[..., :3, :3] = pts.m[..., None, None] * Ot
            Bq[..., 3:, 3:] = np.swapaxes((w[..., None, None, :] @ dH)[..., 0, :], -1, -2) + (
                np.swapaxes(H, -1, -2) @ I0 @ np.swapaxes(Om @ dR, -1, -2))       # ∂_kHᵀ w + HᵀI₀*∂_kRᵀΩ
            if pts.offset:
                m, eta = pts.m[..., None, None], pts.eta
                et = np.einsum("aij,...a->...ij", _SKEW_BASIS, eta)      # η̃
                X = np.stack([pts.s - self.axis_point[0] + z[..., 0], z[..., 1] - self.axis_point[1],
                              z[..., 2] - self.axis_point[2]], axis=-1)
                OX = X @ Ot.T                                            # Ω × X
                y = np.einsum("...ja,...j->...a", R, OX)                 # Rᵀ(Ω × X)
                v = pts.m[..., None] * np.einsum("...ab,...b->...a", et, y)
                Bq[..., :3, 3:] += m * np.einsum("ij,...kjl,...l->...ik", Ot, dR, eta)
                Bq[..., 3:, :3] += m * np.einsum("...ai,...ab,...jb,jl->...il", H, et, R, Ot)
                Bq[..., 3:, 3:] += (np.einsum("...kai,...a->...ik", dH, v)
                                    + m * np.einsum("...ai,...ab,...kjb,...j->...ik", H, et, dR, OX))
            return Bq
        return blocks

    def nodal_motion(self, phi):
        full = self._expand(phi, complex)
        nodes = np.zeros((self.nnode, 3))
        nodes[:, 0] = self.s_nodes
        return nodes, full.reshape(-1, 6)[:, :3].copy()

    def _section_fit(self, phi):
        """The sections' rigid motion at the inertia points (and the tip body's at the tip node):
        translation u and material rotation increment ψ = H(c) δc (a section point ΔX = (0, y, z)
        moves by ψ × ΔX), in the labelling frame — one column of _motion_map's product."""
        if self.differentiation == "jets":
            return self._section_fit_jets(phi)
        A, fixed, _, _ = self._motion_map()
        X = A @ phi                                                          # (6, P): a, v, w, b, c, θ
        return float(np.real(np.vdot(phi, self.state_mass() @ phi))), dict(fixed, **dict(zip(MOTIONS, X)))

    def modes_data(self, vectors):
        """The labels' data of the modes (columns of `vectors`): on the closed path one product maps them to
        every inertia point's section motion (_motion_map), which models/labels.describe_motions turns into
        energy shares and signatures; on the jets' path per mode through _section_fit."""
        if self.differentiation == "jets":
            return super().modes_data(vectors)
        V = np.asarray(vectors)
        A, _, W, root_W = self._motion_map()
        X = (A.reshape(-1, A.shape[-1]) @ V).reshape(6, -1, V.shape[1])
        totals = np.real(np.sum(V.conj() * (self.state_mass() @ V), axis=0))
        return describe_motions(totals, X, W, root_W)

    def _motion_map(self):
        """(A, the points' data, W, √W) at the current state, kept while it does not change (the modes of one
        speed share it): A (6, P, ndofs) maps the independent coordinates to the motions a, v, w, b, c, θ
        (models/labels.MOTIONS) at the P inertia points, (a, v, w) = Fᵀu and (θ, c, −b) = Fᵀ H(c) δc, F the
        labelling frame; the points' s, m w, J_yy w, J_zz w; W (6, P) their weights (labels.motion_weights)."""
        q = self.q
        kept = getattr(self, "_motion_kept", None)
        if kept is not None and np.array_equal(kept[0], q):
            return kept[1]
        Au, Zc, F, fixed, W, root_W = self._motion_static()
        c = (Zc.reshape(-1, Zc.shape[-1]) @ q).reshape(-1, 3)                # c at every inertia point
        lib = self._kernels()
        if lib is None:
            H = wm_derivatives(c, 0)["H"]
        else:
            H = np.empty(c.shape + (3,))
            lib.gebt_material_tangent(c.shape[0], c.ctypes.data, H.ctypes.data)
        HtF = np.swapaxes(H, -1, -2) @ F                                     # ψ = (HtF)ᵀ δc
        A = np.empty((6,) + Au.shape[1:])
        A[:3] = Au
        A[3:] = np.swapaxes(np.swapaxes(HtF[:, :, ::-1] * _B_C_THETA, -1, -2) @ Zc, 0, 1)   # b = −ψ₂, c = ψ₁, θ = ψ₀
        maps = (A, fixed, W, root_W)
        self._motion_kept = (np.array(q), maps)
        return maps

    def _motion_static(self):
        """What _motion_map needs of the model alone, built once: Au (3, P, ndofs) the coordinates → Fᵀu,
        Zc (P, 3, ndofs) → c at the points, F, the points' s, m w, J_yy w, J_zz w, and W, √W."""
        kept = getattr(self, "_motion_fixed", None)
        if kept is not None:
            return kept
        F = np.column_stack(self.label_frame)                              # blade → (span, lag, flap)
        Zs, parts = [], {k: [] for k in ("s", "m", "Iy", "Iz")}
        for pts in self.inertia_sets:
            E, Q = pts.s.shape
            Zp = np.zeros((E, Q, 6, self.nfull))
            for e, el in enumerate(pts.elements):
                Zp[e][:, :, self.dofs_e[el]] = pts.B
            Zs.append(Zp.reshape(-1, 6, self.nfull)[..., self.free])
            J = np.einsum("ai,eqab,bj->eqij", F, pts.JA, F).reshape(-1, 3, 3)   # ρ∫ΔXΔXᵀ dA, label frame
            w = np.broadcast_to(pts.w, pts.s.shape).ravel()
            for k, v in (("s", pts.s.ravel()), ("m", pts.m.ravel() * w), ("Iy", J[:, 1, 1] * w),
                         ("Iz", J[:, 2, 2] * w)):
                parts[k].append(v)
        Z = np.concatenate(Zs)                                             # (P, 6, ndofs): [u, δc] at the points
        fixed = {k: np.concatenate(v) for k, v in parts.items()}
        W = motion_weights(fixed)
        self._motion_fixed = (np.einsum("ij,pin->jpn", F, Z[:, :3]), np.ascontiguousarray(Z[:, 3:]), F, fixed, W,
                              np.sqrt(W))
        return self._motion_fixed

    def _section_fit_jets(self, phi):
        """_section_fit as it was before the closed forms (H by jets, per mode): the reference of the bench."""
        full = self._expand(phi, complex)
        F = np.column_stack(self.label_frame)                              # blade → (span, lag, flap)
        xq = self._element_dofs(self.q)
        parts = {k: [] for k in ("s", "m", "Iy", "Iz", "a", "v", "w", "b", "c", "theta")}
        for pts in self.inertia_sets:
            zm = np.einsum("qvn,en->eqv", pts.B, full[self.dofs_e][pts.elements]).reshape(-1, 6)
            zs = np.einsum("qvn,en->eqv", pts.B, xq[pts.elements])
            H = _tangent_array(zs[..., 3:6]).reshape(-1, 3, 3)
            du = zm[:, :3] @ F
            psi = np.einsum("kij,kj->ki", H, zm[:, 3:]) @ F
            J = np.einsum("ai,eqab,bj->eqij", F, pts.JA, F).reshape(-1, 3, 3)   # ρ∫ΔXΔXᵀ dA, label frame
            w = np.broadcast_to(pts.w, pts.s.shape).ravel()
            for k, v in (("s", pts.s.ravel()), ("m", pts.m.ravel() * w), ("Iy", J[:, 1, 1] * w),
                         ("Iz", J[:, 2, 2] * w), ("a", du[:, 0]), ("v", du[:, 1]), ("w", du[:, 2]),
                         ("b", -psi[:, 2]), ("c", psi[:, 1]), ("theta", psi[:, 0])):
                parts[k].append(v)
        fit = {k: np.concatenate(v) for k, v in parts.items()}
        return float(np.real(np.vdot(phi, self.state_mass() @ phi))), fit
