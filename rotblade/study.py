"""Run a scene: for every model and speed, equilibrium → operators → modes → labels.

Every model type — the UFL solid and plate, the numpy beams — takes this one path
(models/interface.py is all it relies on): one predictor (`predict`), one SNES with its
continuation in Ω² (solvers.equilibrium), one eigen interface (solvers.eigen.solve_modes),
one labelling (models/labels.py) and one tracking (solvers.sweep).

A speed whose equilibrium or eigen solve fails is recorded with its reason and the study
goes on with the next speed from the last good state; results are handed to a writer
after every speed, so nothing computed is lost.
"""
from dataclasses import dataclass, field
import time
import traceback

import numpy as np
from petsc4py import PETSc

from rotblade import interrupt, registry
from rotblade.models.labels import Family, align_degenerate, dominant
from rotblade.solvers.eigen import EigenSolveError, IllConditioned, solve_modes
from rotblade.solvers.equilibrium import EquilibriumError, EquilibriumSolver, LinearEquilibrium
from rotblade.solvers.sweep import track


@dataclass
class SpeedResult:
    model: str
    omega: float
    modes: list = field(default_factory=list)      # solvers.eigen.Mode, labelled, ascending
    equilibrium: dict = None
    solver: dict = None
    seconds: dict = field(default_factory=dict)
    error: str = None
    max_strain: float = None         # the equilibrium's largest |principal Green–Lagrange strain| (models/strain.py)
    discretisation_errors: list = None   # per mode, rad/s, with an accuracy asked for (rotblade.accuracy)


@dataclass
class ModelRun:
    name: str
    type: str
    ndofs: int
    options: dict
    setup_seconds: float
    speeds: list = field(default_factory=list)      # SpeedResult per speed of the scene
    branches: list = field(default_factory=list)    # Campbell branches (solvers.sweep.Branch)


def predict(model, omega, previous_omega, earlier=None):
    """The one predictor of the equilibrium at `omega` from the one at `previous_omega` (the model's
    current state).  The centrifugal load grows as Ω², and the displacement with it: to first order the
    state is scaled by (Ω/Ω_prev)²; given `earlier` = (Ω_e, its saved equilibrium), the state is
    extrapolated to second order in s = Ω² instead — the parabola through the undeformed blade at s = 0,
    the earlier equilibrium and the previous one (a sweep's third speed on).  Either is kept only if it
    lowers the residual at `omega` below the unmoved state's (a coned blade bends back towards the plane
    of rotation and its displacement saturates); else Newton starts from the previous equilibrium,
    whose first step is the tangent (Euler) predictor."""
    if not previous_omega or omega == previous_omega:
        return
    kept = model.save_state()
    before = _residual_norm(model, omega)
    s, s_p = omega ** 2, previous_omega ** 2
    if earlier is not None and earlier[0] ** 2 not in (0.0, s_p):
        s_e = earlier[0] ** 2                      # Lagrange weights on the nodes 0, s_e, s_p
        model.scale_state(s * (s - s_e) / (s_p * (s_p - s_e)), earlier[1], s * (s - s_p) / (s_e * (s_e - s_p)))
    else:
        model.scale_state(s / s_p)
    if _residual_norm(model, omega) > before:
        model.restore_state(kept)
    kept.destroy()


def _residual_norm(model, omega):
    model.set_speed(omega)
    b = model.create_vector()
    model.F(model.x, b)
    norm = b.norm()
    b.destroy()
    return norm


