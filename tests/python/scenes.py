"""The LAMMPS scenes of the tests, built one way.

    script(...)       the commands of a scene, as one string (an input file, or
                      commands_string): a box of grains of the reference material, then the
                      test's own commands
    write_data(...)   a data file of grains for a scene that reads one (bedload.datafile)
    instance()        a quiet in-process LAMMPS with the BEDLOAD styles (bedload.lammps)
    LammpsScene       a script run in-process: run steps, read the grains, close
    DragScene         grains in a periodic box driven by fix bedload/drag

The material and fluid are those of potentials/bedload_reference.cgs (read by
bedload.model), so that no test repeats them: D, SIGMA_REL, RHO, NU, G, CM below. A test
states only what differs from script's defaults: a 2d box (z from -d/2 to d/2), one atom
type of spheres of diameter D and density DENSITY, atom ids mapped, neighbor lists checked
every step.
"""

import numpy as np

import bedload  # bedload.lammps() loads libbedload.so before the instance (the clear hook)
from bedload import datafile, model

REFERENCE = model.read_reference()    # {name: value} of the bl_* numbers of the file
D = REFERENCE["d"]                    # grain diameter (cm)
SIGMA_REL = REFERENCE["sigma_rel"]    # sigma / rho
RHO = REFERENCE["rho"]                # fluid density (g/cm^3)
NU = REFERENCE["nu"]                  # kinematic viscosity (cm^2/s)
G = REFERENCE["g"]                    # gravity (cm/s^2)
CM = REFERENCE["cm"]                  # added-mass coefficient
C_RE = REFERENCE["c_re"]              # Stokes part of the drag coefficient, C_D = ... + c_re/Re
DENSITY = SIGMA_REL * RHO             # grain density sigma (g/cm^3)


def _lines(commands):
    """Command lines of a string (one or several lines) or of a sequence of them; blank
    ones left out."""
    if isinstance(commands, str):
        commands = [commands]
    return [line for text in commands for line in text.splitlines() if line.strip()]


def _grain_lines(grains, dimension, types):
    """create_atoms of each grain (x, y[, z]) and the velocities of those given with one."""
    size = dimension    # position columns; as many velocity columns may follow
    created, moving = [], []
    for i, grain in enumerate(grains):
        position = list(grain[:size]) + ([0] if size == 2 else [])
        kind = 1 if types is None else types[i]
        created.append(f"create_atoms {kind} single " + " ".join(f"{v}" for v in position))
        if len(grain) > size:
            velocity = " ".join(f"v{axis} {v}" for axis, v in zip("xyz", grain[size:]))
            moving.append((i, f"set atom {i + 1} {velocity}"))
    return created, dict(moving)


def script(*body, grains=(), box=(0, 10, 0, 10), dimension=2, boundary="p p p",
           atom_style="sphere", types=1, grain_types=None, material=True, diameter=D,
           density=DENSITY, densities=None, diameters=None, atom_map=True, sort=None,
           ghost_velocities=None, comm_cutoff=None, setup=(), data=None, prelude=()):
    """The commands of a scene, one line each, as a string.

    In order: `prelude`; units cgs, dimension, boundary, atom_style; atom_modify map array
    (unless atom_map is False; `sort`: its sort arguments), comm_modify vel yes or no
    (ghost_velocities True or False; None: no line), neigh_modify delay 0 every 1 check yes,
    comm_modify cutoff (comm_cutoff); `setup`; then either read_data `data`, or the region
    `box` ((xlo, xhi, ylo, yhi), in 2d z from -diameter/2 to diameter/2; 3d: six values)
    with `types` atom types, one create_atoms single per grain (rows (x, y) or (x, y, u, v)
    in 2d, (x, y, z) or (x, y, z, u, v, w) in 3d; of type 1, or of grain_types), the
    material of every type (`material` True: diameter and density; a string: those commands
    instead; False: none), then per grain its velocity (vx vy [vz], as many as the row
    gives) and its own `densities` and `diameters` where given; last `body`, the test's own
    commands. Numbers are written as given (str())."""
    lines = _lines(prelude) + ["units cgs", f"dimension {dimension}", f"boundary {boundary}",
                               f"atom_style {atom_style}"]
    if atom_map:
        lines.append("atom_modify map array" + (f" sort {sort}" if sort else ""))
    if ghost_velocities is not None:
        lines.append(f"comm_modify vel {'yes' if ghost_velocities else 'no'}")
    lines.append("neigh_modify delay 0 every 1 check yes")
    if comm_cutoff is not None:
        lines.append(f"comm_modify cutoff {comm_cutoff}")
    lines += _lines(setup)
    if data is not None:
        lines.append(f"read_data {data}")
    else:
        z = box[4:] if len(box) == 6 else (-diameter / 2, diameter / 2)
        lines += ["region box block " + " ".join(f"{v}" for v in (*box[:4], *z)),
                  f"create_box {types} box"]
        created, velocities = _grain_lines(grains, dimension, grain_types)
        lines += created
        every = "1" if types == 1 else "*"
        if material is True:
            lines += [f"set type {every} diameter {diameter}",
                      f"set type {every} density {density}"]
        elif material:
            lines += _lines(material)
        for i in range(len(grains)):
            if i in velocities:
                lines.append(velocities[i])
            if densities:
                lines.append(f"set atom {i + 1} density {densities[i]}")
            if diameters:
                lines.append(f"set atom {i + 1} diameter {diameters[i]}")
    lines += _lines(body)
    return "\n".join(lines) + "\n"


