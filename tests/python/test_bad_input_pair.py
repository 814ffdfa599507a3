"""Bad input to pair bedload/restitution and fix bedload/collisions (issue 13): each case
changes one line (or, for the atom style, the few lines that depend on it) of a small
working scene (two grains colliding head-on, recorded by fix bedload/collisions) and must
stop with a LAMMPS ERROR that names the style, the keyword and the value: exit status 1,
no crash, no hang. A few run on 2 MPI ranks; the accepted edge cases check the sensible
result (range ends, the frozen bed, run 0, the event times after a restart)."""

import resource
import signal
import subprocess

import numpy as np
import pytest

from bedload import runner
from conftest import assert_clear_lammps_error, edit_lines, thermo_table
from scenes import script

# grain 1 (x = 4, vx = 10) and grain 2 (x = 6, vx = -10): contact (gap 1.5 at 20 cm/s) at
# t = 0.075, in step 76; with e_p = f_p = 0.8 they leave at -8 and +8
BASE = script("""set atom 1 vx 10
set atom 2 vx -10
group grains type 1
group bed type 2
pair_style bedload/restitution
pair_coeff * * 0.8 0.8
fix fluid all bedload/drag fluid 1.0 0.01 drag off addedmass 0
fix coll all bedload/collisions histogram 10 0 10 events events.txt 10
fix 2d all enforce2d
compute p all pair bedload/restitution
thermo_style custom step time c_p[1] c_p[2] f_coll
thermo 50
timestep 1e-3
run 200
print "BASE-OK vx1=$(vx[1]:%.17g) vx2=$(vx[2]:%.17g) x1=$(x[1]:%.17g) x2=$(x[2]:%.17g) recorded=$(f_coll) pdf6=$(f_coll[6][2]:%.17g)"
""", grains=[(4, 5), (6, 5)], grain_types=[1, 2], types=2, ghost_velocities=True)

P = "pair_style bedload/restitution"
C = "fix coll all bedload/collisions"
PAIR, COEFF, COLL, FLUID = "pair_style", "pair_coeff", "fix coll", "fix fluid"
TIMEOUT = 60


def edit(changes, base=BASE):
    return edit_lines(base, changes)


def pair(args):
    return [(PAIR, f"{P} {args}")]


def coeff(args):
    return [(COEFF, f"pair_coeff {args}")]


def coll(args):
    return [(COLL, f"{C} {args}")]


# atom_style atomic: no diameter or density to set, a plain integrator instead of the drag
ATOMIC = [("atom_style", "atom_style atomic"), ("set type * diameter", "mass * 1.0"),
          ("set type * density", "")]

PS = "pair bedload/restitution: "
FC = "fix bedload/collisions: "
INT_ROUNDS = "keyword 'rounds' must be an integer from 1 to 1000000000, got "
DEPTH = ("keyword 'impact_depth' (all, or an integer N >= 0) must be an integer from 0 to "
         "1000, got ")
INT_ITER = "keyword 'iterations' must be an integer from 1 to 1000000, got "
TOL = "keyword 'tolerance' (a fraction of r_i + r_j) must be a number >= 0 and < 0.5, got "
REST = "keyword 'rest' (auto, or a speed) must be a finite number >= 0, got "
E_P = "pair_coeff e_p (tangential restitution) must be a number from 0 to 1, got "
F_P = "pair_coeff f_p (normal restitution) must be a number from 0 to 1, got "
NBINS = "keyword 'histogram' nbins must be an integer from 1 to 10000000, got "
EVERY = "keyword 'events' every must be an integer from 1 to 2147483647, got "

