"""The main job's figures per case and mode: the report's table (table_rows) and the CSV
and JSON files of the results (write_results), one row per case and mode with every value
of the case and the job's settings.

    from bedload import results
    results.write_results("results", settings)    # results.csv, results.json
"""

import csv
import json
import math

import numpy as np

from . import model
from .collect import read_results
from .job import job_cases
from .layout import MODES, JobLayout


def plain(value):
    """A JSON value: numpy numbers as Python's, NaN as None; dicts (of figures, nested) key
    by key, their keys as strings."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def mode_figures(case, summary, mode):
    """The per-run figures of one stage (the report's table, the CSV and JSON files): grain
    count, control volume, hops, grain velocity, collision rate, computed transport rate
    (multi only: the single stage's grains carry no rate of the case), contact solve, length
    and convergence of the statistics, wall time."""
    s = summary
    return {
        "grains": int(s["grains"]), "length_d": s["length"] / case.d,
        "hop_length_d": s["hop_length"] / case.d, "hop_height_d": s["hop_height"] / case.d,
        "u_p": s["u_mean"], "collision_rate": s["collision_rate"],
        "q_b": s["q_b"] if mode == "multi" else np.nan,
        # the pair's contact solve: contacts per step, steps that left an overlap above its
        # tolerance
        "solve_contacts_mean": s.get("solve_contacts_mean", np.nan),
        "tolerance_missed": s.get("tolerance_missed", np.nan),
        "simulated_s": s["stats_time"], "blocks": int(s["blocks"]),
        "converged": bool(s["converged"]), "dt": s["dt"],
        "wall_s": s.get("wall_seconds", np.nan)}


def case_figures(case):
    """The figures of a case that do not depend on a stage: the MPM and Wong & Parker rates
    and tau* from u*."""
    return {"q_mpm": case.mpm_rate(), "q_wong_parker": case.wong_parker_rate(),
            "taustar_computed": case.taustar_computed}


def table_rows(runs):
    """Per-case figures: one dict per case ("MODE KEY" for mode_figures' keys)."""
    rows = []
    for _, st in runs:
        c = st.case
        row = {"case": c.label, "taustar": c.taustar, "ustar": c.ustar, **case_figures(c)}
        for mode, data in st.modes.items():
            row.update({f"{mode} {key}": value
                        for key, value in mode_figures(c, data.summary, mode).items()})
            row[f"{mode} agreement"] = data.agreement()
        rows.append(row)
    return rows


# the CSV and JSON files of the results (bedload.layout.JobLayout): the columns, in order
RESULT_COLUMNS = (
    ("case", "run", "mode", "grains", "length_d", "hop_length_d", "hop_height_d", "u_p",
     "collision_rate", "q_b", "q_mpm", "q_wong_parker", "simulated_s", "blocks", "converged",
     "solve_contacts_mean", "tolerance_missed", "wall_s", "dt") +
    tuple(f.name for f in model.FIELDS if f.name not in ("name", "run")) +
    ("taustar_computed", "seed", "spinup", "dump_interval", "dt_factor", "tolerance"))


def result_rows(settings, results):
    """One dict per case and mode of `results` ({name: {mode: summary}}), RESULT_COLUMNS
    as keys: the stage's figures, the case's values and the job's settings; None where a
    figure does not apply (q_b of a single stage, slope of a case given u*)."""
    rows = []
    for case in job_cases(settings):
        for mode in MODES:
            summary = results.get(case.name, {}).get(mode)
            if summary is None:
                continue
            values = {f.name: getattr(case, f.name) for f in model.FIELDS}
            row = {**values, "case": case.name, "mode": mode,
                   **mode_figures(case, summary, mode), **case_figures(case),
                   "seed": settings.seed, "spinup": settings.spinup,
                   "dump_interval": settings.dump_time, "dt_factor": settings.dt_factor,
                   "tolerance": settings.tolerance}
            rows.append({key: plain(row[key]) for key in RESULT_COLUMNS})
    return rows


def write_results(out, settings, results=None):
    """The CSV and JSON files of the job in `out`, one row (object) per case and mode
    (result_rows); returns their paths."""
    where = JobLayout(out)
    rows = result_rows(settings, read_results(out, settings) if results is None else results)
    csv_path, json_path = where.results_csv, where.results_json
    with open(csv_path, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=RESULT_COLUMNS)
        writer.writeheader()
        writer.writerows({k: "" if v is None else v for k, v in row.items()} for row in rows)
    json_path.write_text(json.dumps(rows, indent=1) + "\n")
    return csv_path, json_path
