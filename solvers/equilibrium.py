"""Static equilibrium R(u; Ω) = 0 under the centrifugal load, with PETSc SNES.

The wrapper owns a SNES under the options prefix ``equilibrium_`` (so
``-equilibrium_snes_monitor`` or ``-equilibrium_snes_linesearch_type bt`` tune
it), checks the converged reason and turns a failure into EquilibriumError.

Tolerances are relative to the load scale ‖R(0; Ω)‖ (the residual of the
undeformed body, i.e. the centrifugal load), never absolute, so the same blade in
other consistent units converges identically.  Divergence is a residual above 1e4
times the first in two consecutive iterations, not one (EquilibriumSolver._converged:
a stiff axis).  When a direct solve from the initial guess fails, the speed is
approached by continuation in Ω.

A `problem` (every model, models/interface.py) provides: create_vector(),
create_matrix(), F(x, b), J(x, A), set_speed(omega), load_norm() (‖R(0)‖ at the
current speed), a solution vector x it owns, for the linear prestress linear_system()
(K(0), R(0)) and set_prestress(x_L), its communicator `comm` and
`equilibrium_options`, PETSc defaults of its own (a dense beam tangent is factored
by PETSc's LU, not MUMPS) that the user's options still override.

The shared factorisation (issue 13; docs/solvers.md).  With ``snes_mf_operator`` (the UFL
models' default) the Newton operator J(u) is applied matrix-free, by differences of F (one
residual assembly per Krylov iteration, a few milliseconds), and preconditioned by the LU of
the problem's tangent matrix P — the very matrix the eigen solver's K is assembled into
(`problem.create_matrix()` returns it).  P is reassembled (and so refactored) inside Newton only
when no factorisation of it exists yet or the last linear solve needed more than
REFRESH_ITERATIONS Krylov iterations; otherwise Newton runs on the LU of the previous speed's K
at its converged state.  `factor_ksp(K)` hands the eigen solver's spectral transformation a
KSP on the same PC: when K — P reassembled at the converged state — is factored there, that one
numeric factorisation serves the shift-and-invert of this speed and the Newton of the next.
"""
from dataclasses import dataclass, field
import math
import time

import numpy as np
from petsc4py import PETSc

from .options import frozen, petsc_options

PREFIX = "equilibrium_"

SNES_DEFAULTS = frozen({
    "snes_type": "newtonls",
    "snes_linesearch_type": "basic",  # full Newton steps: damped ones (l2, bt) crawl on a blade under a transverse centrifugal load
    "snes_rtol": 0.0,          # the test is on the load scale (atol below), not on the initial guess
    # converged when the Newton correction is 1e-8 of the displacement: the quadratic error after it is ~1e-16,
    # and a residual at its round-off floor above the load test (a coned blade at a low speed: ~2.5e-9 of the
    # load, steps of 3e-10 of x) is not mistaken for a Newton that fails, as with 1e-10
    "snes_stol": 1e-8,
    "snes_max_it": 25,
    "ksp_type": "preonly",
    "pc_type": "lu",
    "pc_factor_mat_solver_type": "mumps",
})

#: a Newton linear solve on a lagged factorisation that needs more Krylov iterations than this
#: (or fails) has the next Jacobian evaluation reassemble and refactor the preconditioner P
REFRESH_ITERATIONS = 12

#: the Newton's inner (Krylov) tolerance during a continuation in Ω², whatever the options say otherwise
CONTINUATION_INNER_RTOL = 1e-10

#: PETSc's default divergence tolerance: ‖R‖ > DIVERGENCE_TOLERANCE ‖R₀‖ in two consecutive Newton iterations is
#: divergence (EquilibriumSolver._converged); -equilibrium_snes_divergence_tolerance sets it, -1 turns it off
DIVERGENCE_TOLERANCE = 1e4

#: PETSC_ERR_MAT_LU_ZRPVT, a zero pivot in an LU: a singular tangent
ZERO_PIVOT = 71

#: ‖R‖ ≤ RELATIVE_TOLERANCE · ‖R(0)‖ defines convergence (override: -equilibrium_snes_atol is
#: taken relative too, see EquilibriumSolver.relative_tolerance)
RELATIVE_TOLERANCE = 1e-9


class EquilibriumError(RuntimeError):
    """The equilibrium solve failed; the message names the solver and its converged reason."""


_REASONS = {v: k for k, v in vars(PETSc.SNES.ConvergedReason).items() if isinstance(v, int)}


def reason_name(reason):
    return _REASONS.get(reason, str(reason))


