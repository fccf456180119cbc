"""What the bench scripts say about the machine they measured on (imported from bench/, the
scripts' own folder, which Python puts first on the path)."""
import os
import platform
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def cpu_name():
    """The CPU's model name from /proc/cpuinfo, else what platform knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def commit():
    """The checkout's HEAD, short, with "+changes" if tracked files differ from it; "unknown" without git."""
    try:
        sha = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                               capture_output=True, text=True).stdout.strip()
        return sha + ("+changes" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def busy_since_boot():
    """(busy CPU seconds of the whole machine since boot, CPU seconds of this process and its waited-for
    children, a monotonic clock): a mark for others_share()."""
    import resource
    import time
    ticks = [int(x) for x in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:9]]
    busy = (sum(ticks) - ticks[3] - ticks[4]) / os.sysconf("SC_CLK_TCK")      # all but idle and iowait
    own = sum(getattr(resource.getrusage(who), f) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)
              for f in ("ru_utime", "ru_stime"))
    return busy, own, time.monotonic()


def others_share(mark):
    """The share of the machine's cores that processes other than this bench (and its children) kept busy
    since `mark` (busy_since_boot()): 0 on a quiet machine, whatever this bench itself does."""
    busy, own, now = busy_since_boot()
    return max(0.0, ((busy - mark[0]) - (own - mark[1])) / ((now - mark[2]) * (os.cpu_count() or 1)))


#: a measurement is "quiet" when other processes kept at most this share of the cores busy
QUIET_OTHERS = 0.05


def quiet(load_before, load_after, others=None):
    """Whether a measurement was quiet: with `others` (others_share()) by what other processes did meanwhile
    (≤ QUIET_OTHERS); without it by the 1-minute load, below 0.5 before and after (which a bench that keeps
    one core busy for minutes raises towards 1 itself)."""
    return others <= QUIET_OTHERS if others is not None else max(load_before, load_after) < 0.5


def conditions(load_before, load_after, others=None):
    """One sentence: the machine, the commit and whether it was quiet (quiet())."""
    import numpy as np
    if others is None:
        measured = f"1-min load {load_before:.2f} before, {load_after:.2f} after"
    else:
        measured = (f"other processes kept {100 * others:.1f} % of the cores busy meanwhile (1-min load "
                    f"{load_before:.2f} before, {load_after:.2f} after, this bench's own included)")
    return (f"{platform.platform()}, {cpu_name()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
            f"numpy {np.__version__}; commit {commit()}; {measured}: "
            + ("**quiet**." if quiet(load_before, load_after, others) else
               "**loaded** (other jobs shared the 2 cores; absolute times are upper bounds, the same-round ratios "
               "are the figures to quote)."))
