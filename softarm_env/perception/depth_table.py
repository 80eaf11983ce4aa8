"""Manipulator depth table M_DM(q): the arm's depth map for every C-space grid cell.

Built off-line once per (arm geometry, camera, grid) by exact ray-capsule intersection
of the arm's moving links (upper arm and forearm; the column and the yaw housing do not
move, so no motion can steer them away). Only covered pixels are stored, cell-major
(for neighbourhood queries) and pixel-major sorted by far-side depth (for the full map).
Depths are stored in millimetres: near side rounded down, far side up (conservative).

Cached on disk as .npz under a key hashing geometry, camera and grid; written atomically;
a missing, corrupt or mismatched file is rebuilt with a warning.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
import warnings
import weakref
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from ..files import open_atomically
from ..robot.kinematics import MOVING_CAPSULES, ArmKinematics
from .camera_model import PinholeCamera
from .grid import CSpaceGrid
from .raycast import ray_capsule_interval

FORMAT_VERSION = 1
_ARRAYS = ("cell_offsets", "pixel", "front_mm", "back_mm", "full_view", "pixel_offsets", "pm_cell", "pm_back_mm")


# What reading a damaged, truncated or foreign cache file can raise (a bug elsewhere is not
# turned into a silent rebuild): bad zip or CRC, missing members, bad JSON, stale key
# (ValueError), short reads, unreadable file.
UNUSABLE_CACHE_ERRORS = (ValueError, KeyError, OSError, EOFError, zipfile.BadZipFile)


class CacheWarning(UserWarning):
    """A cached depth table was missing, corrupt or stale and is being (re)built."""


@dataclass
class ManipulatorDepthTable:
    """Compact M_DM over a grid for one camera. E = number of stored (cell, pixel) pairs.

    cell_offsets (N+1,) int64; pixel, front_mm, back_mm (E,) uint16, cell-major;
    full_view (N,) bool: the whole arm projects inside the image in that cell;
    pixel_offsets (P+1,) int64; pm_cell (E,) uint32, pm_back_mm (E,) uint16: pixel-major,
    far-side depth descending within each pixel.
    """

    camera: PinholeCamera
    grid: CSpaceGrid
    cell_offsets: np.ndarray
    pixel: np.ndarray
    front_mm: np.ndarray
    back_mm: np.ndarray
    full_view: np.ndarray
    pixel_offsets: np.ndarray
    pm_cell: np.ndarray
    pm_back_mm: np.ndarray

    def __post_init__(self) -> None:
        # pixel-major search keys, sorted: pixel * 2^16 + (65535 - far-side depth in mm)
        pm_pixel = np.repeat(np.arange(self.camera.n_pixels, dtype=np.uint32), np.diff(self.pixel_offsets))
        self.pm_key = (pm_pixel << np.uint32(16)) + (np.uint32(65535) - self.pm_back_mm.astype(np.uint32))
        for name in (*_ARRAYS, "pm_key"):  # shared between envs: never written after load
            getattr(self, name).setflags(write=False)

    @property
    def n_entries(self) -> int:
        return int(self.pixel.shape[0])

    @property
    def nbytes(self) -> int:
        return int(sum(getattr(self, name).nbytes for name in _ARRAYS))

    def far_side_m(self, cell: int) -> np.ndarray:
        """The grown arm's far side (P,) in m at one cell, -inf where it covers no pixel."""
        a, b = self.cell_offsets[cell], self.cell_offsets[cell + 1]
        out = np.full(self.camera.n_pixels, -np.inf)
        out[self.pixel[a:b]] = self.back_mm[a:b] * 1e-3
        return out

    def near_side_m(self, cell: int) -> np.ndarray:
        """The grown arm's near side (P,) in m at one cell, +inf where it covers no pixel."""
        a, b = self.cell_offsets[cell], self.cell_offsets[cell + 1]
        out = np.full(self.camera.n_pixels, np.inf)
        out[self.pixel[a:b]] = self.front_mm[a:b] * 1e-3
        return out

    def depth_maps(self, cell: int) -> tuple[np.ndarray, np.ndarray]:
        """Dense (near side, far side) depth maps (H, W) of one cell, +inf where no arm."""
        a, b = self.cell_offsets[cell], self.cell_offsets[cell + 1]
        front = np.full(self.camera.n_pixels, np.inf, dtype=np.float32)
        back = np.full(self.camera.n_pixels, np.inf, dtype=np.float32)
        front[self.pixel[a:b]] = self.front_mm[a:b] * 1e-3
        back[self.pixel[a:b]] = self.back_mm[a:b] * 1e-3
        shape = (self.camera.height_px, self.camera.width_px)
        return front.reshape(shape), back.reshape(shape)


