"""The `bedload` command (also `python3 -m bedload`): the main job and its report.

    bedload run [--quick] [--runs 3 5] [--out DIR] ...   the five Table 1 runs and the report
    bedload run --case flume.toml [--seed 7] ...          a flume case (doc/main_job.md)
    bedload report [--out DIR]                            the report again, from DIR's files
    bedload case [FILE | --run R]                         a case file, checked, every field
    bedload paths                                         where the files are found
    bedload --version

Each subcommand takes --root DIR and --build DIR: they set BEDLOAD_ROOT and BEDLOAD_BUILD
for this command and the LAMMPS jobs it starts (bedload.paths).
"""

import argparse
import os
import sys
from dataclasses import replace

from . import __version__


def _locations():
    """Options shared by the subcommands: the settings of bedload.paths."""
    parser = argparse.ArgumentParser(add_help=False)
    group = parser.add_argument_group("where the files are (bedload.paths)")
    group.add_argument("--root", metavar="DIR",
                       help="source tree with potentials/ and examples/ (sets BEDLOAD_ROOT; "
                            "default: the clone this package is imported from)")
    group.add_argument("--build", metavar="DIR",
                       help="CMake build folder with lmp_bedload and libbedload.so (sets "
                            "BEDLOAD_BUILD; default: ROOT/build)")
    return parser


def _bounded(kind, low, closed=True):
    """An argparse type: a `kind` number >= low (> low when not closed)."""
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"must be {'an integer' if kind is int else 'a number'}, got {text!r}") from None
        if value < low or (value == low and not closed):
            raise argparse.ArgumentTypeError(
                f"must be {'>=' if closed else '>'} {low:g}, got {text}")
        return value
    parse.__name__ = kind.__name__    # argparse names the type in its messages
    return parse


def add_arguments(parser):
    """The main job's options (bedload run)."""
    from . import model, runner
    from .job import Settings
    from .layout import DEFAULT_OUT, SCRIPT_FILES, JobLayout
    parser.add_argument("--quick", action="store_true",
                        help="small, short settings for tests (about a minute for all runs)")
    parser.add_argument("--runs", type=int, nargs="+", choices=model.RUNS,
                        help="Table 1 runs (default: all five, none with --case)")
    parser.add_argument("--case", nargs="+", metavar="FILE",
                        help="flume case files (.toml or .json, doc/main_job.md): run these "
                             "cases (after the --runs given)")
    parser.add_argument("--grains", type=_bounded(int, 1), help="stage 2 target grain count N")
    parser.add_argument("--single-grains", type=_bounded(int, 1), help="stage 1 grain count")
    parser.add_argument("--blocks", type=_bounded(int, 1), help="most blocks per stage")
    parser.add_argument("--block", type=_bounded(float, 0, closed=False),
                        help="block length (simulated s)")
    parser.add_argument("--spinup", type=_bounded(float, 0),
                        help="simulated s before the statistics start (default 1; rounded up "
                             "to whole blocks)")
    parser.add_argument("--seed", type=_bounded(int, 1),
                        help=f"random seed: stage 1 creates its grains with SEED + R, stage 2 "
                             f"places them with SEED + 100 R (R: the Table 1 run, 0 for other "
                             f"cases; default {Settings.seed})")
    parser.add_argument("--dump-interval", type=_bounded(float, 0, closed=False),
                        metavar="T", help=f"simulated s between frames of "
                                          f"{SCRIPT_FILES['dump']} (default "
                                          f"{Settings.dump_time})")
    parser.add_argument("--tolerance", type=_bounded(float, 0, closed=False),
                        help="convergence tolerance")
    parser.add_argument("--dt-factor", type=_bounded(float, 0, closed=False),
                        help="time step as a multiple of Eq. 7")
    parser.add_argument("--jobs", type=_bounded(int, 0),
                        help="simultaneous jobs (default: one per core)")
    parser.add_argument("--runner", choices=runner.RUNNERS, help="how LAMMPS is run")
    parser.add_argument("--out", default=DEFAULT_OUT,
                        help=f"output folder (default {DEFAULT_OUT})")
    parser.add_argument("--check-events", action="store_true",
                        help="the report also recomputes the wall and collision PDFs from "
                             "the whole event files (slower)")
    parser.add_argument("--no-report", action="store_true",
                        help=f"skip report and figures ({JobLayout.results_csv.name} and "
                             f"{JobLayout.results_json.name} are written all the same)")
    return parser


def settings_of(args):
    """The Settings that the options of add_arguments ask for (CaseError for a bad case
    file)."""
    from . import cases
    from .job import QUICK, Settings, job_cases
    settings = QUICK if args.quick else Settings()
    case_files = getattr(args, "case", None) or ()
    runs = tuple(args.runs) if args.runs else (() if case_files else None)
    changes = {"runs": runs, "cases": tuple(cases.read_case(path) for path in case_files),
               "grains": args.grains, "single_grains": args.single_grains,
               "blocks": args.blocks, "block": args.block, "spinup": args.spinup,
               "seed": args.seed, "dump_time": args.dump_interval,
               "tolerance": args.tolerance, "dt_factor": args.dt_factor, "jobs": args.jobs,
               "runner": args.runner}
    settings = replace(settings, **{k: v for k, v in changes.items() if v is not None})
    job_cases(settings)    # names unique
    return settings


