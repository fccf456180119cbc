"""Accuracy on request: `[output] accuracy = 1e-3` or `rotblade run --accuracy 1e-3`.

For each model of a scene, rotblade climbs a refinement ladder (LADDERS: the resolution doubled
from rung to rung at a fixed degree) and solves the scene's lowest and highest speed — the pilot
speeds — on each rung.  From three successive rungs it estimates, per mode, the discretisation
error of the finest one (Richardson extrapolation with the observed rate, times Roache's safety
factor) and stops at the first rung whose estimate meets the requested relative accuracy for
every reported mode at both pilot speeds.  The full study then runs at that rung, and every mode
at every speed carries its estimate (frequencies.csv `discretisation_error_rad_s`,
`discretisation_error_rel`; results.json, per mode and under "accuracy" per model with the
ladder, its times and the observed rates).

The estimator, per mode (matched between rungs by family and rank: flap 1, flap 2, lag 1, …),
with f1, f2, f3 the frequencies on three successive rungs and r = 2 their refinement ratio:

    p      = log(|f2 − f1| / |f3 − f2|) / log r, clipped to [RATE_MIN, the type's theoretical rate]
             (the theoretical rate where |f3 − f2| is at round-off, ROUNDOFF |f3|)
    f_ext  = f3 + (f3 − f2) / (r^p − 1)                          (Richardson)
    error  = Fs |f3 − f2| / (r^p − 1), at least ROUNDOFF |f3|

which is Roache's grid convergence index (Roache 1994, J. Fluids Eng. 116, 405-413; Roache 1998,
AIAA J. 36, 696-702) with his factors of safety: Fs = 1.25 (SAFETY_FACTOR) where the asymptotic
range is demonstrated — the rate observed on the rungs k−2 … k agrees within RATE_AGREEMENT with
the one on k−3 … k−1 — and Fs = 3 (SAFETY_FACTOR_UNPROVEN) where it is not (the third rung, whose
rate has nothing to agree with, or rates that disagree).  A mode at an intermediate speed takes
the larger relative estimate of its family and rank at the two pilot speeds: a frequency's
square is a bending part plus a centrifugal part whose weights change monotonically with Ω², so
its relative discretisation error lies between the ends' (bench/accuracy_on_request.py checks
it at every speed).

A request the ladder cannot meet is refused (exit 2, `Unreachable`) before its rung is computed:
from the observed rates, the rung needed is predicted; where it lies beyond the ladder's last
rung or needs more memory than this run may use (rotblade.sizing), the one-line message names the
model and the best accuracy reachable.  Without an accuracy nothing here runs.
"""
from dataclasses import dataclass, field
import math
import time

from rotblade import sizing
from rotblade.validate import SceneError, fail, _number

#: Roache's factor of safety for a study of three or more grids with an observed rate, in the
#: asymptotic range (two successive observed rates agree)
SAFETY_FACTOR = 1.25
#: his factor where the asymptotic range is not demonstrated (as for a two-grid study)
SAFETY_FACTOR_UNPROVEN = 3.0
#: two successive observed rates p, p' agree when |p − p'| ≤ RATE_AGREEMENT · p
RATE_AGREEMENT = 0.25
#: the refinement ratio between successive rungs (element size halved)
REFINEMENT_RATIO = 2
#: the lowest rate believed: a slower observed convergence is taken as this (a large estimate)
RATE_MIN = 0.5
#: relative differences of frequencies below this are round-off (Rayleigh-refined eigenvalues of
#: double-precision operators); the estimate is never smaller
ROUNDOFF = 1e-9
#: modes solved on each rung beyond the reported ones, so that a reported mode of a fine rung is
#: found on the coarser ones (whose order of families may differ)
EXTRA_MODES = 4


def relative_accuracy(section, key, value):
    """A requested relative accuracy: a number in (0, 1)."""
    v = _number(section, key, value)
    if not 0.0 < v < 1.0:
        fail(section, key, value, "must be a relative accuracy, a number in (0, 1), e.g. 1e-3")
    return v


