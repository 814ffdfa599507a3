"""The main job beyond Table 1 (issue 12): case files (bedload.cases, bedload.model.make_case),
`bedload run --case`, --seed, --spinup and --dump-interval, the CSV and JSON results,
the tqdm progress display, and the readers against reference parses.

A case file's values are checked one by one (the message names the field, the value and
its range); Table 1's runs are cases of the same kind, and a case file of run 3 gives the
LAMMPS job exactly the variables of `--runs 3`. The end-to-end job is tiny (20 and 40
grains, two blocks of 0.5 s).
"""

import csv
import io
import json
import math
import os
import re
import subprocess
import sys
from dataclasses import replace
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from lammps.formats import LogFile

from conftest import REPO
from bedload import cases, cli, layout, model, pipeline
from bedload.readers import DumpFile
from bedload.job import read_settings
from bedload.layout import JobLayout, RunLayout
from scenes import REFERENCE, D, G, SIGMA_REL
from bedload.cli import settings_of
from bedload.job import QUICK, job_cases, write_settings
from bedload.progress import Job, Progress
from bedload import readers
from bedload.results import RESULT_COLUMNS

PACKAGE = Path(str(resources.files("bedload")))
TINY = ("--quick", "--grains", "40", "--single-grains", "20", "--blocks", "2")

# a flume of the doc's kind: u* from depth and slope, a random bed
FLUME = """# a steeper, shallower flume on a random bed
name = "flume"
h = 6.0            # flow depth (cm)
slope = 0.02       # u* = sqrt(g h S)
bed = "random"
bed_seed = 7
e = 0.6
"""


def bedload_command(*args):
    """`python3 -m bedload ARGS` in a fresh interpreter, from a folder outside the clone."""
    env = dict(os.environ, PYTHONPATH=str(PACKAGE.parent))
    return subprocess.run([sys.executable, "-m", "bedload", *args], capture_output=True,
                          text=True, env=env, cwd=Path("/"), timeout=300,
                          stdin=subprocess.DEVNULL)


def write(path, text):
    path.write_text(text)
    return path


def run_args(*args):
    return cli.parser().parse_args(["run", *args])


# -- case files ------------------------------------------------------------------------------

@pytest.mark.parametrize("suffix", [".toml", ".json"])
@pytest.mark.parametrize("values", [{"run": 3}, {"run": 1, "bed": "flat"},
                                    {"name": "flume", "h": 6.0, "slope": 0.02, "bed": "random",
                                     "bed_seed": 7, "d": 0.3, "nu": 0.013, "e_p": 0.9}])
def test_case_file_round_trip(tmp_path, values, suffix):
    case = model.make_case(values)
    path = cases.write_case(case, tmp_path / f"{case.name}{suffix}")
    assert cases.read_case(path) == case
    if suffix == ".toml":    # every field with its meaning, and no field twice
        text = path.read_text()
        assert "# grain diameter (cm)" in text
        assert ("slope = " in text) != bool(re.search(r"^ustar = ", text, re.M))


def test_table1_runs_are_cases_of_the_reference_file():
    reference = model.read_reference()
    for run in model.RUNS:
        case = model.case(run)
        assert (case.name, case.label, case.run) == (f"run{run}", f"run {run}", run)
        assert (case.h, case.ustar, case.taustar) == (
            reference[f"h_{run}"], reference[f"ustar_{run}"], reference[f"taustar_{run}"])
        # the paper's values, written out: this test checks the reference file itself
        assert (case.d, case.s, case.ks, case.bed, case.e, case.f, case.e_p, case.f_p) == (
            0.5, 2.6, 0.5, "regular", 0.7, 0.4, 0.8, 0.8)
    assert (reference["d"], reference["sigma_rel"], reference["rho"], reference["nu"],
            reference["g"], reference["cm"], reference["kappa"]) == (
                0.5, 2.6, 1.0, 0.01, 980.0, 0.5, 0.4)
    assert [(reference[f"h_{run}"], reference[f"ustar_{run}"], reference[f"taustar_{run}"])
            for run in model.RUNS] == [(3.19, 9.4, 0.11), (6.05, 11.6, 0.16), (8.29, 13.6, 0.23),
                                       (12.0, 15.6, 0.30), (18.0, 19.1, 0.45)]


