"""Perception: C-space grid, manipulator depth tables, C-obstacle and distances.

numpy, its loops compiled by numba (kernels.py): nothing here imports pybullet or knows about
rewards. Inputs are depth frames (metres, +inf where nothing was measured) and the arm's capsule model.
"""

from .camera_model import PinholeCamera
from .cobstacle import CObstacleMap, NeighbourhoodResult
from .depth_table import ManipulatorDepthTable, load_or_build_table
from .distance import cartesian_distance_m
from .grid import CSpaceGrid

__all__ = [
    "CObstacleMap",
    "CSpaceGrid",
    "ManipulatorDepthTable",
    "NeighbourhoodResult",
    "PinholeCamera",
    "cartesian_distance_m",
    "load_or_build_table",
]
