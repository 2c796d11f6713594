"""The growth options' names and defaults. The native module owns them (one owner for each);
this module only reads them, so that Python, the CLI and Blender offer the same choices."""

from .. import _native

METHODS_2D = _native.GROWTH_METHODS_2D
METHODS_3D = _native.GROWTH_METHODS_3D
TIMINGS = _native.HARMONIC_TIMINGS
INTERPOLATIONS = _native.INTERPOLATIONS
FILL_RULES = _native.FILL_RULES
DEFAULT_METHOD_2D = _native.DEFAULT_METHOD_2D
DEFAULT_METHOD_3D = _native.DEFAULT_METHOD_3D
DEFAULT_TIMING = _native.DEFAULT_TIMING
DEFAULT_TIMING_3D = _native.DEFAULT_TIMING_3D
DEFAULT_INTERPOLATION = _native.DEFAULT_INTERPOLATION
