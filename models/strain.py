"""The one strain measure every model reports of its equilibrium (`Model.max_strain`).

    max_strain = max over the model's evaluation points of max_i |λ_i(E)|

E = ½(FᵀF − I) the Green–Lagrange strain tensor, λ_i its principal values.  Each model evaluates E
where it represents the blade: the solid at the vertices and the centre of every cell (the
surfaces included, where bending strains peak), the director plate there and at z = −h/2, 0, h/2,
the beams at the ends and the quadrature points of every element and at the section's corners and
centre (docs/physics.md, "The equilibrium's strain").  The measure is frame invariant, exactly 0 in
the undeformed blade, and, for a straight blade along a radius, the rotating bar's root strain.
"""
import numpy as np


def largest_principal(E):
    """max |λ_i| over the symmetric 3×3 tensors E (…, 3, 3); 0 for none.  Where every E has only its first
    row and column (the beams' fibre strains: E₁₁ = a, E₁₂ = b, E₁₃ = c), in closed form: the principal
    values are 0 and (a ± √(a² + 4(b² + c²)))/2, the largest in size (|a| + √(a² + 4(b² + c²)))/2."""
    E = np.asarray(E, dtype=float).reshape(-1, 3, 3)
    if E.shape[0] == 0:
        return 0.0
    S = 0.5 * (E + np.swapaxes(E, 1, 2))
    if not S[:, 1:, 1:].any():
        a, b, c = S[:, 0, 0], S[:, 0, 1], S[:, 0, 2]
        return float(np.max(0.5 * (np.abs(a) + np.sqrt(a * a + 4.0 * (b * b + c * c)))))
    return float(np.max(np.abs(np.linalg.eigvalsh(S))))


def reference_cell_points(tdim):
    """The vertices and the centre of the reference square or cube [0, 1]^tdim, (2^tdim + 1, tdim)."""
    corners = np.array(np.meshgrid(*[[0.0, 1.0]] * tdim, indexing="ij")).reshape(tdim, -1).T
    return np.vstack([corners, np.full((1, tdim), 0.5)])
