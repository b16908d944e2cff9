"""The gas pack: grains in a viscous gas (thesis Chapter 4); see granulex.gas.pack.

Its public pieces: :class:`~granulex.gas.phase.GasPhase` (the gas, with units),
:func:`~granulex.gas.phase.gap_warnings`, :func:`~granulex.gas.scene.scene_with_groups` and
the simple-shear balance :mod:`granulex.gas.simple_shear`.
"""

from .phase import GasPhase, gap_warnings
from .scene import scene_with_groups

__all__ = ["GasPhase", "gap_warnings", "scene_with_groups"]