BAD = [
    # (id, changes to BASE, fragment of the ERROR line)
    # -- pair_style keywords: rounds
    ("rounds-overflow", pair("rounds 10000000000"), PS + INT_ROUNDS + "'10000000000'"),
    ("rounds-int-max-plus-1", pair("rounds 2147483648"), PS + INT_ROUNDS + "'2147483648'"),
    ("rounds-zero", pair("rounds 0"), PS + INT_ROUNDS + "'0'"),
    ("rounds-negative", pair("rounds -3"), PS + INT_ROUNDS + "'-3'"),
    ("rounds-fraction", pair("rounds 2.5"), PS + INT_ROUNDS + "'2.5'"),
    ("rounds-exponent", pair("rounds 1e3"), PS + INT_ROUNDS + "'1e3'"),
    ("rounds-text", pair("rounds ten"), PS + INT_ROUNDS + "'ten'"),
    ("rounds-missing", pair("rounds"), PS + "keyword 'rounds' needs an integer N >= 1"),
    ("rounds-twice", pair("rounds 5 rounds 6"), PS + "keyword 'rounds' is given twice"),
    # tolerance
    ("tolerance-half", pair("tolerance 0.5"), PS + TOL + "'0.5'"),
    ("tolerance-above", pair("tolerance 0.7"), PS + TOL + "'0.7'"),
    ("tolerance-negative", pair("tolerance -0.01"), PS + TOL + "'-0.01'"),
    ("tolerance-nan", pair("tolerance nan"), PS + TOL + "'nan'"),
    ("tolerance-inf", pair("tolerance inf"), PS + TOL + "'inf'"),
    ("tolerance-1e400", pair("tolerance 1e400"), PS + TOL + "'1e400'"),
    ("tolerance-text", pair("tolerance small"), PS + TOL + "'small'"),
    ("tolerance-missing", pair("tolerance"), PS + "keyword 'tolerance' needs a fraction"),
    # iterations
    ("iterations-zero", pair("iterations 0"), PS + INT_ITER + "'0'"),
    ("iterations-too-many", pair("iterations 1000001"), PS + INT_ITER + "'1000001'"),
    ("iterations-overflow", pair("iterations 99999999999999999999"),
     PS + INT_ITER + "'99999999999999999999'"),
    ("iterations-fraction", pair("iterations 10.5"), PS + INT_ITER + "'10.5'"),
    ("iterations-missing", pair("iterations"), PS + "keyword 'iterations' needs an integer"),
    # rest
    ("rest-negative", pair("rest -1"), PS + REST + "'-1'"),
    ("rest-nan", pair("rest nan"), PS + REST + "'nan'"),
    ("rest-inf", pair("rest inf"), PS + REST + "'inf'"),
    ("rest-minus-inf", pair("rest -inf"), PS + REST + "'-inf'"),
    ("rest-1e400", pair("rest 1e400"), PS + REST + "'1e400'"),
    ("rest-text", pair("rest fast"), PS + REST + "'fast'"),
    ("rest-missing", pair("rest"), PS + "keyword 'rest' needs auto or a speed >= 0"),
    # sweeps (the walton law's solve)
    ("sweeps-gauss", pair("sweeps gauss"),
     PS + "keyword 'sweeps' needs jacobi or colours, got 'gauss'"),
    ("sweeps-missing", pair("sweeps"), PS + "keyword 'sweeps' needs jacobi or colours"),
    # impact_depth (the walton law's impact stage)
    ("impact-depth-negative", pair("sweeps colours impact_depth -1"), PS + DEPTH + "'-1'"),
    ("impact-depth-too-deep", pair("sweeps colours impact_depth 1001"), PS + DEPTH + "'1001'"),
    ("impact-depth-text", pair("sweeps colours impact_depth some"), PS + DEPTH + "'some'"),
    ("impact-depth-missing", pair("impact_depth"),
     PS + "keyword 'impact_depth' needs all or an integer N >= 0"),
    ("impact-depth-jacobi", pair("impact_depth 1") + coeff("* * walton 0.5 0.4 0.0"),
     PS + "keyword 'impact_depth' needs 'sweeps colours' (the impact stage sweeps over the "
     "colours)"),
    # solve, frozen, unknown
    ("solve-maybe", pair("solve maybe"), PS + "keyword 'solve' needs yes or no, got 'maybe'"),
    ("solve-missing", pair("solve"), PS + "keyword 'solve' needs yes or no"),
    ("frozen-no-group", pair("frozen nosuch"),
     PS + "group 'nosuch' for keyword 'frozen' not found"),
    ("frozen-missing", pair("frozen"), PS + "keyword 'frozen' needs a group ID"),
    ("frozen-all-moved-by-drag", pair("frozen all"),
     PS + "2 grain(s) of the frozen group 'all' (keyword 'frozen': infinite mass, never moved) "
     "are in group 'all' of fix bedload/drag 'fluid', which moves them"),
    ("frozen-bed-moved-by-drag", pair("frozen bed"),
     PS + "1 grain(s) of the frozen group 'bed' (keyword 'frozen': infinite mass, never moved) "
     "are in group 'all' of fix bedload/drag 'fluid'"),
    ("frozen-group-deleted", pair("frozen bed\ngroup bed delete")
     + [(FLUID, "fix fluid grains bedload/drag fluid 1.0 0.01 drag off addedmass 0")],
     PS + "group 'bed' of keyword 'frozen' no longer exists"),
    ("unknown-keyword", pair("speed 3"), PS + "unknown keyword 'speed' (valid: rounds, "
     "tolerance, frozen, solve, iterations, rest, sweeps, impact_depth)"),
    ("keyword-case", pair("Rounds 5"), PS + "unknown keyword 'Rounds'"),
    # -- pair_coeff
    ("e-above-1", coeff("* * 1.2 0.8"), PS + E_P + "'1.2'"),
    ("e-negative", coeff("* * -0.1 0.8"), PS + E_P + "'-0.1'"),
    ("e-nan", coeff("* * nan 0.8"), PS + E_P + "'nan'"),
    ("e-inf", coeff("* * inf 0.8"), PS + E_P + "'inf'"),
    ("e-1e400", coeff("* * 1e400 0.8"), PS + E_P + "'1e400'"),
    ("e-text", coeff("* * high 0.8"), PS + E_P + "'high'"),
    ("e-trailing-junk", coeff("* * 0.8x 0.8"), PS + E_P + "'0.8x'"),
    ("f-above-1", coeff("* * 0.8 1.0001"), PS + F_P + "'1.0001'"),
    ("f-negative", coeff("1 2 0.8 -0.1"), PS + F_P + "'-0.1'"),
    ("f-nan", coeff("* * 0.8 NaN"), PS + F_P + "'NaN'"),
    ("f-minus-inf", coeff("* * 0.8 -inf"), PS + F_P + "'-inf'"),
    ("f-1e400", coeff("* * 0.8 1e400"), PS + F_P + "'1e400'"),
    ("coeff-three-values", coeff("* * 0.8"),
     "pair_coeff for pair bedload/restitution needs I J e_p f_p, got 3 values"),
    ("coeff-five-values", coeff("* * 0.8 0.8 0.8"),
     "pair_coeff for pair bedload/restitution needs I J e_p f_p, got 5 values"),
    # the walton law (pair_coeff I J walton e_n mu beta0)
    ("walton-two-values", coeff("* * walton 0.5 0.4"),
     PS + "keyword 'pair_coeff walton' needs 3 value(s): e_n mu beta0"),
    ("walton-four-values", coeff("* * walton 0.5 0.4 0.0 0.1"),
     "pair_coeff for pair bedload/restitution with the walton law needs I J walton e_n mu "
     "beta0, got 7 values"),
    ("walton-en-negative", coeff("* * walton -0.5 0.4 0.0"),
     PS + "keyword 'pair_coeff walton' e_n (normal restitution) must be a number from 0 to 1, "
     "got '-0.5'"),
    ("walton-mu-nan", coeff("* * walton 0.5 nan 0.0"),
     PS + "keyword 'pair_coeff walton' mu (friction coefficient) must be a finite number >= 0, "
     "got 'nan'"),
    ("walton-mu-1e400", coeff("* * walton 0.5 1e400 0.0"),
     PS + "keyword 'pair_coeff walton' mu (friction coefficient) must be a finite number >= 0, "
     "got '1e400'"),
    ("walton-beta0-below-minus-1", coeff("* * walton 0.5 0.4 -1.5"),
     PS + "keyword 'pair_coeff walton' beta0 (tangential restitution) must be a number from -1 "
     "to 1, got '-1.5'"),
    ("restitution-named-three-values", coeff("* * restitution 0.8 0.8 0.8"),
     "pair_coeff for pair bedload/restitution with the restitution law needs I J restitution "
     "e f, got 6 values"),
    ("walton-and-restitution-types", [(COEFF, "pair_coeff 1 1 walton 0.5 0.4 0.0\n"
                                               "pair_coeff 1 2 0.8 0.8\npair_coeff 2 2 0.8 0.8")],
     PS + "1 type pair(s) have the walton law and 2 the restitution law"),
    ("walton-mixed-laws", [(COEFF, "pair_coeff 1 1 walton 0.5 0.4 0.0\npair_coeff 2 2 0.8 0.8")],
     PS + "1 type pair(s) have the walton law and 1 the restitution law"),
    ("coeff-type-out-of-range", coeff("3 3 0.8 0.8"), "Numeric index 3 is out of bounds"),
    ("coeff-reversed-types", coeff("2 1 0.8 0.8"), PS + "pair_coeff 2 1 sets no type pair"),
    ("coeff-missing-type-pair", coeff("1 1 0.8 0.8"), "All pair coeffs are not set"),
    # -- what the pair style needs at the start of a run
    ("no-ghost-velocities", [("comm_modify", "comm_modify vel no")],
     "pair bedload/restitution requires ghost velocities: use 'comm_modify vel yes'"),
    ("triclinic-box", [("region box", "region box prism 0 10 0 10 -0.25 0.25 0 0 0")],
     "pair bedload/restitution requires an orthogonal box"),
    ("atom-style-atomic-pair", ATOMIC + [(FLUID, "fix nve all nve"), (COLL, ""),
                                         ("thermo_style", "thermo_style custom step c_p[1]"),
                                         ("print", "")],
     "pair bedload/restitution requires per-atom radius and mass (atom_style sphere), "
     "atom_style atomic has none"),
    ("diameter-zero", [("set type * diameter", "set type * diameter 0.0")],
     PS + "every grain needs a finite diameter > 0 (set ... diameter), atom 1 has none"),
    ("one-diameter-zero", [("set atom 2 vx", "set atom 2 vx -10 diameter 0")],
     PS + "every grain needs a finite diameter > 0 (set ... diameter), atom 2 has none"),
    # -- fix bedload/collisions: references
    ("collisions-with-pair-zero", [(PAIR, "pair_style zero 1.0"), (COEFF, "pair_coeff * *"),
                                   ("compute p", ""),
                                   ("thermo_style", "thermo_style custom step f_coll"),
                                   ("print", "")],
     "fix bedload/collisions needs pair_style bedload/restitution, not zero"),
    ("collisions-without-pair", [(PAIR, ""), (COEFF, ""), ("compute p", ""),
                                 ("thermo_style", "thermo_style custom step f_coll"),
                                 ("print", "")],
     "fix bedload/collisions needs pair_style bedload/restitution, not none"),
    ("collisions-twice", coll("events events.txt 10\nfix coll2 all bedload/collisions"),
     FC + "fixes 'coll' and 'coll2' are both defined; pair bedload/restitution records its "
     "collisions for one only"),
    ("atom-style-atomic-collisions", ATOMIC + [(FLUID, "fix nve all nve")],
     "fix bedload/collisions requires per-atom radius and mass (atom_style sphere), "
     "atom_style atomic has none"),
    ("collisions-unknown-keyword", coll("bins 10"),
     FC + "unknown keyword 'bins' (valid: histogram, events)"),
    # histogram
    ("histogram-bad-alloc", coll("histogram 2000000000 0 5"), FC + NBINS + "'2000000000'"),
    ("histogram-1e8-bins", coll("histogram 100000000 0 5"), FC + NBINS + "'100000000'"),
    ("histogram-max-plus-1", coll("histogram 10000001 0 5"), FC + NBINS + "'10000001'"),
    ("histogram-int-overflow", coll("histogram 99999999999999999999 0 5"),
     FC + NBINS + "'99999999999999999999'"),
    ("histogram-zero-bins", coll("histogram 0 0 5"), FC + NBINS + "'0'"),
    ("histogram-negative-bins", coll("histogram -5 0 5"), FC + NBINS + "'-5'"),
    ("histogram-fraction-bins", coll("histogram 2.5 0 5"), FC + NBINS + "'2.5'"),
    ("histogram-yhi-1e400", coll("histogram 10 0 1e400"),
     FC + "keyword 'histogram' yhi must be a finite number, got '1e400'"),
    ("histogram-yhi-inf", coll("histogram 10 0 inf"),
     FC + "keyword 'histogram' yhi must be a finite number, got 'inf'"),
    ("histogram-ylo-minus-inf", coll("histogram 10 -inf 5"),
     FC + "keyword 'histogram' ylo must be a finite number, got '-inf'"),
    ("histogram-ylo-nan", coll("histogram 10 nan 5"),
     FC + "keyword 'histogram' ylo must be a finite number, got 'nan'"),
    ("histogram-ylo-text", coll("histogram 10 bottom 5"),
     FC + "keyword 'histogram' ylo must be a finite number, got 'bottom'"),
    ("histogram-empty-range", coll("histogram 10 5 5"),
     FC + "keyword 'histogram' needs yhi > ylo, got ylo 5 yhi 5"),
    ("histogram-reversed", coll("histogram 10 5 1"),
     FC + "keyword 'histogram' needs yhi > ylo, got ylo 5 yhi 1"),
    ("histogram-infinite-width", coll("histogram 10 -1e308 1e308"),
     FC + "keyword 'histogram' range -1e308 to 1e308 in 10 bins has no usable bin width"),
    ("histogram-missing-values", coll("histogram 10 0"),
     FC + "keyword 'histogram' needs nbins ylo yhi, got 2 value(s)"),
    ("histogram-twice", coll("histogram 10 0 10 histogram 20 0 10"),
     FC + "keyword 'histogram' is given twice"),
    # events
    ("events-every-zero", coll("events events.txt 0"), FC + EVERY + "'0'"),
    ("events-every-negative", coll("events events.txt -1"), FC + EVERY + "'-1'"),
    ("events-every-fraction", coll("events events.txt 1.5"), FC + EVERY + "'1.5'"),
    ("events-every-overflow", coll("events events.txt 3000000000"), FC + EVERY + "'3000000000'"),
    ("events-every-missing", coll("events events.txt"),
     FC + "keyword 'events' needs file every, got 1 value(s)"),
    ("events-twice", coll("events a.txt 10 events b.txt 10"),
     FC + "keyword 'events' is given twice"),
    ("events-dev-full", coll("events /dev/full 10"),
     FC + "cannot write events file /dev/full: No space left on device"),
    ("events-no-such-folder", coll("events no/such/folder/events.txt 10"),
     FC + "cannot open events file no/such/folder/events.txt: No such file or directory"),
    ("events-is-a-folder", coll("events . 10"), FC + "cannot open events file .: Is a directory"),
]

