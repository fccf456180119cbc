"""The one interface every model type implements, and the study relies on (nothing else).

Data flow of one speed Ω (rotblade/study.py):

    set_speed(Ω) → equilibrium (solvers.equilibrium: SNES on F/J, or the linear prestress: one solve
                   of linear_system() handed to set_prestress, or none; Effects.equilibrium)
                 → max_strain() of the equilibrium (models/strain.py)
                 → operators(Ω) = (K, G or None, M) about the equilibrium (linear prestress: the
                   undeformed state, K = K(0) + K_σ of the linear stresses)
                 → solvers.eigen.solve_modes(K, M, G) → Modes
                 → modes_data(vectors) = [(energy shares, signature, family parts)] → labels, tracking

A new model type implements this Protocol (see docs/architecture.md for the thirty lines it
takes) and registers a builder in rotblade/registry.py.
"""
from typing import Any, Callable, Mapping, Optional, Protocol, Tuple, runtime_checkable

from .spec import Blade, Effects


@runtime_checkable
class Model(Protocol):
    type: str                      # the model type, e.g. "solid3d", "gebt"
    name: str                      # the user's label of this model in the scene
    effects: Effects
    blade: Blade
    comm: Any                      # MPI communicator its algebra lives on (COMM_SELF for numpy models)
    x: Any                         # PETSc Vec: the state the SNES iterates on (owned by the model)
    #: extra PETSc defaults for the equilibrium solver of this model type, under the solver's prefix
    equilibrium_options: Mapping[str, str]
    #: extra PETSc defaults for the eigen solver (unprefixed -st_*, -eps_*, -pep_*), e.g. the UFL models'
    #: AMG path's iterative ST; the beams have none
    eigen_options: Mapping[str, str]
    #: vᵀKv as an integral of the energy density (cancellation-free Rayleigh quotient), or None
    stiffness_quadratic: Optional[Callable[[Any], float]]

    @property
    def ndofs(self) -> int: ...

    # the state -----------------------------------------------------------------------
    def reset(self) -> None: ...                       # the undeformed blade
    def save_state(self) -> Any: ...
    def restore_state(self, state: Any) -> None: ...   # None: the undeformed blade
    def scale_state(self, factor: float, other: Any = None, other_factor: float = 0.0) -> None: ...
    #                   displacement × factor (+ other_factor × a saved state other): the predictor

    # the equilibrium problem R(x; Ω) = 0 -------------------------------------------------
    def set_speed(self, omega: float) -> None: ...
    def create_vector(self) -> Any: ...
    def create_matrix(self) -> Any: ...
    def F(self, x: Any, b: Any) -> None: ...           # b = R(x)
    def J(self, x: Any, A: Any) -> None: ...           # A = ∂R/∂x
    def load_norm(self) -> float: ...                  # ‖R(0; Ω)‖, the scale of every tolerance

    # the linear prestress (Effects.equilibrium = "linear_prestress") ------------------------
    def linear_system(self, A=None, b=None) -> Tuple[Any, Any]: ...   # (K(0), R(0)) at the current speed into A, b (new if None)
    def set_prestress(self, x_L: Any) -> None: ...      # the linear state whose stresses prestress K; reset() clears it

    def max_strain(self) -> float: ...                 # the state's largest |principal Green–Lagrange
                                                       # strain| over the blade (models/strain.py; collective)

    # the eigenproblem and its modes ---------------------------------------------------------
    def operators(self, omega: float) -> Tuple[Any, Any, Any]: ...
    def modes_data(self, vectors: Any) -> list: ...    # columns → [(energy shares, signature, family parts)]

    def conditioning_advice(self) -> str: ...          # what to change when K/M is too ill-conditioned

    def destroy(self) -> None: ...                     # free its PETSc objects now (collective); not used after

    # mode shapes ------------------------------------------------------------------------------
    def mode_output_space(self) -> Any: ...            # a dolfinx space, or None (nodal polylines)
    def mode_points(self) -> Any: ...                  # (n, 3) global reference positions
    def mode_displacement(self, vector: Any) -> Any: ...   # (n, 3) complex, global components
