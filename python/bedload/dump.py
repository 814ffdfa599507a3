"""Reading LAMMPS text dump files (``dump custom``): columns from the ``ITEM: ATOMS`` header.

A small reader for the test harness and the examples; every frame is parsed with one
numpy call and sorted by atom id.
"""

import gzip
from dataclasses import dataclass

import numpy as np


class DumpFormatError(ValueError):
    """The file is not a LAMMPS text dump, or is cut short."""


@dataclass
class Frame:
    timestep: int
    columns: list
    data: np.ndarray    # one row per atom, sorted by id when an id column exists

    def __getitem__(self, name):
        try:
            return self.data[:, self.columns.index(name)]
        except ValueError:
            raise KeyError(f"column {name!r} not in dump (columns: {self.columns})") from None


def _open(path):
    path = str(path)
    return gzip.open(path, "rt") if path.endswith(".gz") else open(path)


def read_frames(path):
    """All frames of a text dump (plain or .gz) as a list of Frame."""
    frames = []
    with _open(path) as stream:
        lines = stream.read().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].strip() == "":
            i += 1
            continue
        if not lines[i].startswith("ITEM: TIMESTEP"):
            raise DumpFormatError(f"{path}: line {i + 1}: expected 'ITEM: TIMESTEP', "
                                  f"got {lines[i][:40]!r}")
        try:
            timestep = int(lines[i + 1])
            if not lines[i + 2].startswith("ITEM: NUMBER OF ATOMS"):
                raise DumpFormatError(f"{path}: line {i + 3}: expected 'ITEM: NUMBER OF ATOMS'")
            natoms = int(lines[i + 3])
            header = i + 4
            while not lines[header].startswith("ITEM: ATOMS"):
                header += 1
        except (IndexError, ValueError) as err:
            raise DumpFormatError(f"{path}: frame header near line {i + 1} is cut short "
                                  f"or malformed") from err
        columns = lines[header].split()[2:]
        block = lines[header + 1:header + 1 + natoms]
        if len(block) < natoms:
            raise DumpFormatError(f"{path}: timestep {timestep}: {natoms} atoms announced, "
                                  f"{len(block)} present")
        data = np.array(" ".join(block).split(), dtype=float).reshape(natoms, len(columns)) \
            if natoms else np.zeros((0, len(columns)))
        if "id" in columns:
            data = data[np.argsort(data[:, columns.index("id")], kind="stable")]
        frames.append(Frame(timestep, columns, data))
        i = header + 1 + natoms
    return frames