class SpeedSolver:
    """One model's path through a speed: equilibrium, operators, modes, labels.  Owns the model's
    SNES (one per model, reused across its speeds)."""

    def __init__(self, model, nmodes):
        self.model, self.nmodes = model, nmodes
        self._snes = None
        self._linear = None             # the linear prestress's kept KSP (solvers.equilibrium.LinearEquilibrium)
        self._path = []                 # (Ω, saved state) of the last two nonlinear equilibria, for `predict`

    def equilibrium(self, omega, previous_omega=None):
        """The prestressed state at `omega` as the scene's `[effects] equilibrium` asks: "none" (the
        undeformed blade), "linear_prestress" (one linear solve; the model stays undeformed and keeps
        the linear state for its initial-stress stiffness) or "nonlinear" (Newton from the predicted
        state; only this builds a SNES).  Returns solvers.equilibrium's result or None."""
        model, effects = self.model, self.model.effects
        if self._snes is None and effects.equilibrium == "nonlinear":
            self._snes = EquilibriumSolver(model)   # also at Ω = 0: its LU of K(0) starts the next speed's Newton
        if not effects.needs_equilibrium(omega):
            model.reset()                 # Ω = 0 or no prestress asked for: the undeformed state
            model.set_speed(omega)
            return None
        if effects.equilibrium == "linear_prestress":
            self._linear = self._linear or LinearEquilibrium(model)
            return self._linear.solve(omega)
        path = self._path if previous_omega and self._path and self._path[-1][0] == previous_omega else []
        earlier = path[0] if len(path) == 2 else None

        def predictor(problem, target, from_omega):
            # the earlier equilibrium only from the previous one (a continuation step starts elsewhere)
            predict(problem, target, from_omega, earlier if from_omega == previous_omega else None)
        result = self._snes.solve(omega, previous_omega, predictor=predictor)
        kept = path[-1:]
        for _, state in self._path:
            if not kept or state is not kept[0][1]:
                state.destroy()
        self._path = kept + [(omega, model.save_state())]
        return result

    def solve(self, omega, previous_omega=None):
        """SpeedResult at `omega` (raises EquilibriumError, EigenSolveError, PETSc.Error on failure)."""
        model = self.model
        result = SpeedResult(model.name, omega)
        t0 = time.perf_counter()
        eq = self.equilibrium(omega, previous_omega)
        result.equilibrium = None if eq is None else dict(vars(eq))
        ts = time.perf_counter()
        result.max_strain = model.max_strain()
        t1 = time.perf_counter()
        K, G, M = model.operators(omega)
        t2 = time.perf_counter()
        try:
            st_ksp = self._snes.factor_ksp(K) if self._snes is not None else None
            modeset = solve_modes(K, M, G, nmodes=self.nmodes, stiffness_quadratic=model.stiffness_quadratic,
                                  st_ksp=st_ksp, options=model.eigen_options)
        except IllConditioned as e:
            raise IllConditioned(f"{e}; {model.conditioning_advice()}") from None
        t3 = time.perf_counter()
        result.solver = {"type": modeset.solver, "iterations": modeset.iterations,
                         "nconv": modeset.nconv, "options": modeset.options}
        result.modes = label_modes(model, modeset.modes)
        result.seconds = {"equilibrium": ts - t0, "strain": t1 - ts, "operators": t2 - t1, "eigen": t3 - t2,
                          "labels": time.perf_counter() - t3, "total": time.perf_counter() - t0}
        return result

    def close(self):
        if self._snes is not None:
            self._snes.destroy()
            self._snes = None
        if self._linear is not None:
            self._linear.destroy()
            self._linear = None
        for _, state in self._path:
            state.destroy()
        self._path = []


def label_modes(model, modes):
    """Number, label, energy shares and signature of each mode (a degenerate cluster first rotated
    into a basis that separates the families, models/labels.align_degenerate)."""
    if not modes:
        return modes
    data = model.modes_data(np.column_stack([m.vector for m in modes]))
    for cluster, R in align_degenerate([m.frequency_rad_s for m in modes], [d[1] for d in data],
                                       [d[2] for d in data]):
        vectors = np.column_stack([modes[i].vector for i in cluster]) @ R
        for c, (i, d) in enumerate(zip(cluster, model.modes_data(vectors))):
            modes[i].vector = vectors[:, c]
            data[i] = d
    for i, (mode, (shares, signature, _)) in enumerate(zip(modes, data), start=1):
        mode.number, mode.energy_shares, mode.signature = i, shares, signature
        mode.label, mode.label_share = dominant(shares)
    return modes


def pick_families(modes, wanted=((Family.FLAP, 1), (Family.FLAP, 2), (Family.LAG, 1))):
    """{"flap1": Mode, …}: the k-th mode of each family, by label (not by index)."""
    out = {}
    for family, k in wanted:
        hits = [m for m in modes if m.label == family]
        if len(hits) < k:
            raise LookupError(f"only {len(hits)} '{family}' modes among {len(modes)} computed; "
                              f"ask for more modes")
        out[f"{family}{k}"] = hits[k - 1]
    return out


def equilibrate(model, omega):
    """The model's equilibrium at `omega` from rest, through the study's path; the model is left in
    it.  Returns solvers.equilibrium's result (None where the effects ask for no equilibrium)."""
    solver = SpeedSolver(model, 1)
    model.reset()
    try:
        return solver.equilibrium(float(omega))
    finally:
        solver.close()


def modes_at(model, speeds, nmodes=12):
    """Modes of a model built outside a scene at each speed of `speeds` (a sweep in the given
    order, through the study's own path): a list of mode lists, or one list for a single speed."""
    single = np.isscalar(speeds)
    solver, out, previous = SpeedSolver(model, nmodes), [], None
    try:
        for omega in ([speeds] if single else speeds):
            out.append(solver.solve(float(omega), previous).modes)
            previous = float(omega) if model.effects.needs_equilibrium(omega) else None
    finally:
        solver.close()
    return out[0] if single else out


