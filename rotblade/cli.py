"""rotblade's command line.

    rotblade run [SCENE] [--out DIR] [--modes-out DIR] [--table] [--quiet] [--force] [PETSc/SLEPc options]
    rotblade batch SCENE... --out DIR [--quiet] [--force] [PETSc/SLEPc options]
    rotblade tables [--out DIR]
    rotblade --version

Tokens with a single leading dash (-pep_type linear, -eps_view,
-equilibrium_snes_monitor) are PETSc/SLEPc options; they override rotblade's
defaults, and one that no solver of the run read is reported at the end.  A
single-dash spelling of rotblade's own flags (-out, -quiet, ...) is refused.

Exit status: 0 all speeds solved and every mode stable; 1 some speed failed (the
others are written) or has unstable modes (all written; one line per such speed on
stderr, "gebt at Ω = 81.06 rad/s: 1 unstable mode (1 divergent), growth rates 76.6
1/s", and frequencies.csv says "divergent" or "flutter"
in its stability column); 2 bad input (one line naming key, value and what is
allowed; nothing written), including a scene whose models need more memory than the
machine has (the estimate is in the message; --force runs it anyway) or more modes
than a model can deliver; 3 an output folder cannot be written (checked before
anything is computed); 130 interrupted (Ctrl-C; what was written stays, `rotblade
batch` resumes).
"""
import argparse
import sys
import time
from pathlib import Path

from rotblade.paths import EXIT_NOT_WRITABLE
from rotblade.runner import error_line as _error

EXIT_INTERRUPTED = 130

RUN_EPILOG = """\
PETSc/SLEPc options: every token with a single leading dash, and the value after it, goes to
PETSc/SLEPc and overrides rotblade's defaults; the eigen solvers read -eps_*, -pep_*, -st_*,
the equilibrium SNES -equilibrium_*.  An option no solver read is reported at the end.
  example:  rotblade run s.toml -pep_type linear -eps_view
            rotblade run s.toml -equilibrium_snes_monitor

exit status: 0 all speeds solved, 1 a speed failed (the others are written), 2 bad input,
3 an output folder cannot be written, 130 interrupted (results.json keeps the finished speeds)
"""


def split_petsc_options(argv):
    """Separate PETSc options (-name [value]) from rotblade's own arguments (--name, positionals)."""
    own, petsc = [], []
    i = 0
    while i < len(argv):
        tok = argv[i]
        if tok.startswith("-") and not tok.startswith("--") and tok not in ("-h",) and len(tok) > 1 \
                and not _is_number(tok):
            petsc.append(tok)
            if i + 1 < len(argv) and (not argv[i + 1].startswith("-") or _is_number(argv[i + 1])):
                petsc.append(argv[i + 1])
                i += 1
        else:
            own.append(tok)
        i += 1
    return own, petsc


def _number_or_text(tok):
    """A command-line value as the number it spells, else the text (for a one-line SceneError)."""
    try:
        return float(tok)
    except ValueError:
        return tok


def _is_number(tok):
    try:
        float(tok)
        return True
    except ValueError:
        return False


