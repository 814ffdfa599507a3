"""BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS, from Python.

Importing the package loads nothing but itself: the readers (bedload.readers) need numpy
only. Registering the styles in a LAMMPS instance of Debian's python3-lammps::

    import bedload
    lmp = bedload.lammps(cmdargs=["-log", "none"])   # a lammps.lammps() with the styles
    lmp.command("fix drag all bedload/drag fluid 1.0 0.01")

or, for an instance made elsewhere, ``bedload.register(lmp)``. bedload.lammps() (or
bedload.load_library()) loads libbedload.so; called before the process creates its first
LAMMPS instance, it also keeps the styles registered across LAMMPS's ``clear`` command
(doc/install.md: "Styles at start-up, in -h and across clear").
"""

# the package version (pyproject.toml reads it here); equal to CMakeLists.txt's
# project(BEDLOAD VERSION ...), which tests/python/test_package.py checks
__version__ = "0.1"

from ._library import (clear_hook_count, library_path, load_library, lammps, register,
                       style_count)

__all__ = ["__version__", "clear_hook_count", "library_path", "load_library", "lammps",
           "register", "style_count"]
