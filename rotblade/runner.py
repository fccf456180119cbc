"""Run one validated scene into an output folder: results after every speed, Campbell diagrams,
mode shapes on request, the table on the terminal (used by `rotblade run` and `rotblade batch`)."""
import os
import sys
import time


def error_line(msg):
    """One line on stderr, as every message of rotblade's command line."""
    print(f"rotblade: {msg}", file=sys.stderr)



def amg_shift_conflicts(scene):
    """One message per model of the scene that solves by AMG (linear_solver = "amg") with Coriolis at some
    speed while the PETSc options in force put the PEP's target off 0: the AMG path's CG needs the
    symmetric P(0) = K, and P(σ) = K + σG + σ²M is not (solvers/eigen.py).  `rotblade run` and each scene
    of `rotblade batch` refuse these before anything is computed (in the command line's options)."""
    amg = [m for m in scene.models if m.options.get("linear_solver") == "amg"]
    if not amg or not any(scene.effects.needs_gyroscopic(w) for w in scene.rotation.speeds):
        return []
    from petsc4py import PETSc
    from rotblade.models.fem import FiniteElementModel
    from rotblade.solvers.eigen import symmetric_krylov_shift_conflict
    if not symmetric_krylov_shift_conflict(FiniteElementModel.EIGEN_OPTIONS["amg"]):
        return []
    target = PETSc.Options().getString("pep_target")
    return [f"[model] {m.name}: linear_solver = \"amg\" solves the shift-and-invert by CG, which needs the "
            f"symmetric P(0) = K; with -pep_target {target} it factors P(σ) = K + σG + σ²M, which the Coriolis "
            f"matrix makes non-symmetric: use linear_solver = \"direct\" or -pep_target 0" for m in amg]


class Progress:
    """One line on a terminal (stderr), overwritten at every speed and cleared at the end; nothing
    at all where stderr is not a terminal (a log file, a pipe) or on ranks other than 0."""

    def __init__(self, enabled):
        self.enabled = enabled and sys.stderr.isatty()
        self.shown = 0

    @staticmethod
    def _width():
        try:
            columns = os.get_terminal_size(sys.stderr.fileno()).columns
        except OSError:
            columns = 0
        return max(columns - 1, 20) if columns > 0 else 79      # 0: a terminal that does not say

    def __call__(self, index, total, model, omega, elapsed):
        if not self.enabled:
            return
        eta = f"~{elapsed / (index - 1) * (total - index + 1):.0f} s" if index > 1 else "?"
        text = (f"speed {index}/{total}  {model}  Ω = {omega:.4g} rad/s  elapsed {elapsed:.1f} s"
                f"  remaining {eta}")[:self._width()]      # longer than the terminal, it would wrap
        print("\r" + text.ljust(self.shown), end="", file=sys.stderr, flush=True)
        self.shown = len(text)

    def clear(self):
        if self.enabled and self.shown:
            print("\r" + " " * self.shown + "\r", end="", file=sys.stderr, flush=True)
            self.shown = 0


def execute(scene, out, quiet=False, resume=False, modes_out=None, table=False):
    """Run a validated scene into folder `out`: results after every speed, then Campbell diagrams,
    then (unless `quiet`) the summary on the terminal, or with `table` every mode at every speed.

    With `resume`, speeds already in out/results.json for this very scene (same content hash)
    are kept, as far as the files check out (report.read_previous), and the sweep continues at
    the first speed not yet written."""
    from mpi4py import MPI
    from rotblade import compat, report
    from rotblade.solvers.options import user_options
    from rotblade.study import Study, describe_instability
    comm = MPI.COMM_WORLD
    rank0 = comm.rank == 0
    t_start = time.perf_counter()
    from rotblade.limits import regime_warnings, strain_warnings
    warnings = regime_warnings(scene)
    extra = {"versions": compat.versions(), "mpi_size": comm.size,
             "petsc_options": user_options(), "command_line": sys.argv, "warnings": warnings}
    if rank0:
        for w in warnings:                  # a known limitation in this regime: said before computing
            error_line(f"warning: {w}")
    progress = Progress(rank0 and not quiet)
    choices = None
    if scene.accuracy:                      # rotblade.accuracy: each model's rung, before anything is written
        from rotblade import accuracy
        choices = accuracy.choose(scene, comm)
        scene = accuracy.chosen_scene(scene, choices)
        extra["accuracy"] = accuracy.record(choices)
        if rank0 and not quiet:
            for c in choices:
                print(c.line(), flush=True)

    def write(study, end=None):
        """After every speed: its rows appended, results.json at checkpoints (report.ResultsWriter);
        `end` "finish" or "interrupted" closes the sweep."""
        if choices:
            accuracy.annotate(study, choices)
        if rank0:
            extra["wall_seconds"] = time.perf_counter() - t_start
            extra["warnings"] = warnings + strain_warnings(study.runs)
            getattr(results, end or "speed_done")(study)

    previous = report.read_previous(out, scene.hash) if resume else None
    results = report.ResultsWriter(out, extra, previous) if rank0 else None
    shapes = writer = None
    if modes_out:
        from rotblade.modeshapes import ModeShapeWriter, plot_modes
        from rotblade.paths import model_file
        shapes = ModeShapeWriter(modes_out, comm)
        pic = min(scene.rotation.speeds, key=lambda w: abs(w - scene.rotation.reference_speed))

        def write_modes(model, name, k, omega, modes):
            shapes(model, name, k, omega, modes)
            if omega == pic:
                plot_modes(model, name, omega, modes, model_file(modes_out, name, "_modes.png"))
        writer = write_modes
    study = Study(scene, comm, on_progress=progress, on_speed_done=write,
                  previous=previous and previous.speeds, mode_writer=writer)
    try:
        study.run()
    except BaseException:
        write(study, "interrupted")
        raise
    finally:
        progress.clear()
        if writer:
            shapes.close()
    write(study, "finish")
    if rank0:
        for problem in report.write_campbell(study, out):
            error_line(f"Campbell diagram not drawn: {problem}")
        if not quiet:
            if table:
                report.print_table(study, sys.stdout)
            else:
                print(report.summary(study, paper_reference=report.paper_reference(scene)))
            print(f"\nwrote {out / 'frequencies.csv'} (every mode at every speed), {out / 'results.json'}, "
                  f"{out / 'campbell.csv'} and the Campbell diagrams {out / 'campbell*.png'}")
        for w in strain_warnings(study.runs):       # the computed equilibria beyond small strain
            error_line(f"warning: {w}")
        for f in study.failures:
            error_line(f"{f.model} at Ω = {f.omega:.6g} rad/s failed: {f.error}")
        for speed, modes in study.instabilities:
            error_line(describe_instability(speed, modes))
    return study
