"""Bitwise fingerprints of the styles' results, to check that a refactoring changes nothing.

Runs a fixed set of scenes (the examples and short main-job runs in every bed style and
mode) on 1 and 2 ranks, writes each run's final state with 17 significant digits
(write_dump ... format float %.17g), and records the SHA-256 of that dump and of every
event, histogram and profile file the run wrote. Files that hold timings or versions
(logs) are left out.

    PYTHONPATH=python /usr/bin/python3 bench/bitwise.py --write before.json
    PYTHONPATH=python /usr/bin/python3 bench/bitwise.py --compare before.json

--compare exits with status 1 and names every file that differs. The runner defaults to
lmp_bedload (--runner plugin or intree for the other ways of loading). To fingerprint an
older build, point BEDLOAD_BUILD (or BEDLOAD_LMP, BEDLOAD_PLUGIN) at a copy of it, with
LD_LIBRARY_PATH at the copy too (lmp_bedload's run path names the build folder).
"""

import argparse
import hashlib
import json
import shutil
import sys
import tempfile
from pathlib import Path

from bedload import paths, runner  # noqa: E402

REPO = paths.root()
SHORT = {"blocks": 2, "min_blocks": 1, "block": 0.3, "spinup": 0.2, "grains": 150,
         "length": 60, "traced": 4, "trace_time": 0.2}
# name: (example folder, input, variables)
SCENES = {
    "drag": ("drag", "in.drag", {}),
    "wall": ("wall", "in.wall", {"t_end": 5.0}),
    "compare": ("pair", "in.compare", {}),
    "landing3d": ("contacts", "in.landing3d", {"t_end": 0.1}),
    "single-regular": ("bedload", "in.bedload", dict(SHORT, bl_run=2, mode="single")),
    "multi-regular": ("bedload", "in.bedload", dict(SHORT, bl_run=3, mode="multi")),
    "multi-random": ("bedload", "in.bedload", dict(SHORT, bl_run=5, mode="multi",
                                                   bed="random")),
    "multi-flat": ("bedload", "in.bedload", dict(SHORT, bl_run=1, mode="multi", bed="flat")),
    "multi-dense": ("bedload", "in.bedload", dict(SHORT, bl_run=5, mode="multi", grains=500)),
    # a grain diameter that is not a power of 2, so that d^3 and pi/6 d^3 round
    "multi-d037": ("bedload", "in.bedload", dict(SHORT, bl_run=3, mode="multi", d=0.37,
                                                 length=60, grains=300)),
    "multi-nosolve": ("bedload", "in.bedload", dict(SHORT, bl_run=4, mode="multi",
                                                    solve="no", rest=0)),
}
SKIP_SUFFIXES = (".log", ".json", ".md")
SKIP_PREFIXES = (".plugin.",)    # the plugin runner's wrapper names the plugin's path
FINAL = ("write_dump all custom final.dump id type x y z vx vy vz omegax omegay omegaz "
         "modify sort id format float %.17g\n")


def digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def run_scene(which, name, nprocs):
    folder, script, variables = SCENES[name]
    with tempfile.TemporaryDirectory(prefix="bedload-bitwise-") as tmp:
        work = Path(tmp) / "examples" / folder
        shutil.copytree(REPO / "examples" / folder, work,
                        ignore=shutil.ignore_patterns("log.*", "*.dump", "*.events", "*.txt",
                                                      ".plugin.*"))
        shutil.copytree(REPO / "potentials", Path(tmp) / "potentials")
        wrapper = work / f"bitwise.{script}"
        wrapper.write_text(f"include {script}\n{FINAL}")
        before = {p.name for p in work.iterdir()}
        runner.run(which, wrapper, nprocs=nprocs, variables=variables,
                   extra_args=("-log", "none", "-screen", "none"), timeout=1800)
        return {p.name: digest(p) for p in sorted(work.iterdir())
                if p.is_file() and p.name not in before and not p.name.endswith(SKIP_SUFFIXES)
                and not p.name.startswith(SKIP_PREFIXES)}


def fingerprints(which, names, ranks):
    found = {}
    for name in names:
        for nprocs in ranks:
            key = f"{name}/{nprocs}"
            found[key] = run_scene(which, name, nprocs)
            print(f"{key}: {len(found[key])} files", flush=True)
    return found


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--write", type=Path, help="write the fingerprints to this JSON file")
    what.add_argument("--compare", type=Path, help="compare with the fingerprints in this file")
    parser.add_argument("--runner", default="lmp_bedload", choices=runner.RUNNERS)
    parser.add_argument("--scenes", nargs="*", default=list(SCENES), choices=list(SCENES))
    parser.add_argument("--ranks", nargs="*", type=int, default=[1, 2])
    args = parser.parse_args(argv)
    found = fingerprints(args.runner, args.scenes, args.ranks)
    if args.write:
        args.write.write_text(json.dumps(found, indent=1, sort_keys=True) + "\n")
        return 0
    expected = json.loads(args.compare.read_text())
    differ = []
    for key, files in found.items():
        want = expected.get(key)
        if want is None:
            differ.append(f"{key}: not in {args.compare}")
            continue
        for name in sorted(set(files) | set(want)):
            if files.get(name) != want.get(name):
                differ.append(f"{key}: {name} differs" if name in files and name in want
                              else f"{key}: {name} only in one of the two")
    for line in differ:
        print(line)
    total = sum(len(files) for files in found.values())
    print(f"{total} files in {len(found)} runs: "
          f"{'all identical' if not differ else f'{len(differ)} differ'}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
