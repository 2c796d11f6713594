"""Helpers for tests and benchmarks: primitive meshes and measurements on surfaces. Not used by
the add-on itself."""
