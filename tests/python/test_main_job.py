"""The main job (issue 5): examples/bedload/in.bedload, fix bedload/converge and the
two-stage pipeline with its statistics and report, on quick settings.

Tolerances: PDFs integrate to 1 within 1% (the issue's requirement); the styles'
histograms and the offline ones from the same event files agree to 1e-9 (they bin the
same events; printed with 15 digits); p(y) online (every 10 steps) and offline (dump
frames) agree within 3x the L1 distance their sampling errors explain.
"""

import io
import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from bedload import layout, model, paths, physics, pipeline, readers, report, runner, stats
from bedload.collect import collect
from bedload.job import QUICK
from bedload.layout import JobLayout, RunLayout
from bedload.physics import BedRow
from bedload.progress import Job, Progress
from bedload.readers import DumpFile
from conftest import expect_lammps_error
from scenes import script

SCRIPT = paths.main_script()
POTENTIALS = paths.potentials()
QUICK = QUICK


@pytest.fixture(scope="module")
def run3(tmp_path_factory):
    """Both stages of run 3 on the quick settings, and the report."""
    out = tmp_path_factory.mktemp("main_job")
    stream = io.StringIO()
    settings = replace(QUICK, runs=(3,))
    results = pipeline.run_all(settings, out, stream=stream, progress_every=0.2)
    path = report.write_report(out, settings, results)
    return out, results, collect(out, 3, check_events=True), path, stream.getvalue()


def test_pipeline_writes_every_file_and_the_report(run3):
    out, results, _, path, _ = run3
    job = JobLayout(out)
    for mode in layout.MODES:
        files = job.stage(3, mode)
        for written in (files.log, files.profile, files.converge, layout.gz(files.wall_events),
                        files.wall_hist, files.dump, files.trace, files.summary):
            assert written.stat().st_size > 0, (mode, written.name)
        assert not files.wall_events.exists()    # replaced by its gz copy
    multi = job.stage(3, "multi")
    for written in (multi.init, layout.gz(multi.collision_events), multi.collision_hist):
        assert written.stat().st_size > 0, written.name
    assert path == job.report
    text = path.read_text()
    figures = sorted(job.figures.glob("*.png"))
    assert len(figures) == 9 == len(layout.FIGURES)
    assert figures == sorted(job.figure(name) for name in layout.FIGURES)
    for figure in figures:
        assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"figures/{figure.name}" in text
    assert "| run 3 |" in text and "Wong-Parker" in text and "MPM" in text


def test_statistics_are_finite_and_normalised(run3):
    _, results, st, _, _ = run3
    for mode, data in st.modes.items():
        assert abs(data.profile.integral() - 1) < 0.01, mode
        assert abs(data.profile_offline.integral() - 1) < 0.01, mode
        for q in stats.WALL_QUANTITIES:
            for pdf in (data.wall_online[q], data.wall_offline[q]):
                assert np.all(np.isfinite(pdf.density)), (mode, q)
                assert abs(pdf.integral() - 1) < 0.01, (mode, q, pdf.integral())
        for key in ("u_in", "v_in", "u_out", "v_out", "hop_length", "hop_height", "u_mean",
                    "q_b", "collision_rate"):
            assert math.isfinite(data.summary[key]), (mode, key)
        assert data.summary["contacts"] > 100 and data.summary["hops"] > 100
        assert data.summary["out_of_range"] / data.summary["contacts"] < 0.01
    multi = st.modes["multi"]
    assert abs(multi.collision_online.integral() - 1) < 0.01
    assert abs(multi.collision_offline.integral() - 1) < 0.01
    assert multi.summary["collisions"] > 100
    # stage 1 has no collisions
    assert st.modes["single"].summary["collisions"] == 0


def test_report_without_the_event_check_finds_the_same_traced_collision(run3):
    """The report scans the collision events from their start only, piece by piece, for
    the first collision of two traced grains: the one a read of the whole file finds."""
    out, _, st, _, _ = run3
    quick = collect(out, 3)
    assert quick.modes["multi"].collision_pair == st.modes["multi"].collision_pair
    assert st.modes["multi"].collision_pair is not None
    assert quick.modes["multi"].wall_offline is None and "wall_l1_max" not in \
        quick.modes["multi"].agreement()