@dataclass(frozen=True)
class Ladder:
    """The rungs of one model type: resolution `base * 2^k` (k = 0 … rungs − 1) at a fixed degree."""
    degree: int = None          # the default degree (None: the type has none); the scene's wins
    rungs: int = 8

    def rate(self, mtype, degree):
        """The theoretical rate of a frequency's error in h (tests/test_beams_convergence.py)."""
        if mtype in ("solid3d", "plate", "gebt"):
            return 2.0 * degree              # conforming Galerkin eigenvalue: O(h^(2p))
        if mtype in ("ancf_elastic_line", "ancf_elastic_line_hr"):
            return 4.0                       # Hermite bending (O(h²) where shear-locked)
        return 2.0                           # ANCF continuum beam and plate: linear director


LADDERS = {
    "gebt": Ladder(degree=3, rungs=8),               # 1 … 128 elements
    "ancf_continuum": Ladder(rungs=6),               # 5 … 160 elements
    "ancf_elastic_line": Ladder(rungs=6),
    "ancf_elastic_line_hr": Ladder(rungs=6),
    "ancf_plate": Ladder(rungs=6),
    "solid3d": Ladder(degree=2, rungs=5),            # (n, 1, 1) … 16 (n, 1, 1), n ≈ L / 4w
    "plate": Ladder(degree=2, rungs=6),              # (n, 1) … 32 (n, 1), n ≈ L / 4w
}
BEAM_BASE = {"gebt": 1}
ANCF_BASE = 5


def base_resolution(mtype, blade):
    """Rung 0: beams 1 (GEBT) or 5 (ANCF) elements; the solid and plate one element across the
    section and elements along the span about four times as long as the width (at least 2)."""
    if mtype in ("solid3d", "plate"):
        n = max(2, round(blade.length / (4.0 * blade.width)))
        return (n, 1, 1) if mtype == "solid3d" else (n, 1)
    return BEAM_BASE.get(mtype, ANCF_BASE)


def rung_options(mtype, spec_options, blade, k, degree):
    base = base_resolution(mtype, blade)
    scale = REFINEMENT_RATIO ** k
    res = tuple(n * scale for n in base) if isinstance(base, tuple) else base * scale
    opts = {**spec_options, "resolution": res}
    if degree is not None:
        opts["degree"] = degree
    return opts


def describe(mtype, opts):
    """"Q2 52x4x4", "p2 8 el.", "20 el." (docs/vocabulary.md, case)."""
    res = opts["resolution"]
    if isinstance(res, tuple):
        return f"Q{opts['degree']} " + "x".join(str(n) for n in res)
    return (f"p{opts['degree']} " if "degree" in opts else "") + f"{res} el."


def family_keys(modes):
    """(family, rank) of each mode of a list in ascending frequency: ("flap", 1), ("lag", 1), …"""
    seen, keys = {}, []
    for m in modes:
        seen[str(m.label)] = seen.get(str(m.label), 0) + 1
        keys.append((str(m.label), seen[str(m.label)]))
    return keys


def key_name(key):
    return f"{key[0]} {key[1]}"


@dataclass
class Rung:
    index: int
    options: dict
    ndofs: int
    seconds: float
    frequencies: dict          # {omega: {(family, rank): frequency_rad_s}}
    reported: dict             # {omega: [(family, rank) of the first `modes` modes]}


@dataclass
class Estimate:
    frequency_rad_s: float
    extrapolated_rad_s: float
    error_rad_s: float
    rate: float
    rate_source: str           # "observed", "clipped to minimum", "clipped to theory", "round-off"
    safety_factor: float = SAFETY_FACTOR

    @property
    def relative(self):
        return self.error_rad_s / self.frequency_rad_s if self.frequency_rad_s else math.inf


def estimate(f1, f2, f3, theory, r=REFINEMENT_RATIO, previous_rate=None):
    """The discretisation error of f3 from three rungs (the module doc); `previous_rate`, the rate
    observed one rung coarser (None: none), decides the factor of safety."""
    d1, d2 = abs(f2 - f1), abs(f3 - f2)
    floor = ROUNDOFF * abs(f3)
    if d2 <= floor:
        p, source = theory, "round-off"
    elif d1 <= floor:
        p, source = RATE_MIN, "clipped to minimum"        # converging from round-off: not believed
    else:
        p = math.log(d1 / d2) / math.log(r)
        source = "observed"
        if p < RATE_MIN:
            p, source = RATE_MIN, "clipped to minimum"
        elif p > theory:
            p, source = theory, "clipped to theory"
    denom = r ** p - 1.0
    proven = previous_rate is not None and abs(p - previous_rate) <= RATE_AGREEMENT * p
    safety = SAFETY_FACTOR if proven else SAFETY_FACTOR_UNPROVEN
    return Estimate(f3, f3 + (f3 - f2) / denom, max(safety * d2 / denom, floor), p, source, safety)


