"""The drag laws of fix bedload/drag (keyword drag, bedload_drag_law.h) through real LAMMPS:
the Dallavalle law's terminal settling speed against the root of its force balance, the
named form of the linear law against the bare numbers of before, and bad input to the new
keyword forms."""

import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from scipy.optimize import brentq

from bedload import runner
from conftest import D, G, NU, RHO, SIGMA_REL, assert_clear_lammps_error, thermo_table

# tolerances (relative), as data next to the tests
RTOL_TERMINAL = 1e-12    # the scheme's fixed point is the terminal state: we see < 1e-14
RTOL_BALANCE = 1e-12     # the reported drag against the submerged weight: we see < 2e-14
BRENTQ_XTOL = 1e-14      # the reference root (cm/s), far below RTOL_TERMINAL times 44 cm/s

FLUID = f"fluid {RHO} {NU}"
WEIGHT = f"weight {G} 0 -1 0"
TIMEOUT = 60
RUNNER = "lmp_bedload"


def dallavalle_cd(re, a=0.63, b=4.8):
    """Dallavalle (1948): C_D = (a + b / sqrt(Re))^2."""
    return (a + b / math.sqrt(re)) ** 2


def dallavalle_terminal_velocity(d=D, a=0.63, b=4.8):
    """Root w of 1/2 C_D(Re) rho (pi/4) d^2 w^2 = (sigma - rho) g (pi/6) d^3, Re = d w / nu."""
    weight = (SIGMA_REL - 1) * RHO * G * math.pi / 6 * d**3

    def balance(w):
        return 0.5 * dallavalle_cd(d * w / NU, a, b) * RHO * math.pi / 4 * d**2 * w**2 - weight

    return brentq(balance, 1e-9, 1e4, xtol=BRENTQ_XTOL, rtol=1e-15)


# -- the Dallavalle law in LAMMPS --------------------------------------------------------------

@pytest.mark.parametrize("cm", [0.0, 0.5])
@pytest.mark.parametrize("dt", [1e-3, 2e-2])
def test_dallavalle_terminal_settling_velocity(scene, cm, dt):
    s = scene(f"{FLUID} drag dallavalle 0.63 4.8 addedmass {cm} {WEIGHT}", [(10.0, 390.0)],
              dt=dt)
    s.run(int(round(3.0 / dt)))    # 3 s: 34-44 response times (Re = 2208, w = 44.2 cm/s)
    _, v = s.state()
    w = dallavalle_terminal_velocity()
    assert abs(-v[0, 1] - w) / w < RTOL_TERMINAL, (-v[0, 1], w)
    assert v[0, 0] == 0.0
    # drag (f_ID[2]) balances the submerged weight (f_ID[5]); Re as the per-atom output
    assert abs(s.fix_vector(1) + s.fix_vector(4)) < RTOL_BALANCE * abs(s.fix_vector(4))
    assert s.fix_peratom()[0, 3] == pytest.approx(D * w / NU, rel=RTOL_TERMINAL)


def test_dallavalle_settles_slower_than_the_linear_law_here(scene):
    # at the grain's Re ~ 2200, (0.63 + 4.8/sqrt(Re))^2 = 0.54 > 0.4 + 24/Re = 0.41
    speeds = {}
    for law in ("dallavalle 0.63 4.8", "0.4 24"):
        s = scene(f"{FLUID} drag {law} {WEIGHT}", [(10.0, 390.0)], dt=1e-2)
        s.run(300)
        speeds[law] = -s.state()[1][0, 1]
    assert speeds["dallavalle 0.63 4.8"] < speeds["0.4 24"]


# -- the same results through a named law as through the numbers of before ---------------------
# Scenes are examples/drag/in.drag (part 1: a grain settling with `drag CDinf cRe`; part 2:
# grains taking up the log-law flow with the default law), the drag keyword edited, the
# state written with all digits after each part.