def test_online_and_offline_statistics_agree(run3):
    _, _, st, _, _ = run3
    for mode, data in st.modes.items():
        a = data.agreement()
        assert a["wall_l1_max"] < 1e-9, (mode, a)
        assert a["pdf_l1"] < 3 * a["pdf_l1_sampling"], (mode, a)
        # the same events, the same means
        for q in ("u_in", "v_in", "u_out", "v_out", "angle_in", "angle_out"):
            assert data.wall_samples[q].mean() == pytest.approx(data.summary[q], rel=1e-9,
                                                                  abs=1e-9), (mode, q)
        # u_p(y) weighted by p(y): within 2% of each other
        on, off = stats.coarsen(data.profile, 5), stats.coarsen(data.profile_offline, 5)
        assert physics.weighted_profile_change(on.u, off.u, on.pdf) < 0.02, mode
    multi = st.modes["multi"]
    assert multi.agreement()["collision_l1"] < 1e-9
    assert multi.collisions["y"].size == multi.summary["collisions"]


def test_multi_stage_conserves_the_grains_it_was_given(run3):
    out, results, st, _, _ = run3
    multi = JobLayout(out).stage(3, "multi")
    header = multi.init.read_text().splitlines()[2]
    placed = int(header.split()[0])
    counts = {frame.natoms for frame in DumpFile(multi.dump)}
    assert counts == {placed} and st.modes["multi"].summary["grains"] == placed
    # N = n L W from the single stage's mean velocity and the MPM rate (doc/model.md, section 4)
    case = model.case(3)
    u_mean = st.modes["single"].summary["u_mean"]
    n, length = model.control_volume(case, u_mean, QUICK.grains)
    assert (n, length) == (placed, pytest.approx(st.modes["multi"].summary["length"]))
    per_area = case.grains_per_area(u_mean)
    assert placed == round(per_area * length * case.width)
    assert case.width == pytest.approx(math.pi / 2 * case.d)    # the 3d collision rate


def test_stage_two_starts_from_the_single_stage_profile(run3):
    out, _, st, _, _ = run3
    case = model.case(3)
    init = JobLayout(out).stage(3, "multi").init.read_text().splitlines()
    atoms = init.index("Atoms # sphere")
    velocities = init.index("Velocities")
    rows = np.array([line.split() for line in init[atoms + 2:velocities - 1]], dtype=float)
    x, y = rows[:, 4], rows[:, 5]
    # no overlap between grains (periodic in x) or with the regular bed grains
    dx = x[:, None] - x[None, :]
    dx -= np.round(dx / (st.modes["multi"].summary["length"])) * st.modes["multi"].summary["length"]
    dist = np.hypot(dx, y[:, None] - y[None, :]) + np.eye(len(x)) * 1e9
    assert dist.min() >= case.d * (1 - 1e-9)
    bed = BedRow.regular(st.modes["multi"].summary["length"], case.d)
    assert bed.nearest_distance(x, y).min() >= case.d * (1 - 1e-9)
    # heights follow p(y) of the single stage: mean height within 4 standard errors
    prof = st.modes["single"].profile
    w = prof.pdf * stats.bin_widths(prof.centres)
    mean = np.sum(w * prof.centres)
    spread = math.sqrt(np.sum(w * (prof.centres - mean) ** 2))
    assert abs(y.mean() - mean) < 4 * spread / math.sqrt(len(y))


def test_progress_display_reports_each_stage(run3):
    _, _, _, _, shown = run3
    assert "[1/2] run 3 single:" in shown and "[2/2] run 3 multi:" in shown
    assert "converged" in shown and "wall" in shown


