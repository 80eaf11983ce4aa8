"""One pybullet physics client per environment: connect, step, load, close.

Every pybullet call in the package passes `physicsClientId` explicitly; nothing relies on
pybullet's global default client, so many environments can live in one process.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile

import pybullet as pb


class DisplayUnavailableError(RuntimeError):
    """render_mode='human' was asked for where no display exists."""


class PhysicsClient:
    """A pybullet client (DIRECT, or GUI for render_mode='human')."""

    def __init__(self, physics_dt_s: float, gravity_m_per_s2: float, solver_iterations: int,
                 gui: bool = False) -> None:
        if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
            raise DisplayUnavailableError(
                "render_mode='human' needs a display (DISPLAY is not set); use "
                "render_mode='rgb_array' on a headless machine")
        self.id: int = pb.connect(pb.GUI if gui else pb.DIRECT)
        if self.id < 0:
            raise RuntimeError("pybullet could not start a physics client")
        self.physics_dt_s = physics_dt_s
        pb.setTimeStep(physics_dt_s, physicsClientId=self.id)
        pb.setGravity(0.0, 0.0, -gravity_m_per_s2, physicsClientId=self.id)
        pb.setPhysicsEngineParameter(numSolverIterations=solver_iterations,
                                     deterministicOverlappingPairs=1, physicsClientId=self.id)
        self.floor_id = self._add_floor()

    FLOOR_RGBA = (0.85, 0.85, 0.85, 1.0)

    def _add_floor(self) -> int:
        shape = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=self.id)
        visual = pb.createVisualShape(pb.GEOM_BOX, halfExtents=[3.0, 3.0, 0.001],
                                      visualFramePosition=[0.0, 0.0, -0.001],
                                      rgbaColor=list(self.FLOOR_RGBA), physicsClientId=self.id)
        return pb.createMultiBody(0.0, shape, visual, physicsClientId=self.id)

    @contextlib.contextmanager
    def floor_hidden(self):
        """Renders inside leave the floor out (TinyRenderer skips transparent shapes;
        the floor is most of a depth render's cost and never hides anything above it)."""
        pb.changeVisualShape(self.floor_id, -1, rgbaColor=[1.0, 1.0, 1.0, 0.0], physicsClientId=self.id)
        try:
            yield
        finally:
            pb.changeVisualShape(self.floor_id, -1, rgbaColor=list(self.FLOOR_RGBA), physicsClientId=self.id)

    def load_urdf_text(self, urdf: str, use_fixed_base: bool = True) -> int:
        """Load a URDF given as text (written to a temporary file, then removed)."""
        fd, path = tempfile.mkstemp(suffix=".urdf", prefix="softarm_")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(urdf)
            return pb.loadURDF(path, useFixedBase=use_fixed_base, physicsClientId=self.id)
        finally:
            os.unlink(path)

    def step(self) -> None:
        pb.stepSimulation(physicsClientId=self.id)

    @property
    def connected(self) -> bool:
        return self.id >= 0 and pb.isConnected(physicsClientId=self.id)

    def close(self) -> None:
        """Disconnect; safe to call more than once."""
        if self.id >= 0:
            if pb.isConnected(physicsClientId=self.id):
                pb.disconnect(physicsClientId=self.id)
            self.id = -1