# the same error paths on 2 MPI ranks: a collective error everywhere, no hang
BAD_MPI = ["rounds-overflow", "frozen-all-moved-by-drag", "histogram-bad-alloc",
           "events-dev-full", "collisions-twice", "one-diameter-zero", "coeff-missing-type-pair"]


@pytest.fixture(autouse=True)
def _singleton_without_daemon(monkeypatch):
    """A run on one rank without mpirun (an MPI singleton) need not start Open MPI's
    daemon: half a second less per case (runs under mpirun ignore the setting)."""
    monkeypatch.setenv("OMPI_MCA_ess_singleton_isolated", "1")


def run_script(tmp_path, text, nprocs=1, name="in.case"):
    path = tmp_path / name
    path.write_text(text)
    return runner.run("lmp_bedload", path, nprocs=nprocs, check=False, timeout=TIMEOUT)


def assert_ok(proc):
    output = proc.stdout + proc.stderr
    assert proc.returncode == 0, output[-3000:]
    assert runner.lammps_error(output) is None, output[-3000:]
    return output


def base_values(output):
    """The numbers of the BASE-OK line, and the collisions of the run (c_p[2] of the last
    thermo row)."""
    line = [s for s in output.splitlines() if s.startswith("BASE-OK")][0]
    values = {k: float(v) for k, v in (w.split("=") for w in line.split()[1:])}
    values["collisions"] = thermo_table(output)[1][-1, 3]
    return values


