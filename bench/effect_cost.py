#!/usr/bin/env python3
"""Instructions per particle-step of each BEDLOAD effect against LAMMPS's floor (fix
nve/sphere plus fix gravity) on the same grains, counted with valgrind --tool=callgrind
(repeatable on a shared machine, unlike wall-clock time). Each case runs 0 and STEPS steps;
the difference divided by STEPS * GRAINS is the cost per particle-step.

Usage: /usr/bin/python3 bench/effect_cost.py [grains] [steps]
"""

import re
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
LMP = REPO / "build" / "lmp_bedload"
GRAINS = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
STEPS = int(sys.argv[2]) if len(sys.argv) > 2 else 50

SETUP = """units cgs
dimension 2
boundary p p p
atom_style sphere
region box block 0 {L} -1 {L} -0.25 0.25
create_box 1 box
create_atoms 1 random {n} 4321 NULL
set type 1 diameter 0.5
set type 1 density 2.6
timestep 0.001
thermo 0
"""
FLUID = "fix fluid all bedload/drag fluid 1.0 0.01"
WALL = "fix bed all bedload/wall regular diameter 0.5 restitution 0.7 0.4"
PAIR = ("comm_modify vel yes\nneigh_modify delay 0 every 1 check yes\n"
        "pair_style bedload/restitution\npair_coeff * * 0.8 0.8")
CASES = {
    "floor: nve/sphere + gravity": "fix 1 all nve/sphere\nfix 2 all gravity 980 vector 0 -1 0",
    "bedload/drag weight only (drag off)": f"{FLUID} drag off weight 980 0 -1 0",
    "bedload/drag drag + weight, still fluid": f"{FLUID} weight 980 0 -1 0",
    "bedload/drag drag + weight + log law": f"{FLUID} weight 980 0 -1 0 flow log 9.4 0.4 0.5 0",
    "bedload/drag + atom-style variable flow":
        f"variable U atom 20*y\n{FLUID} weight 980 0 -1 0 flow variable v_U NULL NULL",
    "bedload/drag + log law + wall (regular bed)":
        f"{FLUID} weight 980 0 -1 0 flow log 9.4 0.4 0.5 0\n" + WALL,
    "  ... + wall event file":
        f"{FLUID} weight 980 0 -1 0 flow log 9.4 0.4 0.5 0\n" + WALL + " events ev.txt 100",
    "  ... + grain collisions (pair bedload/restitution)":
        f"{FLUID} weight 980 0 -1 0 flow log 9.4 0.4 0.5 0\n" + WALL + "\n" + PAIR,
}


def instructions(body, steps):
    with tempfile.TemporaryDirectory() as tmp:
        script = Path(tmp) / "in.bench"
        L = float(round((GRAINS * 4.0) ** 0.5))    # a whole number of bed spacings
        script.write_text(SETUP.format(L=L, n=GRAINS) + body + "\nfix 2d all enforce2d\n"
                          + f"run {steps}\n")
        out = Path(tmp) / "callgrind.out"
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                        str(LMP), "-in", str(script), "-log", "none", "-screen", "none",
                        "-nocite"], check=True, capture_output=True, cwd=tmp)
        summary = re.search(r"^summary:\s+(\d+)", out.read_text(), re.M)
        return int(summary.group(1))


def main():
    print(f"instructions per particle-step, {GRAINS} grains, {STEPS} steps, 2d "
          "(valgrind --tool=callgrind)")
    floor = None
    for name, body in CASES.items():
        per = (instructions(body, STEPS) - instructions(body, 0)) / (STEPS * GRAINS)
        floor = floor or per
        print(f"  {name:45s} {per:8.1f}   ratio to floor {per / floor:5.2f}")


if __name__ == "__main__":
    main()
