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

The job's own settings and case files are read, and checked against their schema, by
bedload.job.read_settings and bedload.cases.read_case; results.csv and results.json are
plain CSV and JSON (bedload.results.RESULT_COLUMNS names the columns).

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
        self._text = None      # the file's bytes
        self._frames = None    # (timestep, natoms, box bytes span, ATOMS header, atoms span)

    def _index(self):
        if self._frames is not None:
            return
        text = _read(self.path)
        # where every line starts and ends, found in one vectorised pass over the bytes
        ends = np.flatnonzero(np.frombuffer(text, dtype=np.uint8) == ord("\n"))
        if not text.endswith(b"\n") and text:
            ends = np.append(ends, len(text))
        starts = np.concatenate([[0], ends[:-1] + 1]) if ends.size else np.zeros(0, int)
        count = ends.size

        def line(k):
            return text[starts[k]:ends[k]]

        frames = []
        k = 0
        while k < count:
            if not line(k).strip():
                k += 1
                continue
            if not line(k).startswith(b"ITEM: TIMESTEP"):
                raise DumpHeaderError(f"{self.path}: line {k + 1}: expected 'ITEM: TIMESTEP', "
                                      f"got {line(k)[:40]!r}")
            if k + 3 >= count:
                raise TruncatedDumpError(f"{self.path}: frame header at line {k + 1} is cut "
                                         f"short")
            if not line(k + 2).startswith(b"ITEM: NUMBER OF ATOMS"):
                raise DumpHeaderError(f"{self.path}: line {k + 3}: expected 'ITEM: NUMBER OF "
                                      f"ATOMS', got {line(k + 2)[:40]!r}")
            try:
                timestep, natoms = int(line(k + 1)), int(line(k + 3))
            except ValueError as err:
                raise DumpHeaderError(f"{self.path}: frame at line {k + 1}: timestep or atom "
                                      f"count is not an integer") from err
            if k + 8 >= count or not line(k + 8).startswith(b"ITEM: ATOMS"):
                raise TruncatedDumpError(f"{self.path}: timestep {timestep}: box or atoms "
                                         f"header missing")
            present = min(natoms, count - (k + 9))
            if present < natoms:
                raise TruncatedDumpError(f"{self.path}: timestep {timestep}: {natoms} atoms "
                                         f"announced, {present} present")
            box = (int(starts[k + 5]), int(ends[k + 7]))    # the three bounds' lines
            atoms = (int(starts[k + 9]), int(ends[k + 8 + natoms])) if natoms else (0, 0)
            frames.append((timestep, natoms, box, line(k + 8), atoms))
            k += 9 + natoms
        self._text, self._frames = text, frames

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
        timestep, natoms, (box_start, box_end), header, (start, end) = entry
        box = np.array([[float(v) for v in row.split()[:2]]
                        for row in self._text[box_start:box_end].split(b"\n")])
        columns = header.decode().split()[2:]
        values = _floats(self._text[start:end], self.path, TruncatedDumpError,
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
        after `first_step`, rows sorted by id: every frame must hold the same atoms under
        the same columns (the main job's dumps do). All frames are parsed in one call, for
        statistics over frames without a loop over them."""
        self._index()
        chosen = [f for f in self._frames if first_step is None or f[0] >= first_step]
        if not chosen:
            return np.zeros(0, dtype=int), np.zeros((0, 0, len(columns)))
        heads = {f[3] for f in chosen}
        counts = {f[1] for f in chosen}
        if len(counts) != 1 or len(heads) != 1:
            raise DumpFormatError(f"{self.path}: frames hold {sorted(counts)} atoms under "
                                  f"{len(heads)} column headers; stacked() needs one of each")
        natoms = counts.pop()
        names = heads.pop().decode().split()[2:]
        missing = [c for c in columns if c not in names]
        if missing:
            raise KeyError(f"column {missing[0]!r} not in dump (columns: {names})")
        text = b" ".join(self._text[start:end] for *_, (start, end) in chosen)
        values = _floats(text, self.path, TruncatedDumpError, " (atoms of the frames)")
        if values.size != len(chosen) * natoms * len(names):
            raise TruncatedDumpError(f"{self.path}: {values.size} values for {len(chosen)} "
                                     f"frames of {natoms} atoms x {len(names)} columns")
        data = values.reshape(len(chosen), natoms, len(names))
        if "id" in names:
            order = np.argsort(data[:, :, names.index("id")], axis=1, kind="stable")
            data = np.take_along_axis(data, order[:, :, None], axis=1)
        return (np.array([f[0] for f in chosen]),
                data[:, :, [names.index(c) for c in columns]])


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


def _body(text):
    """`text` from its first line that is not a comment (the event files' headers)."""
    start = 0
    while text.startswith(b"#", start):
        end = text.find(b"\n", start)
        start = len(text) if end < 0 else end + 1
    return text[start:]


def _columns(data, columns):
    return {name: data[:, k] for k, name in enumerate(columns)}


def read_wall_events(path):
    """(contacts, hops) of fix bedload/wall's event file: dicts of arrays keyed by
    CONTACT_COLUMNS and HOP_COLUMNS (plain or .gz).

    The rows of both kinds, in file order, are parsed in one call: their kind letters become
    numbers in place (0 contact, 1 hop), each row's width follows from its kind, and the
    rows of each kind are gathered by index."""
    text = _body(_read(path)).rstrip(b"\n")
    if not text.strip():
        return (_columns(np.zeros((0, len(CONTACT_COLUMNS))), CONTACT_COLUMNS),
                _columns(np.zeros((0, len(HOP_COLUMNS))), HOP_COLUMNS))
    raw = np.frombuffer(text, dtype=np.uint8)
    starts = np.concatenate([[0], np.flatnonzero(raw == ord("\n")) + 1])
    kinds = raw[starts]
    known = ((kinds == ord("c")) | (kinds == ord("h"))) & (raw[np.minimum(starts + 1,
                                                                            raw.size - 1)] == 32)
    if not known.all():
        k = int(np.flatnonzero(~known)[0])
        line = text[starts[k]:starts[k] + 60].split(b"\n")[0]
        raise EventFormatError(f"{path}: row {k + 1} of the events: not a contact or hop row: "
                               f"{line!r}")
    hop = kinds == ord("h")
    codes = raw.copy()
    codes[starts] = np.where(hop, ord("1"), ord("0"))
    values = _floats(codes.tobytes(), path, EventFormatError, " (events)")
    widths = np.where(hop, len(HOP_COLUMNS) + 1, len(CONTACT_COLUMNS) + 1)
    if values.size != widths.sum():
        raise EventFormatError(f"{path}: {values.size} values for {widths.size} event rows "
                               f"(a row cut short or of another width)")
    first = np.concatenate([[0], np.cumsum(widths)[:-1]])
    if not np.array_equal(values[first], hop.astype(float)):
        raise EventFormatError(f"{path}: a row of another width than its kind's")

    def gather(rows, width):
        return values[first[rows, None] + 1 + np.arange(width)]

    return (_columns(gather(~hop, len(CONTACT_COLUMNS)), CONTACT_COLUMNS),
            _columns(gather(hop, len(HOP_COLUMNS)), HOP_COLUMNS))


def _step_of(line, path):
    try:
        return int(line.split(None, 1)[0])
    except (ValueError, IndexError):
        raise EventFormatError(f"{path}: not an event row: {line[:60]!r}") from None


def _chunks_of_rows(path, chunk=1 << 22):
    """The event rows of a file in pieces of about `chunk` bytes (4 MB), each ending at a
    line's end, the comment header left out."""
    rest = b""
    first = True
    with _open(path) as stream:
        while True:
            data = stream.read(chunk)
            text = rest + data
            end = text.rfind(b"\n") + 1 if data else len(text)
            whole, rest = text[:end], text[end:]
            if first:
                whole, first = _body(whole), False
            if whole.strip():
                yield whole
            if not data:
                return


def collision_event_chunks(path, last_step=None):
    """fix bedload/collisions' events as a sequence of dicts like read_collision_events's,
    each of the rows of about 4 MB of the file, in file order (sorted by step): for a scan
    that may stop early. With `last_step`, the rows after that step are left out and the
    file is read no further."""
    width = len(COLLISION_COLUMNS)
    for text in _chunks_of_rows(path):
        if last_step is not None and _step_of(text.rstrip(b"\n").rsplit(b"\n", 1)[-1],
                                              path) > last_step:
            kept = []
            for line in text.split(b"\n"):
                if line.strip() and _step_of(line, path) > last_step:
                    break
                kept.append(line)
            text = b"\n".join(kept)
            if text.strip():
                yield _collision_table(text, path, width)
            return
        yield _collision_table(text, path, width)


def _collision_table(text, path, width):
    values = _floats(text, path, EventFormatError, " (collision rows)")
    if values.size % width or (values.size and text.rstrip(b"\n").count(b"\n") + 1 !=
                               values.size // width):
        bad = next((r for r in text.split(b"\n") if r.strip() and len(r.split()) != width),
                   b"")
        raise EventFormatError(f"{path}: collision row with {len(bad.split())} values, "
                               f"expected {width}: {bad[:60]!r}")
    return _columns(values.reshape(-1, width), COLLISION_COLUMNS)


def read_collision_events(path):
    """fix bedload/collisions' event file (plain or .gz): dict of arrays keyed by
    COLLISION_COLUMNS (empty arrays for a run without collisions); collision_event_chunks
    reads it a piece at a time."""
    return _collision_table(_body(_read(path)), path, len(COLLISION_COLUMNS))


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
