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
    pipeline.add_arguments(commands.add_parser(
        "run", parents=[locations], help="the main job: Table 1 runs, single and multi, to "
        "convergence, then the report", description=pipeline.__doc__.split("\n\n")[0]))
    report = commands.add_parser("report", parents=[locations],
                                 help=f"write OUT/{JobLayout.report.name} again from a finished "
                                      f"main job")
    report.add_argument("--out", default=DEFAULT_OUT,
                        help=f"the main job's output folder (default {DEFAULT_OUT})")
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


def main_job(settings, out, write_report=True):
    """Both stages of the job's cases (bedload.pipeline), then the CSV and JSON files of the
    results and the report (bedload.report): what `bedload run` does."""
    import time
    from . import pipeline, report, runner
    from .job import job_cases
    from .layout import JobLayout
    from .paths import PathError
    try:
        runner.require(settings.runner)
    except PathError as error:
        sys.exit(f"{error} (runner {settings.runner})")
    t0 = time.time()
    results = pipeline.run_all(settings, out)
    print(f"BEDLOAD main job: {2 * len(job_cases(settings))} stages in "
          f"{pipeline.format_seconds(time.time() - t0)} (m:ss) with "
          f"{settings.jobs or os.cpu_count()} jobs at a time")
    if write_report:
        path = report.write_report(out, settings, results)
        print(f"BEDLOAD report: {path}")
    else:
        report.write_results(out, settings, results)
    where = JobLayout(out)
    print(f"BEDLOAD results: {where.results_csv}, {where.results_json}")
    report.print_table(results, settings)
    return results


def _run(args):
    from . import pipeline
    main_job(pipeline.settings_of(args), args.out, write_report=not args.no_report)
    return 0


def _report(args):
    from . import report
    from .job import read_settings
    settings = read_settings(args.out)
    path = report.write_report(args.out, settings)
    print(f"BEDLOAD report: {path}")
    report.print_table(report.read_results(args.out, settings), settings)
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
