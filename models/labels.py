"""Naming and following modes from the rigid motion of the cross-sections.

A continuum mode shape is fitted section by section with the rigid motion of the
cross-section: axial u_s, lag v, flap w, twist θ about the span, and the two section
rotations b, c that come with bending (u_s ≈ a + b y + c z).  The kinetic energy of each
family relative to the mode's total kinetic energy is its share; the largest names the
mode (the remainder is in-plane deformation of the section).  The same fitted motion,
mass-weighted and sampled at a few stations along the span, is the mode's *signature*:
a short vector whose inner products approximate the mass inner products of the modes,
so the MAC of two signatures follows a mode from one speed to the next (solvers/sweep.py)
without keeping the full vectors.
"""
from enum import StrEnum
import functools

import numpy as np


class Family(StrEnum):
    """The motion a mode is named after (its largest kinetic-energy share), in report order."""
    FLAP = "flap"
    LAG = "lag"
    TORSION = "torsion"
    AXIAL = "axial"


SIGNATURE_STATIONS = 41


def dominant(shares):
    """(family, share) of the largest kinetic-energy share: the mode's label."""
    family = max(shares, key=shares.get)
    return Family(family), shares[family]


class Sections:
    """What the section fit of `section_fit` takes from the points alone — the sections, their
    centroids, masses and inertias — computed once for every mode fitted on the same points."""

    def __init__(self, points, weights, frame):
        self.B = np.column_stack([np.asarray(e, dtype=float) for e in frame])
        X = np.asarray(points, dtype=float) @ self.B
        m = self.m = np.asarray(weights, dtype=float)
        s = X[:, 0]
        L = np.ptp(s) or 1.0
        key = np.round((s - s.min()) / L * 1e6).astype(np.int64)   # the points of a section share their span coordinate
        _, first, self.sec = np.unique(key, return_index=True, return_inverse=True)
        self.n = first.size
        msum = self.per_section(m)
        self.ok = msum > 0
        self.inv = inv = np.divide(1.0, msum, out=np.zeros_like(msum), where=self.ok)
        sec = self.sec
        y = self.y = X[:, 1] - (self.per_section(m * X[:, 1]) * inv)[sec]
        z = self.z = X[:, 2] - (self.per_section(m * X[:, 2]) * inv)[sec]
        Iy, Iz, Iyz = self.per_section(m * y * y), self.per_section(m * z * z), self.per_section(m * y * z)
        self.N = np.linalg.pinv(np.stack([np.stack([Iy, Iyz], -1), np.stack([Iyz, Iz], -1)], -2))   # min-norm where singular
        self.polar = Iy + Iz
        self.my, self.mz = m * y, m * z
        self.base = {"s": s[first], "m": msum, "Iy": Iy, "Iz": Iz}

    def per_section(self, v):
        """Σ over each section, real or complex."""
        v = np.asarray(v)
        out = np.bincount(self.sec, weights=v.real, minlength=self.n)
        return out + 1j * np.bincount(self.sec, weights=v.imag, minlength=self.n) if np.iscomplexobj(v) else out

    def fit(self, displacement):
        """(total Σ m|u|², per-section motion) of one mode's displacement (n, 3) at the points."""
        U = np.asarray(displacement) @ self.B
        m, ps = self.m, self.per_section
        total = float(np.sum(m[:, None] * np.abs(U) ** 2))
        us, uy, uz = U[:, 0], U[:, 1], U[:, 2]
        bc = np.einsum("kij,kj->ki", self.N, np.stack([ps(self.my * us), ps(self.mz * us)], -1))
        twist = ps(self.my * uz - self.mz * uy)
        fit = {**self.base, "a": ps(m * us) * self.inv, "b": bc[:, 0], "c": bc[:, 1],
               "v": ps(m * uy) * self.inv, "w": ps(m * uz) * self.inv, "theta": np.where(self.polar > 0, twist / np.where(self.polar > 0, self.polar, 1.0), 0.0)}
        return total, {k: v[self.ok] for k, v in fit.items()}


def section_fit(points, displacement, weights, frame, sections=None):
    """Per-section rigid motion of a mode from its values at points of the blade (nodes or
    quadrature points), vectorised over the sections.

    points       (n, 3) reference coordinates
    displacement (n, 3) complex displacement at the points (same components as points)
    weights      (n,)   the points' masses (lumped nodal masses, or ρ × quadrature weights)
    frame        (span, lag, flap) unit vectors in those components; each section's origin is
                 its mass centroid
    sections     the `Sections` of (points, weights, frame) if the caller keeps them (then the three
                 are not read again)
    Points with the same span coordinate form a section.  Weighted least squares per section:
    u_s ≈ a + b y + c z, (u_lag, u_flap) ≈ (v − θz, w + θy); with centroidal y, z the two fits
    decouple.  Returns (total Σ m|u|², dict of per-section arrays s, m, Iy, Iz, a, b, c, v, w, theta).
    """
    return (sections or Sections(points, weights, frame)).fit(displacement)


#: the section motions of a fit (Sections.fit), each (n,) for one mode or (n, k) for k modes
MOTIONS = ("a", "v", "w", "b", "c", "theta")


def motion_weights(fit):
    """(6, n): the mass weight of each motion of MOTIONS (a, v, w: m; b: J_yy; c: J_zz; θ: J_yy + J_zz)."""
    m, Iy, Iz = fit["m"], fit["Iy"], fit["Iz"]
    return np.stack([m, m, m, Iy, Iz, Iy + Iz])