class Unreachable(SceneError):
    """A requested accuracy the ladder cannot deliver (exit 2); the message is one line."""


@dataclass
class Choice:
    """What the ladder chose for one model: its options, the estimates at the pilot speeds and the
    ladder climbed (results.json "accuracy")."""
    name: str
    type: str
    requested: float
    options: dict
    ndofs: int
    pilots: tuple
    estimates: dict                   # {omega: {(family, rank): Estimate}} of the chosen rung
    rungs: list = field(default_factory=list)
    seconds: float = 0.0

    def relative(self, key):
        """The larger relative estimate of (family, rank) at the pilot speeds, or None."""
        rel = [e[key].relative for e in self.estimates.values() if key in e]
        return max(rel) if rel else None

    worst_case: tuple = (0.0, None, None)      # (relative estimate, key, omega) of the worst case

    def worst(self):
        """(relative estimate, key, omega) of the worst mode the request was checked on (LadderRun.cases)."""
        return self.worst_case

    def record(self):
        rel, key, omega = self.worst()
        return {"requested": self.requested, "chosen": {k: list(v) if isinstance(v, tuple) else v
                                                        for k, v in self.options.items()},
                "case": describe(self.type, self.options), "ndofs": self.ndofs,
                "pilot_speeds": list(self.pilots),
                "refinement_ratio": REFINEMENT_RATIO,
                "worst_estimate_rel": rel, "worst_mode": key and key_name(key), "worst_at_omega": omega,
                "choosing_seconds": self.seconds,
                "ladder": [{"rung": g.index, "case": describe(self.type, g.options), "ndofs": g.ndofs,
                            "seconds": g.seconds} for g in self.rungs],
                "estimates": [{"omega": w, "mode": key_name(k), "frequency_rad_s": e.frequency_rad_s,
                               "extrapolated_rad_s": e.extrapolated_rad_s, "error_rad_s": e.error_rad_s,
                               "error_rel": e.relative, "rate": e.rate, "rate_source": e.rate_source,
                               "safety_factor": e.safety_factor}
                              for w, ests in self.estimates.items() for k, e in ests.items()]}

    def line(self):
        """One line for the terminal."""
        rel, key, omega = self.worst()
        return (f"{self.name}: accuracy {self.requested:g} -> {describe(self.type, self.options)} "
                f"({self.ndofs} DOFs), estimated worst error {rel:.2g} ({key and key_name(key)} at "
                f"Ω = {omega:.4g} rad/s), chosen in {self.seconds:.1f} s over {len(self.rungs)} rungs")


def pilot_speeds(speeds):
    """The scene's lowest and highest speed (one if they are the same)."""
    return tuple(sorted({min(speeds), max(speeds)}))