def test_progress_line_gives_percent_block_and_time_left(tmp_path):
    """A job's progress comes from the thermo lines of its log: percent of the most steps,
    the block it is in, and an upper bound of the time left."""
    job = Job(3, "multi", tmp_path, {}, total_steps=1000, block_steps=100,
                       spinup_steps=100)
    RunLayout(tmp_path).log.write_text(
        "thermo_style custom step time v_N\n   Step Time v_N\n       0  0  100\n"
        "     550  0.4  100\n")
    job.started = __import__("time").time() - 10.0
    stream = io.StringIO()
    progress = Progress(stream, every=0.05)
    progress.expected = 2
    with progress:
        progress.add(job)
        __import__("time").sleep(0.3)
        progress.finish(job, "run 3 multi: done")
    lines = [line for line in stream.getvalue().splitlines() if "done," in line]
    assert lines, stream.getvalue()
    # 550 of 1100 steps: 50%, block 4 after the spin-up; 10 s for half: at most 0:10 left
    assert "run 3 multi:  50% block 4, at most 0:10 left" in lines[-1]
    assert "[1/2] run 3 multi: done" in stream.getvalue()


@pytest.fixture(scope="module")
def singles(tmp_path_factory):
    """Stage 1 of all five runs on the quick settings."""
    out = tmp_path_factory.mktemp("singles")
    settings = QUICK
    from concurrent.futures import ThreadPoolExecutor
    with Progress(io.StringIO()) as progress, ThreadPoolExecutor(2) as pool:
        progress.expected = 5
        jobs = {run: pool.submit(pipeline.single_stage, model.case(run), settings, out, progress)
                for run in model.RUNS}
        return out, {run: job.result() for run, job in jobs.items()}


def test_single_mode_hops_grow_with_the_shields_number(singles):
    _, results = singles
    lengths = [results[run]["hop_length"] for run in model.RUNS]
    heights = [results[run]["hop_height"] for run in model.RUNS]
    assert all(b > a for a, b in zip(lengths, lengths[1:])), lengths
    assert all(b > a for a, b in zip(heights, heights[1:])), heights
    velocities = [results[run]["u_mean"] for run in model.RUNS]
    assert all(b > a for a, b in zip(velocities, velocities[1:])), velocities


# margin of the upper velocity bound: a grain falling from the top of its hop keeps the
# speed it had there, so it passes the flow at its current height by up to the flow's
# increase over its descent; measured: at most 0.21 u_top (u_top = U at the highest grain)
# over the five runs on quick and on 1000-grain settings. Stated margin: 0.3 u_top.
VELOCITY_MARGIN = 0.3


def test_single_mode_grain_velocities_stay_between_zero_and_the_flow(singles):
    out, _ = singles
    for run in model.RUNS:
        case = model.case(run)
        files = JobLayout(out).stage(run, "single")
        frames = list(DumpFile(files.dump))
        y = np.concatenate([f["y"] for f in frames])
        u = np.concatenate([f["vx"] for f in frames])
        u_top = float(case.flow_velocity(y.max()))
        assert u.min() >= 0.0, (run, u.min())       # measured: > 0.11 u_top
        excess = u - case.flow_velocity(y)
        assert excess.max() <= VELOCITY_MARGIN * u_top, (run, excess.max(), u_top)
        # mean profile: between 0 and the flow at every height with grains
        prof = stats.online_profile(files.profile)
        seen = prof.pdf * stats.bin_widths(prof.centres) > 1e-3
        assert np.all(prof.u[seen] > 0), run
        assert np.all(prof.u[seen] < case.flow_velocity(prof.centres[seen])), run


# -- the input script through every runner, and fix bedload/converge ------------------------

def small_variables(tmp_path, mode="multi", **extra):
    """A short stage in `tmp_path`, its outputs named by in.bedload's defaults."""
    variables = {"bl_potentials": POTENTIALS, "bl_run": 4, "mode": mode, "grains": 40,
                 "length": 60, "block": 0.2, "blocks": 3, "spinup": 0.2, "out": tmp_path,
                 "trace_time": 0.1, "dump_time": 0.05}
    variables.update(extra)
    return variables


def test_input_script_names_its_outputs_as_the_layout_does():
    """in.bedload's defaults of the *_file variables are bedload.layout's names (a run by
    hand writes the pipeline's files), and every output it writes into `out` is named by
    one of them."""
    text = SCRIPT.read_text()
    defaults = dict(re.findall(r"^variable\s+(\w+_file)\s+index\s+(\S+)\s*$", text, re.M))
    assert defaults == {layout.script_variable(attribute): name
                        for attribute, name in layout.SCRIPT_FILES.items()}
    commands = [line for line in text.splitlines() if not line.lstrip().startswith("#")]
    written = re.findall(r"\$\{out\}/(\S+?)[\s\"']", "\n".join(commands) + "\n")
    assert sorted(written) == sorted(f"${{{name}}}" for name in defaults)
    variables = RunLayout(Path("/some/stage")).variables()
    assert variables["out"] == str(Path("/some/stage").resolve())
    assert {key: variables[key] for key in defaults} == defaults