def event_rows(path):
    return np.loadtxt(path, ndmin=2)


def test_the_table_is_large_enough():
    assert len(BAD) >= 70 and len(BAD_MPI) >= 5
    assert len({c[0] for c in BAD}) == len(BAD)
    assert set(BAD_MPI) <= {c[0] for c in BAD}


@pytest.mark.parametrize("case", BAD, ids=[c[0] for c in BAD])
def test_bad_input_is_a_clear_error(tmp_path, case):
    _, changes, fragment = case
    assert_clear_lammps_error(run_script(tmp_path, edit(changes)), fragment)


@pytest.mark.mpi
@pytest.mark.parametrize("name", BAD_MPI)
def test_bad_input_is_a_clear_error_on_two_ranks(tmp_path, name):
    _, changes, fragment = [c for c in BAD if c[0] == name][0]
    assert_clear_lammps_error(run_script(tmp_path, edit(changes), nprocs=2), fragment)


# ---------------------------------------------------------------- accepted inputs

def test_base_scene_runs_cleanly(tmp_path):
    out = assert_ok(run_script(tmp_path, BASE))
    values = base_values(out)
    assert values["collisions"] == 1 and values["recorded"] == 1
    assert values["vx1"] == pytest.approx(-8.0, rel=1e-12)
    assert values["vx2"] == pytest.approx(8.0, rel=1e-12)
    # contact point at y = 5: bin 6 of [0, 10] in 10 bins holds it all (density 1 / width)
    assert values["pdf6"] == pytest.approx(1.0, rel=1e-12)
    rows = event_rows(tmp_path / "events.txt")
    assert rows.shape == (1, 19)
    assert rows[0, 0] == 76 and rows[0, 1] == pytest.approx(0.075, rel=1e-12)
    assert "WARNING" not in out