@dataclass
class EquilibriumResult:
    converged: bool
    reason: str
    iterations: int
    residual_norm: float
    load_norm: float
    seconds: float
    continuation_steps: list = field(default_factory=list)
    method: str = "snes"


class EquilibriumSolver:
    """Newton (PETSc SNES) on the static residual of `problem`."""

    def __init__(self, problem, relative_tolerance=RELATIVE_TOLERANCE):
        self.problem = problem
        comm = problem.comm
        self.relative_tolerance = relative_tolerance
        self.b = problem.create_vector()
        self.A = problem.create_matrix()
        # SNES iterates on its own vector: the line search evaluates trial points, which
        # the problem copies into its displacement, so the two must not be the same Vec
        self.xs = problem.x.duplicate()
        self.snes = PETSc.SNES().create(comm)
        self.snes.setOptionsPrefix(PREFIX)
        self.snes.setFunction(lambda snes, x, b: problem.F(x, b), self.b)
        self.snes.setJacobian(self._jacobian, self.A)
        with petsc_options(PREFIX, {**SNES_DEFAULTS, **problem.equilibrium_options}) as self.options:
            self.snes.setFromOptions()
        self.divergence_tolerance = PETSc.Options().getReal(PREFIX + "snes_divergence_tolerance",
                                                            DIVERGENCE_TOLERANCE)
        self.snes.setConvergenceTest(self._converged)
        #: the Newton operator matrix-free, P (= self.A) a lagged factorisation (see the module's note)
        self.lagged = _true(self.options.get(PREFIX + "snes_mf_operator"))
        self.factored = False          # whether self.A holds an assembled tangent (of some state)
        self.refreshes = 0             # assemblies of P inside Newton (each one numeric factorisation)
        self._st_ksp = None
        self._exact = False            # refactor in every iteration (the continuation in Ω²)

    def _converged(self, snes, its, norms):
        """PETSc's default test (SNESConvergedDefault: ‖R‖ < atol, ≤ rtol ‖R₀‖, a step < stol ‖x‖, a non-finite
        ‖R‖), with its divergence test, ‖R_k‖ > DIVERGENCE_TOLERANCE ‖R₀‖, asked of two consecutive
        iterations instead of one.

        Why: where one direction is much stiffer than the others, one Newton step can raise the residual
        far above the load and the next bring it back.  On the NREL 5-MW deck (EA L²/EI = 3.8e9) the first
        step from rest bends the blade without the axial retraction that goes with it: ‖R‖ grows 2.2e5-fold
        (a tension of the stiff axis), which PETSc's test calls divergence; the next step, whose tangent
        carries that tension, brings ‖R‖ to 42 ‖R₀‖, and Newton converges in 6 iterations, with steps that
        contract throughout (3.7e5, 7.2e4, 4.9e4, 1.5e3, 4.0, 2e-5 at 10 × p3), where the continuation in
        Ω² that the test started took 123 iterations in 34 steps.  A Newton that overshoots, as from rest
        under a transverse load (a coned blade: docs/hard-cases.md), keeps its residual up for longer and
        is stopped one iteration later than by PETSc's test."""
        xnorm, ynorm, fnorm = norms
        R = PETSc.SNES.ConvergedReason
        if its == 0:
            self._fnorm0, self._above, self._tolerances = fnorm, False, snes.getTolerances()[:3]
        if not math.isfinite(fnorm):
            return R.DIVERGED_FNORM_NAN
        rtol, atol, stol = self._tolerances
        if fnorm < atol:
            return R.CONVERGED_FNORM_ABS
        if its == 0:
            return R.ITERATING
        if fnorm <= rtol * self._fnorm0:
            return R.CONVERGED_FNORM_RELATIVE
        if ynorm < stol * xnorm:
            return R.CONVERGED_SNORM_RELATIVE
        above, self._above = self._above, 0 < self.divergence_tolerance and fnorm > self.divergence_tolerance * self._fnorm0
        if above and self._above:
            return R.DIVERGED_DTOL
        return R.ITERATING

    def _jacobian(self, snes, x, J, P):
        if not self.lagged:
            self.problem.J(x, P)
            return
        J.assemble()                   # the matrix-free operator takes x as its base point
        ksp = snes.getKSP()
        stale = self._solves > 0 and (ksp.getConvergedReason() < 0 or ksp.getIterationNumber() > REFRESH_ITERATIONS)
        if not self.factored or stale or self._exact:
            self.problem.J(x, P)
            self.factored = True
            self.refreshes += 1
        self._solves += 1

    def mark_assembled(self):
        """The problem has assembled its tangent into P (the eigen K at the converged state)."""
        self.factored = True

    def factor_ksp(self, K):
        """A KSP (preonly) for the eigen solver's shift-and-invert about 0 whose PC is the Newton's, or None
        where it cannot serve: K not the matrix the Newton factors, or a PC that is not a direct LU."""
        pc = self.snes.getKSP().getPC()
        if not self.lagged or K.handle != self.A.handle or pc.getType() not in ("lu", "cholesky"):
            return None
        self.factored = True
        if self._st_ksp is None:      # one, kept: destroying a KSP resets its PC, i.e. frees the factors
            self._st_ksp = PETSc.KSP().create(self.problem.comm)
            self._st_ksp.setType("preonly")
            self._st_ksp.setPC(pc)
        return self._st_ksp

    def _solve_at(self, omega):
        self.problem.set_speed(omega)
        scale = self.problem.load_norm()
        if scale == 0.0:
            self.problem.x.set(0.0)
            return 0, "CONVERGED_FNORM_ABS", 0.0, scale
        rtol, atol, stol, maxit = self.snes.getTolerances()
        self.snes.setTolerances(rtol=rtol, atol=self.relative_tolerance * scale, stol=stol, max_it=maxit)
        self.problem.x.copy(self.xs)
        self._solves = 0
        try:
            self.snes.solve(None, self.xs)
        except PETSc.Error as e:
            # a tangent that PETSc's own (dense) LU finds singular is an error there, where MUMPS reports a
            # failed factorisation (DIVERGED_LINEAR_SOLVE): the same failed Newton for the continuation
            if e.ierr != ZERO_PIVOT:
                raise
            self.xs.copy(self.problem.x)
            return self.snes.getIterationNumber(), "DIVERGED_LINEAR_SOLVE", float("nan"), scale
        self.xs.copy(self.problem.x)
        reason = self.snes.getConvergedReason()
        fnorm = self.snes.getFunctionNorm()
        return self.snes.getIterationNumber(), reason_name(reason), fnorm, scale

    def solve(self, omega, previous_omega=None, predictor=None, max_steps=64, step_iterations=15):
        """Solve at speed `omega` from the current state, the equilibrium at `previous_omega` (or
        rest); continuation in Ω² on failure.

        `predictor(problem, target, from_omega)` moves the state from the equilibrium at from_omega
        towards the one at target before each Newton solve (rotblade.study.predict).  If Newton
        fails, the continuation restarts from the last good equilibrium (not from the predicted
        state) and climbs in Ω² — the load's own parameter — starting with a quarter of the way,
        each step predicted from the previous equilibrium; a step that fails is halved (in Ω²), up
        to `max_steps` steps in all.  Each step may take `step_iterations` Newton iterations: a step that needs
        more is too long; a step that takes at most a third of them is followed by one twice as
        long.  This is what a transverse centrifugal load needs (a coned blade, an
        axis tilted toward the span): from rest the Newton step knows nothing of the centrifugal
        stiffening that will hold the blade and overshoots by (ω_stiffened/ω_rest)², which a line
        search can only crawl along.
        """
        t0 = time.perf_counter()
        predict = predictor or (lambda problem, target, from_omega: None)
        good = previous_omega or 0.0
        x_good = self.problem.x.copy()
        predict(self.problem, omega, good)
        its, reason, fnorm, scale = self._solve_at(omega)
        steps = []
        failed_reason = reason
        if not reason.startswith("CONVERGED"):
            rtol, atol, stol, maxit = self.snes.getTolerances()
            self.snes.setTolerances(max_it=min(maxit, step_iterations))
            # the continuation's step control counts Newton iterations: exact Newton there, the tangent
            # refactored in every iteration (inexact steps on a lagged LU add iterations, which halve the
            # steps: the plate coned 10° took 113–120 instead of 88)
            ksp = self.snes.getKSP()
            inner = ksp.getTolerances()
            ksp.setTolerances(rtol=min(inner[0], CONTINUATION_INNER_RTOL))
            self._exact = True
            x_good.copy(self.problem.x)
            w2, goal = good ** 2, omega ** 2
            step, reached = (goal - w2) / 16, False
            while not reached and len(steps) < max_steps:
                last = w2 + step >= goal
                target = omega if last else np.sqrt(w2 + step) * np.sign(omega)
                x_good.copy(self.problem.x)           # from the last equilibrium, not from a failed step's end
                predict(self.problem, target, good)
                its_c, reason, fnorm, scale = self._solve_at(target)
                steps.append((float(target), reason, its_c))
                its += its_c
                if reason.startswith("CONVERGED"):
                    good, w2, reached = target, target ** 2, last
                    self.problem.x.copy(x_good)
                    if its_c <= step_iterations // 2:      # an easy step: take a longer one next
                        step *= 2
                else:
                    failed_reason = reason
                    step /= 2
            self.snes.setTolerances(max_it=maxit)
            ksp.setTolerances(rtol=inner[0])
            self._exact = False
            if not reached:                 # gave up: the last equilibrium, and why the step failed
                x_good.copy(self.problem.x)
                reason = failed_reason
            self.problem.set_speed(omega)
        x_good.destroy()
        result = EquilibriumResult(reason.startswith("CONVERGED"), reason, its, fnorm, scale,
                                   time.perf_counter() - t0, steps)
        if not result.converged:
            last_good = max((t for t, r, _ in steps if r.startswith("CONVERGED")), default=None)
            raise EquilibriumError(
                f"PETSc SNES ({self.snes.getType()}, prefix '{PREFIX}') did not converge at "
                f"Ω = {omega:.6g} rad/s: converged reason {reason} after {its} iterations, "
                f"‖R‖ = {fnorm:.3e} against load ‖R(0)‖ = {scale:.3e}"
                + (f"; continuation in Ω² gave up after {len(steps)} steps"
                   + (f", last equilibrium at Ω = {last_good:.6g} rad/s" if last_good else "") if steps else ""))
        return result

    def destroy(self):
        if self._st_ksp is not None:
            self._st_ksp.destroy()
        self.snes.destroy(), self.b.destroy(), self.xs.destroy()   # A is the problem's (create_matrix)


