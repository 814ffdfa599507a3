"""Bad input to fix bedload/drag and fix bedload/converge (issue 13): each case changes one
line of a small working scene (grains settling in the log-law flow, a fix ave/chunk of
their height profile and a fix bedload/converge reading it) and must stop with a LAMMPS
ERROR that names the style, the keyword and the value: exit status 1, no crash, no hang.
A few run on 2 MPI ranks; the accepted edge cases check the sensible result."""

import math
import re
from concurrent.futures import ThreadPoolExecutor

import pytest

from bedload import runner
from conftest import assert_clear_lammps_error, edit_lines
from scenes import script

BASE = script("""\
fix fluid all bedload/drag fluid 1.0 0.01 addedmass 0.5 weight 980 0 -1 0 flow log 9.4 0.4 0.5 0.0
fix 2d all enforce2d
compute layers all chunk/atom bin/1d y 0.0 1.0 units box
fix prof all ave/chunk 1 10 10 layers vx vy ave running
fix conv all bedload/converge 10 prof pdf 2 profile 3 tolerance 0.02
timestep 0.001
thermo 10
thermo_style custom step f_fluid[1] f_fluid[5] f_conv[1] f_conv[2]
run 40
print "BASE-OK x=$(x[1]:%.17g) y=$(y[1]:%.17g) vy=$(vy[1]:%.17g) blocks=$(f_conv[1]) D=$(f_conv[2])"
""", grains=[(5, 10), (10, 12), (15, 14)], box=(0, 20, 0, 20))

F = "fix fluid all bedload/drag"
FLUID = "fix fluid"    # the line each drag case replaces
C = "fix conv all bedload/converge"
CONV = "fix conv"      # the line each converge case replaces
TIMEOUT = 60
WORKERS = 4              # LAMMPS runs at a time
RUNNER = "lmp_bedload"   # (bedload.runner.RUNNERS: every build reads the styles alike)


def edit(changes):
    return edit_lines(BASE, changes)


def drag(args):
    return [(FLUID, f"{F} {args}")]


def conv(args):
    return [(CONV, f"{C} {args}")]