@pytest.mark.parametrize("args", ["rounds 1 tolerance 0 iterations 1 rest 0",
                                  "rounds 1000000000 tolerance 0.4999 iterations 1000000",
                                  "solve no rest 0 rounds 100", "solve off iterations 5",
                                  "rest auto tolerance 0.01"])
def test_range_ends_of_the_keywords_are_accepted(tmp_path, args):
    """Values at the ends of the ranges run the base collision unchanged."""
    values = base_values(assert_ok(run_script(tmp_path, edit(pair(args)))))
    assert values["collisions"] == 1
    assert values["vx1"] == pytest.approx(-8.0, rel=1e-12)
    assert values["vx2"] == pytest.approx(8.0, rel=1e-12)


@pytest.mark.parametrize("e,f,vx1", [(1.0, 1.0, -10.0), (0.0, 1.0, -10.0), (1.0, 0.0, 0.0),
                                     (0, 0, 0.0)])
def test_restitution_range_ends_are_accepted(tmp_path, e, f, vx1):
    """f_p = 1: head-on grains exchange velocities; f_p = 0: they stop (e_p has no effect
    on a head-on collision)."""
    values = base_values(assert_ok(run_script(tmp_path, edit(coeff(f"* * {e} {f}")))))
    assert values["vx1"] == pytest.approx(vx1, abs=1e-12)
    assert values["vx2"] == pytest.approx(-vx1, abs=1e-12)