def _true(text):
    """An option's text as PETSc reads a boolean ("" for a bare flag is true)."""
    return text is not None and str(text).strip().lower() in ("", "1", "true", "yes", "on")


class LinearEquilibrium:
    """The linear static state of the classical linear prestress: one solve K(0) x_L = −R(0; Ω) per speed.

    K(0) and R(0) are the tangent and the residual of the undeformed blade at speed Ω (linear
    elasticity plus spin softening if asked for, and the centrifugal load), from
    `problem.linear_system()`.  x_L is handed to `problem.set_prestress`: its linear stresses enter
    the eigen-tangent as the initial-stress stiffness; the problem's own state stays the undeformed
    blade (docs/effects.md).  The residual reported is that of the linear system.

    One per problem, kept across its speeds (rotblade.study.SpeedSolver), as the SNES is: its KSP
    (prefix ``equilibrium_``, the SNES's defaults less the snes_ ones) reads its options once, and
    K(0), R(0) are reassembled into the same matrix and vector, so a new speed refactors K(0)
    numerically on the pattern already analysed (PETSc sees the matrix change)."""

    def __init__(self, problem):
        self.problem = problem
        self.ksp = None

    def _setup(self):
        problem = self.problem
        self.A, self.b = problem.linear_system()
        self.ksp = PETSc.KSP().create(problem.comm)
        self.ksp.setOptionsPrefix(PREFIX)
        self.ksp.setOperators(self.A)
        defaults = {**SNES_DEFAULTS, **problem.equilibrium_options}
        with petsc_options(PREFIX, {k: v for k, v in defaults.items() if not k.startswith("snes")}):
            self.ksp.setFromOptions()
        self.xL, self.r = self.b.duplicate(), self.b.duplicate()

    def solve(self, omega):
        t0 = time.perf_counter()
        problem = self.problem
        problem.reset()
        problem.set_speed(omega)
        if self.ksp is None:
            self._setup()
        else:
            problem.linear_system(self.A, self.b)
        scale = self.b.norm()
        self.ksp.solve(self.b, self.xL)
        reason = self.ksp.getConvergedReason()
        self.xL.scale(-1.0)
        self.A.mult(self.xL, self.r)
        self.r.axpy(1.0, self.b)
        fnorm = self.r.norm()
        if reason < 0:
            raise EquilibriumError(f"PETSc KSP (prefix '{PREFIX}') failed on the linear equilibrium at "
                                   f"Ω = {omega:.6g} rad/s: converged reason {reason}")
        problem.set_prestress(self.xL)
        return EquilibriumResult(True, "LINEAR", 1, fnorm, scale, time.perf_counter() - t0, method="linear")

    def destroy(self):
        if self.ksp is not None:
            for obj in (self.ksp, self.A, self.b, self.xL, self.r):
                obj.destroy()
            self.ksp = None
