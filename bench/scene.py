"""The benchmark scene shared by bench/effect_cost.py and bench/scaling.py: N grains of
doc/model.md, section 5 saltating over the regular bed in the log-law flow of Table 1 run 1,
started on a square lattice of spacing 1.5 d in four rows from 1 d above the bed plane
with the local flow velocity, in a periodic 2d slice whose length grows with N (so the
density, not the box, is fixed)."""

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
set type 1 diameter 0.5
set type 1 density 2.6
variable ux atom 9.4/0.4*ln(30*y/0.5)
velocity all set v_ux 0 0
timestep 1.34e-3
thermo 0
"""

FLOOR = "fix 1 all nve/sphere\nfix 2 all gravity 980 vector 0 -1 0"
FLUID = "fix fluid all bedload/drag fluid 1.0 0.01 weight 980 0 -1 0"
LOG = " flow log 9.4 0.4 0.5 0"
WALL = "fix bed all bedload/wall regular diameter 0.5 restitution 0.7 0.4"
PAIR = "pair_style bedload/restitution\npair_coeff * * 0.8 0.8"
FULL = f"{FLUID} addedmass 0.5{LOG}\n{WALL}\n{PAIR}"


def setup(grains):
    """The scene's set-up commands for about `grains` grains (whole lattice rows)."""
    per_row = max(1, round(grains / ROWS))
    length = per_row * SPACING * 0.5
    top = 0.5 + ROWS * SPACING * 0.5 - 0.01
    return SETUP.format(L=length, a=SPACING * 0.5, top=top), per_row * ROWS


def script(grains, body, steps):
    text, count = setup(grains)
    return text + body + "\nfix 2d all enforce2d\n" + f"run {steps}\n", count