def test_a_huge_rest_speed_makes_every_contact_rest(tmp_path):
    """rest 1e300: finite, so accepted; every contact is slower than it and rests (no
    collision counted, zero normal restitution: both grains stop)."""
    values = base_values(assert_ok(run_script(tmp_path, edit(pair("rest 1e300")))))
    assert values["collisions"] == 0
    assert values["vx1"] == pytest.approx(0.0, abs=1e-9)
    assert values["vx2"] == pytest.approx(0.0, abs=1e-9)


def test_frozen_bed_outside_the_drag_group_is_accepted(tmp_path):
    """The frozen grain not moved by fix bedload/drag: infinite mass, grain 1 rebounds at
    f_p times its speed, the frozen grain stays where it is."""
    changes = pair("frozen bed") + [
        ("set atom 2 vx", "set atom 2 vx 0"),
        (FLUID, "fix fluid grains bedload/drag fluid 1.0 0.01 drag off addedmass 0")]
    values = base_values(assert_ok(run_script(tmp_path, edit(changes))))
    assert values["collisions"] == 1
    assert values["vx1"] == pytest.approx(-8.0, rel=1e-12)
    assert values["vx2"] == 0.0 and values["x2"] == 6.0


@pytest.mark.mpi
def test_frozen_bed_error_names_both_on_two_ranks_with_grains_spread(tmp_path):
    """The frozen grains on the other rank than the drag fix's first grains: the count is
    over all ranks."""
    changes = pair("frozen bed") + [("create_atoms 2", "create_atoms 2 single 6 5 0\n"
                                     "create_atoms 2 single 9 5 0\ncreate_atoms 2 single 8 8 0")]
    assert_clear_lammps_error(run_script(tmp_path, edit(changes), nprocs=2),
                        PS + "3 grain(s) of the frozen group 'bed'")


