"""
luxgrid: GPU lighting calculation (direct illuminance on OpenCL, CIE Basic Method, radiosity)
"""

from collections.abc import Sequence
from typing import Annotated

import numpy
from numpy.typing import NDArray

class Error(Exception):
    """Every luxgrid failure (a runtime failure such as no OpenCL device: the CLI's exit 1)."""

class InputError(Error, ValueError):
    """Bad input (the CLI's exit 2), carrying the message the CLI prints."""

class DeviceError(Error):
    """An OpenCL failure: a kernel build error with its log, out of device memory."""


class PhotometryCache:
    """
    Photometric files already read: pass one to several Scene.from_dict calls (a sweep's variants) and each file is read once.
    """

    def __init__(self) -> None: ...

    def __len__(self) -> int: ...

class Scene:
    """A luxgrid-scene/1 scene, validated, with its photometry loaded."""

    @staticmethod
    def from_dict(d: object, base_dir: str = '.', file_name: str = '<dict>', cache: PhotometryCache | None = None) -> Scene:
        """
        The scene of a dict in the scene-file format; photometry paths relative to base_dir, file_name in messages; files already in `cache` (a PhotometryCache) are not read again.
        """

    def to_dict(self) -> object: ...

    @property
    def name(self) -> str: ...

    @property
    def luminaire_count(self) -> int: ...

    def geometry_key(self) -> str:
        """
        Equal keys: the scenes differ at most in luminaire poses and fluxes (one Engine serves both).
        """

def load_scene(path: str) -> Scene:
    """Loads and validates a scene file and its photometry."""

class Face:
    """
    One face's texels: float32 arrays of shape (nv, nu), v-major, NaN for absent cells.
    """

    @property
    def name(self) -> str: ...

    @property
    def direct(self) -> Annotated[NDArray[numpy.float32], dict(shape=(None, None))]: ...

    @property
    def indirect(self) -> Annotated[NDArray[numpy.float32], dict(shape=(None, None))]: ...

    @property
    def lux(self) -> Annotated[NDArray[numpy.float32], dict(shape=(None, None))]: ...

    @property
    def x(self) -> Annotated[NDArray[numpy.float32], dict(shape=(None, None))]: ...

    @property
    def y(self) -> Annotated[NDArray[numpy.float32], dict(shape=(None, None))]: ...

    @property
    def z(self) -> Annotated[NDArray[numpy.float32], dict(shape=(None, None))]: ...

class Results:
    """What one Engine.compute() produced; independent of the engine."""

    @property
    def summary(self) -> object:
        """The summary.json object as a dict."""

    def face(self, name: str) -> Face: ...

    @property
    def faces(self) -> list[str]: ...

class Engine:
    """Computes one scene on one OpenCL device. One engine per thread."""

    def __init__(self, scene: Scene, device: str | None = None, indirect: str | None = None) -> None: ...

    def compute(self) -> Results:
        """One full update; the GIL is released meanwhile."""

    def set_luminaire_pose(self, index: int, position: Sequence[float], rotation_deg: Sequence[float] = [0.0, 0.0, 0.0]) -> None: ...

    def set_luminaire_flux(self, index: int, flux_lm: float | None = None, multiplier: float = 1.0) -> None: ...

    def update_from(self, scene: Scene) -> None:
        """Takes the luminaire poses and fluxes of a scene of the same geometry (a sweep's variant)."""

    @property
    def device_name(self) -> str: ...

    @property
    def indirect_mode(self) -> str: ...

    @property
    def scene(self) -> Scene: ...

def read_photometry(path: str) -> dict:
    """
    The file's model: the photometry --json fields, the expanded angle lists and candela[c, gamma].
    """