def table_key(kin: ArmKinematics, camera: PinholeCamera, grid: CSpaceGrid, grow_m: float) -> dict:
    """Everything the table depends on."""
    return {
        "format": FORMAT_VERSION,
        "grow_m": round(float(grow_m), 9),
        "arm": {
            "base_height_m": kin.base_height_m,
            "upper_arm_m": kin.upper_arm_m,
            "forearm_m": kin.forearm_m,
            "radius_m": kin.radius_m[list(MOVING_CAPSULES)].tolist(),
        },
        "camera": camera.key(),
        "grid": grid.key(),
    }


def key_digest(key: dict) -> str:
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:20]


def inflation_m(kin: ArmKinematics, camera: PinholeCamera, grid: CSpaceGrid, margin_m: float) -> float:
    """How much the table grows the arm's capsules (m): the margin, plus half a pixel
    diagonal at the arm's farthest depth, so that an obstacle within the margin of the arm
    shares at least one pixel ray with the grown arm (pixel rays sample the image only at
    pixel centres; without growth a small contact can fall between them)."""
    pts = kin.points(grid.cells())
    depth = max(float(camera.project(pts[k])[2].max()) for k in ("elbow", "tip"))
    return margin_m + camera.pixel_footprint_m(depth) * np.sqrt(2.0) / 2.0


def build_table(
    kin: ArmKinematics,
    camera: PinholeCamera,
    grid: CSpaceGrid,
    grow_m: float = 0.0,
    chunk_cells: int = 128,
    progress: bool = True,
) -> ManipulatorDepthTable:
    """Ray-cast the arm's moving capsules, grown by grow_m, in every grid cell (progress
    bar on stderr)."""
    dirs = camera.ray_directions()
    origin = np.asarray(camera.position_m, float)
    cells = grid.cells()
    n = grid.n_cells
    counts = np.zeros(n, dtype=np.int64)
    pix_parts, front_parts, back_parts = [], [], []
    full_view = np.zeros(n, dtype=bool)
    limit_mm = 65535
    for start in tqdm(range(0, n, chunk_cells), desc="M_DM table", unit="chunk", disable=not progress, leave=False):
        q = cells[start : start + chunk_cells]
        caps = kin.capsules(q)
        front = np.full((q.shape[0], camera.n_pixels), np.inf)
        back = np.full((q.shape[0], camera.n_pixels), -np.inf)
        for link in MOVING_CAPSULES:
            f, b = ray_capsule_interval(origin, dirs, caps.p0[:, link], caps.p1[:, link], float(caps.radius_m[link]) + grow_m)
            front, back = np.minimum(front, f), np.maximum(back, b)
        hit = np.isfinite(front) & (back > camera.near_m) & (front < camera.far_m)
        rows, pix = np.nonzero(hit)
        counts[start : start + q.shape[0]] = np.bincount(rows, minlength=q.shape[0])
        pix_parts.append(pix.astype(np.uint16))
        f_mm = np.floor(np.clip(front[rows, pix], camera.near_m, camera.far_m) * 1000.0)
        b_mm = np.ceil(np.clip(back[rows, pix], camera.near_m, camera.far_m) * 1000.0)
        front_parts.append(np.clip(f_mm, 0, limit_mm).astype(np.uint16))
        back_parts.append(np.clip(b_mm, 0, limit_mm).astype(np.uint16))
        full_view[start : start + q.shape[0]] = _fully_in_view(kin, camera, q)
    cell_offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    pixel = np.concatenate(pix_parts) if pix_parts else np.empty(0, np.uint16)
    front_mm = np.concatenate(front_parts) if front_parts else np.empty(0, np.uint16)
    back_mm = np.concatenate(back_parts) if back_parts else np.empty(0, np.uint16)
    entry_cell = np.repeat(np.arange(n, dtype=np.int64), counts)
    order = np.lexsort((-back_mm.astype(np.int64), pixel))
    pixel_counts = np.bincount(pixel, minlength=camera.n_pixels)
    return ManipulatorDepthTable(
        camera=camera,
        grid=grid,
        cell_offsets=cell_offsets,
        pixel=pixel,
        front_mm=front_mm,
        back_mm=back_mm,
        full_view=full_view,
        pixel_offsets=np.concatenate([[0], np.cumsum(pixel_counts)]).astype(np.int64),
        pm_cell=entry_cell[order].astype(np.uint32),
        pm_back_mm=back_mm[order],
    )