@pytest.mark.parametrize("nbins,pdf_row,pdf", [(1, 1, 0.1), (10000000, 5000001, 1e6)])
def test_histogram_bin_counts_at_the_range_ends(tmp_path, nbins, pdf_row, pdf):
    """One bin: density 1 / 10 over [0, 10]; the largest table (kMaxBins): the bin of y = 5
    holds the collision, density 1 / width."""
    changes = coll(f"histogram {nbins} 0 10") + [
        ("print", f'print "PDF $(f_coll[{pdf_row}][2]:%.17g) N $(f_coll)"')]
    out = assert_ok(run_script(tmp_path, edit(changes)))
    line = [s for s in out.splitlines() if s.startswith("PDF")][0].split()
    assert float(line[1]) == pytest.approx(pdf, rel=1e-9) and float(line[3]) == 1


def test_events_every_largest_writes_at_the_end_of_the_run(tmp_path):
    assert_ok(run_script(tmp_path, edit(coll("events events.txt 2147483647"))))
    rows = event_rows(tmp_path / "events.txt")
    assert rows.shape == (1, 19) and rows[0, 0] == 76


def test_run_0_resolves_overlaps_as_documented(tmp_path):
    """Documented (pair doc page, Restrictions): every run's setup resolves collisions, run 0
    included, so run 0 pushes overlapping grains apart; write_data before the first run
    keeps the created configuration."""
    changes = [("create_atoms 2", "create_atoms 2 single 4.3 5 0"),
               ("set atom 1 vx", "set atom 1 vx 0"), ("set atom 2 vx", "set atom 2 vx 0"),
               ("run 200", "write_data created.data\nrun 0\nwrite_data resolved.data")]
    out = assert_ok(run_script(tmp_path, edit(changes)))
    values = base_values(out)

    def x_of(name):
        text = (tmp_path / name).read_text().split("Atoms")[1].split("Velocities")[0]
        rows = sorted(tuple(float(v) for v in line.split()[:7])
                      for line in text.splitlines()[1:] if line.strip())
        return [r[4] for r in rows]

    assert x_of("created.data") == [4.0, 4.3]
    x1, x2 = x_of("resolved.data")
    # pushed apart (equal masses: symmetrically) to the tolerance, 1% of r_i + r_j
    assert x2 - x1 == pytest.approx(0.5 * (1 - 0.01), rel=1e-9)
    assert (x1 + x2) / 2 == pytest.approx(4.15, rel=1e-12)
    assert values["vx1"] == 0.0 and values["vx2"] == 0.0    # no velocity given
    assert values["collisions"] == 0


