"""Readers of every file the BEDLOAD styles and the main job write: pure functions of a
path, numpy only (importing this module loads neither LAMMPS nor libbedload.so).

    from bedload.readers import DumpFile, read_wall_events
    dump = DumpFile("results/run3/multi/grains.dump.gz")
    frame = dump[-1]                      # parsed on demand, rows sorted by atom id
    frame["x"], frame.box, frame.natoms
    contacts, hops = read_wall_events("results/run3/multi/wall.events.gz")

| file                                   | written by                     | reader               |
|----------------------------------------|--------------------------------|----------------------|
| text dump (plain or .gz)               | dump custom, write_dump        | DumpFile, read_frames|
| bed contact and hop events             | fix bedload/wall `events`      | read_wall_events     |
| grain-grain collision events           | fix bedload/collisions `events`| read_collision_events|
| binned profiles                        | fix ave/chunk                  | read_chunk_blocks    |
| histogram arrays (mode vector)         | fix ave/time                   | read_vector_blocks   |
| bed grain centres                      | fix bedload/wall `bedfile`     | read_bedfile         |
| convergence per block                  | fix bedload/converge `file`    | read_converge        |
| `name value` summary                   | in.bedload's print lines       | read_summary         |
| data file of spheres                   | write_data, the main job       | read_data            |
| the LAMMPS version of a log            | LAMMPS                         | log_version          |

Files may be plain or gzip-compressed (name ending in .gz). A file cut short or of another
kind raises a ReaderError (a ValueError) that names the file, the place and what was
expected: DumpFormatError (DumpHeaderError, TruncatedDumpError), EventFormatError or
OutputFormatError. Every table is parsed with one vectorised numpy call per block.

Our own readers: python3-lammps's lammps.formats reads logs and fix ave/chunk files, but
needs the LAMMPS module, keeps rows of a block cut short and raises bare Exceptions;
numpy.loadtxt reads one table, not frames or blocks with headers between them, and is
several times slower than numpy.fromstring.
"""

import gzip
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


class ReaderError(ValueError):
    """A file is not of the kind its reader reads, or is cut short."""


class DumpFormatError(ReaderError):
    """The file is not a readable LAMMPS text dump."""


class DumpHeaderError(DumpFormatError):
    """A frame header line is not what a LAMMPS dump has there."""


class TruncatedDumpError(DumpFormatError):
    """A frame ends before its header or its atoms are complete."""


class EventFormatError(ReaderError):
    """A row of an event file is not one of the file's kinds of row."""


class OutputFormatError(ReaderError):
    """A LAMMPS output file (fix ave/chunk, ave/time, bedload/converge, a summary, a data
    file) does not have the layout its reader expects."""


def _open(path):
    path = str(path)
    return gzip.open(path, "rb") if path.endswith(".gz") else open(path, "rb")


def _read(path):
    with _open(path) as stream:
        return stream.read()


