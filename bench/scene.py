"""The benchmark scene shared by bench/effect_cost.py and bench/scaling.py: N grains of
doc/model.md, section 5 saltating over the regular bed in the log-law flow of Table 1 run 1,
started on a square lattice of spacing 1.5 d in four rows from 1 d above the bed plane
with the local flow velocity, in a periodic 2d slice whose length grows with N (so the
density, not the box, is fixed). The material, fluid, flow and bed values are those of
potentials/bedload_reference.cgs (bedload.model), as the input scripts include them."""

from bedload import model  # the package: PYTHONPATH=python, or pip install -e .

RUN = model.case(1)
REF = model.read_reference()
ROWS = 4
SPACING = 1.5    # in grain diameters

SETUP = """units cgs
dimension 2
boundary p p p
atom_style sphere
atom_modify map array
comm_modify vel yes
neighbor 0.5 bin
neigh_modify delay 0 every 1 check yes
region box block 0 {L} -0.5 10 -0.25 0.25
create_box 1 box
lattice sq {a} origin 0.5 0.5 0
region layer block 0 {L} 0.5 {top} INF INF units box
create_atoms 1 region layer
set type 1 diameter {d}
set type 1 density {density}
variable ux atom {ustar}/{kappa}*ln(30*y/{ks})
velocity all set v_ux 0 0
timestep {dt}
thermo 0
"""

# the reference values of run 1 (the Eq. 7 step to three digits: 1.34e-3 s)
VALUES = dict(d=f"{RUN.d:g}", density=f"{RUN.sigma_rel * RUN.rho:g}", ustar=f"{RUN.ustar:g}",
              kappa=f"{RUN.kappa:g}", ks=f"{RUN.ks:g}", dt=f"{RUN.dt_eq7:.3g}")
FLOOR = f"fix 1 all nve/sphere\nfix 2 all gravity {RUN.g:g} vector 0 -1 0"
FLUID = f"fix fluid all bedload/drag fluid {RUN.rho:g} {RUN.nu:g} weight {RUN.g:g} 0 -1 0"
LOG = f" flow log {RUN.ustar:g} {RUN.kappa:g} {RUN.ks:g} 0"
WALL = (f"fix bed all bedload/wall regular diameter {RUN.d:g} restitution "
        f"{REF['e_regular']:g} {REF['f_regular']:g}")
PAIR = f"pair_style bedload/restitution\npair_coeff * * {RUN.e_p:g} {RUN.f_p:g}"
FULL = f"{FLUID} addedmass {RUN.cm:g}{LOG}\n{WALL}\n{PAIR}"


def setup(grains):
    """The scene's set-up commands for about `grains` grains (whole lattice rows)."""
    per_row = max(1, round(grains / ROWS))
    length = per_row * SPACING * 0.5
    top = 0.5 + ROWS * SPACING * 0.5 - 0.01
    return SETUP.format(L=length, a=SPACING * 0.5, top=top, **VALUES), per_row * ROWS


def script(grains, body, steps):
    text, count = setup(grains)
    return text + body + "\nfix 2d all enforce2d\n" + f"run {steps}\n", count
