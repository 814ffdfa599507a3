"""Case files: one flume case (bedload.model.Case) per TOML or JSON file.

    # flume.toml: a flume of finer sand on a random bed, u* from depth and slope
    name = "fine_random"
    d = 0.3            # grain diameter (cm)
    h = 6.0            # flow depth (cm)
    slope = 0.01       # u* = sqrt(g h S)
    bed = "random"
    bed_seed = 7

    from bedload import cases
    case = cases.read_case("flume.toml")       # checked: CaseError names field, value, range
    cases.write_case(case, "copy.toml")         # every field, with its meaning and unit

The fields, their defaults and ranges are bedload.model.FIELDS and make_case (doc/main_job.md,
"Case files"); a field not given takes its default, a Table 1 run's value when the file
names `run`. `bedload run --case FILE ...` runs the two stages for each file's case.
"""

import json
import tomllib
from pathlib import Path

from . import model
from .model import CaseError

SUFFIXES = (".toml", ".json")


def read_case(path, reference=None):
    """The Case of a .toml or .json case file; its name defaults to the file's stem."""
    path = Path(path)
    source = f"case file {path}"
    if path.suffix not in SUFFIXES:
        raise CaseError(f"{source}: a case file ends in .toml or .json")
    try:
        text = path.read_text()
    except OSError as error:
        raise CaseError(f"{source}: cannot be read ({error.strerror or error})") from None
    try:
        values = tomllib.loads(text) if path.suffix == ".toml" else json.loads(text)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as error:
        kind = "TOML" if path.suffix == ".toml" else "JSON"
        raise CaseError(f"{source}: not valid {kind}: {error}") from None
    if not isinstance(values, dict):
        raise CaseError(f"{source}: must hold one table of fields (name = value)")
    values.setdefault("name", path.stem)
    return model.make_case(values, source, reference)


def _toml_value(value):
    if isinstance(value, str):
        return json.dumps(value)    # a TOML basic string for the names of model.NAME_PATTERN
    return repr(value)              # int, or float with every digit (read back exactly)


def case_text(case):
    """A TOML case file of every field of `case`, each with its meaning and unit."""
    lines = [f"# BEDLOAD case {case.name} (bedload.cases; doc/main_job.md, \"Case files\")"]
    for field in model.FIELDS:
        value = getattr(case, field.name)
        if value is None:
            continue
        if field.name == "ustar" and case.slope is not None:
            # written as its slope (the file gives one of the two)
            lines.append(f"# ustar = {value!r} (cm/s), sqrt(g h slope)")
            continue
        unit = f" ({field.unit})" if field.unit else ""
        lines.append(f"{field.name + ' = ' + _toml_value(value):<22} # {field.meaning}{unit}")
    return "\n".join(lines) + "\n"


def write_case(case, path):
    """Write `case` to `path`: TOML (.toml, with comments) or JSON (.json)."""
    path = Path(path)
    if path.suffix == ".json":
        values = case.values()
        if case.slope is not None:
            del values["ustar"]
        path.write_text(json.dumps(values, indent=1) + "\n")
    else:
        path.write_text(case_text(case))
    return path
