"""Naming modes: flap, lag, torsion or axial, from modal kinetic-energy shares.

A continuum mode shape is decomposed section by section into the rigid motion
of the cross-section (axial u_s, lag v, flap w, twist θ about the span, and the
two section rotations that come with bending); the kinetic energy of each family
relative to the mode's total kinetic energy is its share.  The largest share
names the mode; the remainder is in-plane section deformation.
"""
import numpy as np

FAMILIES = ("flap", "lag", "torsion", "axial")


def section_energy_shares(points, displacement, weights, frame, n_layers=None):
    """Kinetic-energy shares of a mode from its values at nodes.

    points       (n, 3) reference node coordinates (global)
    displacement (n, 3) complex nodal displacement (global components)
    weights      (n,)   nodal (lumped) masses
    frame        (span, lag, flap) unit vectors; origin: the weighted centroid of each section
    """
    span, lag, flap = (np.asarray(e, dtype=float) for e in frame)
    B = np.column_stack([span, lag, flap])
    X = np.asarray(points, dtype=float) @ B
    U = np.asarray(displacement) @ B
    m = np.asarray(weights, dtype=float)
    total = float(np.sum(m[:, None] * np.abs(U) ** 2))
    energy = dict.fromkeys(FAMILIES, 0.0)
    if total == 0.0:
        return energy
    s = X[:, 0]
    L = np.ptp(s) or 1.0
    key = np.round((s - s.min()) / L * 1e6).astype(np.int64)   # nodes of a layer share their span coordinate
    for k in np.unique(key):
        i = key == k
        mi = m[i]
        msum = mi.sum()
        if msum <= 0:
            continue
        y = X[i, 1] - np.dot(mi, X[i, 1]) / msum
        z = X[i, 2] - np.dot(mi, X[i, 2]) / msum
        us, uy, uz = U[i, 0], U[i, 1], U[i, 2]
        # axial: u_s ≈ a + b y + c z  (b, c: section rotations of lag and flap bending)
        A = np.column_stack([np.ones_like(y), y, z])
        W = mi[:, None]
        coef = np.linalg.lstsq(np.sqrt(W) * A, np.sqrt(mi) * us, rcond=None)[0]
        a, b, c = coef
        # in-plane rigid motion: u_y ≈ v − θ z,  u_z ≈ w + θ y
        Ain = np.block([[np.ones_like(y)[:, None], np.zeros_like(y)[:, None], -z[:, None]],
                        [np.zeros_like(y)[:, None], np.ones_like(y)[:, None], y[:, None]]])
        win = np.sqrt(np.concatenate([mi, mi]))
        v, w, th = np.linalg.lstsq(win[:, None] * Ain, win * np.concatenate([uy, uz]), rcond=None)[0]
        energy["axial"] += msum * abs(a) ** 2
        energy["lag"] += msum * abs(v) ** 2 + abs(b) ** 2 * np.dot(mi, y ** 2)
        energy["flap"] += msum * abs(w) ** 2 + abs(c) ** 2 * np.dot(mi, z ** 2)
        energy["torsion"] += abs(th) ** 2 * np.dot(mi, y ** 2 + z ** 2)
    return {f: float(e / total) for f, e in energy.items()}


def label_from_shares(shares):
    """(family, share) of the dominant family."""
    family = max(shares, key=shares.get)
    return family, shares[family]
