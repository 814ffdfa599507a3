"""BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS, from Python.

Registering the styles in a LAMMPS instance of Debian's python3-lammps::

    import bedload                  # loads libbedload.so before liblammps
    lmp = bedload.lammps(cmdargs=["-log", "none"])   # a lammps.lammps() with the styles
    lmp.command("fix drag all bedload/drag fluid 1.0 0.01")

or, for an instance made elsewhere, ``bedload.register(lmp)``. The styles stay
registered across LAMMPS's ``clear`` command when this module was imported before
the first LAMMPS instance was created (see README: "Styles and clear").
"""

# the package version (pyproject.toml reads it here); equal to CMakeLists.txt's
# project(BEDLOAD VERSION ...), which tests/python/test_package.py checks
__version__ = "0.1"

from ._library import (clear_hook_count, library_path, load_library, lammps, register,
                       style_count)

__all__ = ["__version__", "clear_hook_count", "library_path", "load_library", "lammps",
           "register", "style_count"]

# libbedload.so goes first into the process, ahead of liblammps, so that its
# Input::clear() takes the place of LAMMPS's own (it re-registers the styles).
try:
    load_library()
except OSError:    # not built yet: register() will say so
    pass
