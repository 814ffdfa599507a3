"""The main job: the five Table 1 runs, single and multi, by the two-stage method of
doc/model.md, section 4, from the LAMMPS input script examples/bedload/in.bedload.

    bedload run                          # all five runs, default settings
    bedload run --quick --runs 3         # or: python3 -m bedload run ...
    bedload run --grains 5000 --out big

For each run: stage 1 (single: non-interacting grains over the rough bed) gives p(y),
u_p(y) and the mean grain velocity u_p; the MPM rate and u_p give the grains per unit bed
area n = q_B / (A3 d^3 u_p), and the control volume L (whole grain diameters) is chosen so
that N = n L W (W = d) is closest to the target grain count; stage 2 (multi: all three
mechanisms) starts from N grains placed by p(y) with velocities from u_p(y), v_p(y).
Both stages accumulate statistics in blocks and stop when fix bedload/converge finds
p(y) and u_p(y) unchanged between blocks. Jobs run side by side, one per core; a
progress line shows each one. The report (report.md, figures/) follows.
"""

import ast
import gzip
import shutil
import math
import os
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path

import numpy as np

from . import model, paths, runner, stats

SAMPLE_EVERY = 10    # steps between samples of fix ave/chunk (in.bedload)


@dataclass(frozen=True)
class Settings:
    runs: tuple = model.RUNS
    single_grains: int = 2000     # stage 1: non-interacting grains
    single_length: int = 400      # stage 1: periodic length (grain diameters)
    grains: int = 5000            # stage 2: target grain count N (the MPM rate sets L)
    block: float = 1.0            # block length (simulated s)
    blocks: int = 60              # most blocks per stage
    spinup: float = 1.0           # simulated s before statistics start
    tolerance: float = 0.001      # fix bedload/converge: L1 change of p(y), relative of u_p(y)
    dt_factor: float = 1.0        # time step / Eq. 7 step
    dump_time: float = 0.1        # s between frames of the full dump
    trace_time: float = 2.0       # s of every-step trace of the first grains
    traced: int = 40
    seed: int = 20241
    jobs: int = 0                 # simultaneous LAMMPS jobs (0: one per core)
    runner: str = "lmp_bedload"


QUICK = Settings(single_grains=60, single_length=100, grains=120, block=0.5, blocks=4,
                 spinup=0.5, tolerance=0.02, dump_time=0.05, trace_time=1.0, traced=12)


def stage_dir(out, run, mode):
    return Path(out) / f"run{run}" / mode


def write_settings(out, settings):
    """out/settings.txt: one `name value` line per field of `settings`."""
    path = Path(out) / "settings.txt"
    path.write_text("\n".join(f"{k} {v}" for k, v in asdict(settings).items()) + "\n")
    return path


def read_settings(out):
    """The Settings that write_settings wrote to out/settings.txt."""
    path = Path(out) / "settings.txt"
    if not path.is_file():
        raise paths.PathError(f"bedload: {path} not found: no main job ran there "
                              f"(bedload run --out {out})")
    kinds = {f.name: f.type for f in fields(Settings)}
    values = {}
    for line in path.read_text().splitlines():
        key, _, text = line.partition(" ")
        if key in kinds:
            kind = kinds[key]
            values[key] = (tuple(ast.literal_eval(text)) if kind is tuple else
                           text if kind is str else kind(text))
    return Settings(**values)


def stage_summary(directory):
    """summary.txt of a finished stage, with the job's wall_seconds when recorded."""
    directory = Path(directory)
    summary = stats.read_summary(directory / "summary.txt")
    wall_seconds = directory / "wall_seconds.txt"
    if wall_seconds.exists():
        summary["wall_seconds"] = float(wall_seconds.read_text())
    return summary


def read_results(out, runs):
    """{run: {mode: summary}} of the stages finished in `out`, as run_all returns them."""
    results = {}
    for run in runs:
        folders = {mode: stage_dir(out, run, mode) for mode in ("single", "multi")}
        results[run] = {mode: stage_summary(folder) for mode, folder in folders.items()
                        if (folder / "summary.txt").exists()}
    return results


def steps_of(case, settings):
    """(spin-up steps, block steps, most steps) as in.bedload computes them."""
    dt = settings.dt_factor * case.dt_eq7
    block = SAMPLE_EVERY * max(1, round(settings.block / dt / SAMPLE_EVERY))
    spinup = block * math.ceil(settings.spinup / (block * dt) - 1e-9)
    return spinup, block, settings.blocks * block


