"""luxgrid: lighting calculation on OpenCL (direct illuminance, CIE Basic Method, radiosity).

The module wraps the C++ library: one implementation, the same numbers as the ``luxgrid`` CLI.

>>> import luxgrid
>>> engine = luxgrid.Engine(luxgrid.load_scene("examples/office.json"))
>>> engine.compute().summary["workplane"]["mean_lux"]
"""
from ._luxgrid import (  # noqa: F401
    DeviceError,
    Engine,
    Error,
    Face,
    InputError,
    PhotometryCache,
    Results,
    Scene,
    __version__,
    load_scene,
    read_photometry,
)
from ._sweep import sweep  # noqa: F401

__all__ = ["DeviceError", "Engine", "Error", "Face", "InputError", "PhotometryCache", "Results", "Scene", "load_scene",
           "read_photometry", "sweep"]
