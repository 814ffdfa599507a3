"""bedload.physics against the C++ kernels the styles call (libbedload.so's C interface,
src/loaders/bedload_kernels_capi.cpp): the log law with its datum, the wall's rest
threshold, the bed row's centres and surface, and fix bedload/converge's change measures.
Each comparison is on many points, to round-off (RTOL), so a Python formula that drifts
from the C++ one fails here; the closed forms of doc/model.md are checked on known values."""

import ctypes
import math

import numpy as np
import pytest

from bedload import _library, model, physics
from bedload.physics import BedPlane, BedRow

RTOL = 1e-14    # the same operations in the same order: equal but for libm's last bit


@pytest.fixture(scope="module")
def kernel():
    try:
        _library.load_library()
    except OSError as error:
        pytest.fail(f"libbedload.so is needed to check bedload.physics: {error}")
    return _library.kernel


def doubles(values):
    values = np.ascontiguousarray(values, dtype=float)
    return values, values.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


@pytest.mark.parametrize("datum", [0.0, 0.25, -0.1])
def test_log_law_is_the_drag_fix_kernel(kernel, datum):
    ustar, kappa, ks = 4.5, 0.4, 0.5
    y = np.concatenate([np.linspace(-0.5, 6.0, 401), [datum + ks / 30, datum + ks / 30 * 1.001]])
    python = physics.log_law_velocity(y, ustar, kappa, ks, datum)
    cpp = np.array([kernel("log_law_velocity")(v, ustar, kappa, ks, datum) for v in y])
    np.testing.assert_allclose(python, cpp, rtol=RTOL, atol=0.0)
    assert np.count_nonzero(cpp == 0.0) > 10 and np.count_nonzero(cpp > 0.0) > 300


def test_case_flow_takes_its_datum(kernel):
    """The report's U(y) overlay calls Case.flow_velocity: a case whose log law starts at a
    datum above the bed plane must give the drag fix's flow there (it ignored the datum)."""
    case = model.make_case({"run": 3, "datum": 0.125})
    y = np.linspace(0.0, 3.0, 61)
    cpp = [kernel("log_law_velocity")(v, case.ustar, case.kappa, case.ks, case.datum) for v in y]
    np.testing.assert_allclose(case.flow_velocity(y), cpp, rtol=RTOL, atol=0.0)
    assert case.flow_velocity(case.datum + case.ks / 30 * 0.999) == 0.0


@pytest.mark.parametrize("run", model.RUNS)
def test_rest_threshold_is_the_wall_kernel(kernel, run):
    case = model.case(run)
    mass = case.sigma_rel * case.rho * math.pi / 6 * case.d ** 3
    cpp = kernel("rest_speed")(mass, case.d, case.rho, case.cm, case.g)
    assert case.rest_speed() == pytest.approx(cpp, rel=RTOL)
    assert cpp > 0.0


def test_bed_row_centres_and_surface_are_the_wall_kernel(kernel):
    rng = np.random.default_rng(7)
    d = 0.5
    heights, pointer = doubles(rng.normal(0.0, d / 3, 37))
    row = BedRow(d, heights, origin=0.3, plane=0.05)
    args = (row.origin, d, row.plane, d / 2, pointer, heights.size)
    xy = (ctypes.c_double * 2)()
    for k in range(-40, 80):
        kernel("bed_row_centre")(*args, k, xy)
        assert tuple(float(v) for v in row.centre(k)) == pytest.approx(tuple(xy), rel=RTOL)
    for radius in (d / 2, 0.3 * d):
        x = rng.uniform(-5.0, 25.0, 500)
        cpp = np.array([kernel("bed_row_surface")(*args, v, radius) for v in x])
        np.testing.assert_allclose(row.surface(x, radius), cpp, rtol=RTOL, atol=1e-15)
        # a grain there touches the bed: overlaps a hair below the surface, clear above it
        assert not row.overlaps(x, cpp + 1e-9, radius).any()
        assert row.overlaps(x, cpp - 1e-9, radius).all()


def test_flat_bed_surface():
    plane = BedPlane(0.2)
    assert plane.surface(np.array([0.0, 3.0]), 0.25).tolist() == [0.45, 0.45]
    assert plane.overlaps(0.0, 0.4499, 0.25) and not plane.overlaps(0.0, 0.4501, 0.25)


def test_convergence_measures_are_the_converge_kernels(kernel):
    rng = np.random.default_rng(3)
    for trial in range(50):
        n = int(rng.integers(1, 40))
        a, pa = doubles(rng.random(n) * (rng.random(n) > 0.3))
        b, pb = doubles(rng.random(n) * (rng.random(n) > 0.3) * (trial % 7 != 0))
        w, pw = doubles(rng.random(n) * (rng.random(n) > 0.5))
        assert physics.pdf_l1_change(a, b) == pytest.approx(
            kernel("pdf_l1_change")(pa, pb, n), rel=1e-13, abs=1e-15)
        cpp = kernel("weighted_profile_change")(pa, pb, pw, n)
        python = physics.weighted_profile_change(a, b, w)
        assert python == cpp or python == pytest.approx(cpp, rel=1e-13)
    zeros, pz = doubles(np.zeros(4))
    ones, po = doubles(np.ones(4))
    assert physics.weighted_profile_change(zeros, ones, ones) == math.inf == \
        kernel("weighted_profile_change")(pz, po, po, 4)


def test_closed_forms_on_known_values():
    """Known answers, not the formulas retyped: tau* of u* = 2 cm/s for s = 2.65, g = 981,
    d = 0.1 cm; the MPM and Wong & Parker rates at tau* = 0.1 and the threshold; Eq. 7 at
    tau* = 0 and at its minimum tau* = 2.09 / 4.06."""
    assert physics.shields_number(2.0, 2.65, 981.0, 0.1) == pytest.approx(4.0 / 161.865)
    scale = physics.rate_scale(2.65, 981.0, 0.1)
    assert scale == pytest.approx(math.sqrt(1.65 * 981.0 * 1e-3))
    assert physics.mpm_rate(0.047, 2.65, 981.0, 0.1) == 0.0
    assert physics.mpm_rate(0.02, 2.65, 981.0, 0.1) == 0.0
    assert physics.mpm_rate(0.1, 2.65, 981.0, 0.1) / scale == pytest.approx(0.0976, rel=1e-3)
    assert physics.wong_parker_rate(0.1, 2.65, 981.0, 0.1) / scale == pytest.approx(0.04505,
                                                                                   rel=1e-3)
    assert physics.eq7_time_step(0.0, 0.5, 5.0) == pytest.approx(3.17e-3)
    t_min = 2.09 / 4.06
    assert physics.eq7_time_step(t_min, 0.5, 5.0) < physics.eq7_time_step(t_min * 1.01, 0.5, 5.0)
    assert physics.eq7_time_step(t_min, 0.5, 5.0) < physics.eq7_time_step(t_min * 0.99, 0.5, 5.0)
