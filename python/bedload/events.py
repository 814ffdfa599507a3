"""Reading the event file of fix bedload/wall (keyword ``events``).

Two kinds of rows (see doc/fix_bedload_wall.rst):
  c step time id x y alpha u_in v_in u_out v_out angle_in angle_out   (a bed contact)
  h step time id x_start length height duration                        (a hop)
"""

import gzip

import numpy as np

CONTACT_COLUMNS = ("step", "time", "id", "x", "y", "alpha", "u_in", "v_in", "u_out", "v_out",
                   "angle_in", "angle_out")
HOP_COLUMNS = ("step", "time", "id", "x_start", "length", "height", "duration")


class EventFormatError(ValueError):
    """A row of the event file is not a contact or hop row."""


def _open_text(path):
    path = str(path)
    return gzip.open(path, "rt") if path.endswith(".gz") else open(path)


def read_wall_events(path):
    """(contacts, hops): dicts of numpy arrays keyed by column name (plain or .gz file).

    Our own: numpy.loadtxt reads rows of one kind, and this file interleaves two (contact
    and hop rows of different widths); each kind is parsed in one vectorised call."""
    rows = {"c": [], "h": []}
    width = {"c": len(CONTACT_COLUMNS), "h": len(HOP_COLUMNS)}
    with _open_text(path) as stream:
        for number, line in enumerate(stream, 1):
            kind = line[:1]
            if kind in rows:
                rows[kind].append(line[2:])
            elif line.strip() and kind != "#":
                raise EventFormatError(f"{path}:{number}: not a contact or hop row: {line[:60]!r}")

    def table(kind, columns):
        fields = " ".join(rows[kind]).split()
        if len(fields) != len(rows[kind]) * width[kind]:
            bad = next(r for r in rows[kind] if len(r.split()) != width[kind])
            raise EventFormatError(f"{path}: {kind} row with {len(bad.split())} values, "
                                   f"expected {width[kind]}: {bad[:60]!r}")
        data = np.array(fields, dtype=float).reshape(-1, len(columns))
        return {name: data[:, k] for k, name in enumerate(columns)}

    return table("c", CONTACT_COLUMNS), table("h", HOP_COLUMNS)