class Study:
    """Models × speeds of a scene.  `previous` (rotblade.report.read_previous(...).speeds) holds speeds already
    solved for this very scene: they are taken as they are and the sweep continues with the others.
    `branches=False` leaves the runs' Campbell branches empty (rotblade tables: its cells need the labels only)."""

    def __init__(self, scene, comm, on_progress=None, on_speed_done=None, previous=None, mode_writer=None,
                 branches=True):
        self.scene, self.comm = scene, comm
        self.branches = branches          # follow the modes across the speeds (solvers.sweep.track)
        self.mode_writer = mode_writer    # called (model, name, speed index, omega, modes)
        self.on_progress = on_progress or (lambda **kw: None)
        self.on_speed_done = on_speed_done or (lambda study: None)
        self.previous = previous or {}
        self.runs = []
        self.computed = 0           # speeds solved in this run (not taken from `previous`)

    @property
    def failures(self):
        return [s for r in self.runs for s in r.speeds if s.error]

    @property
    def instabilities(self):
        """Speeds solved with unstable modes (solvers.eigen.Mode.stability not "stable"): a list of
        (SpeedResult, [the unstable modes])."""
        out = []
        for r in self.runs:
            for s in r.speeds:
                bad = [m for m in s.modes if m.stability != "stable"]
                if bad and not s.error:
                    out.append((s, bad))
        return out

    def run(self):
        scene = self.scene
        n_total = len(scene.models) * len(scene.rotation.speeds)
        done, t_start = 0, time.perf_counter()
        for spec in scene.models:
            prev = self.previous.get(spec.name, {"speeds": {}})
            model = solver = None
            if all(omega in prev["speeds"] for omega in scene.rotation.speeds):
                run = ModelRun(spec.name, spec.type, prev["ndofs"], dict(spec.options), prev["setup_seconds"])
            else:
                t0 = time.perf_counter()
                model = registry.build(spec, scene, self.comm)
                solver = SpeedSolver(model, scene.modes)
                run = ModelRun(spec.name, spec.type, model.ndofs, dict(spec.options), time.perf_counter() - t0)
            self.runs.append(run)
            good_state, good_omega = None, None
            for omega in scene.rotation.speeds:
                if omega in prev["speeds"]:
                    run.speeds.append(prev["speeds"][omega])
                    done += 1
                    continue
                interrupt.check(self.comm)           # Ctrl-C is taken here, between speeds
                self.on_progress(index=done + 1, total=n_total, model=spec.name, omega=omega,
                                 elapsed=time.perf_counter() - t_start)
                self.computed += 1
                try:
                    result = solver.solve(omega, good_omega)
                    if self.mode_writer:
                        self.mode_writer(model, spec.name, len(run.speeds), omega, result.modes)
                    if good_state is not None:
                        good_state.destroy()         # else only set aside on its communicator (models/fem.py's destroy)
                    good_state = model.save_state()
                    good_omega = omega if scene.effects.needs_equilibrium(omega) else None
                except (EquilibriumError, EigenSolveError, PETSc.Error, ArithmeticError,
                        RuntimeError, ValueError) as e:
                    result = SpeedResult(spec.name, omega, error=f"{type(e).__name__}: {e}".splitlines()[0])
                    if isinstance(e, PETSc.Error):
                        result.error += " | " + traceback.format_exc().strip().splitlines()[-1]
                    model.restore_state(good_state)
                for m in result.modes:
                    m.vector = None           # the signature follows the mode from here on
                run.speeds.append(result)
                done += 1
                self.on_speed_done(self)
            if solver:
                solver.close()
                if good_state is not None:
                    good_state.destroy()
                model.destroy()                      # its matrices now, not at the end of the process
            if self.branches:
                run.branches = track([None if s.error else ([m.signature for m in s.modes],
                                                             [m.energy_shares for m in s.modes])
                                      for s in run.speeds])
            self.on_speed_done(self)
        return self


def describe_instability(speed, modes):
    """One line: "gebt at Ω = 540.4 rad/s: 3 unstable modes (3 divergent), growth rates 4.08e+03, … 1/s"."""
    kinds = {k: sum(m.stability == k for m in modes) for k in ("divergent", "flutter")}
    what = ", ".join(f"{n} {k}" for k, n in kinds.items() if n)
    rates = ", ".join(f"{m.growth_rate:.3g}" for m in modes)
    return (f"{speed.model} at Ω = {speed.omega:.6g} rad/s: {len(modes)} unstable mode"
            f"{'s' if len(modes) > 1 else ''} ({what}), growth rates {rates} 1/s")
