"""Where a main job's results come from: the git commit of the source tree and the LAMMPS
version of a stage's log, for the report's first lines.
"""

import subprocess

from . import paths
from .layout import MODES, JobLayout


def git_commit(folder=None):
    """`git describe --always --dirty` of the source tree (bedload.paths.root()), or
    "unknown" outside a git clone or without git."""
    try:
        folder = paths.root() if folder is None else folder
        proc = subprocess.run(["git", "-C", str(folder), "describe", "--always", "--dirty"],
                              capture_output=True, text=True, timeout=30,
                              stdin=subprocess.DEVNULL)
    except (OSError, subprocess.SubprocessError):    # PathError is an OSError
        return "unknown"
    return proc.stdout.strip() if proc.returncode == 0 and proc.stdout.strip() else "unknown"


def first_log(out, runs):
    """The LAMMPS log of the first stage found in `out` (None if there is none); `runs`:
    Cases, Table 1 runs or names."""
    for run in runs:
        for mode in MODES:
            log = JobLayout(out).stage(run, mode).log
            if log.is_file():
                return log
    return None