def _parser():
    from rotblade import __version__
    # allow_abbrev=False everywhere: --modes=3 must not be read as --modes-out 3
    p = argparse.ArgumentParser(prog="rotblade", description="Natural frequencies of rotating blades.",
                                allow_abbrev=False)
    p.add_argument("--version", action="version", version=f"rotblade {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scene (default: scenes/maqueda2007.toml)", allow_abbrev=False,
                         epilog=RUN_EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    run.add_argument("scene", nargs="?", help="TOML scene file")
    run.add_argument("--out", help="output directory (default: the scene's [output] directory)")
    run.add_argument("--quiet", action="store_true", help="no progress, no summary")
    run.add_argument("--table", action="store_true",
                     help="print every mode at every speed instead of the summary (frequencies.csv has them too)")
    run.add_argument("--force", action="store_true",
                     help="run even where the memory estimate exceeds what the machine has")
    run.add_argument("--accuracy", metavar="REL",
                     help="relative accuracy asked of every reported mode (e.g. 1e-3): each model's resolution "
                          "is chosen to meet it, and each frequency is reported with its estimated "
                          "discretisation error (overrides the scene's [output] accuracy)")
    run.add_argument("--modes-out", help="write every mode shape (XDMF/VTX for the solid, VTK for beams) "
                                         "and a PNG of the first four at the reference speed into this folder")
    bat = sub.add_parser("batch", help="run many scenes, each into its own folder; resumable", allow_abbrev=False)
    bat.add_argument("scenes", nargs="+", help="TOML scene files")
    bat.add_argument("--out", required=True, help="output directory (one folder per scene, manifest.json)")
    bat.add_argument("--quiet", action="store_true", help="no per-scene tables")
    bat.add_argument("--force", action="store_true",
                     help="run even where the memory estimate exceeds what the machine has")
    ben = sub.add_parser("bench", help="measurements of bench/ (from a checkout)", allow_abbrev=False)
    ben.add_argument("what", choices=["accuracy"], help="accuracy: every model's error against time")
    ben.add_argument("--out", default=None, help="output directory (default: docs/results of the checkout)")
    tab = sub.add_parser("tables", help="reproduce Tables 2-5 of Maqueda, Bauchau & Shabana (2007)",
                         allow_abbrev=False)
    tab.add_argument("--out", default="out", help="output directory for tables.csv and tables.md")
    tab.add_argument("--quiet", action="store_true", help="no table on the terminal")
    return p


def _own_flags(parser):
    """Every --flag of the parser and of its subcommands, without the dashes."""
    flags = set()
    for action in parser._actions:
        flags.update(o[2:] for o in action.option_strings if o.startswith("--"))
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                flags |= _own_flags(sub)
    return flags


def lookalike(petsc_args, flags):
    """The first single-dash token that is one of rotblade's own --flags (-out, -modes-out,
    -modes_out, -quiet=1), and the flag meant, or None."""
    for tok in petsc_args:
        if tok.startswith("-") and not _is_number(tok):
            name = tok[1:].split("=", 1)[0]
            for candidate in (name, name.replace("_", "-")):
                if candidate in flags:
                    return tok, "--" + candidate
    return None


def _mpi_size():
    """The MPI job's size, without starting MPI where rotblade did not (bad input never starts it)."""
    MPI = sys.modules.get("mpi4py.MPI")
    if MPI is None or not MPI.Is_initialized() or MPI.Is_finalized():
        return 1
    return MPI.COMM_WORLD.size


def _abort_job(code):
    """In a job of more than one rank, end every rank now: a rank that stops alone leaves the
    others waiting in a collective for ever."""
    if _mpi_size() > 1:
        sys.stdout.flush()
        sys.stderr.flush()
        sys.modules["mpi4py.MPI"].COMM_WORLD.Abort(code)


def _rank0():
    MPI = sys.modules.get("mpi4py.MPI")
    return MPI is None or not MPI.Is_initialized() or MPI.COMM_WORLD.rank == 0


def main(argv=None):
    try:
        return _main(argv)
    except KeyboardInterrupt:
        if _rank0():
            _error(_interrupted.get("hint") or "interrupted")
        _abort_job(EXIT_INTERRUPTED)
        return EXIT_INTERRUPTED
    except Exception as e:
        if _mpi_size() > 1:
            MPI = sys.modules["mpi4py.MPI"]
            first = (str(e).splitlines() or [""])[0]
            _error(f"rank {MPI.COMM_WORLD.rank} of {MPI.COMM_WORLD.size}: {type(e).__name__}: {first}; "
                   "aborting the MPI job")
            _abort_job(1)
        raise


#: what to tell on Ctrl-C, set by the command as it goes
_interrupted = {}


def _main(argv=None):
    import logging
    logging.getLogger().setLevel(logging.WARNING)    # the JIT's C-compiler log is INFO noise
    argv = list(sys.argv[1:] if argv is None else argv)
    own, petsc_args = split_petsc_options(argv)
    parser = _parser()
    look = lookalike(petsc_args, _own_flags(parser))
    if look:
        _error(f"{look[0]}: not a rotblade option (single-dash tokens go to PETSc/SLEPc); "
               f"did you mean {look[1]}?")
        return 2
    _interrupted.clear()
    args = parser.parse_args(own)
    if args.command in ("run", "tables", "batch"):
        from rotblade.models.beams.compiled import setting_error
        if setting_error():
            if _rank0():
                _error(setting_error())
            return 2
    from rotblade import interrupt
    interrupt.install()
    if args.command == "run":
        return run(args, petsc_args)
    if args.command == "tables":
        return tables(args, petsc_args)
    if args.command == "bench":
        import runpy
        bench = Path(__file__).resolve().parent.parent / "bench" / f"{args.what}.py"
        if not bench.exists():
            _error(f"bench {args.what}: {bench} not found (bench/ ships with the source checkout)")
            return 2
        mod = runpy.run_path(str(bench))
        return mod["main"](["--out", args.out] if args.out else [])
    if args.command == "batch":
        from mpi4py import MPI
        from rotblade.batch import batch
        from rotblade.solvers.options import command_line_options
        out = Path(args.out)
        if not _petsc_types_ok(petsc_args):
            return 2
        if not _writable([out], MPI.COMM_WORLD):
            return EXIT_NOT_WRITABLE
        _interrupted["hint"] = (f"interrupted; {out / 'manifest.json'} keeps what is done: run the same "
                                "rotblade batch command again to resume")
        with command_line_options(petsc_args) as given:
            status = batch(args.scenes, out, petsc_args, quiet=args.quiet, force=args.force)
            warn_unused(given)
        return status
    return 2


def _writable(folders, comm=None):
    """Check the output folders before anything is computed; False (after one line) if one cannot
    be written."""
    from rotblade.paths import NotWritable, check_output_folders
    try:
        check_output_folders(folders, comm)
    except NotWritable as e:
        if comm is None or comm.rank == 0:
            _error(str(e))
        return False
    return True


def _petsc_types_ok(petsc_args):
    """False (after one line per option) if a PETSc/SLEPc option names a solver type that does not exist
    (-st_pc_type nonsense): bad input, refused before anything is computed.  Checked: the command line's
    options and those PETSc read at start-up (the PETSC_OPTIONS variable, a .petscrc file)."""
    from petsc4py import PETSc
    from rotblade.solvers.eigen import SYMMETRIC_ONLY, nonsymmetric_shift_conflicts
    from rotblade.solvers.options import command_line_options, invalid_numbers, invalid_types
    with command_line_options(petsc_args) as given:
        names = sorted(PETSc.Options().getAll())                  # the command line's `given` among them
        bad, not_numbers = invalid_types(names), invalid_numbers(names)
        conflicts = nonsymmetric_shift_conflicts() if not not_numbers else []
    where = lambda name: "" if name in given else " (from PETSC_OPTIONS or a PETSc options file)"  # noqa: E731
    for name, value, what, allowed in bad if _rank0() else ():
        _error(f"PETSc option -{name} {value}{where(name)}: not a {what}; one of {', '.join(allowed)}")
    for name, value, what in not_numbers if _rank0() else ():
        _error(f"PETSc option -{name} {value}{where(name)}: not {what}")
    for name, value, target in conflicts if _rank0() else ():
        _error(f"PETSc option -{name} {value}{where(name)}: needs a symmetric matrix, and with -pep_target "
               f"{target} the shift-and-invert factors P(σ) = K + σG + σ²M, which the Coriolis matrix makes "
               f"non-symmetric; use {SYMMETRIC_ONLY[name][1]} (the default there) or -pep_target 0")
    return not bad and not not_numbers and not conflicts


def _amg_shift_ok(scene, petsc_args):
    """False (after one line per model) if the scene asks the AMG path for a PEP target off 0
    (runner.amg_shift_conflicts): refused before anything is computed, instead of failing at every speed."""
    from rotblade.runner import amg_shift_conflicts
    from rotblade.solvers.options import command_line_options
    with command_line_options(petsc_args):
        conflicts = amg_shift_conflicts(scene)
    for line in conflicts if _rank0() else ():
        _error(line)
    return not conflicts


def warn_unused(names):
    """One warning line per PETSc/SLEPc option of the command line that no solver read."""
    from petsc4py import PETSc
    from rotblade.solvers.options import unused_options
    if not _rank0():
        return
    given = PETSc.Options().getAll()
    for name in unused_options(names):
        value = given.get(name)
        shown = f"-{name}" + (f" {value}" if value not in (None, "") else "")
        _error(f"warning: PETSc option {shown} was not used: no solver of this run reads it "
               "(a typo, or a solver this scene does not configure)")


def tables(args, petsc_args):
    """Every cell of Tables 2-5 beside the paper's value: DIR/tables.csv and DIR/tables.md."""
    import csv
    import io
    from rotblade import report, tables as study
    from rotblade.solvers.options import command_line_options
    out = Path(args.out)
    if not _petsc_types_ok(petsc_args):
        return 2
    if not _writable([out]):
        return EXIT_NOT_WRITABLE
    t0 = time.perf_counter()
    timings = {}
    with command_line_options(petsc_args) as given:
        try:
            rows = study.compute_cells(timings=timings)
        except study.TablesError as e:
            _error(str(e))
            return 1
        warn_unused(given)
    seconds = time.perf_counter() - t0
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(study.COLUMNS)
    for r in rows:
        w.writerow([repr(x) if isinstance(x, float) else x for x in r])
    md = study.markdown(rows)
    report.atomic_write(out / "tables.csv", buf.getvalue())
    report.atomic_write(out / "tables.md", md + "\n")
    if not args.quiet:
        print(md)
        print(f"\nTables 2-5: {len(rows)} cells in {seconds:.2f} s "
              f"({', '.join(f'{k} {v:.2f} s' for k, v in timings.items())}); "
              f"wrote {out / 'tables.csv'} and {out / 'tables.md'}")
    return 0


def run(args, petsc_args):
    from rotblade import runner, scene as scenes
    try:
        scene = scenes.load(args.scene or scenes.default_scene_path(), force=args.force)
        if args.accuracy is not None:
            import dataclasses
            from rotblade.accuracy import relative_accuracy
            try:
                value = relative_accuracy("output", "accuracy", _number_or_text(args.accuracy))
            except scenes.SceneError as e:          # the flag's name, not the scene key's
                raise scenes.SceneError("--accuracy" + str(e)[len("[output] accuracy"):]) from None
            scene = dataclasses.replace(scene, accuracy=value)
    except scenes.SceneError as e:
        _error(str(e))
        return 2
    # MPI/PETSc enter only now: bad input never pays for their start-up
    from mpi4py import MPI
    out = Path(args.out or scene.output_directory)
    modes_out = args.modes_out and Path(args.modes_out)
    if not _petsc_types_ok(petsc_args) or not _amg_shift_ok(scene, petsc_args):
        return 2
    if not _writable([out, modes_out], MPI.COMM_WORLD):
        return EXIT_NOT_WRITABLE
    results = out / "results.json"
    _interrupted["hint"] = (f"interrupted; {results} keeps the speeds finished so far (rotblade run "
                            "starts a sweep again; rotblade batch resumes one where it stopped)")
    from rotblade.solvers.options import command_line_options
    from rotblade.accuracy import Unreachable
    with command_line_options(petsc_args) as given:
        try:
            study = runner.execute(scene, out, quiet=args.quiet, modes_out=modes_out, table=args.table)
        except Unreachable as e:
            _error(str(e))
            return 2
        warn_unused(given)
    return 1 if study.failures or study.instabilities else 0


if __name__ == "__main__":
    sys.exit(main())