BAD = [
    # (id, changes to BASE, fragment of the ERROR line)
    # -- fix bedload/drag: fluid
    ("fluid-rho-1e400", drag("fluid 1e400 0.01"),
     "keyword 'fluid' density rho must be a finite number > 0, got '1e400'"),
    ("fluid-nu-1e400", drag("fluid 1 1e400"),
     "keyword 'fluid' kinematic viscosity nu must be a finite number > 0, got '1e400'"),
    ("fluid-rho-inf", drag("fluid inf 0.01"), "density rho must be a finite number > 0, got 'inf'"),
    ("fluid-rho-nan", drag("fluid nan 0.01"), "density rho must be a finite number > 0, got 'nan'"),
    ("fluid-nu-nan", drag("fluid 1 NaN"), "kinematic viscosity nu must be a finite number > 0, "
     "got 'NaN'"),
    ("fluid-rho-zero", drag("fluid 0 0.01"), "density rho must be a finite number > 0, got '0'"),
    ("fluid-rho-negative", drag("fluid -1 0.01"), "density rho must be a finite number > 0, "
     "got '-1'"),
    ("fluid-nu-zero", drag("fluid 1 0"), "viscosity nu must be a finite number > 0, got '0'"),
    ("fluid-nu-negative", drag("fluid 1 -0.01"), "nu must be a finite number > 0, got '-0.01'"),
    ("fluid-rho-word", drag("fluid water 0.01"), "density rho must be a finite number > 0, "
     "got 'water'"),
    ("fluid-rho-trailing", drag("fluid 1.0x 0.01"), "got '1.0x'"),
    ("fluid-missing-value", drag("fluid 1.0"), "keyword 'fluid' needs 2 value(s): rho nu"),
    ("fluid-absent", drag("weight 980 0 -1 0"), "keyword 'fluid rho nu' is required"),
    ("fluid-twice", drag("fluid 1 0.01 fluid 2 0.01"), "keyword 'fluid' given twice"),
    # -- drag law
    ("drag-cd-1e400", drag("fluid 1 0.01 drag 1e400 24"),
     "keyword 'drag' CDinf must be a finite number >= 0, got '1e400'"),
    ("drag-cre-nan", drag("fluid 1 0.01 drag 0.4 nan"),
     "keyword 'drag' cRe must be a finite number >= 0, got 'nan'"),
    ("drag-cd-negative", drag("fluid 1 0.01 drag -0.4 24"), "CDinf must be a finite number >= 0, "
     "got '-0.4'"),
    ("drag-both-zero", drag("fluid 1 0.01 drag 0 0"), "not both 0 (use 'drag off'), got 0 0"),
    ("drag-missing-value", drag("fluid 1 0.01 drag 0.4"), "keyword 'drag' needs 2 value(s)"),
    ("drag-off-then-on", drag("fluid 1 0.01 drag off drag 0.4 24"), "keyword 'drag' given twice"),
    ("drag-constant-overflow", drag("fluid 1e300 1e300"),
     "the drag constant rho (pi/8) cRe nu (keywords 'fluid' rho nu and 'drag' cRe) must be a "
     "finite number >= 0, got inf"),
    ("drag-cd-overflow", drag("fluid 1e300 0.01 drag 1e10 24"),
     "the drag constant rho (pi/8) CDinf (keywords 'fluid' rho and 'drag' CDinf) must be a "
     "finite number >= 0, got inf"),
    # -- added mass
    ("addedmass-1e400", drag("fluid 1 0.01 addedmass 1e400"),
     "keyword 'addedmass' CM must be a finite number >= 0, got '1e400'"),
    ("addedmass-negative", drag("fluid 1 0.01 addedmass -0.5"), "CM must be a finite number >= 0, "
     "got '-0.5'"),
    ("addedmass-word", drag("fluid 1 0.01 addedmass half"), "got 'half'"),
    ("addedmass-missing", drag("fluid 1 0.01 addedmass"), "keyword 'addedmass' needs 1 value(s)"),
    ("addedmass-overflow", drag("fluid 1e300 0.01 addedmass 1e300"),
     "the added mass per d^3, CM rho pi/6 (keywords 'addedmass', 'fluid') must be a finite "
     "number >= 0, got inf"),
    # -- weight
    ("weight-g-1e400", drag("fluid 1 0.01 weight 1e400 0 -1 0"),
     "keyword 'weight' gravity g must be a finite number > 0, got '1e400'"),
    ("weight-g-zero", drag("fluid 1 0.01 weight 0 0 -1 0"), "gravity g must be a finite number > 0, "
     "got '0'"),
    ("weight-g-negative", drag("fluid 1 0.01 weight -980 0 -1 0"), "got '-980'"),
    ("weight-direction-nan", drag("fluid 1 0.01 weight 980 0 nan 0"),
     "keyword 'weight' direction gy must be a finite number, got 'nan'"),
    ("weight-direction-zero", drag("fluid 1 0.01 weight 980 0 0 0"),
     "needs a non-zero direction gx gy gz, got 0 0 0"),
    ("weight-direction-overflow", drag("fluid 1 0.01 weight 980 0 -1e200 -1e200"),
     "direction gx gy gz must have a finite length"),
    ("weight-2d-gz", drag("fluid 1 0.01 weight 980 0 0 -1"), "must have gz = 0 in 2d, got -1"),
    ("weight-missing-values", drag("fluid 1 0.01 weight 980"), "keyword 'weight' needs 4 value(s)"),
    ("weight-off-then-on", drag("fluid 1 0.01 weight off weight 980 0 -1 0"),
     "keyword 'weight' given twice"),
    ("weight-grain-overflow", drag("fluid 1e300 0.01 drag off weight 1e10 0 -1 0"),
     "or a submerged weight (m - rho pi d^3/6) g that is not finite"),
    # -- flow log
    ("flow-log-ustar-1e308", drag("fluid 1 0.01 flow log 1e308 0.4 0.5 0.0"),
     "keyword 'flow log' ustar/kappa must be a finite number >= 0, got inf"),
    ("flow-log-datum-minus-1e400", drag("fluid 1 0.01 flow log 9.4 0.4 0.5 -1e400"),
     "keyword 'flow log' datum must be a finite number, got '-1e400'"),
    ("flow-log-datum-minus-1e308", drag("fluid 1 0.01 flow log 9.4 0.4 0.5 -1e308"),
     "the log-law flow speed at the top of the box (y = 20) of keyword 'flow log' must be a "
     "finite number >= 0, got inf"),
    ("flow-log-ks-tiny", drag("fluid 1 0.01 flow log 9.4 0.4 1e-307 0.0"),
     "the log-law flow speed at the top of the box (y = 20) of keyword 'flow log' must be a "
     "finite number >= 0, got inf"),
    ("flow-log-ks-denormal", drag("fluid 1 0.01 flow log 9.4 0.4 1e-320 0.0"),
     "roughness ks must be a finite number > 0, got '1e-320'"),
    ("flow-log-ustar-inf", drag("fluid 1 0.01 flow log inf 0.4 0.5 0.0"),
     "keyword 'flow log' ustar must be a finite number >= 0, got 'inf'"),
    ("flow-log-ustar-negative", drag("fluid 1 0.01 flow log -9.4 0.4 0.5 0.0"),
     "ustar must be a finite number >= 0, got '-9.4'"),
    ("flow-log-kappa-zero", drag("fluid 1 0.01 flow log 9.4 0 0.5 0.0"),
     "keyword 'flow log' kappa must be a finite number > 0, got '0'"),
    ("flow-log-kappa-nan", drag("fluid 1 0.01 flow log 9.4 nan 0.5 0.0"),
     "kappa must be a finite number > 0, got 'nan'"),
    ("flow-log-ks-zero", drag("fluid 1 0.01 flow log 9.4 0.4 0 0.0"),
     "keyword 'flow log' roughness ks must be a finite number > 0, got '0'"),
    ("flow-log-ks-negative", drag("fluid 1 0.01 flow log 9.4 0.4 -0.5 0.0"), "got '-0.5'"),
    ("flow-log-datum-above-top", drag("fluid 1 0.01 flow log 9.4 0.4 0.5 25"),
     "needs datum + ks/30 below the top of the box"),
    ("flow-log-missing-values", drag("fluid 1 0.01 flow log 9.4 0.4"),
     "keyword 'flow log' needs 4 value(s)"),
    # -- flow uniform, variable, other
    ("flow-uniform-1e400", drag("fluid 1 0.01 flow uniform 1e400 0 0"),
     "keyword 'flow uniform' Ux must be a finite number, got '1e400'"),
    ("flow-uniform-overflow", drag("fluid 1 0.01 flow uniform 1e200 1e200 0"),
     "keyword 'flow uniform' speed |(Ux, Uy, Uz)| must be a finite number >= 0, got inf"),
    ("flow-uniform-2d-uz", drag("fluid 1 0.01 flow uniform 1 0 1"), "needs Uz = 0 in 2d, got 1"),
    ("flow-uniform-word", drag("fluid 1 0.01 flow uniform fast 0 0"), "Ux must be a finite "
     "number, got 'fast'"),
    ("flow-style-unknown", drag("fluid 1 0.01 flow parabolic 1"), "unknown flow style 'parabolic'"),
    ("flow-style-missing", drag("fluid 1 0.01 flow"), "keyword 'flow' needs a style"),
    ("flow-twice", drag("fluid 1 0.01 flow none flow log 9.4 0.4 0.5 0.0"),
     "keyword 'flow' given twice"),
    ("flow-variable-equal-inf",
     [(FLUID, f"variable U equal 1e300*1e300\n{F} fluid 1 0.01 flow variable v_U NULL NULL")],
     "variable 'U' (Ux) of keyword 'flow variable' must be a finite number, got inf"),
    ("flow-variable-equal-inf-later",
     [(FLUID, f"variable U equal 10*exp(1000*(step>14))\n{F} fluid 1 0.01 flow variable v_U NULL NULL")],
     "variable 'U' (Ux) of keyword 'flow variable' must be a finite number, got inf"),
    ("flow-variable-atom-inf",
     [(FLUID, f"variable V atom exp(100*y)\n{F} fluid 1 0.01 flow variable NULL v_V NULL")],
     "variable 'V' (Uy) of keyword 'flow variable' at atom "),
    ("flow-variable-not-found", drag("fluid 1 0.01 flow variable v_nothere NULL NULL"),
     "variable 'nothere' for keyword 'flow variable' not found"),
    ("flow-variable-string-style",
     [(FLUID, f"variable s string abc\n{F} fluid 1 0.01 flow variable v_s NULL NULL")],
     "must be equal- or atom-style"),
    ("flow-variable-token", drag("fluid 1 0.01 flow variable U NULL NULL"), "v_name or NULL"),
    ("flow-variable-2d-uz", drag("fluid 1 0.01 flow variable NULL NULL v_w"), "NULL for Uz in 2d"),
    ("axes-same", drag("fluid 1 0.01 flow log 9.4 0.4 0.5 0.0 axes x x"), "two different axes"),
    ("axes-2d-z", drag("fluid 1 0.01 flow log 9.4 0.4 0.5 0.0 axes x z"), "must use x and y in 2d"),
    ("axes-unknown", drag("fluid 1 0.01 flow log 9.4 0.4 0.5 0.0 axes x up"),
     "two different axes among x y z, got x up"),
    ("axes-without-log", drag("fluid 1 0.01 flow uniform 10 0 0 axes x y"),
     "keyword 'axes' orients the log law and needs 'flow log' (the flow is uniform here)"),
    ("unknown-keyword", drag("fluid 1 0.01 viscosity 3"), "unknown keyword 'viscosity'"),
    ("spin-missing-style", drag("fluid 1 0.01 spin"),
     "fix bedload/drag: keyword 'spin' needs a style: stokes or off"),
    ("spin-unknown-style", drag("fluid 1 0.01 spin viscous"),
     "fix bedload/drag: keyword 'spin' has no style 'viscous' (valid: stokes, off)"),
    ("spin-twice", drag("fluid 1 0.01 spin stokes spin off"), "keyword 'spin' given twice"),
    ("spin-flow-variable", drag("fluid 1 0.01 flow variable v_u NULL NULL spin stokes"),
     "keyword 'spin stokes' takes the spins towards the fluid's rotation, which 'flow "
     "variable' does not give"),
    # -- the scene around it
    ("timestep-negative", [("timestep", "timestep -0.001")],
     "fix bedload/drag: the time step (timestep command) must be a finite number > 0, got -0.001"),
    ("timestep-zero", [("timestep", "timestep 0")],
     "fix bedload/drag: the time step (timestep command) must be a finite number > 0, got 0"),
    ("grain-zero-diameter", [("set type 1 diameter", "set type 1 diameter 0.0")],
     "needs radius > 0 and mass > 0"),
    ("grain-huge-density", [("set type 1 density", "set type 1 density 1e308")],
     "that is not finite (keywords 'fluid', 'addedmass', 'weight' and the grain's size and mass)"),
    ("atom-style-atomic", [("atom_style", "atom_style atomic"), ("set type 1 diameter", "mass 1 1"),
                           ("set type 1 density", "")],
     "requires per-atom radius and mass (atom_style sphere), atom_style atomic has none"),
    ("respa", [("timestep", "timestep 0.001\nrun_style respa 2 2")],
     "does not support run_style respa"),
    # -- fix bedload/converge: tolerance and counts
    ("converge-tolerance-1e400", conv("10 prof pdf 2 tolerance 1e400"),
     "fix bedload/converge: keyword 'tolerance' t must be a number > 0 and <= 2, got '1e400'"),
    ("converge-tolerance-zero", conv("10 prof pdf 2 tolerance 0"), "must be a number > 0 and <= 2, "
     "got '0'"),
    ("converge-tolerance-negative", conv("10 prof pdf 2 tolerance -0.1"), "got '-0.1'"),
    ("converge-tolerance-nan", conv("10 prof pdf 2 tolerance nan"), "got 'nan'"),
    ("converge-tolerance-above-2", conv("10 prof pdf 2 tolerance 2.5"),
     "keyword 'tolerance' t must be a number > 0 and <= 2, got '2.5'"),
    ("converge-tolerance-missing", conv("10 prof pdf 2 tolerance"),
     "keyword 'tolerance' needs a value"),
    ("converge-blocks-zero", conv("10 prof pdf 2 blocks 0"),
     "keyword 'blocks' count k must be an integer from 1 to 2147483647, got '0'"),
    ("converge-blocks-huge", conv("10 prof pdf 2 blocks 99999999999"),
     "keyword 'blocks' count k must be an integer from 1 to 2147483647, got '99999999999'"),
    ("converge-blocks-fraction", conv("10 prof pdf 2 blocks 2.5"), "got '2.5'"),
    ("converge-stop-maybe", conv("10 prof pdf 2 stop maybe"), "keyword 'stop' needs yes or no, "
     "got 'maybe'"),
    ("converge-unknown-keyword", conv("10 prof pdf 2 colour red"), "unknown keyword 'colour'"),
    ("converge-too-few", conv("10"), "needs: N fix-ID pdf c [keyword values ...], got 1 "
     "argument(s)"),
    # -- block length
    ("converge-N-zero", conv("0 prof pdf 2"),
     "block length N must be an integer from 1 to 2147483647, got '0'"),
    ("converge-N-negative", conv("-10 prof pdf 2"), "block length N must be an integer from 1 "
     "to 2147483647, got '-10'"),
    ("converge-N-huge", conv("99999999999 prof pdf 2"), "got '99999999999'"),
    ("converge-N-fraction", conv("10.5 prof pdf 2"), "got '10.5'"),
    ("converge-N-not-multiple", conv("15 prof pdf 2"),
     "block length 15 is not a multiple of fix prof's output frequency 10"),
    # -- references
    ("converge-fix-missing", conv("10 nothere pdf 2"), "no fix with ID nothere"),
    ("converge-compute-id", conv("10 layers pdf 2"), "no fix with ID layers: layers is a compute"),
    ("converge-compute-ref", conv("10 c_layers pdf 2"),
     "no fix with ID c_layers: layers is a compute"),
    ("converge-fix-without-array", conv("10 fluid pdf 2"),
     "fix fluid does not compute a global array"),
    ("converge-before-source", [("fix prof", ""), ("fix conv", "fix conv all bedload/converge 10 "
                                                   "prof pdf 2\nfix prof all ave/chunk 1 10 10 "
                                                   "layers vx vy ave running")],
     "define it after fix prof, which it reads"),
    # -- columns
    ("converge-pdf-velocity", conv("10 prof pdf 3"),
     "keyword 'pdf' column 3 of fix prof (ave/chunk) is its value column 1 of 2 (a mean per bin, "
     "such as a velocity): it must be the Ncount column of grains per bin, column 2"),
    ("converge-pdf-coordinate", conv("10 prof pdf 1"),
     "keyword 'pdf' column 1 of fix prof (ave/chunk) is its chunk ID/coordinate column 1"),
    ("converge-pdf-velocity-values",    # the layout is unknown: two chunk computes disagree
     [("compute layers", "compute layers all chunk/atom bin/1d y 0.0 1.0 units box\n"
       "compute cells all chunk/atom bin/2d x 0.0 5.0 y 0.0 5.0 units box"),
      (CONV, f"{C} 10 prof pdf 4")],
     "keyword 'pdf' column 4 of fix prof holds -"),
    ("converge-pdf-zero", conv("10 prof pdf 0"),
     "keyword 'pdf' column must be an integer from 1 to 2147483647, got '0'"),
    ("converge-pdf-negative", conv("10 prof pdf -2"), "got '-2'"),
    ("converge-pdf-huge", conv("10 prof pdf 4294967298"), "got '4294967298'"),
    ("converge-pdf-word", conv("10 prof pdf Ncount"), "got 'Ncount'"),
    ("converge-pdf-beyond", conv("10 prof pdf 9"),
     "fix prof has 4 columns, column 9 was asked for (keyword 'pdf')"),
    ("converge-pdf-absent", conv("10 prof profile 3"), "keyword 'pdf' is required"),
    ("converge-pdf-no-value", conv("10 prof pdf"), "keyword 'pdf' needs a column"),
    ("converge-pdf-twice", conv("10 prof pdf 2 pdf 2"), "keyword 'pdf' given twice"),
    ("converge-profile-is-pdf", conv("10 prof pdf 2 profile 2"),
     "keyword 'profile' lists column 2, the pdf column"),
    ("converge-profile-coordinate", conv("10 prof pdf 2 profile 1"),
     "keyword 'profile' column 1 of fix prof (ave/chunk) is its chunk ID/coordinate column 1: a "
     "profile column must be a value column (a mean per bin), column 3 to 4"),
    ("converge-profile-beyond", conv("10 prof pdf 2 profile 3 7"),
     "fix prof has 4 columns, column 7 was asked for (keyword 'profile')"),
    ("converge-profile-zero", conv("10 prof pdf 2 profile 0"),
     "keyword 'profile' column must be an integer from 1 to 2147483647, got '0'"),
    ("converge-profile-word", conv("10 prof pdf 2 profile vx"),
     "keyword 'profile' needs one or more column numbers (integers >= 1), got 'vx'"),
    ("converge-profile-none", conv("10 prof pdf 2 profile"),
     "keyword 'profile' needs one or more column numbers (integers >= 1), got none"),
    ("converge-profile-twice-column", conv("10 prof pdf 2 profile 3 3"),
     "keyword 'profile' lists column 3 twice"),
    ("converge-profile-huge", conv("10 prof pdf 2 profile 3 4294967296"), "got '4294967296'"),
    # -- file
    ("converge-file-directory", conv("10 prof pdf 2 file ."), "cannot open file ."),
    ("converge-file-no-folder", conv("10 prof pdf 2 file no/such/folder/converge.txt"),
     "cannot open file no/such/folder/converge.txt"),
    ("converge-file-full", conv("10 prof pdf 2 file /dev/full"), "cannot write to file /dev/full"),
    ("converge-file-missing-name", conv("10 prof pdf 2 file"), "keyword 'file' needs a name"),
]