# -- stage 2 start: grains placed by p(y) -----------------------------------------------------

def place_grains(profile, case, grains, length, seed, bed_origin=None):
    """(x, y, u, v) of `grains` grains: heights drawn from p(y), x uniform over the periodic
    length, no grain overlapping another or a bed grain; velocities the single stage's mean
    u_p(y), v_p(y) in the grain's bin."""
    rng = np.random.default_rng(seed)
    d = case.d
    origin = d / 2 if bed_origin is None else bed_origin
    edges = profile.edges
    weights = profile.pdf * np.diff(edges)
    if weights.sum() <= 0:
        raise ValueError("the single stage has an empty p(y): no grain to place by")
    cdf = np.cumsum(weights) / weights.sum()
    cells = {}
    ncell = max(1, int(length // d))
    placed = []

    def free(x, y):
        # bed grains at x = origin + k d on y = 0
        k = round((x - origin) / d)
        for kk in (k - 1, k, k + 1):
            if (x - origin - kk * d) ** 2 + y * y < d * d:
                return False
        cx, cy = int(x // d) % ncell, int(y // d)
        for i in (cx - 1, cx, cx + 1):
            for j in (cy - 1, cy, cy + 1):
                for (px, py) in cells.get((i % ncell, j), ()):
                    dx = (x - px + length / 2) % length - length / 2
                    if dx * dx + (y - py) ** 2 < d * d * (1 + 1e-9):
                        return False
        return True

    for _ in range(grains):
        for _attempt in range(100000):
            b = min(int(np.searchsorted(cdf, rng.random(), side="right")), cdf.size - 1)
            y = edges[b] + rng.random() * (edges[b + 1] - edges[b])
            x = rng.random() * length
            if free(x, y):
                break
        else:
            raise RuntimeError(f"could not place grain {len(placed) + 1} of {grains} without "
                               f"overlap in a length of {length} cm")
        cells.setdefault((int(x // d) % ncell, int(y // d)), []).append((x, y))
        placed.append((x, y, profile.u[b], profile.v[b]))
    return np.array(placed)


def write_data(path, case, placed, length, title):
    d = case.d
    sigma = case.s * case.rho
    lines = [f"LAMMPS data file: {title}", "", f"{len(placed)} atoms", "1 atom types", "",
             f"0 {length!r} xlo xhi", f"{-d!r} {case.h!r} ylo yhi", f"{-d / 2!r} {d / 2!r} zlo zhi",
             "", "Atoms # sphere", ""]
    lines += [f"{k + 1} 1 {d!r} {sigma!r} {x!r} {y!r} 0.0" for k, (x, y, _, _) in
              enumerate(placed)]
    lines += ["", "Velocities", ""]
    lines += [f"{k + 1} {u!r} {v!r} 0.0 0.0 0.0 0.0" for k, (_, _, u, v) in enumerate(placed)]
    Path(path).write_text("\n".join(lines) + "\n")


# -- running jobs with a progress display -----------------------------------------------------

class Job:
    def __init__(self, run, mode, directory, variables, total_steps, block_steps, spinup_steps):
        self.run, self.mode, self.directory = run, mode, Path(directory)
        self.variables = variables
        self.total_steps, self.block_steps, self.spinup_steps = (total_steps, block_steps,
                                                                 spinup_steps)
        self.started = None
        self.finished = None
        self.step = 0

    @property
    def name(self):
        return f"run {self.run} {self.mode}"

    def poll(self):
        """Current step from the last thermo line of the job's log."""
        log = self.directory / "log.lammps"
        try:
            with open(log, "rb") as stream:
                stream.seek(max(0, log.stat().st_size - 4000))
                tail = stream.read().decode(errors="replace").splitlines()
        except OSError:
            return
        for line in reversed(tail):
            parts = line.split()
            if len(parts) >= 3 and parts[0].isdigit():
                self.step = int(parts[0])
                return

    def fraction(self):
        if self.finished:
            return 1.0
        total = self.spinup_steps + self.total_steps
        return min(1.0, self.step / total) if total else 0.0

    def describe(self):
        f = self.fraction()
        block = max(0, (self.step - self.spinup_steps) // self.block_steps)
        text = f"{self.name}: {100 * f:3.0f}%"
        if self.started and not self.finished and f > 0.02:
            left = (time.time() - self.started) * (1 - f) / f
            # the run stops at convergence, usually before its last block: an upper bound
            text += f" block {block}, at most {format_seconds(left)} left"
        return text


def format_seconds(seconds):
    seconds = int(round(seconds))
    return f"{seconds // 60}:{seconds % 60:02d}"


class Progress:
    """One line with every running job (percent, block, estimated time left), refreshed
    in place on a terminal and every `every` seconds otherwise."""

    def __init__(self, stream=sys.stderr, every=10.0):
        self.stream, self.every = stream, every
        self.jobs = []
        self.done = 0
        self.expected = 0
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.tty = hasattr(stream, "isatty") and stream.isatty()
        self.t0 = time.time()
        self.thread = threading.Thread(target=self._loop, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join()
        self._show(final=True)

    def add(self, job):
        with self.lock:
            self.jobs.append(job)

    def finish(self, job, message):
        with self.lock:
            self.jobs.remove(job)
            self.done += 1
            self.stream.write(("\r\033[K" if self.tty else "") +
                              f"[{self.done}/{self.expected}] {message}\n")
            self.stream.flush()

    def _loop(self):
        while not self.stop.wait(1.0 if self.tty else self.every):
            self._show()

    def _show(self, final=False):
        with self.lock:
            for job in self.jobs:
                job.poll()
            running = " | ".join(job.describe() for job in self.jobs)
            if final or not running:
                return
            line = f"[{self.done}/{self.expected} done, {format_seconds(time.time() - self.t0)}] " \
                   f"{running}"
            self.stream.write(("\r\033[K" + line[:200]) if self.tty else line + "\n")
            self.stream.flush()


def compress(path):
    """Replace an event file by its gzip-compressed copy (path + .gz); the readers take both."""
    path = Path(path)
    if not path.exists():
        return None
    target = path.with_name(path.name + ".gz")
    with open(path, "rb") as source, gzip.open(target, "wb", compresslevel=1) as sink:
        shutil.copyfileobj(source, sink, 1 << 20)
    path.unlink()
    return target


def run_job(job, settings, progress):
    job.directory.mkdir(parents=True, exist_ok=True)
    script = paths.main_script()
    args = runner.command(settings.runner, script, variables=job.variables,
                          extra_args=("-log", str(job.directory / "log.lammps"), "-screen",
                                      "none"))
    job.started = time.time()
    progress.add(job)
    proc = subprocess.run(args, cwd=script.parent, env=runner.mpi_environment(),
                          stdin=subprocess.DEVNULL, capture_output=True, text=True)
    job.finished = time.time()
    if proc.returncode != 0:
        progress.finish(job, f"{job.name}: FAILED ({proc.returncode})")
        log = job.directory / "log.lammps"
        tail = log.read_text()[-3000:] if log.exists() else proc.stdout[-3000:]
        raise RuntimeError(f"{job.name} failed: {' '.join(args)}\n{tail}\n{proc.stderr[-2000:]}")
    for name in ("wall.events", "collisions.events"):
        compress(job.directory / name)
    summary = stats.read_summary(job.directory / "summary.txt")
    summary["wall_seconds"] = job.finished - job.started
    (job.directory / "wall_seconds.txt").write_text(f"{summary['wall_seconds']:.3f}\n")
    progress.finish(job, f"{job.name}: {int(summary['grains'])} grains, "
                         f"{summary['stats_time']:.1f} s simulated in {int(summary['blocks'])} "
                         f"blocks, converged {'yes' if summary['converged'] else 'no'}, "
                         f"{format_seconds(summary['wall_seconds'])} wall")
    return summary


def common_variables(case, settings, directory):
    return {"bl_run": case.run, "dt_factor": settings.dt_factor, "block": settings.block,
            "blocks": settings.blocks, "spinup": settings.spinup,
            "tolerance": settings.tolerance, "out": str(directory.resolve()),
            "traced": settings.traced, "trace_time": settings.trace_time,
            "dump_time": settings.dump_time, "seed": settings.seed + case.run}


def make_job(case, mode, settings, out, extra):
    directory = stage_dir(out, case.run, mode)
    spin, block, most = steps_of(case, settings)
    variables = common_variables(case, settings, directory)
    variables.update(extra, mode=mode)
    return Job(case.run, mode, directory, variables, most, block, spin)


def single_stage(case, settings, out, progress):
    job = make_job(case, "single", settings, out,
                   {"grains": settings.single_grains, "length": settings.single_length})
    return run_job(job, settings, progress)


def multi_stage(case, settings, out, progress, single_summary):
    single_dir = stage_dir(out, case.run, "single")
    directory = stage_dir(out, case.run, "multi")
    directory.mkdir(parents=True, exist_ok=True)
    u_mean = single_summary["u_mean"]
    grains, length = model.control_volume(case, u_mean, settings.grains)
    profile = stats.online_profile(single_dir / "profile.txt")
    placed = place_grains(profile, case, grains, length, settings.seed + 100 * case.run)
    data = directory / "init.data"
    write_data(data, case, placed, length,
               f"BEDLOAD run {case.run} stage 2: {grains} grains placed by the single stage's "
               f"p(y) (u_p = {u_mean:.3f} cm/s)")
    job = make_job(case, "multi", settings, out, {"init": str(data.resolve())})
    return run_job(job, settings, progress)


def run_all(settings, out, stream=sys.stderr, progress_every=10.0):
    """Both stages of every run in settings.runs; returns {run: {mode: summary}}."""
    out = Path(out).resolve()    # LAMMPS runs in the script's folder: absolute paths
    out.mkdir(parents=True, exist_ok=True)
    write_settings(out, settings)
    workers = settings.jobs or os.cpu_count() or 1
    results = {run: {} for run in settings.runs}
    with Progress(stream, progress_every) as progress, ThreadPoolExecutor(workers) as pool:
        progress.expected = 2 * len(settings.runs)

        def both(run):
            case = model.case(run)
            results[run]["single"] = single_stage(case, settings, out, progress)
            results[run]["multi"] = multi_stage(case, settings, out, progress,
                                                results[run]["single"])

        # heaviest first (small steps, dense grains), so the last job to start is short
        futures = [pool.submit(both, run) for run in sorted(settings.runs, reverse=True)]
        for future in futures:
            future.result()
    return results


def add_arguments(parser):
    """The main job's options (bedload run)."""
    parser.add_argument("--quick", action="store_true",
                        help="small, short settings for tests (about a minute for all runs)")
    parser.add_argument("--runs", type=int, nargs="+", choices=model.RUNS,
                        help="Table 1 runs (default: all five)")
    parser.add_argument("--grains", type=int, help="stage 2 target grain count N")
    parser.add_argument("--single-grains", type=int, help="stage 1 grain count")
    parser.add_argument("--blocks", type=int, help="most blocks per stage")
    parser.add_argument("--block", type=float, help="block length (simulated s)")
    parser.add_argument("--tolerance", type=float, help="convergence tolerance")
    parser.add_argument("--dt-factor", type=float, help="time step as a multiple of Eq. 7")
    parser.add_argument("--jobs", type=int, help="simultaneous jobs (default: one per core)")
    parser.add_argument("--runner", choices=runner.RUNNERS, help="how LAMMPS is run")
    parser.add_argument("--out", default="results", help="output folder (default results)")
    parser.add_argument("--no-report", action="store_true", help="skip report and figures")
    return parser


def settings_of(args):
    """The Settings that the options of add_arguments ask for."""
    settings = QUICK if args.quick else Settings()
    changes = {"runs": tuple(args.runs) if args.runs else None, "grains": args.grains,
               "single_grains": args.single_grains, "blocks": args.blocks,
               "block": args.block, "tolerance": args.tolerance, "dt_factor": args.dt_factor,
               "jobs": args.jobs, "runner": args.runner}
    return replace(settings, **{k: v for k, v in changes.items() if v is not None})


def main_job(settings, out, write_report=True):
    """Both stages of the runs, then the report: what `bedload run` does."""
    try:
        runner.require(settings.runner)
    except paths.PathError as error:
        sys.exit(f"{error} (runner {settings.runner})")
    t0 = time.time()
    results = run_all(settings, out)
    print(f"BEDLOAD main job: {2 * len(settings.runs)} stages in "
          f"{format_seconds(time.time() - t0)} (m:ss) with {settings.jobs or os.cpu_count()} "
          f"jobs at a time")
    if write_report:
        from . import report
        path = report.write_report(out, settings, results)
        print(f"BEDLOAD report: {path}")
        report.print_table(results, settings)
    return results


def main(argv=None):
    """python3 -m bedload.pipeline [options]: the same as bedload run [options]."""
    from .cli import main as cli_main
    return cli_main(["run", *(sys.argv[1:] if argv is None else argv)])


if __name__ == "__main__":
    sys.exit(main())