def test_ustar_from_depth_and_slope():
    case = model.make_case({"h": 10.0, "slope": 0.01})
    assert case.ustar == pytest.approx(math.sqrt(G * 10.0 * 0.01), rel=1e-15)
    assert case.taustar == pytest.approx(case.ustar ** 2 / ((SIGMA_REL - 1) * G * D), rel=1e-15)
    assert model.make_case({"h": 10.0, "slope": 0.01, "g": 981.0}).ustar == pytest.approx(
        math.sqrt(981.0 * 10.0 * 0.01), rel=1e-15)
    # a Table 1 run with a slope: its u* and its tau* label give way
    steep = model.make_case({"run": 3, "slope": 0.02})
    assert steep.ustar == pytest.approx(math.sqrt(G * REFERENCE["h_3"] * 0.02), rel=1e-15)
    assert steep.taustar == pytest.approx(steep.taustar_computed, rel=1e-15) != 0.23
    # a change that keeps the flow keeps the label
    assert model.make_case({"run": 3, "e_p": 0.9}).taustar == 0.23


@pytest.mark.parametrize("text, message", [
    ("h = 10\nustar = 5\ne = 1.3", "e must be between 0 and 1, got 1.3"),
    ("h = 10\nustar = 5\nd = -0.5", "d (cm) must be > 0, got -0.5"),
    ("h = 10\nustar = 5\nd = 'big'", "d (cm) must be a number > 0, got 'big'"),
    ("h = 10\nustar = true", "ustar (cm/s) must be a number > 0, got True"),
    ("h = 10\nustar = 5\nsigma_rel = 0.9", "sigma_rel must be > 1, got 0.9"),
    ("h = 10\nslope = 1.0", "slope must be > 0 and < 1, got 1.0"),
    ("h = 10\nustar = 5\nbed = 'wavy'", "bed must be one of regular, random, flat, got 'wavy'"),
    ("h = 10\nustar = 5\nbed = 'random'\nbed_seed = 0", "bed_seed must be an integer >= 1, "
                                                         "got 0"),
    ("h = 10\nustar = 5\nbed_seed = 3", "bed_seed applies to bed = 'random' only"),
    ("h = 10\nustar = 5\ncm = -1", "cm must be >= 0, got -1"),
    ("h = 10\nustar = 5\ncd_inf = 0\nc_re = 0", "cd_inf and c_re must not both be 0"),
    ("run = 6", "run must be an integer between 1 and 5, got 6"),
    ("h = 10\nustar = 5\ncolour = 'red'", "unknown field 'colour' (valid: name, run, d,"),
    ("h = 10\nustar = 5\nslope = 0.01", "give ustar or slope, not both"),
    ("h = 10", "give ustar (shear velocity, cm/s) or slope"),
    ("ustar = 5", "h (flow depth, cm) is required"),
    ("h = 1.0\nustar = 5", "h (cm) must be > 2.5 d = 1.25"),
    ("name = 'a b'\nh = 10\nustar = 5", "name must be letters, digits"),
    ("h = 10\nustar = ", "not valid TOML"),
    ("[case]\nh = 10", "unknown field 'case'"),
])
def test_invalid_case_fields_name_field_value_and_range(tmp_path, text, message):
    path = write(tmp_path / "bad.toml", text + "\n")
    with pytest.raises(model.CaseError) as error:
        cases.read_case(path)
    assert str(error.value).startswith(f"case file {path}: "), error.value
    assert message in str(error.value), error.value


def test_case_file_errors_stop_the_command_without_a_traceback(tmp_path):
    bad = write(tmp_path / "bad.toml", "h = 10\nustar = 5\nf = 2\n")
    for args in (("run", "--case", str(bad), "--out", str(tmp_path / "out")), ("case", str(bad))):
        proc = bedload_command(*args)
        assert proc.returncode == 1 and "Traceback" not in proc.stderr, proc.stderr
        assert f"case file {bad}: f must be between 0 and 1, got 2" in proc.stderr
    assert not (tmp_path / "out").exists()
    missing = bedload_command("case", str(tmp_path / "none.toml"))
    assert missing.returncode == 1 and "cannot be read" in missing.stderr
    # options are checked too
    proc = bedload_command("run", "--spinup", "-1")
    assert proc.returncode == 2 and "--spinup: must be >= 0, got -1" in proc.stderr