RESTART_FIRST = edit([("run 200", "run 100\nwrite_restart part1.restart")])
RESTART_SECOND = """read_restart part1.restart
comm_modify vel yes
neigh_modify delay 0 every 1 check yes
pair_style bedload/restitution
fix fluid all bedload/drag fluid 1.0 0.01 drag off addedmass 0
fix coll all bedload/collisions histogram {nbins} 0 10 events events2.txt 10
fix 2d all enforce2d
run 600
print "SECOND-OK recorded=$(f_coll)"
"""
# unbroken: the same 700 steps in one run (the grains meet again across the periodic
# boundary at t = 0.6375, step 638)
UNBROKEN = edit([("run 200", "run 700")])


@pytest.mark.parametrize("nprocs", [1, 2])
def test_event_times_continue_after_a_restart(tmp_path, nprocs):
    """The restart file stores the time: the restarted run's event times go on from it
    (LAMMPS 29Sep2021's own time starts again from 0), equal to an unbroken run's."""
    assert_ok(run_script(tmp_path, RESTART_FIRST, nprocs=nprocs, name="in.first"))
    out = assert_ok(run_script(tmp_path, RESTART_SECOND.format(nbins=10), nprocs=nprocs,
                               name="in.second"))
    assert "SECOND-OK recorded=2" in out    # the collision count came back from the restart
    first, second = event_rows(tmp_path / "events.txt"), event_rows(tmp_path / "events2.txt")
    (tmp_path / "unbroken").mkdir()
    assert_ok(run_script(tmp_path / "unbroken", UNBROKEN, nprocs=nprocs))
    unbroken = event_rows(tmp_path / "unbroken" / "events.txt")
    assert first.shape == (1, 19) and second.shape == (1, 19) and unbroken.shape == (2, 19)
    assert second[0, 0] == 638 == unbroken[1, 0]
    assert second[0, 1] == pytest.approx(0.6375, rel=1e-12)
    np.testing.assert_allclose(second[0], unbroken[1], rtol=1e-12, atol=1e-12)


def test_restart_with_other_bins_is_an_error(tmp_path):
    assert_ok(run_script(tmp_path, RESTART_FIRST, name="in.first"))
    assert_clear_lammps_error(run_script(tmp_path, RESTART_SECOND.format(nbins=20), name="in.second"),
                        FC + "the restart file's fix coll has 10 histogram bins, this command "
                        "20: give 'histogram 10 ...'")


def test_a_failed_write_during_the_run_is_an_error(tmp_path):
    """A file that takes the header but not the events (a file size limit: the write
    fails with EFBIG): an error naming the file, not lost events."""
    path = tmp_path / "in.case"
    path.write_text(edit(coll("events events.txt 1")))
    header = 3 * 80    # the three comment lines (about 230 bytes) fit, one event row not
    # Open MPI's PMIx keeps its data in files by default, which the limit would stop
    env = dict(runner.mpi_environment(), PMIX_MCA_gds="hash")

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (header, header))
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)

    proc = subprocess.run(runner.command("lmp_bedload", path, extra_args=("-log", "none")),
                          cwd=tmp_path, capture_output=True, text=True, timeout=TIMEOUT,
                          stdin=subprocess.DEVNULL, preexec_fn=limit, env=env)
    assert_clear_lammps_error(proc, FC + "cannot write events file events.txt: File too large")
    assert "Step" in proc.stdout    # the run had started: the write failed at step 76
    assert (tmp_path / "events.txt").stat().st_size <= header
