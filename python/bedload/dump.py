"""Reading LAMMPS text dump files (``dump custom``, plain or gzip-compressed).

    from bedload.dump import DumpFile
    dump = DumpFile(path)              # e.g. a main job stage's dump (bedload.layout)
    len(dump), dump.timesteps          # frames, found by a lazy scan of the headers
    frame = dump[-1]                   # parsed on demand, rows sorted by atom id
    frame["x"], frame.box, frame.natoms

Columns come from the ``ITEM: ATOMS`` header of each frame, the atom count may change
from frame to frame, and each frame's atom block is parsed with one vectorised numpy call.
A malformed file raises a specific error: DumpHeaderError for an unexpected header line,
TruncatedDumpError for a frame cut short.

Our own: python3-lammps's lammps.formats reads log and fix ave/chunk files, not dumps, and
numpy.loadtxt reads one table, not frames with headers between them.
"""

import gzip
import itertools
from dataclasses import dataclass, field

import numpy as np


class DumpFormatError(ValueError):
    """The file is not a readable LAMMPS text dump."""


class DumpHeaderError(DumpFormatError):
    """A frame header line is not what a LAMMPS dump has there."""


class TruncatedDumpError(DumpFormatError):
    """A frame ends before its header or its atoms are complete."""


@dataclass
class Frame:
    timestep: int
    natoms: int
    box: np.ndarray           # (3, 2) lower and upper bounds (orthogonal part)
    columns: list
    data: np.ndarray          # one row per atom, sorted by id when an id column exists
    units: dict = field(default_factory=dict)

    def __getitem__(self, name):
        try:
            return self.data[:, self.columns.index(name)]
        except ValueError:
            raise KeyError(f"column {name!r} not in dump (columns: {self.columns})") from None


def _open(path):
    path = str(path)
    return gzip.open(path, "rb") if path.endswith(".gz") else open(path, "rb")


class DumpFile:
    """A LAMMPS text dump; frames are indexed lazily and parsed on demand."""

    def __init__(self, path):
        self.path = path
        self._offsets = None    # byte offset of each "ITEM: TIMESTEP" line
        self._timesteps = None

    # -- index ---------------------------------------------------------------------------
    def _index(self):
        if self._offsets is not None:
            return
        offsets, timesteps = [], []
        with _open(self.path) as stream:
            number = 0
            while True:
                offset = stream.tell()
                line = stream.readline()
                number += 1
                if not line:
                    break
                if not line.strip():
                    continue
                if not line.startswith(b"ITEM: TIMESTEP"):
                    raise DumpHeaderError(f"{self.path}: line {number}: expected 'ITEM: TIMESTEP', "
                                          f"got {line[:40]!r}")
                step_line = stream.readline()
                count_header = stream.readline()
                count_line = stream.readline()
                number += 3
                if not count_line:
                    raise TruncatedDumpError(f"{self.path}: frame header at line {number - 3} "
                                             f"is cut short")
                if not count_header.startswith(b"ITEM: NUMBER OF ATOMS"):
                    raise DumpHeaderError(f"{self.path}: line {number - 1}: expected "
                                          f"'ITEM: NUMBER OF ATOMS', got {count_header[:40]!r}")
                try:
                    timestep, natoms = int(step_line), int(count_line)
                except ValueError as err:
                    raise DumpHeaderError(f"{self.path}: frame at line {number - 3}: timestep or "
                                          f"atom count is not an integer") from err
                # box (header and 3 bounds) and atoms header, then skip the atom lines
                header = list(itertools.islice(stream, 5))
                number += len(header)
                if len(header) < 5 or not header[-1].startswith(b"ITEM: ATOMS"):
                    raise TruncatedDumpError(f"{self.path}: timestep {timestep}: box or atoms "
                                             f"header missing")
                skipped = sum(1 for _ in itertools.islice(stream, natoms))
                number += skipped
                if skipped < natoms:
                    raise TruncatedDumpError(f"{self.path}: timestep {timestep}: {natoms} atoms "
                                             f"announced, {skipped} present")
                offsets.append(offset)
                timesteps.append(timestep)
        self._offsets, self._timesteps = offsets, timesteps

    def __len__(self):
        self._index()
        return len(self._offsets)

    @property
    def timesteps(self):
        self._index()
        return list(self._timesteps)

    # -- frames --------------------------------------------------------------------------
    def __getitem__(self, index):
        self._index()
        offset = self._offsets[index]
        with _open(self.path) as stream:
            stream.seek(offset)
            return self._parse(stream)

    def __iter__(self):
        self._index()
        with _open(self.path) as stream:
            for offset in self._offsets:
                stream.seek(offset)
                yield self._parse(stream)

    def _parse(self, stream):
        stream.readline()    # ITEM: TIMESTEP
        timestep = int(stream.readline())
        stream.readline()    # ITEM: NUMBER OF ATOMS
        natoms = int(stream.readline())
        stream.readline()    # ITEM: BOX BOUNDS ...
        box = np.array([[float(v) for v in stream.readline().split()[:2]] for _ in range(3)])
        columns = stream.readline().decode().split()[2:]
        block = b"".join(itertools.islice(stream, natoms))
        values = np.array(block.split(), dtype=float)    # one vectorised parse
        if values.size != natoms * len(columns):
            raise TruncatedDumpError(f"{self.path}: timestep {timestep}: {values.size} values "
                                     f"for {natoms} atoms x {len(columns)} columns")
        data = values.reshape(natoms, len(columns))
        if "id" in columns:
            data = data[np.argsort(data[:, columns.index("id")], kind="stable")]
        return Frame(timestep, natoms, box, columns, data)


def read_frames(path):
    """All frames of a text dump (plain or .gz) as a list of Frame."""
    return list(DumpFile(path))