def test_bedload_case_prints_a_case_file_that_reads_back(tmp_path):
    proc = bedload_command("case", "--run", "3")
    assert proc.returncode == 0, proc.stderr
    assert cases.read_case(write(tmp_path / "run3.toml", proc.stdout)) == model.case(3)


def test_doc_case_files_are_valid():
    """Every ```toml block of doc/main_job.md is a valid case file."""
    text = (REPO / "doc" / "main_job.md").read_text()
    blocks = re.findall(r"```toml\n(.*?)```", text, re.S)
    assert len(blocks) >= 2
    for block in blocks:
        model.make_case(__import__("tomllib").loads(block), "doc/main_job.md")


# -- the LAMMPS variables of a case ---------------------------------------------------------

RUN3_BY_HAND = """name = "run3"
run = 3
d = 0.5
sigma_rel = 2.60
h = 8.29
ustar = 13.6
taustar = 0.23
bed = "regular"
e = 0.70
f = 0.40
"""


def stage_variables(settings, out):
    """The -var values of both stages of every case of the job, by case name."""
    found = {}
    for case in job_cases(settings):
        found[case.name] = [pipeline.make_job(case, mode, settings, out, {}).variables
                            for mode in layout.MODES]
    return found


@pytest.mark.parametrize("how", ["by hand", "written", "run only"])
def test_run3_as_a_case_file_gives_the_variables_of_runs_3(tmp_path, how):
    text = {"by hand": RUN3_BY_HAND, "written": cases.case_text(model.case(3)),
            "run only": "run = 3\n"}[how]
    path = write(tmp_path / "run3.toml", text)
    table = settings_of(run_args("--runs", "3"))
    from_file = settings_of(run_args("--case", str(path)))
    assert from_file.runs == () and len(from_file.cases) == 1
    expected = stage_variables(table, tmp_path)
    assert stage_variables(from_file, tmp_path) == expected
    variables = expected["run3"][0]
    assert variables["bl_run"] == 3 and variables["ustar"] == 13.6 and variables["bed"] == "regular"


def test_job_case_names_are_unique(tmp_path):
    path = write(tmp_path / "run3.toml", "run = 3\n")
    with pytest.raises(model.CaseError, match="two cases of the job are named 'run3'"):
        settings_of(run_args("--runs", "3", "--case", str(path)))


def test_options_reach_the_settings_and_the_lammps_variables(tmp_path):
    settings = settings_of(run_args("--runs", "2", "--seed", "7", "--spinup", "0.3",
                                             "--dump-interval", "0.02"))
    assert (settings.seed, settings.spinup, settings.dump_time) == (7, 0.3, 0.02)
    variables = stage_variables(settings, tmp_path)["run2"][0]
    assert (variables["seed"], variables["spinup"], variables["dump_time"]) == (9, 0.3, 0.02)
    write_settings(tmp_path, settings)
    assert read_settings(tmp_path) == settings
    assert "seed 7\n" in JobLayout(tmp_path).settings.read_text()


# -- the main job end to end for a case file -------------------------------------------------

@pytest.fixture(scope="module")
def flume_job(tmp_path_factory):
    """`bedload run --quick --case flume.toml` on tiny settings, then `bedload report`."""
    folder = tmp_path_factory.mktemp("flume")
    case_file = write(folder / "flume.toml", FLUME)
    out = folder / "out"
    proc = bedload_command("run", *TINY, "--case", str(case_file), "--seed", "5",
                           "--spinup", "0.3", "--dump-interval", "0.02", "--out", str(out))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out, cases.read_case(case_file), proc


