"""Loading libbedload.so and registering its styles in a lammps.lammps() instance."""

import ctypes

from . import paths

_library = None


def library_path():
    """Path of libbedload.so: $BEDLOAD_LIBRARY, else $BEDLOAD_BUILD/libbedload.so
    (bedload.paths)."""
    return paths.built("library")


def load_library():
    """Load libbedload.so once, with RTLD_GLOBAL, and return the ctypes handle."""
    global _library
    if _library is None:
        path = paths.require("library")    # PathError, an OSError, naming the setting
        lib = ctypes.CDLL(str(path), mode=ctypes.RTLD_GLOBAL)
        lib.bedload_register.argtypes = [ctypes.c_void_p]
        lib.bedload_register.restype = ctypes.c_int
        lib.bedload_clear_hook_count.restype = ctypes.c_int
        lib.bedload_lammps_version.restype = ctypes.c_int
        lib.bedload_style_count.restype = ctypes.c_int
        _library = lib
    return _library


def register(lmp):
    """Register every BEDLOAD style in the lammps.lammps() instance lmp.

    Returns the number of styles registered. Raises RuntimeError when the
    library was built for another LAMMPS version than the instance runs.
    """
    lib = load_library()
    built_for = lib.bedload_lammps_version()
    if lmp.version() != built_for:
        raise RuntimeError(f"bedload: libbedload.so was built for LAMMPS {built_for}, "
                           f"the instance is LAMMPS {lmp.version()}")
    return lib.bedload_register(lmp.lmp)


def lammps(*args, **kwargs):
    """A lammps.lammps(*args, **kwargs) instance with the BEDLOAD styles registered."""
    load_library()
    import lammps as lammps_module
    lmp = lammps_module.lammps(*args, **kwargs)
    register(lmp)
    return lmp


def style_count():
    """How many styles the package registers."""
    return load_library().bedload_style_count()


def clear_hook_count():
    """How often the `clear` hook has re-registered the styles in this process."""
    return load_library().bedload_clear_hook_count()


_KERNELS = {    # name: (restype, argtypes) of src/loaders/bedload_kernels_capi.cpp
    "log_law_velocity": (ctypes.c_double, [ctypes.c_double] * 5),
    "rest_speed": (ctypes.c_double, [ctypes.c_double] * 5),
    "bed_row_surface": (ctypes.c_double, [ctypes.c_double] * 4 + [
        ctypes.POINTER(ctypes.c_double), ctypes.c_long, ctypes.c_double, ctypes.c_double]),
    "bed_row_centre": (None, [ctypes.c_double] * 4 + [
        ctypes.POINTER(ctypes.c_double), ctypes.c_long, ctypes.c_long,
        ctypes.POINTER(ctypes.c_double)]),
    "pdf_l1_change": (ctypes.c_double, [ctypes.POINTER(ctypes.c_double)] * 2 + [ctypes.c_long]),
    "weighted_profile_change": (ctypes.c_double,
                                [ctypes.POINTER(ctypes.c_double)] * 3 + [ctypes.c_long]),
}


def kernel(name):
    """The C++ kernel `name` of libbedload.so (bedload_kernel_<name>), typed for ctypes: the
    functions the styles call, for checking bedload.physics against them."""
    function = getattr(load_library(), f"bedload_kernel_{name}")
    function.restype, function.argtypes = _KERNELS[name]
    return function
