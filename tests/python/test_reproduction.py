"""The reproduction report's machinery (issue 16): the open assumptions as inputs of the main
job (the log law's datum, the slice thickness W, the rest threshold, the tau* of the
transport formula), the offline statistics of bedload.reproduction under each sampling
choice, the sensitivity bench and the fits of measured saltation.

Tolerances: statistics recomputed offline from the event files equal the styles' own means
to 1e-9 (the same events, printed with 15 digits); the sampled moments of 2e5 normal
samples are within 5 standard errors of their exact values.
"""

import io
import json
import math
from dataclasses import replace

import numpy as np
import pytest

from bedload import measured, model, paths, pipeline, reproduction, runner
from bedload.layout import RunLayout
from scenes import D
from bedload.job import QUICK
from bedload import readers

SCRIPT = paths.main_script()
POTENTIALS = paths.potentials()


def small_variables(out, mode="single", **extra):
    variables = {"bl_potentials": POTENTIALS, "bl_run": 4, "mode": mode, "grains": 40,
                 "length": 60, "block": 0.2, "blocks": 3, "spinup": 0.2, "out": out,
                 "trace_time": 0.2, "dump_time": 0.05, "traced": 40}
    variables.update(extra)
    return variables


def run_stage(tmp_path, name, **extra):
    out = tmp_path / name
    out.mkdir()
    runner.run("lmp_bedload", SCRIPT, variables=small_variables(out, **extra),
               extra_args=("-log", str(RunLayout(out).log), "-screen", "none"))
    return out


# -- the open assumptions as inputs ------------------------------------------------------

def test_case_takes_datum_and_width_with_their_defaults(tmp_path):
    case = model.case(3)
    assert (case.datum, case.width) == (0.0, 0.5 * math.pi * case.d)
    other = model.make_case({"run": 3, "datum": 0.125, "width": 0.785})
    assert (other.datum, other.width) == (0.125, 0.785)
    assert other.variables()["datum"] == 0.125 and other.variables()["width"] == 0.785
    with pytest.raises(model.CaseError, match=r"width \(cm\) must be > 0, got -1"):
        model.make_case({"run": 3, "width": -1})
    # a case file keeps both
    path = tmp_path / "wide.toml"
    from bedload import cases
    cases.write_case(other, path)
    assert cases.read_case(path) == other


def test_control_volume_holds_n_l_w_grains_for_any_width_and_taustar():
    """N = n L W: a wider slice holds the same N over a length shorter by the ratio of the
    widths; the table's tau* label gives N in the ratio of the two MPM rates."""
    case = model.case(3)
    u_mean = 96.0
    narrow = replace(case, width=case.d)
    n_d, length_d = model.control_volume(narrow, u_mean, 5000)
    wide = replace(case, width=0.5 * math.pi * case.d)
    n_w, length_w = model.control_volume(wide, u_mean, 5000)
    assert abs(n_w / length_w - n_d / length_d * 0.5 * math.pi) / (n_d / length_d) < 2e-3
    per_area = case.grains_per_area(u_mean)
    assert n_d == pytest.approx(per_area * length_d * case.d, abs=0.5)
    n_l, length_l = model.control_volume(narrow, u_mean, 5000, taustar=case.taustar)
    ratio = case.mpm_rate(case.taustar) / case.mpm_rate()
    assert ratio < 1
    assert (n_l / length_l) / (n_d / length_d) == pytest.approx(ratio, rel=2e-3)
    assert narrow.transport_rate(1000.0, 10.0) == pytest.approx(
        case.transport_rate(1000.0, 10.0) * (0.5 * math.pi), rel=1e-12)


def test_input_script_passes_datum_width_and_rest_to_the_styles(tmp_path):
    """-var datum reaches flow log, -var bed_rest reaches both bed fixes, -var width changes
    q_B alone: the same grains move the same way, and q_B scales as 1/W (default pi d / 2)."""
    base = run_stage(tmp_path, "base")
    wide = run_stage(tmp_path, "wide", width=2 * D)
    high = run_stage(tmp_path, "high", datum=0.25 * D)
    rest = run_stage(tmp_path, "rest", bed_rest=5.0)
    s_base, s_wide = (readers.read_summary(RunLayout(o).summary) for o in (base, wide))
    for key in ("hop_length", "hop_height", "u_mean", "contacts"):
        assert s_wide[key] == s_base[key], key
    assert s_wide["q_b"] == pytest.approx(s_base["q_b"] * math.pi / 4, rel=1e-12)
    log_high = RunLayout(high).log.read_text()
    assert f"flow log 15.6 0.4 0.5 {0.25 * D:g}" in log_high
    s_high = readers.read_summary(RunLayout(high).summary)
    assert s_high["u_mean"] < s_base["u_mean"]    # a higher datum: slower flow at every height
    log_rest = RunLayout(rest).log.read_text()
    assert log_rest.count("rest 5.0") >= 2
    assert "rest auto" in RunLayout(base).log.read_text()