def _motion_energies(totals, W, X):
    """(6, k): Σ w|x|² per motion of MOTIONS of each of k modes over its total, for motions X (6, n, k)."""
    return np.einsum("ij,ijk->ik", W, X.real * X.real + X.imag * X.imag) / np.asarray(totals, dtype=float)


@functools.lru_cache(maxsize=64)
def _signature_sections(n, stations):
    """The ≤ `stations` section indices, evenly spread over n, that a signature samples."""
    return np.unique(np.linspace(0, n - 1, min(stations, n)).round().astype(int))


def _signatures(W, X, stations=SIGNATURE_STATIONS, root_W=None):
    """(6 × stations, k): each mode's mass-weighted section motion at ≤ `stations` sections, flattened
    (motion by motion, MOTIONS' order), from the weights W (6, n) (or their square roots) and motions X (6, n, k)."""
    root_W = np.sqrt(W) if root_W is None else root_W
    idx = _signature_sections(W.shape[1], stations)
    if idx.size == W.shape[1]:                      # every section: no gather
        return (root_W[..., None] * X).reshape(6 * idx.size, -1).astype(complex)
    return (root_W[:, idx][..., None] * X[:, idx]).reshape(6 * idx.size, -1).astype(complex)


def stack_fits(fits):
    """(totals (k,), one fit with motions (n, k)) from k one-mode (total, fit) pairs on the same sections."""
    totals = np.array([t for t, _ in fits], dtype=float)
    first = fits[0][1]
    fit = {k: (np.stack([f[k] for _, f in fits], axis=-1) if k in MOTIONS else v) for k, v in first.items()}
    return totals, fit


def describe_many(totals, fit):
    """[(energy shares, signature, family parts)] of k modes from their section motions (n, k) and
    totals (k,), in one pass of array operations: what every model's modes_data returns
    (models/interface.py)."""
    totals = np.asarray(totals, dtype=float)
    X = np.stack([np.asarray(fit[k]).reshape(fit["m"].size, totals.size) for k in MOTIONS])   # (6, n, k)
    return describe_motions(totals, X, motion_weights(fit))


def describe_motions(totals, X, W, root_W=None):
    """describe_many's result from the motions X (6, n, k) of k modes at n sections, in MOTIONS' order,
    their weights W (6, n) (motion_weights; root_W = √W if the caller keeps it) and the totals (k,)."""
    totals = np.asarray(totals, dtype=float)
    if W.shape[1] == 0:
        e = np.zeros((6, totals.size))
    else:
        e = _motion_energies(np.where(totals == 0.0, 1.0, totals), W, X) * (totals != 0.0)
    flap, lag, torsion, axial = ((e[2] + e[4]).tolist(), (e[1] + e[3]).tolist(), e[5].tolist(), e[0].tolist())
    signatures = _signatures(W, X, root_W=root_W)
    parts = family_parts(signatures)
    return [({Family.FLAP: flap[j], Family.LAG: lag[j], Family.TORSION: torsion[j], Family.AXIAL: axial[j]},
             signatures[:, j], {f: p[:, j] for f, p in parts.items()})
            for j in range(totals.size)]


def family_parts(signatures):
    """A signature (6k,) (signature_from_fit), or k modes' as columns (6k, n), split into mass-weighted
    components per family: {family: (·,) or (·, n)}."""
    signatures = np.asarray(signatures)
    a, v, w, b, c, th = signatures.reshape((6, signatures.shape[0] // 6) + signatures.shape[1:])
    return {Family.AXIAL: a, Family.LAG: np.concatenate([v, b]), Family.FLAP: np.concatenate([w, c]),
            Family.TORSION: th}


def align_degenerate(frequencies, signatures, parts, rtol=1e-8):
    """A basis of each degenerate cluster of modes that separates the families.

    Eigenvectors of a multiple eigenvalue (a square section at rest: flap = lag) are any
    basis of their subspace, so their labels and the MAC tracking from them would be a coin
    toss.  Within each cluster (frequencies equal to `rtol`), the basis is rotated to the
    eigenvectors of Σ_f c_f C_fᴴC_f (C_f: the modes' family-f parts, `parts[i][f]`, c_f
    distinct weights) in the signature inner product: pure flap, pure lag, ... modes.
    Returns a list of (cluster indices, m×m coefficient matrix R): new vectors = old @ R.
    """
    import scipy.linalg
    order = sorted(range(len(frequencies)), key=lambda i: frequencies[i])
    clusters, cur = [], [order[0]] if len(order) else []
    for i in order[1:]:
        if abs(frequencies[i] - frequencies[cur[-1]]) <= rtol * max(abs(frequencies[i]), 1e-300):
            cur.append(i)
        else:
            clusters.append(cur)
            cur = [i]
    if cur:
        clusters.append(cur)
    out = []
    for cl in clusters:
        if len(cl) < 2:
            continue
        S = np.column_stack([signatures[i] for i in cl])
        Gram = S.conj().T @ S
        W = np.zeros_like(Gram)
        for weight, fam in enumerate(Family, start=1):
            C = np.column_stack([parts[i][fam] for i in cl])
            W += weight * (C.conj().T @ C)
        _, R = scipy.linalg.eigh(W, Gram)
        out.append((cl, R))
    return out