def test_input_script_runs_unchanged_with_every_runner(lammps_runner, tmp_path):
    files = RunLayout(tmp_path)
    proc = runner.run(lammps_runner, SCRIPT, variables=small_variables(tmp_path),
                      extra_args=("-log", str(files.log), "-screen", "none"))
    summary = readers.read_summary(files.summary)
    assert summary["grains"] == 40 and summary["mode"] == "multi"
    assert summary["dt"] == pytest.approx(model.case(4).dt_eq7, rel=1e-12)
    assert summary["collisions"] > 0 and summary["contacts"] > 0
    # the three builds give the same numbers (the reference is lmp_bedload's)
    reference = tmp_path.parent / "reference_summary.txt"
    if lammps_runner == "lmp_bedload":
        reference.write_text(files.summary.read_text())
    elif reference.exists():
        assert files.summary.read_text() == reference.read_text()


def test_input_script_runs_from_python(tmp_path):
    import bedload
    variables = small_variables(tmp_path, mode="single")
    args = ["-log", "none", "-screen", "none", "-nocite"]
    for name, value in variables.items():
        args += ["-var", name, str(value)]
    lmp = bedload.lammps(cmdargs=args)
    try:
        lmp.file(str(SCRIPT))
        assert lmp.get_natoms() == 40
    finally:
        lmp.close()
    summary = readers.read_summary(RunLayout(tmp_path).summary)
    assert summary["collisions"] == 0 and summary["hops"] > 0


def test_time_step_is_eq7_unless_overridden(tmp_path):
    factor = tmp_path / "factor"
    factor.mkdir()
    runner.run("lmp_bedload", SCRIPT, variables=small_variables(factor, mode="single",
                                                                dt_factor=4))
    assert readers.read_summary(RunLayout(factor).summary)["dt"] == pytest.approx(
        4 * model.case(4).dt_eq7, rel=1e-12)
    explicit = tmp_path / "explicit"
    explicit.mkdir()
    runner.run("lmp_bedload", SCRIPT, variables=small_variables(explicit, mode="single",
                                                                dt=2.5e-4))
    assert readers.read_summary(RunLayout(explicit).summary)["dt"] == 2.5e-4


def test_converge_stops_the_run_and_reports_the_changes(tmp_path):
    runner.run("lmp_bedload", SCRIPT, variables=small_variables(
        tmp_path, mode="single", blocks=50, tolerance=0.05, grains=200))
    files = RunLayout(tmp_path)
    summary = readers.read_summary(files.summary)
    table = readers.read_converge(files.converge)
    assert summary["converged"] == 1
    assert summary["blocks"] < 49          # stopped before the 50 blocks asked for
    assert table[-1, 4] == 1 and np.all(table[:-2, 4] == 0)
    assert np.all(table[-2:, 2] < 0.05) and np.all(table[-2:, 3] < 0.05)
    # the changes it reports are those of the fix ave/chunk blocks it read
    blocks = readers.read_chunk_blocks(files.profile)
    for row in table:
        k = int(row[1])
        new, old = blocks[k], blocks[k - 1]
        p_new, p_old = new.count / new.count.sum(), old.count / old.count.sum()
        assert row[2] == pytest.approx(np.abs(p_new - p_old).sum(), rel=1e-4, abs=1e-9)
        w = new.count
        change = np.sum(w * np.abs(new.values["vx"] - old.values["vx"])) / np.sum(
            w * np.abs(new.values["vx"]))
        assert row[3] == pytest.approx(change, rel=1e-3, abs=1e-6)


# one grain and a fix ave/chunk for fix bedload/converge to read
CONVERGE_SCENE = script("compute layers all chunk/atom bin/1d y 0.0 1.0 units box",
                        "fix prof all ave/chunk 1 10 10 layers vx ave running",
                        grains=[(5, 5)], box=(0, 10, 0, 10), boundary="p f p", atom_map=False,
                        material=False)


