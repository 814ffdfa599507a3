"""A main job as data: its Settings (QUICK: the small, short ones of the tests), its cases
(job_cases) and the files that record both in its output folder (JobLayout.settings and
each case's JobLayout.case_file, bedload.layout). bedload.pipeline runs a job,
bedload.report reads what it left; both take it from here.
"""

import ast
from dataclasses import asdict, dataclass, fields

from . import cases, model, paths
from .layout import JobLayout


@dataclass(frozen=True)
class Settings:
    runs: tuple = model.RUNS      # Table 1 runs
    cases: tuple = ()             # other flume cases (bedload.model.Case), after the runs
    single_grains: int = 2000     # stage 1: non-interacting grains
    single_length: int = 400      # stage 1: periodic length (grain diameters)
    grains: int = 5000            # stage 2: target grain count N (the MPM rate sets L)
    block: float = 1.0            # block length (simulated s)
    blocks: int = 60              # most blocks per stage
    spinup: float = 1.0           # simulated s before statistics start
    tolerance: float = 0.001      # fix bedload/converge: L1 change of p(y), relative of u_p(y)
    dt_factor: float = 1.0        # time step / Eq. 7 step
    dump_time: float = 0.1        # s between frames of the full dump (--dump-interval)
    trace_time: float = 2.0       # s of every-step trace of the first grains
    traced: int = 40
    seed: int = 20241             # stage 1 seed + R, stage 2 seed + 100 R (R: Table 1 run or 0)
    jobs: int = 0                 # simultaneous LAMMPS jobs (0: one per core)
    runner: str = "lmp_bedload"


QUICK = Settings(single_grains=60, single_length=100, grains=120, block=0.5, blocks=4,
                 spinup=0.5, tolerance=0.02, dump_time=0.05, trace_time=1.0, traced=12)


def job_cases(settings):
    """The cases a job runs: its Table 1 runs, then its other cases; names are unique."""
    found = tuple(model.case(run) for run in settings.runs) + tuple(settings.cases)
    seen = set()
    for case in found:
        if case.name in seen:
            raise model.CaseError(f"two cases of the job are named {case.name!r} "
                                  f"(each gets the folder OUT/{case.name}); rename one")
        seen.add(case.name)
    return found


def write_settings(out, settings):
    """The job's settings file in OUT: one `name value` line per field of `settings` (the
    cases by name), and every case of the job as its case file OUT/NAME/...; returns the
    settings file's path."""
    where = JobLayout(out)
    lines = []
    for key, value in asdict(settings).items():
        if key == "cases":
            value = tuple(case.name for case in settings.cases)
        lines.append(f"{key} {value}")
    where.settings.write_text("\n".join(lines) + "\n")
    for case in job_cases(settings):
        where.case_dir(case).mkdir(parents=True, exist_ok=True)
        cases.write_case(case, where.case_file(case))
    return where.settings


def read_settings(out):
    """The Settings that write_settings wrote to OUT (the cases from their case files)."""
    where = JobLayout(out)
    if not where.settings.is_file():
        raise paths.PathError(f"bedload: {where.settings} not found: no main job ran there "
                              f"(bedload run --out {out})")
    kinds = {f.name: f.type for f in fields(Settings)}
    values = {}
    for line in where.settings.read_text().splitlines():
        key, _, text = line.partition(" ")
        if key == "cases":
            values[key] = tuple(cases.read_case(where.case_file(name))
                                for name in ast.literal_eval(text))
        elif key in kinds:
            kind = kinds[key]
            values[key] = (tuple(ast.literal_eval(text)) if kind is tuple else
                           text if kind is str else kind(text))
    return Settings(**values)