EXAMPLE = runner.REPO / "examples" / "drag" / "in.drag"
PART1_DRAG = "drag ${bl_cd_inf} ${bl_c_re}"
PART1_FIX = ("fix         fluid all bedload/drag fluid ${bl_rho} ${bl_nu} drag ${bl_cd_inf} "
             "${bl_c_re} &\n            addedmass ${bl_cm} weight ${bl_g} 0 -1 0\n")
PART2_FLUID = "fluid ${bl_rho} ${bl_nu} addedmass ${bl_cm} &"
DUMP = ("write_dump all custom {name} id x y vx vy f_fluid[1] f_fluid[2] f_fluid[4] "
        "modify sort id format float %.17g")


def example(part1_drag=PART1_DRAG, part2_drag="", part1_fix=None):
    """in.drag with its drag keywords replaced and a full-precision dump after each part."""
    text = EXAMPLE.read_text()
    for old in (PART1_DRAG, PART1_FIX, PART2_FLUID, "run         3000\n", "run         6000\n"):
        assert text.count(old) == 1, old    # the example still reads as this test expects
    if part1_fix is not None:
        text = text.replace(PART1_FIX, f"fix fluid all bedload/drag {part1_fix}\n")
    text = text.replace(PART1_DRAG, part1_drag)
    text = text.replace(PART2_FLUID, PART2_FLUID.replace("addedmass", f"{part2_drag} addedmass"))
    text = text.replace("run         3000\n", "run 3000\n" + DUMP.format(name="part1.dump") + "\n")
    return text.replace("run         6000\n", "run 6000\n" + DUMP.format(name="part2.dump") + "\n")