def test_converge_stop_ends_only_its_own_run(tmp_path):
    script = tmp_path / "in.two_runs"
    script.write_text(CONVERGE_SCENE + """set type 1 diameter 0.5
fix conv all bedload/converge 10 prof pdf 2 profile 3 tolerance 0.1 stop yes
fix nve all nve/sphere
fix 2d all enforce2d
timestep 0.001
run 1000
print "FIRST $(step) $(f_conv[4]) $(f_conv[5])"
run 100
print "SECOND $(step)"
""")
    proc = runner.run("lmp_bedload", script)
    # a resting grain: no change from the second comparison on; converged after 2 blocks
    assert "FIRST 30 1 30" in proc.stdout
    assert "SECOND 130" in proc.stdout




@pytest.mark.parametrize("line, fragment", [
    ("fix conv all bedload/converge 10 prof profile 3", "keyword 'pdf' is required"),
    ("fix conv all bedload/converge 0 prof pdf 2", "block length N must be an integer from 1"),
    ("fix conv all bedload/converge 10 prof pdf 0", "keyword 'pdf' column must be an integer from 1"),
    ("fix conv all bedload/converge 10 prof pdf 2 tolerance 0", "must be a number > 0 and <= 2"),
    ("fix conv all bedload/converge 10 prof pdf 2 blocks 0",
     "keyword 'blocks' count k must be an integer from 1"),
    ("fix conv all bedload/converge 10 prof pdf 2 stop maybe", "needs yes or no"),
    ("fix conv all bedload/converge 10 prof pdf 2 colour red", "unknown keyword 'colour'"),
    ("fix conv all bedload/converge 10 nothere pdf 2", "no fix with ID nothere"),
    ("fix conv all bedload/converge 15 prof pdf 2", "not a multiple of fix prof"),
    ("fix conv all bedload/converge 10 prof pdf 9", "fix prof has 3 columns, column 9"),
])
def test_converge_bad_input_names_the_keyword(tmp_path, line, fragment):
    script = tmp_path / "in.bad"
    script.write_text(f"{CONVERGE_SCENE}{line}\nrun 10\n")
    expect_lammps_error("lmp_bedload", script, fragment)


def test_converge_must_follow_the_fix_it_reads(tmp_path):
    script = tmp_path / "in.order"
    script.write_text(CONVERGE_SCENE + "fix conv all bedload/converge 10 prof pdf 2\nunfix prof\n"
                      "fix prof all ave/chunk 1 10 10 layers vx ave running\nrun 10\n")
    expect_lammps_error("lmp_bedload", script, "define it after fix prof")


def test_mode_must_be_single_or_multi(tmp_path):
    proc = runner.run("lmp_bedload", SCRIPT, variables=small_variables(tmp_path, mode="both"),
                      check=False)
    assert proc.returncode != 0
    assert "variable mode must be single or multi, got both" in proc.stdout


# -- the readers of the statistics files ----------------------------------------------------

def test_chunk_reader_rejects_a_cut_block(run3, tmp_path):
    out = run3[0]
    text = JobLayout(out).stage(3, "single").profile.read_text().splitlines()
    cut = tmp_path / "cut_profile.txt"
    cut.write_text("\n".join(text[:-3]) + "\n")
    with pytest.raises(readers.OutputFormatError, match="rows"):
        readers.read_chunk_blocks(cut)
    bad = tmp_path / "bad.txt"
    bad.write_text("# Chunk Coord1 Ncount vx\n1 2\n")
    with pytest.raises(readers.OutputFormatError, match="not a fix ave/chunk file"):
        readers.read_chunk_blocks(bad)


def test_pipeline_takes_a_relative_output_folder(tmp_path, monkeypatch):
    # LAMMPS runs in the script's folder: a relative --out must still name the caller's
    monkeypatch.chdir(tmp_path)
    settings = replace(QUICK, runs=(1,), blocks=2, single_grains=20, grains=40)
    results = pipeline.run_all(settings, "relative", stream=io.StringIO())
    assert results["run1"]["multi"]["grains"] > 0
    assert JobLayout(tmp_path / "relative").stage(1, "multi").log.stat().st_size > 0
