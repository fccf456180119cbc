"""Run a scene: for every model and speed, equilibrium → operators → modes → labels.

A speed whose equilibrium or eigen solve fails is recorded with its reason and
the study goes on with the next speed from the last good state; results are
handed to a writer after every speed, so nothing computed is lost.
"""
from dataclasses import dataclass, field
import time
import traceback

from petsc4py import PETSc

import numpy as np

from rotblade import registry
from rotblade.models.labels import align_degenerate
from rotblade.solvers.eigen import EigenSolveError, solve_modes
from rotblade.solvers.equilibrium import EquilibriumError, EquilibriumSolver, solve_linear
from rotblade.solvers.sweep import track


@dataclass
class SpeedResult:
    model: str
    omega: float
    modes: list = field(default_factory=list)      # dicts, one per mode
    equilibrium: dict = None
    solver: dict = None
    seconds: dict = field(default_factory=dict)
    error: str = None
    signatures: list = field(default_factory=list, repr=False)   # per mode (models/labels.py); not in JSON


@dataclass
class ModelRun:
    name: str
    type: str
    ndofs: int
    options: dict
    setup_seconds: float
    speeds: list = field(default_factory=list)
    branches: list = field(default_factory=list)    # Campbell branches (solvers.sweep.track)


class Study:
    """Models × speeds of a scene.  `previous` (rotblade.report.load_previous) holds speeds already
    solved for this very scene: they are taken as they are and the sweep continues with the others."""

    def __init__(self, scene, comm, on_progress=None, on_speed_done=None, previous=None, mode_writer=None):
        self.scene, self.comm = scene, comm
        self.mode_writer = mode_writer    # called (model, name, speed index, omega, modes, mode dicts)
        self.on_progress = on_progress or (lambda **kw: None)
        self.on_speed_done = on_speed_done or (lambda study: None)
        self.previous = previous or {}
        self.runs = []
        self.computed = 0           # speeds solved in this run (not taken from `previous`)
        self._snes = {}             # model -> its EquilibriumSolver (one SNES per model, reused across speeds)

    @property
    def failures(self):
        return [s for r in self.runs for s in r.speeds if s.error]

    def run(self):
        scene = self.scene
        n_total = len(scene.models) * len(scene.rotation.speeds)
        done, t_start = 0, time.perf_counter()
        for spec in scene.models:
            prev = self.previous.get(spec.name, {"speeds": {}})
            model = None
            if all(omega in prev["speeds"] for omega in scene.rotation.speeds):
                run = ModelRun(spec.name, spec.type, prev["ndofs"], dict(spec.options), prev["setup_seconds"])
            else:
                t0 = time.perf_counter()
                model = registry.build(spec, scene, self.comm)
                run = ModelRun(spec.name, spec.type, model.ndofs, dict(spec.options), time.perf_counter() - t0)
            self.runs.append(run)
            good_state, good_omega = None, None
            steps = []                       # (signatures, shares) per speed, for mode tracking
            for omega in scene.rotation.speeds:
                if omega in prev["speeds"]:
                    result = prev["speeds"][omega]
                    steps.append((result.signatures, [m["energy_shares"] for m in result.modes]))
                    run.speeds.append(result)
                    done += 1
                    continue
                self.on_progress(index=done + 1, total=n_total, model=spec.name, omega=omega,
                                 elapsed=time.perf_counter() - t_start)
                result = SpeedResult(spec.name, omega)
                self.computed += 1
                try:
                    modes = self._solve_speed(model, omega, good_omega, result)
                    if self.mode_writer:
                        self.mode_writer(model, spec.name, len(run.speeds), omega, modes, result.modes)
                    steps.append((result.signatures, [m["energy_shares"] for m in result.modes]))
                    good_state, good_omega = model.save_state(), omega
                except (EquilibriumError, EigenSolveError, PETSc.Error, ArithmeticError,
                        RuntimeError, ValueError) as e:
                    result.error = f"{type(e).__name__}: {e}".splitlines()[0]
                    if isinstance(e, PETSc.Error):
                        result.error += " | " + traceback.format_exc().strip().splitlines()[-1]
                    model.restore_state(good_state)
                    steps.append(None)
                run.speeds.append(result)
                done += 1
                self.on_speed_done(self)
            run.branches = self._branches(run, steps)
            self.on_speed_done(self)
        return self

    @staticmethod
    def _branches(run, steps):
        """Follow the modes across the speeds (MAC of signatures + optimal assignment) into Campbell branches."""
        out = []
        for b in track(steps):
            pts = []
            for k, j, mac in b.points:
                s = run.speeds[k]
                pts.append({"omega": s.omega, "mode": j + 1, "frequency_rad_s": s.modes[j]["frequency_rad_s"],
                            "mac_to_previous": mac})
            out.append({"branch": b.id + 1, "label": b.label, "label_share": b.share, "points": pts,
                        "low_mac_at_omega": [run.speeds[k].omega for k in b.flags]})
        return out

    def _solve_speed(self, model, omega, previous_omega, result):
        effects = self.scene.effects
        t0 = time.perf_counter()
        if effects.needs_equilibrium(omega):
            if previous_omega:
                # predictor: the equilibrium displacement grows as Ω² to first order
                model.scale_state((omega / previous_omega) ** 2)
            if hasattr(model, "solve_equilibrium"):           # numpy models own their Newton
                eq = model.solve_equilibrium(omega)
            elif effects.geometric_nonlinearity:
                if model not in self._snes:
                    self._snes[model] = EquilibriumSolver(model, self.comm)
                eq = self._snes[model].solve(omega, previous_omega)
            else:
                eq = solve_linear(model, self.comm, omega)
            result.equilibrium = dict(vars(eq))
        else:
            model.reset()                 # Ω = 0 or no prestress asked for: the undeformed state
        t1 = time.perf_counter()
        K, G, M = model.operators(omega)
        t2 = time.perf_counter()
        modeset = solve_modes(K, M, G, nmodes=self.scene.modes,
                              stiffness_quadratic=getattr(model, "stiffness_quadratic", None))
        t3 = time.perf_counter()
        result.solver = {"type": modeset.solver, "iterations": modeset.iterations,
                         "nconv": modeset.nconv, "options": modeset.options}
        modes = modeset.modes
        data = [model.mode_data(m.vector) for m in modes]
        for cluster, R in align_degenerate([m.frequency_rad_s for m in modes], [d[1] for d in data],
                                           [d[2] for d in data]):
            vectors = np.column_stack([modes[i].vector for i in cluster]) @ R
            for c, i in enumerate(cluster):
                modes[i].vector = vectors[:, c]
                data[i] = model.mode_data(modes[i].vector)
        for i, (mode, (shares, signature, _)) in enumerate(zip(modes, data), start=1):
            result.signatures.append(signature)
            family = max(shares, key=shares.get)
            result.modes.append({
                "mode": i, "label": family, "label_share": shares[family], "energy_shares": shares,
                "frequency_rad_s": mode.frequency_rad_s, "frequency_hz": mode.frequency_hz,
                "backward_error": mode.backward_error, "real_part": mode.real_part,
                "flagged": mode.flagged, "condition": mode.condition,
            })
        t4 = time.perf_counter()
        result.seconds = {"equilibrium": t1 - t0, "operators": t2 - t1, "eigen": t3 - t2,
                          "labels": t4 - t3, "total": t4 - t0}
        return modeset.modes
