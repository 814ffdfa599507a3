"""The main job's progress display: one line (or one tqdm bar on a terminal) per running
stage, with its percent, block and time left, read from the stage's LAMMPS log.

    with Progress(sys.stderr) as progress:
        progress.expected = 10          # stages in all
        progress.add(job)               # a Job: one stage of one case (bedload.pipeline)
        ...
        progress.finish(job, "run 3 single: 500 grains ...")
"""

import shutil
import sys
import threading
import time
from pathlib import Path

from . import model
from .layout import RunLayout


class Job:
    """One stage of one case: its LAMMPS variables and its progress, read from its log."""

    def __init__(self, case, mode, directory, variables, total_steps, block_steps,
                 spinup_steps):
        self.case, self.mode, self.directory = case, mode, Path(directory)
        self.files = RunLayout(self.directory)
        self.variables = variables
        self.total_steps, self.block_steps, self.spinup_steps = (total_steps, block_steps,
                                                                 spinup_steps)
        self.started = None
        self.finished = None
        self.step = 0

    @property
    def name(self):
        label = (self.case.label if isinstance(self.case, model.Case) else
                 f"run {self.case}" if isinstance(self.case, int) else str(self.case))
        return f"{label} {self.mode}"

    def poll(self):
        """Current step from the last thermo line of the job's log.

        Not lammps.formats.LogFile: it reads the whole log and keeps a run's thermo rows only
        once the run has ended ("Loop time"), so it cannot follow a run in progress."""
        log = self.files.log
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

    @property
    def steps(self):
        return self.spinup_steps + self.total_steps

    def fraction(self):
        if self.finished:
            return 1.0
        return min(1.0, self.step / self.steps) if self.steps else 0.0

    def status(self):
        """"block K, at most M:SS left" once an estimate can be made, else ""."""
        f = self.fraction()
        if not self.started or self.finished or f <= 0.02:
            return ""
        block = max(0, (self.step - self.spinup_steps) // self.block_steps)
        left = (time.time() - self.started) * (1 - f) / f
        # the run stops at convergence, usually before its last block: an upper bound
        return f"block {block}, at most {format_seconds(left)} left"

    def describe(self):
        text = f"{self.name}: {100 * self.fraction():3.0f}%"
        status = self.status()
        return f"{text} {status}" if status else text


def format_seconds(seconds):
    seconds = int(round(seconds))
    return f"{seconds // 60}:{seconds % 60:02d}"


def _tqdm():
    """A tqdm.tqdm (Debian's python3-tqdm) whose bar_format may use {status}, the bar's
    `status` text; None where python3-tqdm is not installed."""
    try:
        from tqdm import tqdm
    except ImportError:
        return None

    class Bar(tqdm):
        status = ""

        @property
        def format_dict(self):
            return dict(super().format_dict, status=self.status)

    return Bar


class Progress:
    """Every running job (run, stage, percent, block, time left: an upper bound, as a stage
    stops at convergence) and the stages done. On a terminal, one tqdm bar per job under a
    line of the stages done, refreshed every second; otherwise (a file, a pipe, or no
    python3-tqdm) one plain line every `every` seconds. Finished stages print one line each."""

    JOB_BAR = "{desc}: {percentage:3.0f}%|{bar:20}| {status}"
    TOTAL_BAR = "{desc}: {n_fmt}/{total_fmt} stages done, {elapsed} elapsed"

    def __init__(self, stream=sys.stderr, every=10.0):
        self.stream, self.every = stream, every
        self.jobs = []
        self.done = 0
        self._expected = 0
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.tty = hasattr(stream, "isatty") and stream.isatty()
        self.tqdm = _tqdm() if self.tty else None
        self.bars = {}
        self.total = None
        self.t0 = time.time()
        self.thread = threading.Thread(target=self._loop, daemon=True)

    @property
    def expected(self):
        return self._expected

    @expected.setter
    def expected(self, count):
        with self.lock:
            self._expected = count
            if self.total is not None:
                self.total.total = count
                self.total.refresh()

    def __enter__(self):
        if self.tqdm:
            self.total = self.tqdm(total=self._expected, desc="BEDLOAD", file=self.stream,
                                   bar_format=self.TOTAL_BAR, position=0, leave=True,
                                   ncols=self._columns())
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join()
        with self.lock:
            for bar in self.bars.values():
                bar.close()
            self.bars.clear()
            if self.total is not None:
                self.total.close()

    def add(self, job):
        with self.lock:
            self.jobs.append(job)
            if self.tqdm:
                self.bars[job] = self.tqdm(total=job.steps, desc=job.name, file=self.stream,
                                           bar_format=self.JOB_BAR, leave=False,
                                           ncols=self._columns())

    def finish(self, job, message):
        with self.lock:
            self.jobs.remove(job)
            self.done += 1
            line = f"[{self.done}/{self._expected}] {message}"
            if self.tqdm:
                self.bars.pop(job).close()
                self.tqdm.write(line, file=self.stream)
                self.total.update(1)
            else:
                self.stream.write(line + "\n")
                self.stream.flush()

    @staticmethod
    def _columns():
        # the terminal's width; 100 where it says 0 (tqdm would drop bar_format then)
        return shutil.get_terminal_size((100, 24)).columns

    def _loop(self):
        while not self.stop.wait(1.0 if self.tty else self.every):
            self._show()

    def _show(self):
        with self.lock:
            for job in self.jobs:
                job.poll()
            if self.tqdm:
                for job, bar in self.bars.items():
                    bar.n = min(job.step, bar.total)
                    bar.status = job.status()
                    bar.refresh()
                self.total.refresh()
                return
            running = " | ".join(job.describe() for job in self.jobs)
            if running:
                self.stream.write(f"[{self.done}/{self._expected} done, "
                                  f"{format_seconds(time.time() - self.t0)}] {running}\n")
                self.stream.flush()
