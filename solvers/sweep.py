"""Speed sweeps: following modes across Ω (Campbell diagrams).

Modes at consecutive speeds are paired by the modal assurance criterion

    MAC(a, b) = |aᴴb|² / ((aᴴa)(bᴴb))

of their signatures (mass-weighted, so aᴴb approximates the modes' mass inner
product; see models/labels.py and rotblade.registry.BeamDriver)
with an optimal assignment (Hungarian algorithm, scipy.optimize.linear_sum_assignment)
maximising the total MAC.  A pair with MAC ≥ CONTINUE continues its branch; a lower one
ends the old branch and starts a new one (a mode left or entered the computed window).
Pairs with CONTINUE ≤ MAC < WARN are flagged: two modes crossed or veered there, so the
branch identity is uncertain.  Each branch is labelled by the family with the largest
mean kinetic-energy share along it.
"""
from dataclasses import dataclass, field

import numpy as np

CONTINUE = 0.5
WARN = 0.9


@dataclass
class Branch:
    id: int
    points: list = field(default_factory=list)     # (speed index, mode index, mac_to_previous or None)
    label: str = ""
    share: float = 0.0
    flags: list = field(default_factory=list)      # speed indices where 0.5 <= MAC < 0.9


def mac_matrix(A, B):
    """MAC between every vector of A and every vector of B (rows: A, columns: B).

    With the vectors stacked as columns, one matrix product gives all aᴴb at once:
    MAC = |AᴴB|² / outer(diag(AᴴA), diag(BᴴB)).
    """
    A = np.column_stack(A)
    B = np.column_stack(B)
    na = np.sum(np.abs(A) ** 2, axis=0)          # diag(AᴴA), without forming AᴴA
    nb = np.sum(np.abs(B) ** 2, axis=0)
    return np.abs(A.conj().T @ B) ** 2 / np.outer(na, nb)


def track(steps, continue_mac=CONTINUE, warn_mac=WARN):
    """Branches through `steps`, a list of (signatures, shares) per speed (None for a failed speed).

    signatures: list of mode signatures; shares: list of {family: share} dicts of those modes.
    Returns the list of Branch.
    """
    from scipy.optimize import linear_sum_assignment    # here: scipy.optimize costs 50 ms to import
    branches, open_ = [], {}          # open_: mode index at the last good step -> branch
    prev = None
    for k, step in enumerate(steps):
        if step is None:
            continue
        vectors, shares = step
        if prev is None:
            for j in range(len(vectors)):
                b = Branch(len(branches), [(k, j, None)])
                branches.append(b)
                open_[j] = b
        else:
            C = mac_matrix(prev, vectors)
            rows, cols = linear_sum_assignment(-C)
            new_open = {}
            for i, j in zip(rows, cols):
                mac = float(C[i, j])
                if mac >= continue_mac and i in open_:
                    b = open_[i]
                    b.points.append((k, j, mac))
                    if mac < warn_mac:
                        b.flags.append(k)
                else:
                    b = Branch(len(branches), [(k, j, None)])
                    branches.append(b)
                new_open[j] = b
            for j in set(range(len(vectors))) - set(cols):
                b = Branch(len(branches), [(k, j, None)])
                branches.append(b)
                new_open[j] = b
            open_ = new_open
        prev = vectors
        for j, b in open_.items():
            b._shares = getattr(b, "_shares", []) + [shares[j]]
    for b in branches:
        mean = {f: np.mean([s[f] for s in b._shares]) for f in b._shares[0]}
        b.label = max(mean, key=mean.get)
        b.share = float(mean[b.label])
        del b._shares
    return branches