class LadderRun:
    """One model's ladder, its rungs computed on demand and kept (the bench reads several requested
    accuracies off one ladder; a request walks it exactly as `choose` does)."""

    def __init__(self, spec, scene, comm, modes=None, pilots=None, available=None):
        self.spec, self.scene, self.comm = spec, scene, comm
        if spec.type not in LADDERS:        # a type registered without one (docs/architecture.md)
            raise Unreachable(f"[model] {spec.name!r} ({spec.type}): no refinement ladder for this type, so no "
                              f"accuracy on request; types with one: {', '.join(LADDERS)}")
        self.ladder = LADDERS[spec.type]
        self.degree = spec.options.get("degree", self.ladder.degree)
        self.theory = self.ladder.rate(spec.type, self.degree)
        self.modes = modes or scene.modes
        self.pilots = pilots or pilot_speeds(scene.rotation.speeds)
        self.rungs = []
        self._available = available

    def options(self, k):
        return rung_options(self.spec.type, self.spec.options, self.scene.blade, k, self.degree)

    def size(self, k):
        return sizing.estimate(self.spec.type, self.options(k), self.scene.effects, self.pilots,
                               self.modes + EXTRA_MODES)

    def available(self):
        if self._available is None:
            self._available = sizing.available()
        return self._available

    def fits(self, k):
        """None if rung k fits the ladder and the memory, else why not."""
        if k >= self.ladder.rungs:
            return f"the ladder ends at {describe(self.spec.type, self.options(self.ladder.rungs - 1))}"
        size, avail = self.size(k), self.available()
        if size.memory > avail.node or size.address_space > avail.process:
            return (f"{describe(self.spec.type, self.options(k))} ({sizing.human_count(size.ndofs)} DOFs) "
                    f"needs ~{sizing.human_bytes(size.memory)}, more than the "
                    f"{sizing.human_bytes(min(avail.node, avail.process))} available")
        return None

    def rung(self, k):
        while len(self.rungs) <= k:
            self.rungs.append(self._compute(len(self.rungs)))
        return self.rungs[k]

    def _compute(self, k):
        from rotblade import registry
        from rotblade.scene import ModelSpec
        from rotblade.study import modes_at
        opts = self.options(k)
        t0 = time.perf_counter()
        model = registry.build(ModelSpec(self.spec.name, self.spec.type, opts), self.scene, self.comm)
        size = self.size(k)
        nmodes = min(self.modes + EXTRA_MODES, size.max_modes)
        results = modes_at(model, self.pilots, nmodes)
        ndofs = model.ndofs
        model.destroy()                      # every model's (models/interface.py): its matrices now
        del model
        freqs, reported = {}, {}
        for omega, modes in zip(self.pilots, results):
            keys = family_keys(modes)
            freqs[omega] = {key: m.frequency_rad_s for key, m in zip(keys, modes)}
            reported[omega] = keys[:self.modes]
        return Rung(k, opts, ndofs, time.perf_counter() - t0, freqs, reported)

    def estimates(self, k):
        """{omega: {key: Estimate}} of rung k (k ≥ 2) for every key found on rungs k−2 … k, each with
        the rate observed on k−3 … k−1 (where there is one) to judge the asymptotic range."""
        previous = self.estimates(k - 1) if k >= 3 else {}
        a, b, c = (self.rung(j) for j in (k - 2, k - 1, k))
        out = {}
        for omega in self.pilots:
            out[omega] = {}
            for key, f3 in c.frequencies[omega].items():
                if key in a.frequencies[omega] and key in b.frequencies[omega]:
                    before = previous.get(omega, {}).get(key)
                    out[omega][key] = estimate(a.frequencies[omega][key], b.frequencies[omega][key], f3,
                                               self.theory, previous_rate=before and before.rate)
        return out

    def reported(self, k):
        """The (family, rank) reported at either pilot speed on rung k."""
        keys = []
        for omega in self.pilots:
            keys += [key for key in self.rung(k).reported[omega] if key not in keys]
        return keys

    def cases(self, k, ests):
        """(key, omega, Estimate or None) that the request must meet on rung k: each mode reported at
        either pilot speed, at both pilot speeds where it has an estimate (a mode in between takes the
        larger, Choice.relative); None where a mode reported there was not found on the coarser rungs."""
        for key in self.reported(k):
            for omega in self.pilots:
                e = ests[omega].get(key)
                if e is not None or key in self.rung(k).reported[omega]:
                    yield key, omega, e

    def worst(self, k, ests):
        """The worst relative estimate of rung k (a mode without one counts as infinitely wrong) and its
        (key, omega, Estimate)."""
        return max(((math.inf if e is None else e.relative, key, omega, e) for key, omega, e in self.cases(k, ests)),
                   key=lambda t: t[0], default=(0.0, None, None, None))

    def choose(self, accuracy):
        """The Choice for `accuracy`, or raise Unreachable.  The ladder is climbed while its next rung
        fits; once three rungs give a trustworthy estimate (every reported mode found on all three,
        no rate clipped to RATE_MIN), the rung needed is predicted from the observed rates and a
        request whose rung cannot be had is refused before the rungs in between are computed."""
        name = f"[model] {self.spec.name!r} ({self.spec.type})"
        k, last = 0, None                 # last: (rung, estimates) of the finest rung estimated
        while True:
            why = self.fits(k)
            if why:
                raise Unreachable(self._refusal(name, accuracy, k, why, last))
            self.rung(k)
            if k >= 2:
                ests = self.estimates(k)
                last = (k, ests)
                rel, key, omega, e = self.worst(k, ests)
                if rel <= accuracy:
                    used = self.rungs[:k + 1]
                    # the cost of the choice: its rungs' time (also when read off a kept ladder)
                    return Choice(self.spec.name, self.spec.type, accuracy, self.rungs[k].options,
                                  self.rungs[k].ndofs, self.pilots, ests, used, sum(g.seconds for g in used),
                                  (rel, key, omega))
                if self._trustworthy(k, ests):
                    for j in range(k + 1, k + self._rungs_needed(k, ests, accuracy) + 1):
                        why = self.fits(j)
                        if why:
                            raise Unreachable(self._refusal(name, accuracy, j, why, last))
            k += 1

    def _trustworthy(self, k, ests):
        return all(e is not None and e.rate_source != "clipped to minimum" for _, _, e in self.cases(k, ests))

    def _rungs_needed(self, k, ests, accuracy):
        """Further rungs the worst reported mode needs at its rate (at least one)."""
        need = 1
        for _, _, e in self.cases(k, ests):
            if e.relative > accuracy:
                need = max(need, math.ceil(math.log(e.relative / accuracy)
                                           / (e.rate * math.log(REFINEMENT_RATIO)) - 1e-9))
        return need

    def _refusal(self, name, accuracy, j, why, last):
        """The one line: the rung needed, why it cannot be had, and the best accuracy reachable —
        extrapolated at the observed rates to the finest rung that can be had, or the estimate of
        the finest rung computed where the estimate is not yet trustworthy."""
        if last is None:
            return (f"{name}: accuracy {accuracy:g} cannot be estimated: three rungs are needed and {why}")
        k, ests = last
        reachable = j - 1
        if self._trustworthy(k, ests):
            best = max(max(e.relative / REFINEMENT_RATIO ** (e.rate * (reachable - k)), ROUNDOFF)
                       for _, _, e in self.cases(k, ests))
        else:
            best, reachable = self.worst(k, ests)[0], k
        return (f"{name}: accuracy {accuracy:g} needs {describe(self.spec.type, self.options(j))} or finer, "
                f"but {why}; best reachable ≈ {best:.2g} (at {describe(self.spec.type, self.options(reachable))}, "
                "from the observed rates)")