def test_case_run_writes_results_csv_and_json(flume_job):
    out, case, proc = flume_job
    with open(JobLayout(out).results_csv, newline="") as stream:
        reader = csv.DictReader(stream)
        rows = list(reader)
    assert tuple(reader.fieldnames) == RESULT_COLUMNS
    for column in ("case", "mode", "grains", "hop_length_d", "hop_height_d", "u_p",
                   "collision_rate", "q_b", "q_mpm", "q_wong_parker", "d", "sigma_rel", "nu",
                   "ustar", "slope", "h", "e", "f", "e_p", "f_p", "bed", "bed_seed", "seed",
                   "spinup", "dump_interval"):
        assert column in reader.fieldnames, column
    assert [(r["case"], r["mode"]) for r in rows] == [("flume", "single"), ("flume", "multi")]
    objects = json.loads(JobLayout(out).results_json.read_text())
    assert [tuple(o) for o in objects] == [RESULT_COLUMNS] * 2
    single, multi = objects
    assert single["grains"] == 20 and multi["grains"] > 0
    assert single["q_b"] is None and multi["q_b"] > 0 and single["collision_rate"] == 0
    assert multi["collision_rate"] > 0
    assert (multi["bed"], multi["bed_seed"], multi["e"], multi["slope"], multi["seed"],
            multi["spinup"], multi["dump_interval"]) == ("random", 7, 0.6, 0.02, 5, 0.3, 0.02)
    assert multi["ustar"] == case.ustar and multi["q_mpm"] == pytest.approx(case.mpm_rate())
    # the CSV holds the JSON's numbers
    assert float(rows[1]["hop_length_d"]) == multi["hop_length_d"]
    assert rows[0]["q_b"] == "" and rows[1]["bed"] == "random"
    assert "BEDLOAD results:" in proc.stdout and "BEDLOAD flume (tau*" in proc.stdout


def test_case_run_reaches_lammps(flume_job):
    out, case, _ = flume_job
    for mode in layout.MODES:
        files = JobLayout(out).stage("flume", mode)
        summary = readers.read_summary(files.summary)
        assert (summary["case"], summary["run"]) == ("flume", 0)
        assert summary["ustar"] == pytest.approx(case.ustar, rel=1e-12)
        assert summary["taustar"] == pytest.approx(case.taustar, rel=1e-12)
        assert summary["dt"] == pytest.approx(case.dt_eq7, rel=1e-12)
        steps = DumpFile(files.dump).timesteps
        assert np.all(np.diff(steps) == round(0.02 / summary["dt"]))    # --dump-interval
        log = files.log.read_text()
        assert "bedload/wall random 7 diameter 0.5 plane 0.0 restitution 0.6 0.4" in log
    # stage 2 starts clear of the random bed that fix bedload/wall builds
    multi = JobLayout(out).stage("flume", "multi")
    bed = np.loadtxt(multi.bed_file, ndmin=2)
    init = multi.init.read_text().splitlines()
    atoms = init.index("Atoms # sphere")
    rows = np.array([line.split() for line in init[atoms + 2:init.index("Velocities") - 1]],
                    dtype=float)
    assert np.std(bed[:, 2]) > 0.1 * case.d      # random heights, sigma d/3
    gap = np.hypot(rows[:, 4, None] - bed[None, :, 1], rows[:, 5, None] - bed[None, :, 2])
    assert gap.min() >= case.d * (1 - 1e-9)