def run_example(folder, text, which=RUNNER, nprocs=1, check=True):
    """The CompletedProcess of `text` run in `folder` (potentials from the repository)."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "in.drag"
    path.write_text(text)
    proc = runner.run(which, path, nprocs=nprocs, check=False, timeout=TIMEOUT,
                      variables={"bl_potentials": str(runner.REPO / "potentials")})
    if check:
        assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    return proc


def results(folder, text, which=RUNNER, nprocs=1):
    """What a run of `text` gives: both dumps (bytes), its thermo rows and its print lines."""
    proc = run_example(folder, text, which, nprocs)
    _, rows = thermo_table(proc.stdout)
    prints = [line for line in proc.stdout.splitlines() if line.startswith("BEDLOAD drag")]
    assert len(prints) == 2 and len(rows) > 10, proc.stdout[-3000:]
    return [(folder / "part1.dump").read_bytes(), (folder / "part2.dump").read_bytes(),
            rows.tobytes(), prints]


@pytest.mark.parametrize("named", [
    "drag linear ${bl_cd_inf} ${bl_c_re}",    # the reference law, 0.4 24
    "drag linear 0 24",                       # Stokes only, against drag 0 24
    "drag linear 1.1 0",                      # Newton only, against drag 1.1 0
])
def test_linear_law_named_equals_bare_numbers(tmp_path, named):
    bare = named.replace("linear ", "")
    # part 2: the default law against the same law named
    assert (results(tmp_path / "named", example(named, "drag linear 0.4 24"))
            == results(tmp_path / "bare", example(bare)))


def test_dallavalle_through_every_runner(tmp_path, lammps_runner):
    """Every way of loading the styles (lmp_bedload, plugin load, in-tree) reads the law the
    same way, to the last bit."""
    text = example("drag dallavalle 0.63 4.8", "drag dallavalle 0.63 4.8")
    ours = results(tmp_path / "ours", text)
    theirs = results(tmp_path / lammps_runner, text, lammps_runner)
    # the states, written with 17 digits, and the printed lines to the last digit; the thermo
    # rows to the digits LAMMPS prints (its thermo format differs between versions: the
    # runner may be another LAMMPS than lmp_bedload's)
    assert theirs[:2] == ours[:2] and theirs[3] == ours[3]
    np.testing.assert_allclose(np.frombuffer(theirs[2]), np.frombuffer(ours[2]), rtol=1e-6)


@pytest.mark.mpi
def test_dallavalle_on_two_ranks_equals_one(tmp_path):
    text = example("drag dallavalle 0.63 4.8", "drag dallavalle 0.63 4.8")
    one = results(tmp_path / "np1", text)
    two = results(tmp_path / "np2", text, nprocs=2)
    assert two[:2] == one[:2]    # the dumps; the thermo sums may differ in the last bit


# -- bad input to the new keyword forms ---------------------------------------------------------

BAD = [
    # (id, arguments of the settling grain's fix, fragment of the ERROR line)
    ("linear-missing-value", "fluid 1 0.01 drag linear 0.4",
     "keyword 'drag linear' needs 2 value(s): CDinf cRe"),
    ("linear-both-zero", "fluid 1 0.01 drag linear 0 0",
     "keyword 'drag linear' needs CDinf >= 0 and cRe >= 0, not both 0 (use 'drag off'), got 0 0"),
    ("linear-cd-negative", "fluid 1 0.01 drag linear -0.4 24",
     "keyword 'drag linear' CDinf must be a finite number >= 0, got '-0.4'"),
    ("dallavalle-missing-value", "fluid 1 0.01 drag dallavalle 0.63",
     "keyword 'drag dallavalle' needs 2 value(s): a b"),
    ("dallavalle-a-negative", "fluid 1 0.01 drag dallavalle -0.63 4.8",
     "keyword 'drag dallavalle' a must be a finite number >= 0, got '-0.63'"),
    ("dallavalle-b-inf", "fluid 1 0.01 drag dallavalle 0.63 inf",
     "keyword 'drag dallavalle' b must be a finite number >= 0, got 'inf'"),
    ("dallavalle-b-word", "fluid 1 0.01 drag dallavalle 0.63 large addedmass 0.5", "got 'large'"),
    ("dallavalle-both-zero", "fluid 1 0.01 drag dallavalle 0 0",
     "keyword 'drag dallavalle' needs a >= 0 and b >= 0, not both 0 (use 'drag off'), got 0 0"),
    ("dallavalle-overflow", "fluid 1e300 0.01 drag dallavalle 1e300 4.8",
     "the drag constant sqrt(rho pi/8) a (keywords 'fluid' rho and 'drag dallavalle' a) must be "
     "a finite number >= 0, got inf"),
    ("law-unknown", "fluid 1 0.01 drag stokes 24",
     "unknown drag law 'stokes' (valid: linear or dallavalle, the numbers CDinf cRe of the "
     "linear law, or off)"),
    ("law-missing", "fluid 1 0.01 drag",
     "keyword 'drag' needs 2 value(s): CDinf cRe (or 'off', or a law: linear or dallavalle)"),
    ("law-twice", "fluid 1 0.01 drag dallavalle 0.63 4.8 drag linear 0.4 24",
     "keyword 'drag' given twice"),
    ("law-then-off", "fluid 1 0.01 drag dallavalle 0.63 4.8 drag off",
     "keyword 'drag' given twice"),
]
CASES = {case[0]: case for case in BAD}


@pytest.fixture(scope="module")
def bad_runs(tmp_path_factory):
    """Every case of BAD, run side by side once for the module: {id: CompletedProcess}."""
    root = tmp_path_factory.mktemp("bad_drag_laws")

    def run(case):
        return run_example(root / case[0], example(part1_fix=case[1]), check=False)

    with ThreadPoolExecutor(max_workers=4) as pool:
        return dict(zip(CASES, pool.map(run, BAD)))


def test_bad_cases_are_distinct():
    assert len(CASES) == len(BAD)


@pytest.mark.parametrize("case", BAD, ids=[c[0] for c in BAD])
def test_bad_drag_law_is_a_clear_error(bad_runs, case):
    error = assert_clear_lammps_error(bad_runs[case[0]], case[2])
    assert error.startswith("ERROR: fix bedload/drag: "), error