# -- offline statistics under each sampling choice --------------------------------------

def test_sampling_rejects_an_unknown_choice():
    with pytest.raises(ValueError, match="contacts must be one of all, no_rest, airborne"):
        reproduction.Sampling(contacts="some")


def test_rest_speed_is_the_case_threshold_unless_given():
    """rest auto's threshold is the case's (checked against the wall's kernel in
    test_physics.py); a number given instead is taken as it is."""
    case = model.case(1)
    assert reproduction.rest_speed(case) == case.rest_speed() > 0
    assert reproduction.rest_speed(case, 3.0) == 3.0


def test_contacts_are_classified_by_normal_rebound_speed_and_step_end():
    case = model.case(1)
    dt = 1e-3
    v_rest = reproduction.rest_speed(case)
    # flat contacts (alpha 0, n = +y): normal speed v_in; rest where f |v_in| < v_rest
    v_in = np.array([-10.0, -0.9 * v_rest / case.f, -1.1 * v_rest / case.f, 0.5])
    contacts = {"alpha": np.zeros(4), "u_in": np.full(4, 30.0), "v_in": v_in,
                "step": np.array([10, 11, 12, 13.0]),
                "time": np.array([9.5e-3, 11e-3, 12e-3, 12.2e-3])}
    rest, rolling = reproduction.classify_contacts(contacts, case, dt)
    assert rest.tolist() == [False, True, False, True]
    assert rolling.tolist() == [False, False, True, False]    # at its step's end, not rest
    # a plane inclined at 30 degrees, n = (-sin 30, cos 30): a horizontal velocity u has the
    # normal speed u/2 into it; f u/2 = 2 cm/s rests (below 2.249), 4 cm/s rebounds
    tilted = dict(contacts, alpha=np.full(4, 30.0), u_in=np.array([10.0, 20.0, 10.0, 20.0]),
                  v_in=np.zeros(4))
    rest, _ = reproduction.classify_contacts(tilted, case, dt)
    assert rest.tolist() == [True, False, True, False]


def test_height_figures_of_normal_samples():
    rng = np.random.default_rng(4)
    y = rng.normal(3.0, 0.5, 200000)
    f = reproduction.height_figures(y)
    se = 0.5 / math.sqrt(y.size)
    assert abs(f["mean_d"] - 3.0) < 5 * se
    assert abs(f["std_d"] - 0.5) < 5 * se / math.sqrt(2) * 1.5
    assert abs(f["skewness"]) < 5 * math.sqrt(6 / y.size)
    assert abs(f["peak_y_d"] - 3.0) <= 0.1
    assert f["peak_pdf_d"] == pytest.approx(1 / (0.5 * math.sqrt(2 * math.pi)), rel=0.03)


def test_height_figures_find_the_maximum_above_the_bed_layer():
    """A bed layer at 1.05 d and a saltation layer at 3 d: the maximum is the bed layer's,
    the maximum above 1.5 d the saltation layer's; where p only falls above 1.5 d, there
    is none."""
    rng = np.random.default_rng(5)
    y = np.concatenate([rng.normal(1.05, 0.02, 60000), rng.normal(3.0, 0.3, 100000)])
    f = reproduction.height_figures(y)
    assert f["peak_y_d"] == pytest.approx(1.05, abs=0.051)
    assert f["upper_peak_y_d"] == pytest.approx(3.0, abs=0.1)
    falling = np.concatenate([rng.normal(1.05, 0.02, 60000), 1.0 + rng.exponential(0.5, 60000)])
    assert math.isnan(reproduction.height_figures(falling)["upper_peak_y_d"])


@pytest.fixture(scope="module")
def stages(tmp_path_factory):
    """A short single and multi stage of run 4 with every grain traced every step."""
    root = tmp_path_factory.mktemp("reproduction")
    found = {}
    for mode in ("single", "multi"):
        out = root / mode
        out.mkdir()
        runner.run("lmp_bedload", SCRIPT, variables=small_variables(out, mode=mode,
                                                                    grains=60))
        found[mode] = out
    return found