def _floats(text, path, error=ReaderError, where=""):
    """The whitespace-separated numbers of `text` (bytes) in one C-level parse (numpy's
    fromstring: 3-4 times faster than float() per field); `error` if one is not a number."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        try:
            return np.fromstring(text, dtype=float, sep=" ")
        except (DeprecationWarning, ValueError):
            bad = next((w for w in text.split() if not _is_number(w)), b"?")
            raise error(f"{path}{where}: {bad[:30]!r} is not a number") from None


def _is_number(word):
    try:
        float(word)
        return True
    except ValueError:
        return False


# -- text dumps ---------------------------------------------------------------------------

@dataclass
class Frame:
    """One frame of a dump: its columns by name (frame["x"])."""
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


_TIMESTEP = b"ITEM: TIMESTEP"


class DumpFile:
    """A LAMMPS text dump (``dump custom``, plain or .gz). Columns come from the ``ITEM:
    ATOMS`` header of each frame and the atom count may change from frame to frame.

    The file is read once, into memory, at the first access; frames are located by their
    headers then and parsed on demand (dump[k], iteration), each with one numpy call.
    A malformed file raises DumpHeaderError (an unexpected header line) or
    TruncatedDumpError (a frame cut short)."""

    def __init__(self, path):
        self.path = path
        self._lines = None     # the file's lines (bytes)
        self._frames = None    # (timestep, natoms, index of its ITEM: TIMESTEP line)

    def _index(self):
        if self._frames is not None:
            return
        lines = _read(self.path).split(b"\n")
        if lines and not lines[-1]:
            lines.pop()    # the file's last newline
        frames = []
        k = 0
        while k < len(lines):
            if not lines[k].strip():
                k += 1
                continue
            if not lines[k].startswith(b"ITEM: TIMESTEP"):
                raise DumpHeaderError(f"{self.path}: line {k + 1}: expected 'ITEM: TIMESTEP', "
                                      f"got {lines[k][:40]!r}")
            if k + 3 >= len(lines):
                raise TruncatedDumpError(f"{self.path}: frame header at line {k + 1} is cut "
                                         f"short")
            if not lines[k + 2].startswith(b"ITEM: NUMBER OF ATOMS"):
                raise DumpHeaderError(f"{self.path}: line {k + 3}: expected 'ITEM: NUMBER OF "
                                      f"ATOMS', got {lines[k + 2][:40]!r}")
            try:
                timestep, natoms = int(lines[k + 1]), int(lines[k + 3])
            except ValueError as err:
                raise DumpHeaderError(f"{self.path}: frame at line {k + 1}: timestep or atom "
                                      f"count is not an integer") from err
            if k + 8 >= len(lines) or not lines[k + 8].startswith(b"ITEM: ATOMS"):
                raise TruncatedDumpError(f"{self.path}: timestep {timestep}: box or atoms "
                                         f"header missing")
            present = min(natoms, len(lines) - (k + 9))
            if present < natoms:
                raise TruncatedDumpError(f"{self.path}: timestep {timestep}: {natoms} atoms "
                                         f"announced, {present} present")
            frames.append((timestep, natoms, k))
            k += 9 + natoms
        self._lines, self._frames = lines, frames

    def __len__(self):
        self._index()
        return len(self._frames)

    @property
    def timesteps(self):
        self._index()
        return [f[0] for f in self._frames]

    def __getitem__(self, index):
        self._index()
        return self._parse(self._frames[index])

    def __iter__(self):
        self._index()
        for entry in self._frames:
            yield self._parse(entry)

    def _parse(self, entry):
        timestep, natoms, k = entry
        lines = self._lines
        box = np.array([[float(v) for v in lines[k + j].split()[:2]] for j in (5, 6, 7)])
        columns = lines[k + 8].decode().split()[2:]
        values = _floats(b" ".join(lines[k + 9:k + 9 + natoms]), self.path, TruncatedDumpError,
                         f": timestep {timestep}")
        if values.size != natoms * len(columns):
            raise TruncatedDumpError(f"{self.path}: timestep {timestep}: {values.size} values "
                                     f"for {natoms} atoms x {len(columns)} columns")
        data = values.reshape(natoms, len(columns))
        if "id" in columns:
            data = data[np.argsort(data[:, columns.index("id")], kind="stable")]
        return Frame(timestep, natoms, box, columns, data)

    def stacked(self, columns, first_step=None):
        """(timesteps, array of shape (frames, atoms, len(columns))) of the frames at or
        after `first_step`, rows sorted by id: every frame must hold the same atoms (the
        main job's dumps do). One array for vectorised statistics over frames."""
        self._index()
        chosen = [f for f in self._frames if first_step is None or f[0] >= first_step]
        if not chosen:
            return np.zeros(0, dtype=int), np.zeros((0, 0, len(columns)))
        counts = {f[1] for f in chosen}
        if len(counts) != 1:
            raise DumpFormatError(f"{self.path}: frames hold {sorted(counts)} atoms; stacked() "
                                  f"needs one count")
        frames = [self._parse(f) for f in chosen]
        index = [frames[0].columns.index(c) if c in frames[0].columns else None
                 for c in columns]
        missing = [c for c, k in zip(columns, index) if k is None]
        if missing:
            raise KeyError(f"column {missing[0]!r} not in dump (columns: {frames[0].columns})")
        data = np.stack([f.data[:, index] for f in frames])
        return np.array([f.timestep for f in frames]), data


def read_frames(path):
    """All frames of a text dump (plain or .gz) as a list of Frame."""
    return list(DumpFile(path))


# -- event files --------------------------------------------------------------------------

# fix bedload/wall (doc/fix_bedload_wall.rst): two kinds of rows,
#   c step time id x y alpha u_in v_in u_out v_out angle_in angle_out   (a bed contact)
#   h step time id x_start length height duration                        (a hop)
CONTACT_COLUMNS = ("step", "time", "id", "x", "y", "alpha", "u_in", "v_in", "u_out", "v_out",
                   "angle_in", "angle_out")
HOP_COLUMNS = ("step", "time", "id", "x_start", "length", "height", "duration")
# fix bedload/collisions (doc/fix_bedload_collisions.rst): one kind of row
COLLISION_COLUMNS = ("step", "time", "id_a", "id_b", "x", "y", "z", "ua", "va", "wa", "ub",
                     "vb", "wb", "ua_after", "va_after", "wa_after", "ub_after", "vb_after",
                     "wb_after")


def _table(rows, columns, path, kind, error):
    """{column: array} of the rows (bytes lines, the kind letter removed), in one parse."""
    text = b"\n".join(rows)
    values = _floats(text, path, error, f" ({kind} rows)")
    if values.size != len(rows) * len(columns):
        bad = next((r for r in rows if len(r.split()) != len(columns)), b"")
        raise error(f"{path}: {kind} row with {len(bad.split())} values, expected "
                    f"{len(columns)}: {bad[:60]!r}")
    data = values.reshape(-1, len(columns))
    return {name: data[:, k] for k, name in enumerate(columns)}


def read_wall_events(path):
    """(contacts, hops) of fix bedload/wall's event file: dicts of arrays keyed by
    CONTACT_COLUMNS and HOP_COLUMNS (plain or .gz)."""
    rows = {b"c": [], b"h": []}
    for number, line in enumerate(_read(path).split(b"\n"), 1):
        kind = line[:1]
        if kind in rows and line[1:2] == b" ":
            rows[kind].append(line[2:])
        elif line.strip() and kind != b"#":
            raise EventFormatError(f"{path}:{number}: not a contact or hop row: {line[:60]!r}")
    return (_table(rows[b"c"], CONTACT_COLUMNS, path, "c", EventFormatError),
            _table(rows[b"h"], HOP_COLUMNS, path, "h", EventFormatError))


def read_collision_events(path):
    """fix bedload/collisions' event file (plain or .gz): dict of arrays keyed by
    COLLISION_COLUMNS (empty arrays for a run without collisions)."""
    rows = [line for line in _read(path).split(b"\n") if line.strip() and line[:1] != b"#"]
    return _table(rows, COLLISION_COLUMNS, path, "collision", EventFormatError)


# -- LAMMPS averaging fixes ---------------------------------------------------------------

@dataclass
class ChunkBlock:
    """One output of fix ave/chunk (one coordinate column, bin/1d)."""
    step: int
    coord: np.ndarray
    count: np.ndarray        # averaged grains per bin
    values: dict             # name -> per-bin mean


def _comment_lines(text, count, path):
    lines = text.split(b"\n", count)
    if len(lines) <= count or not all(line.startswith(b"#") for line in lines[:count]):
        raise OutputFormatError(f"{path}: not a fix ave/chunk file (expected {count} comment "
                                f"lines of LAMMPS's header)")
    return lines[:count], lines[count]


def _block_line(line, width, path, meaning):
    """(step, rows) of the line that starts a block of an averaging fix's file."""
    head = line.split()
    try:
        if len(head) != width:
            raise ValueError
        return int(head[0]), int(head[1])
    except ValueError:
        raise OutputFormatError(f"{path}: expected a block line '{meaning}', got "
                                f"{line[:50]!r}") from None


def read_chunk_blocks(path):
    """Every block of a fix ave/chunk file with one coordinate column: list of ChunkBlock.

    The header's third line names the columns (# Chunk Coord1 Ncount name ...); each block
    is a line `step chunks total` and `chunks` rows."""
    header, body = _comment_lines(_read(path), 3, path)
    names = header[2][1:].decode(errors="replace").split()
    if names[:3] != ["Chunk", "Coord1", "Ncount"] or "Coord2" in names:
        raise OutputFormatError(f"{path}: not a fix ave/chunk file with one coordinate "
                                f"(bin/1d): columns {names}")
    lines = [line for line in body.split(b"\n") if line.strip()]
    blocks = []
    k = 0
    while k < len(lines):
        step, chunks = _block_line(lines[k], 3, path, "step chunks total")
        rows = lines[k + 1:k + 1 + chunks]
        if len(rows) < chunks or any(len(r.split()) != len(names) for r in rows):
            raise OutputFormatError(f"{path}: block at step {step} has {len(rows)} of {chunks} "
                                    f"rows of {len(names)} values")
        table = _floats(b"\n".join(rows), path, OutputFormatError,
                        f": block at step {step}").reshape(chunks, len(names))
        blocks.append(ChunkBlock(step, table[:, 1], table[:, 2],
                                 {name: table[:, j] for j, name in enumerate(names)
                                  if j >= 3}))
        k += 1 + chunks
    if not blocks:
        raise OutputFormatError(f"{path}: no blocks")
    return blocks


def read_vector_blocks(path):
    """Every output of a fix ave/time file in mode vector: list of (step, array), the
    array without the row-number column."""
    lines = [line for line in _read(path).split(b"\n") if line.strip()
             and not line.startswith(b"#")]
    blocks = []
    k = 0
    while k < len(lines):
        step, nrows = _block_line(lines[k], 2, path, "step rows")
        rows = lines[k + 1:k + 1 + nrows]
        width = len(rows[0].split()) if rows else 0
        if len(rows) < nrows or any(len(r.split()) != width for r in rows):
            raise OutputFormatError(f"{path}: output at step {step} has {len(rows)} of {nrows} "
                                    f"rows")
        table = _floats(b"\n".join(rows), path, OutputFormatError, f": output at step {step}")
        blocks.append((step, table.reshape(nrows, width)[:, 1:]))
        k += 1 + nrows
    if not blocks:
        raise OutputFormatError(f"{path}: no output")
    return blocks


# -- files of the BEDLOAD styles and of the main job ---------------------------------------

CONVERGE_COLUMNS = ("step", "block", "pdf_change", "profile_change", "converged")


def read_converge(path):
    """fix bedload/converge's file: array of rows CONVERGE_COLUMNS (one per block)."""
    rows = [line for line in _read(path).split(b"\n") if line.strip() and line[:1] != b"#"]
    values = _floats(b"\n".join(rows), path, OutputFormatError)
    if values.size != len(rows) * len(CONVERGE_COLUMNS):
        raise OutputFormatError(f"{path}: rows of {len(CONVERGE_COLUMNS)} values expected "
                                f"({', '.join(CONVERGE_COLUMNS)})")
    return values.reshape(-1, len(CONVERGE_COLUMNS))


def read_bedfile(path):
    """fix bedload/wall's bedfile: (index, x, y) arrays of the bed grain centres and the bed
    grain diameter its header gives."""
    text = _read(path)
    first = text.split(b"\n", 1)[0].decode(errors="replace")
    match = re.match(r"# fix bedload/wall bed grains: .*diameter (\S+)", first)
    if not match:
        raise OutputFormatError(f"{path}: not a bedfile of fix bedload/wall (first line "
                                f"{first[:60]!r})")
    rows = [line for line in text.split(b"\n")[1:] if line.strip()]
    values = _floats(b"\n".join(rows), path, OutputFormatError)
    if values.size != 3 * len(rows):
        raise OutputFormatError(f"{path}: rows of 3 values (index x y) expected")
    data = values.reshape(-1, 3)
    return data[:, 0].astype(np.int64), data[:, 1], data[:, 2], float(match.group(1))


def read_summary(path):
    """The `name value` lines in.bedload prints at the end: {name: float, or the word}."""
    summary = {}
    for line in Path(path).read_text().splitlines():
        parts = line.split()
        if len(parts) != 2:
            continue
        try:
            summary[parts[0]] = float(parts[1])
        except ValueError:
            summary[parts[0]] = parts[1]
    if not summary:
        raise OutputFormatError(f"{path}: no 'name value' lines")
    return summary


@dataclass
class DataFile:
    """A LAMMPS data file of spheres (atom_style sphere): box and per-atom columns."""
    title: str
    box: np.ndarray            # (3, 2)
    atoms: dict                # id, type, diameter, density, x, y, z (arrays, sorted by id)
    velocities: dict = None    # id, vx, vy, vz, wx, wy, wz where the file has them


ATOM_COLUMNS = ("id", "type", "diameter", "density", "x", "y", "z")
VELOCITY_COLUMNS = ("id", "vx", "vy", "vz", "wx", "wy", "wz")


def read_data(path):
    """A data file of atom_style sphere (as write_data and bedload.datafile write it)."""
    lines = _read(path).decode(errors="replace").splitlines()
    if not lines:
        raise OutputFormatError(f"{path}: empty file")
    natoms = None
    box = np.zeros((3, 2))
    sections = {}
    k = 1
    while k < len(lines):
        words = lines[k].split("#", 1)[0].split()
        if words[-1:] == ["atoms"] and len(words) == 2:
            natoms = int(words[0])
        elif len(words) == 4 and words[2][1:] == "lo" and words[2][0] in "xyz":
            box["xyz".index(words[2][0])] = float(words[0]), float(words[1])
        elif words and words[0] in ("Atoms", "Velocities"):
            if natoms is None:
                raise OutputFormatError(f"{path}: section {words[0]} before the atom count")
            body = [line.split("#", 1)[0] for line in lines[k + 1:] if line.strip()][:natoms]
            sections[words[0]] = body
            k += 1 + natoms
        k += 1
    if "Atoms" not in sections:
        raise OutputFormatError(f"{path}: no Atoms section")

    def table(name, columns):
        rows = sections[name]
        values = _floats(" ".join(rows).encode(), path, OutputFormatError, f": {name}")
        width = len(rows[0].split()) if rows else len(columns)
        if len(rows) != natoms or values.size != natoms * width or width < len(columns):
            raise OutputFormatError(f"{path}: {name} has {len(rows)} rows of {width} values, "
                                    f"expected {natoms} of {len(columns)} or more")
        data = values.reshape(natoms, width)[:, :len(columns)]
        data = data[np.argsort(data[:, 0], kind="stable")]
        return {c: data[:, j] for j, c in enumerate(columns)}

    return DataFile(lines[0], box, table("Atoms", ATOM_COLUMNS),
                    table("Velocities", VELOCITY_COLUMNS) if "Velocities" in sections else None)


def log_version(log):
    """The version in a LAMMPS log's first line, "LAMMPS (29 Sep 2021 - Update 2)" ->
    "29 Sep 2021 - Update 2"; None when the file is missing or does not start so."""
    try:
        with open(log, errors="replace") as stream:
            first = stream.readline()
    except OSError:
        return None
    match = re.match(r"LAMMPS \((.+)\)\s*$", first)
    return match.group(1) if match else None