def parser():
    from . import model, pipeline
    from .layout import DEFAULT_OUT, JobLayout
    top = argparse.ArgumentParser(
        prog="bedload", description="BEDLOAD: Lagrangian bed-load sediment transport for "
        "LAMMPS. The main job runs the five Table 1 cases (or flume case files) and writes "
        "the report.")
    top.add_argument("--version", action="version", version=f"BEDLOAD {__version__}")
    commands = top.add_subparsers(dest="command", metavar="{run,report,case,paths}",
                                  required=True)
    locations = _locations()
    add_arguments(commands.add_parser(
        "run", parents=[locations], help="the main job: Table 1 runs, single and multi, to "
        "convergence, then the report", description=pipeline.__doc__.split("\n\n")[0]))
    report = commands.add_parser("report", parents=[locations],
                                 help=f"write OUT/{JobLayout.report.name} again from a finished "
                                      f"main job")
    report.add_argument("--out", default=DEFAULT_OUT,
                        help=f"the main job's output folder (default {DEFAULT_OUT})")
    report.add_argument("--check-events", action="store_true",
                        help="also recompute the wall and collision PDFs from the whole "
                             "event files (slower)")
    case = commands.add_parser(
        "case", parents=[locations], help="print a case file with every field (checked): "
        "FILE's case, or Table 1 run R", description="Print a flume case as a TOML case file "
        "for bedload run --case: every field with its meaning and unit, defaults filled in, "
        "every value checked.")
    which = case.add_mutually_exclusive_group(required=True)
    which.add_argument("file", nargs="?", metavar="FILE", help="a case file (.toml or .json)")
    which.add_argument("--run", type=int, choices=model.RUNS, help="Table 1 run R")
    commands.add_parser("paths", parents=[locations],
                        help="show where the source tree, the build and the runners are")
    return top


def _apply_locations(args):
    for option, setting in (("root", "BEDLOAD_ROOT"), ("build", "BEDLOAD_BUILD")):
        value = getattr(args, option, None)
        if value:
            os.environ[setting] = os.path.abspath(value)


def main_job(settings, out, write_report=True, check_events=False):
    """Both stages of the job's cases (bedload.pipeline), then the CSV and JSON files of the
    results and the report (bedload.report): what `bedload run` does."""
    import time
    from . import pipeline, report, runner
    from . import results as results_module
    from .job import job_cases
    from .progress import format_seconds
    from .layout import JobLayout
    from .paths import PathError
    try:
        runner.require(settings.runner)
    except PathError as error:
        sys.exit(f"{error} (runner {settings.runner})")
    t0 = time.time()
    results = pipeline.run_all(settings, out)
    print(f"BEDLOAD main job: {2 * len(job_cases(settings))} stages in "
          f"{format_seconds(time.time() - t0)} (m:ss) with "
          f"{settings.jobs or os.cpu_count()} jobs at a time")
    if write_report:
        path = report.write_report(out, settings, results, check_events=check_events)
        print(f"BEDLOAD report: {path}")
    else:
        results_module.write_results(out, settings, results)
    where = JobLayout(out)
    print(f"BEDLOAD results: {where.results_csv}, {where.results_json}")
    report.print_table(results, settings)
    return results


def _run(args):
    main_job(settings_of(args), args.out, write_report=not args.no_report,
             check_events=args.check_events)
    return 0


def _report(args):
    from . import collect, report
    from .job import read_settings
    settings = read_settings(args.out)
    path = report.write_report(args.out, settings, check_events=args.check_events)
    print(f"BEDLOAD report: {path}")
    report.print_table(collect.read_results(args.out, settings), settings)
    return 0


def _case(args):
    from . import cases, model
    case = model.case(args.run) if args.run else cases.read_case(args.file)
    sys.stdout.write(cases.case_text(case))
    return 0


def _paths(args):
    from . import paths
    missing = 0
    for name, path, error, setting in paths.describe():
        print(f"{name:12s} {path if path is not None else 'MISSING'}  ({setting})")
        if error:
            print(f"{'':12s} {error}")
            missing += 1
    return 1 if missing else 0


def main(argv=None):
    from .model import CaseError
    from .paths import PathError
    args = parser().parse_args(sys.argv[1:] if argv is None else argv)
    _apply_locations(args)
    try:
        return {"run": _run, "report": _report, "case": _case, "paths": _paths}[args.command](args)
    except PathError as error:    # a file not where a setting says: the message names it
        sys.exit(str(error))
    except CaseError as error:    # a case's value: the message names field, value and range
        sys.exit(f"bedload: {error}")
