"""Running LAMMPS input scripts with the BEDLOAD styles, the two ways that work from a shell.

- ``lmp_bedload``: the pre-registering program linked to Debian's liblammps;
- ``plugin``: a LAMMPS built with the PLUGIN package, with ``plugin load bedloadplugin.so``
  put in front of the script;
- ``intree``: a LAMMPS built with the style sources copied into its src/ folder.

Used by the test harness and the examples; all take the same scripts.
"""

import os
import shutil
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("BEDLOAD_BUILD", REPO / "build"))
RUNNERS = ("lmp_bedload", "plugin", "intree")


def lmp_bedload_path():
    return Path(os.environ.get("BEDLOAD_LMP", BUILD / "lmp_bedload"))


def plugin_path():
    return Path(os.environ.get("BEDLOAD_PLUGIN", BUILD / "bedloadplugin.so"))


def plugin_lmp_path():
    """The LAMMPS with PLUGIN built by scripts/build-lammps-plugin.sh."""
    return Path(os.environ.get("BEDLOAD_PLUGIN_LMP",
                               REPO / "third_party" / "lammps-plugin-build" / "lmp"))


def intree_lmp_path():
    """The LAMMPS with the styles in-tree built by scripts/build-lammps-intree.sh."""
    return Path(os.environ.get("BEDLOAD_INTREE_LMP",
                               REPO / "third_party" / "lammps-intree-build" / "lmp"))


def available(runner):
    if runner == "lmp_bedload":
        return lmp_bedload_path().is_file()
    if runner == "plugin":
        return plugin_lmp_path().is_file() and plugin_path().is_file()
    if runner == "intree":
        return intree_lmp_path().is_file()
    raise ValueError(f"unknown runner {runner!r}; valid: {RUNNERS}")


def mpi_environment():
    """Environment for Open MPI, also as root and with more ranks than cores."""
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def command(runner, script, nprocs=1, variables=None, extra_args=()):
    """The command line that runs input file `script` with `runner` on `nprocs` ranks.

    For the plugin runner, the script is run through a two-line wrapper that loads the
    plugin and then includes it, so the script itself is unchanged.
    """
    script = Path(script)
    args = []
    if runner == "lmp_bedload":
        exe, infile = lmp_bedload_path(), script
    elif runner == "plugin":
        exe = plugin_lmp_path()
        infile = script.with_name(f".plugin.{script.name}")
        infile.write_text(f"plugin load {plugin_path()}\ninclude {script.name}\n")
    elif runner == "intree":
        exe, infile = intree_lmp_path(), script
    else:
        raise ValueError(f"unknown runner {runner!r}; valid: {RUNNERS}")
    args = [str(exe), "-in", infile.name]
    for name, value in (variables or {}).items():
        args += ["-var", str(name), str(value)]
    args += list(extra_args)
    if nprocs > 1:
        mpirun = shutil.which("mpirun") or "mpirun"
        args = [mpirun, "-np", str(nprocs), "--oversubscribe"] + args
    return args


def run(runner, script, nprocs=1, variables=None, extra_args=("-log", "none"), check=True,
        timeout=600):
    """Run `script` (a path) in its own folder; return the CompletedProcess (text output).

    With check=True a failed run raises RuntimeError carrying the run's output.
    """
    script = Path(script).resolve()
    args = command(runner, script, nprocs, variables, extra_args)
    proc = subprocess.run(args, cwd=script.parent, env=mpi_environment(), capture_output=True,
                          text=True, timeout=timeout, stdin=subprocess.DEVNULL)
    if check and proc.returncode != 0:
        raise RuntimeError(f"{' '.join(args)} failed ({proc.returncode}):\n"
                           f"{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}")
    return proc


def lammps_error(output):
    """The first 'ERROR: ...' line LAMMPS printed, or None."""
    for line in output.splitlines():
        if line.startswith("ERROR"):
            return line
    return None