def test_case_run_report_and_its_case_file(flume_job):
    out, case, _ = flume_job
    job = JobLayout(out)
    text = job.report.read_text()
    assert text.startswith("# BEDLOAD main job: flume, single and multi")
    assert "## Cases" in text and "| flume |" in text and "random (seed 7)" in text
    assert cases.read_case(job.case_file("flume")) == case
    assert read_settings(out).cases == (case,)
    job.results_csv.unlink()
    proc = bedload_command("report", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    assert job.results_csv.is_file() and "BEDLOAD flume" in proc.stdout


def test_plain_progress_lines_when_not_a_terminal(flume_job):
    _, _, proc = flume_job
    assert "[1/2] flume single: 20 grains" in proc.stderr
    assert "[2/2] flume multi:" in proc.stderr
    assert "\r" not in proc.stderr and "\033[" not in proc.stderr


# -- --seed ----------------------------------------------------------------------------------

def test_seed_changes_the_start_and_the_same_seed_reproduces_it(tmp_path):
    settings = replace(QUICK, runs=(1,), blocks=1, single_grains=20, grains=40,
                       spinup=0.1, trace_time=0.1)
    for name, seed in (("a", 11), ("b", 11), ("c", 12)):
        pipeline.run_all(replace(settings, seed=seed), tmp_path / name, stream=io.StringIO())

    def start(name, mode):
        first = DumpFile(JobLayout(tmp_path / name).stage(1, mode).dump)[0]
        return first.data

    for mode in layout.MODES:
        assert np.array_equal(start("a", mode), start("b", mode)), mode
    assert not np.array_equal(start("a", "single"), start("c", "single"))
    init = {name: JobLayout(tmp_path / name).stage(1, "multi").init.read_text()
            for name in "abc"}
    assert init["a"] == init["b"] != init["c"]


# -- progress through tqdm ------------------------------------------------------------------

class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_on_a_terminal_shows_tqdm_bars(tmp_path):
    pytest.importorskip("tqdm")
    job = Job(3, "multi", tmp_path, {}, total_steps=1000, block_steps=100,
                       spinup_steps=100)
    RunLayout(tmp_path).log.write_text("   Step Time v_N\n       0  0  100\n"
                                         "     550  0.4  100\n")
    job.started = __import__("time").time() - 10.0
    stream = Terminal()
    with Progress(stream) as progress:
        progress.expected = 2
        progress.add(job)
        progress._show()
        shown = stream.getvalue()
        progress.finish(job, "run 3 multi: done")
    # the job's bar: run, stage, percent, block, time left; the stages done; carriage returns
    assert re.search(r"run 3 multi:  50%\|.*\| block 4, at most 0:10 left", shown), shown
    assert "BEDLOAD: 0/2 stages done" in shown and "\r" in shown
    assert "[1/2] run 3 multi: done\n" in stream.getvalue()
    assert "BEDLOAD: 1/2 stages done" in stream.getvalue()


# -- bedload.readers against reference parses of the same files (numpy.loadtxt, split) ------

def chunk_blocks_by_rows(path):
    """Reference parse of a fix ave/chunk file: np.loadtxt over each block's rows."""
    lines = [line for line in Path(path).read_text().splitlines() if not line.startswith("#")]
    blocks, k = [], 0
    while k < len(lines):
        step, count, _ = lines[k].split()
        table = np.loadtxt(lines[k + 1:k + 1 + int(count)], ndmin=2)
        blocks.append((int(step), table))
        k += 1 + int(count)
    return blocks


def test_chunk_reader_equals_the_rows_numpy_loadtxt_reads(flume_job):
    out, _, _ = flume_job
    for mode in layout.MODES:
        path = JobLayout(out).stage("flume", mode).profile
        blocks = readers.read_chunk_blocks(path)
        reference = chunk_blocks_by_rows(path)
        assert len(blocks) == len(reference) >= 2
        for block, (step, table) in zip(blocks, reference):
            assert block.step == step
            assert np.array_equal(block.coord, table[:, 1])
            assert np.array_equal(block.count, table[:, 2])
            assert np.array_equal(block.values["vx"], table[:, 3])
            assert np.array_equal(block.values["vy"], table[:, 4])


def test_collision_reader_equals_the_values_parsed_by_hand(flume_job, tmp_path):
    out, _, _ = flume_job
    path = layout.gz(JobLayout(out).stage("flume", "multi").collision_events)
    events = readers.read_collision_events(path)
    import gzip
    with gzip.open(path, "rt") as stream:
        values = " ".join(line for line in stream if not line.startswith("#")).split()
    table = np.array(values, dtype=float).reshape(-1, len(readers.COLLISION_COLUMNS))
    assert table.shape[0] > 0
    for k, name in enumerate(readers.COLLISION_COLUMNS):
        assert np.array_equal(events[name], table[:, k]), name
    empty = write(tmp_path / "none.events", "# no collisions\n")
    assert readers.read_collision_events(empty)["y"].shape == (0,)
    cut = write(tmp_path / "cut.events", " ".join(["1"] * 19) + "\n" + "1 2 3\n")
    with pytest.raises(readers.EventFormatError, match="collision row with 3 values, expected 19"):
        readers.read_collision_events(cut)


def test_progress_reads_the_log_itself_as_lammps_formats_waits_for_the_run_end(flume_job,
                                                                               tmp_path):
    """lammps.formats.LogFile keeps a run's thermo rows once the run has ended: a log in
    progress has none, where the progress display needs its last step."""
    out, _, _ = flume_job
    log = JobLayout(out).stage("flume", "single").log
    finished = LogFile(str(log))
    job = Job("flume", "single", log.parent, {}, 1, 1, 0)
    job.poll()
    assert job.step == finished.runs[-1]["Step"][-1]
    text = log.read_text()
    partial = write(RunLayout(tmp_path).log, text[:text.rindex("Loop time")])
    in_progress = LogFile(str(partial))
    assert len(in_progress.runs) == len(finished.runs) - 1
    job = Job("flume", "single", tmp_path, {}, 1, 1, 0)
    job.poll()
    assert job.step == finished.runs[-1]["Step"][-1]
