"""The on-disk layout of a main job: the name of every file and folder that the job writes
and reads, in one place (bedload.pipeline writes them, bedload.report reads them).

    OUT/                     JobLayout(OUT)
        settings.txt         the job's settings (bedload.job)
        report.md, results.csv, results.json, figures/NAME.png
        NAME/case.toml       each case (bedload.cases)
        NAME/MODE/           RunLayout: one stage, one run of examples/bedload/in.bedload

    from bedload.layout import JobLayout
    stage = JobLayout("results").stage(3, "single")     # Table 1 run 3, stage 1
    stage.profile, stage.summary                          # results/run3/single/profile.txt, ...
    JobLayout.report.name                                 # "report.md"

in.bedload writes its outputs into its folder `-var out DIR` under the names of
SCRIPT_FILES, each given by a variable of the script (`-var profile_file NAME`, see
script_variable); the script's defaults are the same names, so that it runs by hand with
the same files, and the pipeline passes them all (RunLayout.variables).
"""

import gzip
import numbers
import shutil
from pathlib import Path

from . import model

MODES = ("single", "multi")    # the two stages, in order: their folder names
DEFAULT_OUT = "results"        # the job's folder unless --out says otherwise

# the figures of the report (bedload.plots), each OUT/figures/NAME.png
FIGURES = ("mean_bed_velocities", "bed_velocity_pdfs", "angle_pdfs", "hop_pdfs",
           "trajectories", "height_profiles", "collision_heights", "collision_timeseries",
           "convergence")


class File:
    """A file (or folder) of a layout's folder, by its name: on a layout, its path; on the
    layout's class, this File (File.name: the name)."""

    def __init__(self, name, meaning, script=False):
        self.name, self.__doc__, self.script = name, meaning, script

    def __get__(self, layout, owner=None):
        return self if layout is None else layout.folder / self.name


def script_variable(attribute):
    """The in.bedload variable that names the file of RunLayout attribute `attribute`."""
    return f"{attribute}_file"


def case_name(case):
    """The folder name of a case: a Case's name, a Table 1 run number's run<R>, or a name."""
    if isinstance(case, model.Case):
        return case.name
    if isinstance(case, numbers.Integral) and not isinstance(case, bool):    # numpy's too
        return f"run{int(case)}"
    return str(case)


def gz(path):
    """The gzip-compressed copy of `path` (path + .gz), as compress makes it."""
    path = Path(path)
    return path.with_name(path.name + ".gz")


def compress(path):
    """Replace an event file by its gzip-compressed copy (gz); the readers
    take both."""
    path = Path(path)
    if not path.exists():
        return None
    target = gz(path)
    with open(path, "rb") as source, gzip.open(target, "wb", compresslevel=1) as sink:
        shutil.copyfileobj(source, sink, 1 << 20)
    path.unlink()
    return target


def either(path):
    """`path` + .gz where that exists, else `path` (the event readers take both)."""
    packed = gz(path)
    return packed if packed.exists() else Path(path)


class RunLayout:
    """The files of one stage's folder: those in.bedload writes (script=True: SCRIPT_FILES)
    and those the pipeline adds."""

    profile = File("profile.txt", "p(y), u_p(y), v_p(y) per block (fix ave/chunk)", True)
    converge = File("converge.txt", "block, changes, converged (fix bedload/converge)", True)
    wall_events = File("wall.events", "every bed contact and hop (fix bedload/wall); the "
                       "pipeline keeps its gz copy", True)
    wall_hist = File("wall_hist.txt", "the wall's histogram array (fix ave/time)", True)
    collision_events = File("collisions.events", "every collision (fix bedload/collisions, "
                            "multi); the pipeline keeps its gz copy", True)
    collision_hist = File("collisions_hist.txt", "the collision-height histogram (multi)", True)
    dump = File("grains.dump.gz", "all grains every dump_time s", True)
    trace = File("trace.dump", "a few grains every step for trace_time s", True)
    summary = File("summary.txt", "the stage's figures, `name value` lines (print)", True)
    log = File("log.lammps", "the LAMMPS log (-log)")
    wall_seconds = File("wall_seconds.txt", "the stage's wall time (s)")
    init = File("init.data", "stage 2's start: the grains placed by p(y) (-var init)")
    bed_script = File("in.bed", "0 steps of fix bedload/wall writing a random bed")
    bed_file = File("bed.txt", "the bed grain centres fix bedload/wall wrote (index x y)")

    def __init__(self, folder):
        self.folder = Path(folder)

    def compressed(self):
        """The event files the pipeline replaces by their gz copies once the stage ran."""
        return (self.wall_events, self.collision_events)

    def variables(self):
        """The -var values of in.bedload that make it write here under these names."""
        variables = {"out": str(self.folder.resolve())}
        variables.update({script_variable(attribute): name
                          for attribute, name in SCRIPT_FILES.items()})
        return variables


# what in.bedload writes into its folder: RunLayout attribute -> file name
SCRIPT_FILES = {attribute: entry.name for attribute, entry in vars(RunLayout).items()
                if isinstance(entry, File) and entry.script}


class JobLayout:
    """The files of a main job's output folder OUT."""

    settings = File("settings.txt", "the job's Settings (bedload.job)")
    report = File("report.md", "the report page (bedload.report)")
    results_csv = File("results.csv", "the per-run figures, one row per case and mode")
    results_json = File("results.json", "the same, one object per case and mode")
    figures = File("figures", "the report's figures, NAME.png for NAME in FIGURES")
    CASE_FILE = "case.toml"    # in each case's folder (bedload.cases)

    def __init__(self, out):
        self.out = self.folder = Path(out)

    def figure(self, name):
        """figures/NAME.png of one of FIGURES."""
        if name not in FIGURES:
            raise ValueError(f"bedload: unknown figure {name!r}; valid: {FIGURES}")
        return self.figures / f"{name}.png"

    def case_dir(self, case):
        """OUT/NAME (case: a Case, a Table 1 run or a name)."""
        return self.out / case_name(case)

    def case_file(self, case):
        return self.case_dir(case) / self.CASE_FILE

    def stage(self, case, mode):
        """The RunLayout of OUT/NAME/MODE."""
        if mode not in MODES:
            raise ValueError(f"bedload: unknown stage {mode!r}; valid: {MODES}")
        return RunLayout(self.case_dir(case) / mode)


def stage_dir(out, case, mode):
    """OUT/NAME/MODE: the folder of one stage (case: a Case, a Table 1 run or a name)."""
    return JobLayout(out).stage(case, mode).folder
