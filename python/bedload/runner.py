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

from . import paths

RUNNERS = ("lmp_bedload", "plugin", "intree")
NEEDS = {"lmp_bedload": ("lmp_bedload",), "plugin": ("plugin_lmp", "plugin"),
         "intree": ("intree_lmp",)}    # the built files (bedload.paths.BUILT) of each runner


def __getattr__(name):
    # runner.REPO: the source tree (bedload.paths.root()), resolved when asked for
    if name == "REPO":
        return paths.root()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def lmp_bedload_path():
    return paths.built("lmp_bedload")


def plugin_path():
    return paths.built("plugin")


def plugin_lmp_path():
    """The LAMMPS with PLUGIN built by scripts/build-lammps.sh plugin."""
    return paths.built("plugin_lmp")


def intree_lmp_path():
    """The LAMMPS with the styles in-tree built by scripts/build-lammps.sh intree."""
    return paths.built("intree_lmp")


def _needs(runner):
    try:
        return NEEDS[runner]
    except KeyError:
        raise ValueError(f"unknown runner {runner!r}; valid: {RUNNERS}") from None


def available(runner):
    """Whether every file `runner` needs is built (and where the settings say)."""
    try:
        require(runner)
    except paths.PathError:
        return False
    return True


def require(runner):
    """Raise bedload.paths.PathError, naming the setting, when `runner` is not built."""
    for name in _needs(runner):
        paths.require(name)


def mpi_environment():
    """Environment for Open MPI on this machine, also as root and with more ranks than
    cores."""
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    env.setdefault("OMP_NUM_THREADS", "1")
    # the ranks of one machine talk through shared memory; without this, every LAMMPS
    # started as a singleton also probes the TCP interfaces: 0.54 s of start-up against
    # 0.22 s (Open MPI 4.1), paid by each of the test suite's thousand runs
    env.setdefault("OMPI_MCA_btl", "self,vader")
    return env


def _plugin_wrapper(script):
    """The two-line input that loads the plugin and includes `script` (run in the script's
    folder), in a folder of this thread under the system's temporary folder: not next to
    the script, where runs of the same script from several processes or threads
    (pytest-xdist's workers, the main job's stages) would write the same file, and which
    may be a clone's examples/ folder."""
    import hashlib
    import tempfile
    import threading
    folder = (Path(tempfile.gettempdir()) / f"bedload-plugin-{os.getuid()}" /
              f"{os.getpid()}-{threading.get_ident()}")
    folder.mkdir(parents=True, exist_ok=True)
    key = hashlib.sha1(str(script).encode()).hexdigest()[:12]
    wrapper = folder / f"{key}.{script.name}"
    wrapper.write_text(f"plugin load {plugin_path()}\ninclude {script.name}\n")
    return wrapper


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
        infile = _plugin_wrapper(script)
    elif runner == "intree":
        exe, infile = intree_lmp_path(), script
    else:
        raise ValueError(f"unknown runner {runner!r}; valid: {RUNNERS}")
    args = [str(exe), "-in", infile.name if infile.parent == script.parent else str(infile)]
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