@pytest.mark.parametrize("mode", ["single", "multi"])
def test_offline_means_equal_the_wall_means(stages, mode):
    case = model.case(4)
    figures = reproduction.stage_figures(stages[mode], case)
    summary = figures["summary"]
    for key in ("u_in", "v_in", "u_out", "v_out", "angle_in", "angle_out"):
        assert figures["contacts"][key] == pytest.approx(summary[key], rel=1e-9, abs=1e-12), key
    assert figures["contacts"]["samples"] == summary["contacts"]
    assert figures["hops"]["hops"] == summary["hops"]
    assert figures["hops"]["length_d"] * case.d == pytest.approx(summary["hop_length"], 1e-9)
    assert figures["hops"]["height_d"] * case.d == pytest.approx(summary["hop_height"], 1e-9)
    crest = reproduction.stage_figures(stages[mode], case,
                                       reproduction.Sampling(origin="crest"))
    assert crest["hops"]["height_d"] == pytest.approx(figures["hops"]["height_d"] - 0.5, 1e-9)
    assert crest["profile"]["mean_d"] == pytest.approx(figures["profile"]["mean_d"] - 0.5,
                                                       1e-9)
    if mode == "multi":
        assert figures["collisions"]["collisions"] == summary["collisions"]
    # saltations: the hops whose centre rose 1.5 d above the bed plane
    _, hops = reproduction.read_wall_events(RunLayout(stages[mode]).wall_events)
    high = hops["height"] >= 1.5 * case.d
    salt = reproduction.stage_figures(stages[mode], case,
                                      reproduction.Sampling(hops="saltations"))["hops"]
    assert salt["hops"] == high.sum() > 0
    assert salt["height_d"] * case.d == pytest.approx(hops["height"][high].mean(), 1e-12)
    assert salt["velocity"] == pytest.approx(
        hops["length"][high].sum() / hops["duration"][high].sum(), 1e-12)


@pytest.mark.parametrize("mode", ["single", "multi"])
def test_step_end_velocities_bracket_each_contact(stages, mode):
    """The velocity at the end of the step before a contact approaches the bed and the one
    at the end of its step leaves it (an off-by-one step would pair the rebound with the
    rebound); in single mode the velocity before is the start of the contact's step, from
    which the interpolated contact velocity differs by less than one step of acceleration."""
    case = model.case(4)
    files = RunLayout(stages[mode])
    contacts, _ = reproduction.read_wall_events(files.wall_events)
    rows, u0, v0, u1, v1 = reproduction.step_end_velocities(contacts, files.trace)
    assert rows.size > 50
    assert np.mean(v0 < 0) > 0.95 and np.mean(v1 > 0) > 0.9
    if mode == "single":
        dt = readers.read_summary(files.summary)["dt"]
        accel = 2000.0    # cm/s^2: above submerged weight plus drag at these slips
        assert np.all(np.abs(contacts["v_in"][rows] - v0) < accel * dt)
    step_ends = reproduction.stage_figures(stages[mode], case,
                                           reproduction.Sampling(velocities="step_ends"))
    assert step_ends["contacts"]["samples"] == rows.size
    assert step_ends["contacts"]["paired"]["samples"] == rows.size


# -- the sensitivity bench ----------------------------------------------------------------

