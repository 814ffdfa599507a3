"""The main job: the five Table 1 runs (or any flume case), single and multi, by the
two-stage method of doc/model.md, section 4, from the LAMMPS input script
examples/bedload/in.bedload.

    bedload run                          # all five runs, default settings
    bedload run --quick --runs 3         # or: python3 -m bedload run ...
    bedload run --case flume.toml        # a flume of a case file (bedload.cases)
    bedload run --grains 5000 --seed 7 --out big

For each case: stage 1 (single: non-interacting grains over the rough bed) gives p(y),
u_p(y) and the mean grain velocity u_p; the MPM rate and u_p give the grains per unit bed
area n = q_B / (A3 d^3 u_p), and the control volume L (whole grain diameters) is chosen so
that N = n L W (W: the case's width, default pi d / 2) is closest to the target grain count; stage 2 (multi: all three
mechanisms) starts from N grains placed by p(y) with velocities from u_p(y), v_p(y).
Both stages accumulate statistics in blocks and stop when fix bedload/converge finds
p(y) and u_p(y) unchanged between blocks. Jobs run side by side, one per core; a
progress display shows each one. The report follows (bedload.report; the files of a job
and of its stages: bedload.layout). This module runs the stages; stage 2's start is
bedload.placement's, the display bedload.progress's, the options bedload.cli's.
"""

import math
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from . import model, paths, runner
from .job import job_cases, write_settings
from .layout import RunLayout, compress, stage_dir
from .placement import bed_of, place_grains, write_data
from .progress import Job, Progress, format_seconds
from .readers import read_summary
from .stats import online_profile

SAMPLE_EVERY = 10    # steps between samples of fix ave/chunk (in.bedload)


def steps_of(case, settings):
    """(spin-up steps, block steps, most steps) as in.bedload computes them."""
    dt = settings.dt_factor * case.dt_eq7
    block = SAMPLE_EVERY * max(1, round(settings.block / dt / SAMPLE_EVERY))
    spinup = block * math.ceil(settings.spinup / (block * dt) - 1e-9)
    return spinup, block, settings.blocks * block


def run_job(job, settings, progress):
    job.directory.mkdir(parents=True, exist_ok=True)
    script = paths.main_script()
    files = job.files
    args = runner.command(settings.runner, script, variables=job.variables,
                          extra_args=("-log", str(files.log), "-screen", "none"))
    job.started = time.time()
    progress.add(job)
    proc = subprocess.run(args, cwd=script.parent, env=runner.mpi_environment(),
                          stdin=subprocess.DEVNULL, capture_output=True, text=True)
    job.finished = time.time()
    if proc.returncode != 0:
        progress.finish(job, f"{job.name}: FAILED ({proc.returncode})")
        tail = files.log.read_text()[-3000:] if files.log.exists() else proc.stdout[-3000:]
        raise RuntimeError(f"{job.name} failed: {' '.join(args)}\n{tail}\n{proc.stderr[-2000:]}")
    for path in files.compressed():
        compress(path)
    summary = read_summary(files.summary)
    summary["wall_seconds"] = job.finished - job.started
    files.wall_seconds.write_text(f"{summary['wall_seconds']:.3f}\n")
    progress.finish(job, f"{job.name}: {int(summary['grains'])} grains, "
                         f"{summary['stats_time']:.1f} s simulated in {int(summary['blocks'])} "
                         f"blocks, converged {'yes' if summary['converged'] else 'no'}, "
                         f"{format_seconds(summary['wall_seconds'])} wall")
    return summary


def common_variables(case, settings, directory):
    """The -var values of in.bedload for a stage of `case`: the case's (Case.variables),
    the job's settings, and where the stage's files go (bedload.layout: folder and names)."""
    variables = case.variables()
    variables.update({
        "dt_factor": settings.dt_factor, "block": settings.block, "blocks": settings.blocks,
        "spinup": settings.spinup, "tolerance": settings.tolerance,
        "traced": settings.traced, "trace_time": settings.trace_time,
        "dump_time": settings.dump_time, "seed": settings.seed + case.seed_offset})
    variables.update(RunLayout(directory).variables())
    return variables


def make_job(case, mode, settings, out, extra):
    directory = stage_dir(out, case, mode)
    spin, block, most = steps_of(case, settings)
    variables = common_variables(case, settings, directory)
    variables.update(extra, mode=mode)
    return Job(case, mode, directory, variables, most, block, spin)


def single_stage(case, settings, out, progress):
    job = make_job(case, "single", settings, out,
                   {"grains": settings.single_grains, "length": settings.single_length})
    return run_job(job, settings, progress)


def write_multi_start(case, settings, out, single_summary, taustar=None, single_dir=None):
    """Stage 2's start of `case` (OUT/NAME/multi/init.data) from its single stage's p(y) and
    mean velocity (`single_summary`, the single stage's summary; its folder OUT/NAME/single
    unless `single_dir`); returns its path. N comes from the MPM rate of tau* u*^2/((s-1) g d),
    or of `taustar` where given. The benchmarks (bench/wallclock.py, bench/sensitivity.py)
    start from it too."""
    single = RunLayout(single_dir or stage_dir(out, case, "single"))
    multi = RunLayout(stage_dir(out, case, "multi"))
    multi.folder.mkdir(parents=True, exist_ok=True)
    u_mean = single_summary["u_mean"]
    grains, length = model.control_volume(case, u_mean, settings.grains, taustar=taustar)
    profile = online_profile(single.profile)
    bed = bed_of(case, length, multi.folder, settings.runner)
    placed = place_grains(profile, case, grains, length, settings.seed + 100 * case.seed_offset,
                          bed=bed)
    write_data(multi.init, case, placed, length,
               f"BEDLOAD {case.label} stage 2: {grains} grains placed by the single stage's "
               f"p(y) (u_p = {u_mean:.3f} cm/s)")
    return multi.init


def multi_stage(case, settings, out, progress, single_summary):
    init = write_multi_start(case, settings, out, single_summary)
    job = make_job(case, "multi", settings, out, {"init": str(init.resolve())})
    return run_job(job, settings, progress)


def run_all(settings, out, stream=sys.stderr, progress_every=10.0):
    """Both stages of every case of the job (job_cases); returns {name: {mode: summary}}."""
    job = job_cases(settings)
    out = Path(out).resolve()    # LAMMPS runs in the script's folder: absolute paths
    out.mkdir(parents=True, exist_ok=True)
    write_settings(out, settings)
    workers = settings.jobs or os.cpu_count() or 1
    results = {case.name: {} for case in job}
    with Progress(stream, progress_every) as progress, ThreadPoolExecutor(workers) as pool:
        progress.expected = 2 * len(job)

        def both(case):
            results[case.name]["single"] = single_stage(case, settings, out, progress)
            results[case.name]["multi"] = multi_stage(case, settings, out, progress,
                                                      results[case.name]["single"])

        # heaviest first (smallest Eq. 7 step: run 5 of Table 1), so the last job to start
        # is short
        futures = [pool.submit(both, case) for case in sorted(job, key=lambda c: c.dt_eq7)]
        for future in futures:
            future.result()
    return results