# cases also run on 2 MPI ranks: error->all and error->one paths must not hang
TWO_RANKS = ["fluid-rho-1e400", "flow-log-ustar-1e308", "timestep-negative",
             "flow-variable-equal-inf-later", "flow-variable-atom-inf", "converge-tolerance-1e400",
             "converge-pdf-velocity", "converge-pdf-velocity-values", "converge-file-full"]

CASES = {case[0]: case for case in BAD}


def run(folder, text, nprocs=1):
    """(CompletedProcess, stdout + stderr) of `text` run in `folder` by RUNNER."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "in.case"
    path.write_text(text)
    proc = runner.run(RUNNER, path, nprocs=nprocs, check=False, timeout=TIMEOUT)
    return proc, proc.stdout + proc.stderr


@pytest.fixture(scope="module")
def table_runs(request, tmp_path_factory):
    """The selected cases of the table run side by side (each LAMMPS mostly waits for its
    start-up): {(id, nprocs): (proc, output)}, run once for the module."""
    wanted = []
    for item in request.session.items:
        if item.module is not request.module:    # other files' tables have cases too
            continue
        params = getattr(getattr(item, "callspec", None), "params", {})
        if "case" in params:
            wanted.append((params["case"][0], 1))
        elif "name" in params and item.name.startswith("test_bad_input_on_two_ranks"):
            wanted.append((params["name"], 2))
    root = tmp_path_factory.mktemp("bad_input_drag")
    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        futures = {key: pool.submit(run, root / f"{key[0]}.np{key[1]}",
                                    edit(CASES[key[0]][1]), key[1]) for key in wanted}
        return {key: future.result() for key, future in futures.items()}


def assert_clean_error(result, fragment):
    error = assert_clear_lammps_error(result[0], fragment)
    assert "fix bedload/drag" in error or "fix bedload/converge" in error, error
    return error


def test_cases_are_many_and_distinct():
    assert len(BAD) >= 70
    assert len(CASES) == len(BAD)
    assert sum(c[0].startswith("converge-") for c in BAD) >= 30


@pytest.mark.parametrize("case", BAD, ids=[c[0] for c in BAD])
def test_bad_input_is_a_clear_error(table_runs, case):
    assert_clean_error(table_runs[case[0], 1], case[2])


@pytest.mark.mpi
@pytest.mark.parametrize("name", TWO_RANKS)
def test_bad_input_on_two_ranks_stops_without_hanging(table_runs, name):
    assert_clean_error(table_runs[name, 2], CASES[name][2])


def test_the_inf_flow_variable_is_caught_on_the_step_it_appears(tmp_path):
    # 10 exp(1000) overflows from step 15 on: the first 14 steps run, the error names the value
    _, changes, _ = CASES["flow-variable-equal-inf-later"]
    proc, out = run(tmp_path, edit(changes))
    assert proc.returncode == 1
    assert re.search(r"^\s+10\s", out, re.M), out[-2000:]    # thermo row of step 10
    assert not re.search(r"^\s+20\s", out, re.M)


def test_infinite_time_step_is_an_error(tmp_path):
    # LAMMPS 29Sep2021 reads 1e400 as inf (the fix stops); 4Feb2025 rejects it itself
    proc, out = run(tmp_path, edit([("timestep", "timestep 1e400")]))
    error = runner.lammps_error(out)
    assert proc.returncode == 1 and error is not None, out[-3000:]
    assert ("the time step (timestep command) must be a finite number > 0, got inf" in error
            or "1e400 in input script or data file is out of range" in error), error


# -- accepted edge cases -----------------------------------------------------------------------

def base_result(out):
    match = re.search(r"BASE-OK x=(\S+) y=(\S+) vy=(\S+) blocks=(\S+) D=(\S+)", out)
    assert match, out[-3000:]
    return [float(v) for v in match.groups()]


def accepted(tmp_path, changes, nprocs=1):
    proc, out = run(tmp_path, edit(changes), nprocs)
    assert proc.returncode == 0 and "ERROR" not in out, out[-3000:]
    values = base_result(out)
    assert all(math.isfinite(v) for v in values), values
    return values


def test_base_scene_runs_cleanly(tmp_path):
    x, y, vy, blocks, change = accepted(tmp_path, [])
    assert x > 5.0 and 9.0 < y < 10.0 and vy < 0.0    # carried downstream, settling
    assert blocks == 3 and 0.0 <= change <= 2.0


@pytest.mark.mpi
def test_base_scene_runs_cleanly_on_two_ranks(tmp_path):
    assert accepted(tmp_path, [], nprocs=2) == accepted(tmp_path, [])


def test_weight_direction_is_normalized(tmp_path):
    # 0 -2 0 is the same direction as 0 -1 0: the same trajectory to the last bit
    assert accepted(tmp_path, drag("fluid 1.0 0.01 addedmass 0.5 weight 980 0 -2 0 "
                                   "flow log 9.4 0.4 0.5 0.0")) == accepted(tmp_path, [])


@pytest.mark.parametrize("args", [
    "fluid 1.0 0.01 drag 0 24 weight 980 0 -1 0",                  # CDinf = 0: Stokes only
    "fluid 1.0 0.01 drag 0.4 0 weight 980 0 -1 0",                 # cRe = 0: Newton only
    "fluid 1.0 0.01 addedmass 0 weight 980 0 -1 0",                # no added mass
    "fluid 1.0 0.01 weight 980 0 -1 0 flow log 0 0.4 0.5 0.0",     # u* = 0: still fluid
    "fluid 1.0 0.01 weight 980 0 -1 0 flow log 9.4 0.4 0.5 -1e6",  # a far datum, finite U
    "fluid 1.0 0.01 weight 980 0 -1 0 flow uniform 0 0 0",
    "fluid 1.0 0.01 weight 980 0 -1 0 flow log 9.4 0.4 0.5 0.0 axes x y",
    "fluid 1.0 0.01 drag off weight 980 0 -1 0",
])
def test_valid_drag_settings_at_the_range_ends_are_accepted(tmp_path, args):
    x, y, vy, _, _ = accepted(tmp_path, drag(args))
    assert vy < 0.0


def test_still_fluid_log_law_equals_no_flow(tmp_path):
    still = accepted(tmp_path, drag("fluid 1.0 0.01 addedmass 0.5 weight 980 0 -1 0 "
                                    "flow log 0 0.4 0.5 0.0"))
    none = accepted(tmp_path, drag("fluid 1.0 0.01 addedmass 0.5 weight 980 0 -1 0"))
    assert still[:3] == none[:3]


def test_finite_flow_variables_are_accepted(tmp_path):
    x, _, _, _, _ = accepted(tmp_path, [(FLUID, "variable U equal 10.0\nvariable V atom 0.0*y\n"
                                        f"{F} fluid 1 0.01 weight 980 0 -1 0 "
                                        "flow variable v_U v_V NULL")])
    assert x > 5.0    # carried downstream


@pytest.mark.parametrize("args", [
    "10 prof pdf 2 profile 3 tolerance 2",       # the largest tolerance
    "10 prof pdf 2 profile 3 4 blocks 1",        # two profiles, one block
    "10 f_prof pdf 2 profile 3 stop no",         # f_ID form of the reference
    "2147483640 prof pdf 2",                     # a huge block length: never compares
])
def test_valid_converge_settings_are_accepted(tmp_path, args):
    _, _, _, blocks, change = accepted(tmp_path, conv(args))
    if args.startswith("2147483640"):
        assert blocks == 0 and change == -1.0
    else:
        assert blocks == 3 and 0.0 <= change <= 2.0


def test_converge_tolerance_two_converges_on_the_blocks_asked_for(tmp_path):
    proc, out = run(tmp_path, edit(conv("10 prof pdf 2 tolerance 2 blocks 1 stop yes")))
    assert proc.returncode == 0, out[-3000:]
    assert "bedload/converge: converged on step 20 after 1 blocks" in out


def test_converge_file_lines_are_written(tmp_path):
    accepted(tmp_path, conv("10 prof pdf 2 profile 3 file converge.txt"))
    lines = (tmp_path / "converge.txt").read_text().splitlines()
    assert lines[0].startswith("# fix conv bedload/converge of fix prof every 10 steps")
    assert [line.split()[:2] for line in lines[2:]] == [["20", "1"], ["30", "2"], ["40", "3"]]
