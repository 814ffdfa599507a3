"""Where BEDLOAD finds its files: one place, explicit settings first.

Every location comes from its environment variable when that is set, else from the
source-checkout layout: the clone this package was imported from (``pip install -e .``
or ``PYTHONPATH=python``), found through importlib.resources and checked.

    setting              default                                        holds
    BEDLOAD_ROOT         the clone holding this package                 potentials/, examples/
    BEDLOAD_BUILD        $BEDLOAD_ROOT/build                            the CMake build
    BEDLOAD_LMP          $BEDLOAD_BUILD/lmp_bedload                     runner lmp_bedload
    BEDLOAD_LIBRARY      $BEDLOAD_BUILD/libbedload.so                   bedload.lammps()
    BEDLOAD_PLUGIN       $BEDLOAD_BUILD/bedloadplugin.so                runner plugin
    BEDLOAD_CACHE        ~/.cache/bedload ($XDG_CACHE_HOME/bedload)     LAMMPS sources, builds
    BEDLOAD_PLUGIN_LMP   $BEDLOAD_CACHE/lammps-build/installed-plugin/lmp   runner plugin
    BEDLOAD_INTREE_LMP   $BEDLOAD_CACHE/lammps-build/installed-intree/lmp   runner intree

``bedload run --root DIR --build DIR`` sets the first two. Settings are read each time a
location is asked for, so a command line or a test may change them. A location that is
not there raises PathError, which names the setting to change.
"""

import os
from dataclasses import dataclass
from functools import partial
from importlib import resources
from pathlib import Path

# files that make a folder a BEDLOAD source tree (what the package reads from it)
MARKERS = ("potentials/bedload_reference.cgs", "examples/bedload/in.bedload")


class PathError(FileNotFoundError):
    """A BEDLOAD file or folder is not where its setting (or the default) puts it."""


def _setting(name):
    value = os.environ.get(name, "").strip()
    return Path(value).expanduser().absolute() if value else None


def _missing_markers(folder):
    return [m for m in MARKERS if not (folder / m).is_file()]


def root():
    """The source tree holding potentials/ and examples/: $BEDLOAD_ROOT, else the clone
    this package was imported from."""
    folder = _setting("BEDLOAD_ROOT")
    if folder is not None:
        missing = _missing_markers(folder)
        if missing:
            raise PathError(f"bedload: BEDLOAD_ROOT={os.environ['BEDLOAD_ROOT']} is not a "
                            f"BEDLOAD source tree (no {', '.join(missing)}); set it to the "
                            f"top folder of a clone")
        return folder
    package = resources.files(__package__)
    # source-checkout layout: <clone>/python/bedload
    clone = Path(str(package)).resolve().parents[1]
    if _missing_markers(clone):
        raise PathError(f"bedload: the package at {package} is not inside a BEDLOAD clone "
                        f"(no {' or '.join(MARKERS)} in {clone}); set BEDLOAD_ROOT to the "
                        f"top folder of a clone")
    return clone


def build():
    """The CMake build folder: $BEDLOAD_BUILD, else <root>/build."""
    folder = _setting("BEDLOAD_BUILD")
    return folder if folder is not None else root() / "build"


def potentials():
    """The potentials/ folder the input scripts include (variable bl_potentials)."""
    return root() / "potentials"


def reference():
    """potentials/bedload_reference.cgs: the constants of Table 1 and the material."""
    return potentials() / "bedload_reference.cgs"


def example(*parts):
    """A file or folder under examples/, e.g. example("bedload", "in.bedload")."""
    return root().joinpath("examples", *parts)


def main_script():
    """examples/bedload/in.bedload: one stage of the main job."""
    return example("bedload", "in.bedload")


@dataclass(frozen=True)
class Built:
    """A file a build makes: its setting, its default place and what builds it."""
    setting: str
    folder: str          # "BEDLOAD_BUILD" or "BEDLOAD_ROOT": where the default lies
    relative: str        # the default, relative to that folder
    made_by: str

    def default(self):
        folders = {"BEDLOAD_BUILD": build, "BEDLOAD_ROOT": root, "BEDLOAD_CACHE": cache}
        return folders[self.folder]() / self.relative


def cache():
    """The cache of LAMMPS sources and builds that scripts/build-lammps.sh fills, outside
    the clone: $BEDLOAD_CACHE, else $XDG_CACHE_HOME/bedload, else ~/.cache/bedload."""
    folder = _setting("BEDLOAD_CACHE")
    if folder is not None:
        return folder
    base = _setting("XDG_CACHE_HOME")
    return (base if base is not None else Path.home() / ".cache") / "bedload"


BUILT = {
    "lmp_bedload": Built("BEDLOAD_LMP", "BEDLOAD_BUILD", "lmp_bedload", "./bedload.sh build"),
    "library": Built("BEDLOAD_LIBRARY", "BEDLOAD_BUILD", "libbedload.so", "./bedload.sh build"),
    "plugin": Built("BEDLOAD_PLUGIN", "BEDLOAD_BUILD", "bedloadplugin.so", "./bedload.sh build"),
    # the latest builds for the installed liblammps's version (links kept by the script)
    "plugin_lmp": Built("BEDLOAD_PLUGIN_LMP", "BEDLOAD_CACHE", "lammps-build/installed-plugin/lmp",
                        "scripts/build-lammps.sh plugin installed"),
    "intree_lmp": Built("BEDLOAD_INTREE_LMP", "BEDLOAD_CACHE", "lammps-build/installed-intree/lmp",
                        "scripts/build-lammps.sh intree installed"),
}


def _built(name):
    try:
        return BUILT[name]
    except KeyError:
        raise ValueError(f"bedload: unknown built file {name!r}; valid: {tuple(BUILT)}") from None


def built(name):
    """Where the built file `name` (a key of BUILT) is expected; it may not exist yet."""
    entry = _built(name)
    path = _setting(entry.setting)
    return path if path is not None else entry.default()


def require(name):
    """built(name), which must be a file; else PathError naming the setting."""
    entry = _built(name)
    path = built(name)
    if path.is_file():
        return path
    if _setting(entry.setting) is not None:
        raise PathError(f"bedload: {name} not found: {entry.setting}={os.environ[entry.setting]}"
                        f" is not a file")
    raise PathError(f"bedload: {name} not found at {path}; build it ({entry.made_by}) or set "
                    f"{entry.setting} (or {entry.folder}, the folder it is looked for in)")


def describe():
    """Rows (name, path or None, error or None, the setting used or "default") of every
    location, for `bedload paths`."""
    rows = []
    for name, where, setting in (("root", root, "BEDLOAD_ROOT"),
                                 ("build", build, "BEDLOAD_BUILD")):
        rows.append((name, *_try(where), setting if _setting(setting) else "default"))
    for name, entry in BUILT.items():
        rows.append((name, *_try(partial(require, name)),
                     entry.setting if _setting(entry.setting) else "default"))
    return rows


def _try(function):
    try:
        return function(), None
    except PathError as error:
        return None, str(error)
