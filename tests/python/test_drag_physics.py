"""fix bedload/drag against analytic answers of doc/model.md, Eq. 1-2, run through real LAMMPS."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from scenes import D, G, NU, RHO, SIGMA_REL

# tolerances (relative unless named otherwise)
RTOL_TERMINAL = 1e-3        # the 0.1%; the scheme's fixed point is exact, we see ~1e-14
RTOL_EXACT = 1e-10          # closed-form histories the exponential update reproduces exactly
RTOL_QUADRATIC = 2e-4       # full quadratic law at dt = 5e-4 s against a DOP853 reference
ORDER_MIN = 1.8             # observed convergence order of the quadratic-law error

VOLUME = math.pi / 6 * D**3
MASS = SIGMA_REL * RHO * VOLUME
FLUID = f"fluid {RHO} {NU}"
WEIGHT = f"weight {G} 0 -1 0"


def inertia(cm):
    return MASS + cm * RHO * VOLUME


def beta(slip, cd_inf=0.4, c_re=24.0, d=D):
    return 0.5 * RHO * math.pi / 4 * d**2 * (cd_inf * slip + c_re * NU / d)


def terminal_velocity(d=D, cd_inf=0.4, c_re=24.0):
    """Root of 1/2 C_D rho A2 d^2 w^2 = (sigma - rho) g A3 d^3 with C_D = cd_inf + c_re/Re."""
    a = 0.5 * RHO * math.pi / 4 * d**2 * cd_inf
    b = 0.5 * RHO * math.pi / 4 * d**2 * c_re * NU / d
    c = (SIGMA_REL - 1) * RHO * G * math.pi / 6 * d**3
    return (-b + math.sqrt(b * b + 4 * a * c)) / (2 * a) if a > 0 else c / b


def log_law(y, ustar=9.4, kappa=0.4, ks=D, datum=0.0):
    h = y - datum
    return ustar / kappa * math.log(30 * h / ks) if 30 * h > ks else 0.0


@pytest.mark.parametrize("cm", [0.0, 0.5])
@pytest.mark.parametrize("dt", [1e-3, 2e-2])
def test_terminal_settling_velocity(scene, cm, dt):
    s = scene(f"{FLUID} addedmass {cm} {WEIGHT}", [(10.0, 390.0)], dt=dt)
    s.run(int(round(3.0 / dt)))    # 3 s is 30 response times
    _, v = s.state()
    w = terminal_velocity()
    assert abs(-v[0, 1] - w) / w < RTOL_TERMINAL
    assert abs(v[0, 0]) == 0.0
    # the reported drag balances the submerged weight at terminal velocity
    assert abs(s.fix_vector(1) + s.fix_vector(4)) < RTOL_TERMINAL * abs(s.fix_vector(4))
    assert s.fix_vector(4) == pytest.approx(-(SIGMA_REL - 1) * RHO * VOLUME * G, rel=1e-12)


def test_stokes_release_in_log_law_is_exact(scene):
    """Stokes drag, weight off: u(t) = U (1 - exp(-t/tau)), x(t) = U (t - tau (1 - exp(-t/tau)))."""
    y0, cm, dt = 1.3, 0.5, 2e-3
    s = scene(f"{FLUID} drag 0 24 addedmass {cm} flow log 9.4 0.4 {D} 0.0", [(5.0, y0)], dt=dt)
    U = log_law(y0)
    tau = inertia(cm) / (3 * math.pi * RHO * NU * D)
    x0 = 5.0
    for _ in range(5):
        s.run(100)
        t = s.time()
        x, v = s.state()
        assert v[0, 0] == pytest.approx(U * (1 - math.exp(-t / tau)), rel=RTOL_EXACT)
        assert x[0, 0] - x0 == pytest.approx(U * (t - tau * (1 - math.exp(-t / tau))),
                                             rel=RTOL_EXACT)
        assert x[0, 1] == y0 and v[0, 1] == 0.0


def quadratic_reference(y0, t_end, cm, ustar=9.4):
    """Eq. 1 with the full drag law, log-law flow and weight, integrated by DOP853."""
    M = inertia(cm)
    weight = -(SIGMA_REL - 1) * RHO * VOLUME * G

    def rhs(_, s):
        x, y, u, v = s
        U = log_law(y, ustar=ustar)
        wx, wy = U - u, -v
        b = beta(math.hypot(wx, wy))
        return [u, v, b * wx / M, (b * wy + weight) / M]

    sol = solve_ivp(rhs, (0.0, t_end), [0.0, y0, 0.0, 0.0], method="DOP853", rtol=1e-12,
                    atol=1e-12)
    return sol.y[:, -1]


@pytest.mark.parametrize("cm", [0.0, 0.5])
def test_quadratic_law_converges_to_fine_reference(scene, cm):
    y0, t_end = 3.0, 0.1
    ref = quadratic_reference(y0, t_end, cm)
    errors = []
    for dt in (1e-3, 5e-4):
        s = scene(f"{FLUID} addedmass {cm} {WEIGHT} flow log 9.4 0.4 {D} 0.0", [(0.0, y0)],
                  dt=dt)
        s.run(int(round(t_end / dt)))
        x, v = s.state()
        got = np.array([x[0, 0], x[0, 1], v[0, 0], v[0, 1]])
        errors.append(np.abs(got - ref) / np.abs(ref))
    assert np.all(errors[1] < RTOL_QUADRATIC), errors
    order = np.log2(errors[0].max() / errors[1].max())
    assert order > ORDER_MIN, (order, errors)


def test_added_mass_scales_acceleration_only(scene):
    """Drag off: dv/dt = -g (s-1)/(s+C_M); the ratio to C_M = 0 is s/(s+C_M)."""
    accel = {}
    for cm in (0.0, 0.5):
        s = scene(f"{FLUID} drag off addedmass {cm} {WEIGHT}", [(5.0, 390.0)], dt=1e-3)
        s.run(100)
        _, v = s.state()
        accel[cm] = v[0, 1] / s.time()
        assert accel[cm] == pytest.approx(-G * (SIGMA_REL - 1) / (SIGMA_REL + cm), rel=1e-12)
    assert accel[0.5] / accel[0.0] == pytest.approx(SIGMA_REL / (SIGMA_REL + 0.5), rel=1e-12)


def test_added_mass_leaves_terminal_velocity_unchanged(scene):
    final = []
    for cm in (0.0, 0.5, 2.0):
        s = scene(f"{FLUID} addedmass {cm} {WEIGHT}", [(5.0, 390.0)], dt=5e-3)
        s.run(1500)
        final.append(s.state()[1][0, 1])
    assert final[1] == pytest.approx(final[0], rel=1e-10)
    assert final[2] == pytest.approx(final[0], rel=1e-10)


def test_stiff_drag_relaxes_without_oscillation(scene):
    """Fine silt, d = 50 um: response time 0.01 dt. Monotone approach, no overshoot."""
    d = 0.005
    tau = (SIGMA_REL + 0.5) * d**2 / (18 * NU)      # Stokes response time (s)
    dt = 100 * tau
    s = scene(f"{FLUID} {WEIGHT} flow uniform 12.0 0 0", [(5.0, 390.0)], diameter=d, dt=dt)
    w = terminal_velocity(d=d)
    history = []
    for _ in range(30):
        s.run(1)
        history.append(s.state()[1][0].copy())
    history = np.array(history)
    assert np.all(np.isfinite(history))
    # both components land on the steady state within one step (1e-6: the end-of-step
    # drag coefficient comes from one predictor pass) and stay there to round-off
    assert np.all(np.abs(history[:, 0] - 12.0) < 1e-6 * 12.0)
    assert np.all(np.abs(-history[:, 1] - w) < 1e-6 * w)
    assert np.all(np.abs(history[1:, 0] - 12.0) < 1e-12 * 12.0)
    assert np.all(np.abs(-history[1:, 1] - w) < 1e-12 * w)
    # and the path there is monotone: from rest, never beyond the target
    s2 = scene(f"{FLUID} {WEIGHT} flow uniform 12.0 0 0", [(5.0, 390.0)], diameter=d,
               dt=0.05 * tau)
    path = []
    for _ in range(200):
        s2.run(1)
        path.append(s2.state()[1][0].copy())
    path = np.array(path)
    assert np.all(np.diff(path[:, 0]) >= 0) and np.all(path[:, 0] <= 12.0 * (1 + 1e-12))
    assert np.all(np.diff(path[:, 1]) <= 0) and np.all(-path[:, 1] <= w * (1 + 1e-12))


def test_each_effect_off_removes_its_part(scene):
    # no flow, no weight: a grain at rest stays at rest
    s = scene(FLUID, [(5.0, 5.0)])
    s.run(100)
    x, v = s.state()
    assert np.all(v == 0.0) and x[0, 0] == 5.0 and x[0, 1] == 5.0
    # weight off: a grain in horizontal flow never moves vertically
    s = scene(f"{FLUID} flow log 9.4 0.4 {D} 0.0", [(5.0, 2.0)])
    s.run(100)
    x, v = s.state()
    assert v[0, 1] == 0.0 and x[0, 1] == 2.0 and v[0, 0] > 0.0
    # drag off: the flow does not act; only the submerged weight does
    s = scene(f"{FLUID} drag off {WEIGHT} flow uniform 50 0 0", [(5.0, 390.0)])
    s.run(100)
    x, v = s.state()
    assert v[0, 0] == 0.0 and x[0, 0] == 5.0 and v[0, 1] < 0.0
    # weight alone in still fluid with drag equals the settling run without flow keyword
    a = scene(f"{FLUID} {WEIGHT}", [(5.0, 390.0)]).run(200).state()
    b = scene(f"{FLUID} {WEIGHT} flow none", [(5.0, 390.0)]).run(200).state()
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_variable_profiles_equal_builtin_flows(scene):
    # weight off keeps the grains at their heights, above k_s/30 where the formula holds
    grains = [(1.0, 3.0, 0.0, 5.0), (4.0, 1.5, 2.0, -3.0)]
    builtin = scene(f"{FLUID} flow log 9.4 0.4 {D} 0.0", grains)
    by_atom = scene(f"{FLUID} flow variable v_U NULL NULL", grains,
                    before=f'variable U atom "9.4/0.4*ln(30*y/{D})"')
    builtin.run(100)
    by_atom.run(100)
    for a, b in zip(builtin.state(), by_atom.state()):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
    uniform = scene(f"{FLUID} {WEIGHT} flow uniform 30 0 0", [(1.0, 3.0)]).run(100).state()
    equal = scene(f"{FLUID} {WEIGHT} flow variable v_Ueq NULL NULL", [(1.0, 3.0)],
                  before="variable Ueq equal 30.0")
    equal.run(100)
    for a, b in zip(uniform, equal.state()):
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-13)


def test_peratom_outputs_fluid_velocity_and_reynolds(scene):
    s = scene(f"{FLUID} flow log 9.4 0.4 {D} 0.0", [(1.0, 3.0, 0.0, 2.0), (4.0, 0.01)])
    s.run(10)
    x, v = s.state()
    out = s.fix_peratom()
    for i in range(2):
        U = log_law(x[i, 1])
        assert out[i, 0] == pytest.approx(U, rel=1e-12, abs=1e-12)
        assert out[i, 1] == 0.0 and out[i, 2] == 0.0
        slip = math.hypot(U - v[i, 0], v[i, 1])
        assert out[i, 3] == pytest.approx(D * slip / NU, rel=1e-12)
    assert out[1, 0] == 0.0    # below k_s/30 the log law gives no flow


def test_three_dimensional_settling(scene):
    s = scene(f"{FLUID} {WEIGHT}", [(5.0, 390.0)], dimension=3, dt=5e-3)
    s.run(600)
    _, v = s.state()
    w = terminal_velocity()
    assert -v[0, 1] == pytest.approx(w, rel=RTOL_TERMINAL)
    assert v[0, 0] == 0.0 and v[0, 2] == 0.0


def test_polydisperse_grains_each_reach_their_own_terminal_velocity(scene):
    s = scene(f"{FLUID} {WEIGHT}", [(5.0, 390.0), (15.0, 390.0)], dt=5e-3)
    s.lmp.commands_string("set atom 2 diameter 0.2\nset atom 2 density 2.6")
    s.run(1500)
    _, v = s.state()
    assert -v[0, 1] == pytest.approx(terminal_velocity(d=0.5), rel=RTOL_TERMINAL)
    assert -v[1, 1] == pytest.approx(terminal_velocity(d=0.2), rel=RTOL_TERMINAL)
