"""Reading the event file of fix bedload/wall (keyword ``events``).

Two kinds of rows (see doc/fix_bedload_wall.rst):
  c step time id x y alpha u_in v_in u_out v_out angle_in angle_out   (a bed contact)
  h step time id x_start length height duration                        (a hop)
"""

import numpy as np

CONTACT_COLUMNS = ("step", "time", "id", "x", "y", "alpha", "u_in", "v_in", "u_out", "v_out",
                   "angle_in", "angle_out")
HOP_COLUMNS = ("step", "time", "id", "x_start", "length", "height", "duration")


class EventFormatError(ValueError):
    """A row of the event file is not a contact or hop row."""


def read_wall_events(path):
    """(contacts, hops): dicts of numpy arrays keyed by column name."""
    rows = {"c": [], "h": []}
    width = {"c": len(CONTACT_COLUMNS), "h": len(HOP_COLUMNS)}
    with open(path) as stream:
        for number, line in enumerate(stream, 1):
            if not line.strip() or line.startswith("#"):
                continue
            fields = line.split()
            kind = fields[0]
            if kind not in rows or len(fields) != width[kind] + 1:
                raise EventFormatError(f"{path}:{number}: not a contact or hop row: {line[:60]!r}")
            rows[kind].append([float(v) for v in fields[1:]])

    def table(kind, columns):
        data = np.array(rows[kind], dtype=float).reshape(-1, len(columns))
        return {name: data[:, k] for k, name in enumerate(columns)}

    return table("c", CONTACT_COLUMNS), table("h", HOP_COLUMNS)