def write_data(path, title, box, positions, velocities=None, diameter=D, density=DENSITY,
               **options):
    """A data file of grains of the reference material at `positions` (bedload.datafile:
    box ((xlo, xhi), (ylo, yhi), (zlo, zhi)), rows (x, y) or (x, y, z); options: ids,
    digits). Returns the path."""
    return datafile.write_spheres(path, title, box, positions, diameter, density,
                                  velocities=velocities, **options)


def instance():
    """An in-process LAMMPS with the BEDLOAD styles, printing nothing."""
    return bedload.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


def sorted_by_id(lmp, values):
    """Rows of a per-atom array in atom id order (single rank)."""
    n = lmp.get_natoms()
    order = np.argsort(np.array(lmp.numpy.extract_atom("id")[:n]))
    return np.array(values[:n])[order]


def positions_velocities(lmp):
    """(x, v) as (n, 3) arrays sorted by atom id."""
    return (sorted_by_id(lmp, lmp.numpy.extract_atom("x")),
            sorted_by_id(lmp, lmp.numpy.extract_atom("v")))


class LammpsScene:
    """A scene's commands run in a new in-process LAMMPS: run steps, read the grains, close."""

    def __init__(self, commands):
        self.lmp = instance()
        self.lmp.commands_string(commands)

    def run(self, steps):
        self.lmp.command(f"run {steps} pre no post no")
        return self

    def state(self):
        """(x, v) as (n, 3) arrays sorted by atom id."""
        return positions_velocities(self.lmp)

    def close(self):
        self.lmp.close()


class DragScene(LammpsScene):
    """Grains (x, y[, u, v]) in a periodic box, driven by fix bedload/drag `fix_args`
    (`before`: commands before the fix, `extra`: after the time step); 3d grains sit at
    half the box's x length in z."""

    def __init__(self, fix_args, grains, diameter=D, sigma_rel=SIGMA_REL, dt=1e-3,
                 dimension=2, box=(0.0, 50.0, 0.0, 400.0), before="", extra=""):
        if dimension == 3:
            grains = [(g[0], g[1], 0.5 * box[1], *g[2:]) for g in grains]
            box = (*box, 0.0, box[1])
        super().__init__(script(
            before, f"fix fluid all bedload/drag {fix_args}",
            "fix 2d all enforce2d" if dimension == 2 else "", f"timestep {dt}", extra,
            "run 0 post no", grains=grains, box=box, dimension=dimension, diameter=diameter,
            density=sigma_rel * RHO))

    def fix_vector(self, index):
        return self.lmp.extract_fix("fluid", 0, 1, index)

    def fix_peratom(self):
        """fix bedload/drag per-atom array (Ux, Uy, Uz, Re), sorted by atom id."""
        return sorted_by_id(self.lmp, self.lmp.numpy.extract_fix("fluid", 1, 2))

    def time(self):
        return self.lmp.get_thermo("time")
