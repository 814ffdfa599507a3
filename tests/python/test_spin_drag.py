"""The fluid's torque on spinning grains, fix bedload/drag keyword `spin stokes` (issue 24),
through real LAMMPS: a spin decays as exp(-k t) in still fluid, k = 10 pi rho nu d / m
(Stokes' torque pi rho nu d^3 omega over the grain's moment of inertia m d^2 / 10); in the
log-law flow it relaxes to the fluid's rotation, half the vorticity, -(1/2) U'(y) along z;
the torques of pair granular add to it, and without the keyword nothing changes."""

import math

import numpy as np
import pytest

from bedload import runner
from conftest import thermo_table

D = 0.5          # grain diameter (cm)
SIGMA = 2.65     # grain density (g/cm^3)
RHO, NU = 1.0, 0.01
MASS = SIGMA * math.pi / 6.0 * D ** 3
RATE = 10.0 * math.pi * RHO * NU * D / MASS    # 1/s
SPIN_RTOL = 1e-12    # the exact integrator against its closed form, relative to omega0
USTAR, KAPPA, KS, DATUM = 9.4, 0.4, 0.5, 0.0


def scene(drag_args, omega0=(30.0, -5.0, 12.0), y=3.0, steps=2000, dt=1e-3, pair=""):
    wx, wy, wz = omega0
    return f"""units cgs
dimension 3
boundary p p p
atom_style sphere
atom_modify map array
region box block 0 10 0 10 -5 5
create_box 1 box
create_atoms 1 single 5 {y} 0
set type 1 diameter {D}
set type 1 density {SIGMA}
set atom 1 omega {wx} {wy} {wz}
{pair}
fix drag all bedload/drag fluid {RHO} {NU} {drag_args}
timestep {dt}
group first id 1
compute om all property/atom omegax omegay omegaz
compute w first reduce sum c_om[1] c_om[2] c_om[3]
thermo_style custom step time c_w[1] c_w[2] c_w[3]
thermo_modify format float %.17g
thermo 100
run {steps}
"""


def spins(tmp_path, text):
    path = tmp_path / "in.spin"
    path.write_text(text)
    names, rows = thermo_table(runner.run("lmp_bedload", path, timeout=600).stdout)
    return rows[:, names.index("Time")], rows[:, [names.index(f"c_w[{k}]") for k in (1, 2, 3)]]


def test_spin_decays_in_still_fluid(tmp_path):
    """omega(t) = omega0 exp(-k t) on every axis, to round-off, for any k dt."""
    omega0 = np.array([30.0, -5.0, 12.0])
    for dt in (1e-3, 0.2):    # k dt = 0.9e-3 and 0.18
        t, w = spins(tmp_path, scene("weight off spin stokes", dt=dt, steps=20))
        expected = omega0[None, :] * np.exp(-RATE * t)[:, None]
        assert np.max(np.abs(w - expected)) < SPIN_RTOL * np.abs(omega0).max() * 10


def test_spin_relaxes_to_the_flows_rotation(tmp_path):
    """In the log law at height y (the weight off: the grain stays there), omega_z tends to
    -(1/2) U'(y) = -(u*/kappa) / (2 (y - datum)), the others to zero, exponentially at k."""
    y = 3.0
    t, w = spins(tmp_path, scene(f"weight off flow log {USTAR} {KAPPA} {KS} {DATUM} spin stokes",
                                 omega0=(4.0, 0.0, 0.0), y=y))
    target = -0.5 * USTAR / KAPPA / (y - DATUM)
    decay = np.exp(-RATE * t)
    assert np.max(np.abs(w[:, 0] - 4.0 * decay)) < SPIN_RTOL * 40
    assert np.max(np.abs(w[:, 1])) == 0.0
    assert np.max(np.abs(w[:, 2] - target * (1.0 - decay))) < SPIN_RTOL * 40


def test_without_the_keyword_spins_are_kept(tmp_path):
    """No torque from the fluid by default (and with 'spin off'): the spin stays as set."""
    for args in ("weight off", "weight off spin off"):
        _, w = spins(tmp_path, scene(args, steps=200))
        assert np.all(w == np.array([30.0, -5.0, 12.0])[None, :])


def test_pair_torques_add_to_the_fluids(tmp_path):
    """Two grains in contact through pair granular (a tangential history spring) with spin
    drag: the run stays finite and the spins end below their start (the fluid takes energy);
    the same run without spin drag keeps more rotational energy."""
    pair = f"""create_atoms 1 single 5.49 {3.0} 0
set atom 2 diameter {D}
set atom 2 density {SIGMA}
set atom 2 omega 0 0 0
pair_style granular
pair_coeff * * hooke 1e6 0.5 tangential linear_history 0.5 0.5 0.4 damping mass_velocity
comm_modify vel yes"""
    energies = []
    for args in ("weight off spin stokes", "weight off"):
        text = scene(args, omega0=(0.0, 0.0, 30.0), steps=500, dt=1e-5, pair=pair)
        text = text.replace("group first id 1", "group first id 1\ncompute rot all erotate/sphere")
        text = text.replace("c_w[3]", "c_w[3] c_rot")
        path = tmp_path / "in.pair"
        path.write_text(text)
        names, rows = thermo_table(runner.run("lmp_bedload", path, timeout=600).stdout)
        rot = rows[:, names.index("c_rot")]
        assert np.all(np.isfinite(rot))
        energies.append(rot[-1])
    assert energies[0] < energies[1]