def arm_sides_m(
    kin: ArmKinematics,
    camera: PinholeCamera,
    q_rad: np.ndarray,
    grow_m: float = 0.0,
    moving: bool = True,
    pixels: np.ndarray | None = None,
    fixed_sides_m: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Near and far side (P,) each, in m, of the whole arm (column and yaw housing
    included) at q, its capsules grown by grow_m; only the parts that do not move if not
    `moving`; +inf / -inf where it covers no pixel, and outside `pixels` (flat indices; all
    pixels if None).

    fixed_sides_m: this function's result for every pixel with moving=False at the same
    growth, if the caller keeps it; its pixels are then read, not cast again."""
    caps = kin.capsules(np.asarray(q_rad, float)[None])
    rays = camera.ray_directions() if pixels is None else camera.ray_directions()[pixels]
    origin = np.asarray(camera.position_m, float)
    read_fixed = fixed_sides_m is not None
    if read_fixed:
        front, back = ((side.copy() if pixels is None else side[pixels]) for side in fixed_sides_m)
    else:
        front, back = np.full(len(rays), np.inf), np.full(len(rays), -np.inf)
    for part in range(caps.p0.shape[1]):
        if (part in MOVING_CAPSULES and not moving) or (part not in MOVING_CAPSULES and read_fixed):
            continue
        f, b = ray_capsule_interval(origin, rays, caps.p0[:, part], caps.p1[:, part], float(caps.radius_m[part]) + grow_m)
        front, back = np.minimum(front, f[0]), np.maximum(back, b[0])
    if pixels is None:
        return front, back
    full_front, full_back = np.full(camera.n_pixels, np.inf), np.full(camera.n_pixels, -np.inf)
    full_front[pixels], full_back[pixels] = front, back
    return full_front, full_back


def _fully_in_view(kin: ArmKinematics, camera: PinholeCamera, q: np.ndarray) -> np.ndarray:
    """Whether shoulder, elbow and tip of each q (C, 3) project inside the image."""
    pts = kin.points(q)
    stacked = np.stack([pts["shoulder"], pts["elbow"], pts["tip"]], axis=1)
    row, col, depth = camera.project(stacked)
    inside = (
        (row >= 0)
        & (row <= camera.height_px - 1)
        & (col >= 0)
        & (col <= camera.width_px - 1)
        & (depth > camera.near_m)
        & (depth < camera.far_m)
    )
    return inside.all(axis=1)


def save_table(table: ManipulatorDepthTable, path: Path, key: dict) -> None:
    """Write atomically (softarm_env.files)."""
    with open_atomically(path, "wb") as fh:
        np.savez(fh, key_json=np.array(json.dumps(key, sort_keys=True)), **{name: getattr(table, name) for name in _ARRAYS})


def load_table(path: Path, key: dict, camera: PinholeCamera, grid: CSpaceGrid) -> ManipulatorDepthTable:
    """Load and check a cached table; raises ValueError if it is stale or inconsistent."""
    with np.load(path, allow_pickle=False) as data:
        stored_key = json.loads(str(data["key_json"]))
        if stored_key != json.loads(json.dumps(key, sort_keys=True)):
            raise ValueError("key mismatch (arm, camera or grid changed)")
        arrays = {name: data[name] for name in _ARRAYS}  # reading checks each member's CRC
    n, p = grid.n_cells, camera.n_pixels
    e = arrays["pixel"].shape[0]
    checks = [
        arrays["cell_offsets"].shape == (n + 1,),
        arrays["pixel_offsets"].shape == (p + 1,),
        arrays["full_view"].shape == (n,),
        all(arrays[k].shape == (e,) for k in ("front_mm", "back_mm", "pm_cell", "pm_back_mm")),
        e == 0 or (int(arrays["cell_offsets"][-1]) == e and int(arrays["pixel_offsets"][-1]) == e),
        e == 0 or (int(arrays["pixel"].max()) < p and int(arrays["pm_cell"].max()) < n),
        bool(np.all(np.diff(arrays["cell_offsets"]) >= 0)),
        bool(np.all(arrays["back_mm"] >= arrays["front_mm"])),
    ]
    if not all(checks):
        raise ValueError("arrays are inconsistent")
    return ManipulatorDepthTable(camera=camera, grid=grid, **arrays)


def default_cache_dir() -> Path:
    env = os.environ.get("SOFTARM_HRC_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "softarm-hrc"


# Tables in use in this process, shared read-only by every env that needs the same one
# (freed when the last env using a table is closed and collected).
_IN_USE: weakref.WeakValueDictionary[tuple, ManipulatorDepthTable] = weakref.WeakValueDictionary()


def load_or_build_table(
    kin: ArmKinematics,
    camera: PinholeCamera,
    grid: CSpaceGrid,
    grow_m: float,
    cache_dir: str | os.PathLike | None = None,
    progress: bool = True,
) -> tuple[ManipulatorDepthTable, Path]:
    """The cached table for (arm, camera, grid, growth), built and stored if missing or bad.

    A table already loaded in this process from the same, unchanged file is reused."""
    key = table_key(kin, camera, grid, grow_m)
    folder = Path(cache_dir) if cache_dir else default_cache_dir()
    path = folder / f"mdm_{key_digest(key)}.npz"
    if path.exists():
        stat = path.stat()
        memo_key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size)
        table = _IN_USE.get(memo_key)
        if table is not None:
            return table, path
        try:
            table = load_table(path, key, camera, grid)
            _IN_USE[memo_key] = table
            return table, path
        except UNUSABLE_CACHE_ERRORS as exc:
            warnings.warn(f"depth table cache {path} is unusable ({exc}); rebuilding it", CacheWarning, stacklevel=2)
    else:
        warnings.warn(
            f"no cached depth table at {path}; building it (once for this arm, camera and grid)", CacheWarning, stacklevel=2
        )
    problem = unwritable(folder)  # checked before the build, not after it
    if problem:
        warnings.warn(
            f"depth table cache folder {folder} is not writable ({problem}); the table is kept in "
            "memory only (built once per process; set perception.cache_dir or "
            "$SOFTARM_HRC_CACHE to a writable folder)",
            CacheWarning,
            stacklevel=2,
        )
    memo = ("memory", key_digest(key))
    if problem and memo in _IN_USE:  # built already in this process
        return _IN_USE[memo], path
    table = build_table(kin, camera, grid, grow_m, progress=progress)
    if not problem:
        try:
            save_table(table, path, key)
        except OSError as exc:  # the folder became unwritable (disk full, permissions)
            problem = f"{type(exc).__name__}: {exc}"
            warnings.warn(
                f"could not write the depth table to {path} ({problem}); it is kept in memory only", CacheWarning, stacklevel=2
            )
    if problem:
        _IN_USE[memo] = table
    return table, path


def unwritable(folder: Path) -> str:
    """Why files cannot be written in `folder` (created if missing), or "" if they can."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        return f"{type(exc).__name__}: {exc.strerror or exc}"
    return ""