def choose(scene, comm, accuracy=None):
    """A Choice per model of the scene for its requested accuracy (scene.accuracy unless given),
    raising Unreachable for the first model that cannot meet it."""
    accuracy = accuracy or scene.accuracy
    return [LadderRun(spec, scene, comm).choose(accuracy) for spec in scene.models]


def chosen_scene(scene, choices):
    """The scene with each model at its chosen rung."""
    import dataclasses
    from rotblade.scene import ModelSpec
    models = [ModelSpec(spec.name, spec.type, dict(c.options)) for spec, c in zip(scene.models, choices)]
    return dataclasses.replace(scene, models=models)


def annotate(study, choices):
    """Give every solved speed of the study its modes' estimated discretisation errors [rad/s]
    (SpeedResult.discretisation_errors; None for a mode whose family and rank the pilot speeds
    did not have)."""
    by_name = {c.name: c for c in choices}
    for run in study.runs:
        c = by_name.get(run.name)
        if c is None:
            continue
        for s in run.speeds:
            if s.discretisation_errors is not None or s.error:
                continue
            errs = []
            for m, key in zip(s.modes, family_keys(s.modes)):
                rel = c.relative(key)
                errs.append(None if rel is None else rel * m.frequency_rad_s)
            s.discretisation_errors = errs


def record(choices):
    """results.json "accuracy": the request and, per model, what was chosen and why."""
    return {"requested": choices[0].requested if choices else None,
            "safety_factors": {"asymptotic": SAFETY_FACTOR, "not_demonstrated": SAFETY_FACTOR_UNPROVEN},
            "rate_agreement": RATE_AGREEMENT, "refinement_ratio": REFINEMENT_RATIO,
            "models": {c.name: c.record() for c in choices}}