def test_sensitivity_bench_runs_its_variants_and_writes_the_tables(tmp_path):
    import sensitivity
    out = tmp_path / "sens"
    sensitivity.main(["--runs", "3", "--variants", "baseline", "seed", "width_d",
                      "taustar_label", "datum_0.25d", "--blocks", "1", "--spinup", "0.2",
                      "--grains", "300", "--single-grains", "60", "--traced", "20",
                      "--trace-time", "0.2", "--out", str(out), "--jobs", "2"])
    results = json.loads((out / "figures.json").read_text())
    variants = results["variants"]
    base = variants["baseline"]["3"]
    assert set(base) == {"single", "multi"}
    assert set(base["single"]) == set(sensitivity.SAMPLINGS)
    assert set(variants["width_d"]["3"]) == {"multi"}    # single stage: the baseline's
    density = {name: variants[name]["3"]["multi"]["package"]["control_volume"]["grains_per_d"]
               for name in ("baseline", "width_d", "taustar_label")}
    assert density["baseline"] / density["width_d"] == pytest.approx(math.pi / 2, rel=0.02)
    case = model.case(3)
    # both from the baseline's single stage: N in the ratio of the MPM rates
    assert density["taustar_label"] / density["baseline"] == pytest.approx(
        case.mpm_rate(case.taustar) / case.mpm_rate(), rel=0.02)
    log = (out / "datum_0.25d" / "run3" / "single" / "log.lammps").read_text()
    assert f"flow log 13.6 0.4 0.5 {0.125:g}" in log
    assert not (out / "datum_0.25d" / "run3" / "single" / "wall.events.gz").exists()
    with pytest.raises(SystemExit, match="no event file"):    # nothing kept to refigure
        sensitivity.main(["--runs", "3", "--variants", "datum_0.25d", "--refigure",
                          "--out", str(out)])
    text = (out / "sensitivity.md").read_text()
    for label in ("mean hop length (d)", "p(y) maximum at (d)", "width_d", "seed"):
        assert label in text


# -- fits of measured saltation -------------------------------------------------------------

def test_transport_stage_and_the_fits_scale_as_published():
    case = model.case(3)
    stage = measured.transport_stage(0.06, 0.03)
    assert stage == pytest.approx(1.0)
    fits = measured.sklar_dietrich(stage)
    assert fits == pytest.approx({"hop_height_d": 1.44, "hop_length_d": 8.0,
                                  "velocity": 1.56})
    assert measured.sklar_dietrich(4.0)["hop_length_d"] == pytest.approx(8.0 * 4 ** 0.88)
    # Fernandez Luque & van Beek: 11.5 (u* - 0.7 u*c), zero at u* = 0.7 u*c
    assert measured.fernandez_luque_van_beek(0.49 * 0.05, 0.05) == pytest.approx(0, abs=1e-12)
    scale = measured.velocity_scale(case)
    assert scale == pytest.approx(math.sqrt(1.6 * 980 * 0.5))


def test_flume_comparison_draws_the_runs_against_the_fits(tmp_path):
    import flume_comparison
    out = tmp_path / "job"
    settings = replace(QUICK, runs=(2, 4))
    pipeline.run_all(settings, out, stream=io.StringIO())
    values = flume_comparison.run_values(out, runs=(2, 4))
    case = model.case(4)
    summary = readers.read_summary(out / "run4" / "multi" / "summary.txt")
    assert values[4]["stage"] == pytest.approx(case.taustar_computed / 0.03 - 1)
    assert values[4]["multi"]["hop_velocity"] == pytest.approx(
        summary["hop_length"] / summary["hop_duration"] / measured.velocity_scale(case))
    assert values[4]["multi"]["hop_height_d"] == pytest.approx(summary["hop_height"] / case.d)
    figures = tmp_path / "figures"
    table = tmp_path / "table.md"
    flume_comparison.main(["--job", str(out), "--out", str(figures), "--table", str(table)])
    for name in ("flume_hop_length", "flume_hop_height", "flume_velocity"):
        assert (figures / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = [line for line in table.read_text().splitlines() if line.startswith("| 2 |") or
            line.startswith("| 4 |")]
    assert len(rows) == 2
    # the tables of doc/reproduction.md from the same job
    import reproduction_tables
    found = reproduction_tables.job_figures(out, (2, 4))
    text = reproduction_tables.tables(found, (2, 4))
    for title, _ in reproduction_tables.FIGURES:
        assert f"**{title}**" in text
    assert "| run 2 s | run 2 m | run 4 s | run 4 m |" in text
    rate = next(line for line in text.splitlines() if line.startswith("| collisions per grain"))
    assert rate.split("|")[5].strip() == f"{summary['collision_rate']:.2f}"    # run 4 multi


def test_sensitivity_refigure_recomputes_the_same_figures_from_kept_files(tmp_path):
    import sensitivity
    out = tmp_path / "kept"
    common = ["--runs", "2", "--variants", "baseline", "--out", str(out)]
    sensitivity.main(common + ["--blocks", "1", "--spinup", "0.2", "--grains", "200",
                               "--single-grains", "60", "--traced", "10", "--trace-time",
                               "0.2", "--keep-files"])
    first = json.loads((out / "figures.json").read_text())
    sensitivity.main(common + ["--refigure"])
    assert json.loads((out / "figures.json").read_text()) == first
