"""C-obstacle (condition (2) of the paper) and minimum-distance estimate from depth maps.

Each camera's frame arrives as U(x, y), the depth from which pixel (x, y)'s ray is
possibly occupied (`perception.visibility`: a seen person's surface, the start of the
unknown space behind the arm, a dropped-out pixel; +inf where the ray was seen free). A
cell q is in the C-obstacle of one camera iff the whole arm at q is not in its view, or
some pixel has an arm depth whose far side reaches U minus the margin:

    M_back(q)(x, y) >= U(x, y) - eps

(the obstacle's grey area fills every depth behind its surface). The distance estimate is
d_min(q) = min over pixels of U(x, y) - M_front(q)(x, y) (m; +inf if nothing overlaps).

Fusion of several cameras is conservative: a cell leaves the C-obstacle only where some
camera saw the whole space the arm sweeps there as free, i.e. the fused C-obstacle is the
intersection of the cameras' C-obstacles (each already counting what it cannot see).
d_min of the fusion is the largest d_min of the cameras seeing the whole arm (the
smallest where none does).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .depth_table import ManipulatorDepthTable
from .kernels import fill_d_min, fill_membership


def _ranges(starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Concatenated indices of [starts[i], ends[i]) and the segment id of each."""
    lengths = np.maximum(ends - starts, 0)
    total = int(lengths.sum())
    seg = np.repeat(np.arange(len(starts)), lengths)
    if total == 0:
        return np.empty(0, dtype=np.int64), seg
    first = np.cumsum(lengths) - lengths
    return np.repeat(starts - first, lengths) + np.arange(total), seg


@dataclass(frozen=True)
class NeighbourhoodResult:
    """Cells near q: flat indices (K,), C-obstacle membership (K,), d_min (K,) in m."""

    cells: np.ndarray
    in_obstacle: np.ndarray
    d_min_m: np.ndarray


class CObstacleMap:
    """C-obstacle queries on the latest obstacle depth frames of one or more cameras."""

    def __init__(self, tables: Sequence[ManipulatorDepthTable], margin_m: float) -> None:
        if not tables:
            raise ValueError("CObstacleMap needs at least one depth table")
        grid = tables[0].grid
        if any(t.grid.key() != grid.key() for t in tables):
            raise ValueError("all depth tables must share one C-space grid")
        self.tables = list(tables)
        self.grid = grid
        self.margin_m = float(margin_m)
        self._frames = [np.full(t.camera.n_pixels, np.inf, dtype=np.float32) for t in tables]
        self._thresholds = [f.copy() for f in self._frames]   # U less the margin (float32), per camera
        self._full_view = np.stack([t.full_view for t in tables])  # (n_cams, N)
        # per-frame memos per camera: membership per cell (-1 = not computed yet) and d_min
        # per cell (NaN = not computed yet); neighbourhood queries fill them cell by cell
        # through the cell-major table, full_map() through the pixel-major index
        n = grid.n_cells
        self._memo_in = [np.full(n, -1, dtype=np.int8) for _ in tables]
        self._memo_d = [np.full(n, np.nan) for _ in tables]
        self._empty = [True for _ in tables]

    def set_frames(self, obstacle_depths: Sequence[np.ndarray]) -> None:
        """New maps U, one per camera: the depth (m) from which each pixel's ray is possibly
        occupied (+inf/NaN = seen free); an O_DM of seen people is one such map."""
        if len(obstacle_depths) != len(self.tables):
            raise ValueError(f"got {len(obstacle_depths)} frames for {len(self.tables)} cameras")
        for i, (t, frame) in enumerate(zip(self.tables, obstacle_depths)):
            flat = np.asarray(frame, dtype=np.float32).reshape(-1)
            if flat.shape[0] != t.camera.n_pixels:
                raise ValueError(f"frame {i} has {flat.shape[0]} pixels; camera has {t.camera.n_pixels}")
            self._frames[i] = np.where(np.isnan(flat), np.inf, flat)
            self._thresholds[i] = self._frames[i] - self.margin_m
            self._empty[i] = not np.isfinite(self._frames[i]).any()
            self._memo_in[i].fill(-1)
            self._memo_d[i].fill(np.nan)

    # ------------------------------------------------------------------ per camera
    def _camera_full_map(self, i: int) -> np.ndarray:
        t, frame = self.tables[i], self._frames[i]
        pixels = np.flatnonzero(np.isfinite(frame))
        mask = np.zeros(self.grid.n_cells, dtype=bool)
        if pixels.size == 0 or t.n_entries == 0:
            return mask
        threshold_mm = np.clip(np.ceil((frame[pixels].astype(np.float64) - self.margin_m) * 1000.0), 0, 65535)
        limit = (pixels.astype(np.uint32) << np.uint32(16)) + (np.uint32(65535) - threshold_mm.astype(np.uint32))
        ends = np.searchsorted(t.pm_key, limit, side="right")
        idx, _ = _ranges(t.pixel_offsets[pixels], ends)
        mask[t.pm_cell[idx]] = True
        return mask

    def _camera_d_min_full(self, i: int) -> np.ndarray:
        t, frame = self.tables[i], self._frames[i]
        out = np.full(self.grid.n_cells, np.inf)
        if t.n_entries == 0:
            return out
        values = frame[t.pixel] - t.front_mm * np.float32(1e-3)
        counts = np.diff(t.cell_offsets)
        nonempty = np.flatnonzero(counts > 0)
        out[nonempty] = np.minimum.reduceat(values, t.cell_offsets[nonempty])
        return out

    def _camera_map(self, i: int) -> np.ndarray:
        """Cells where camera i's pixels say possibly occupied (pixel-major index), memoised."""
        full = self._camera_full_map(i)
        self._memo_in[i][:] = full
        return full

    def camera_map(self, i: int) -> np.ndarray:
        """Camera i's own C-obstacle over the whole grid (bool (n_cells,)), counting the
        cells where the arm is not wholly in its view."""
        return self._camera_map(i) | ~self._full_view[i]

    def _camera_membership(self, i: int, cells: np.ndarray) -> np.ndarray:
        """Camera i's C-obstacle membership of `cells` (cell-major), memoised."""
        if self._empty[i]:
            return np.zeros(len(cells), dtype=bool)
        t, memo = self.tables[i], self._memo_in[i]
        fill_membership(t.cell_offsets, t.pixel, t.back_mm, self._thresholds[i], cells, memo)
        return memo[cells] > 0

    def _camera_d_min(self, i: int, cells: np.ndarray) -> np.ndarray:
        """Camera i's d_min of `cells` (m), memoised until the next frame."""
        if self._empty[i]:
            return np.full(len(cells), np.inf)
        t, memo = self.tables[i], self._memo_d[i]
        fill_d_min(t.cell_offsets, t.pixel, t.front_mm, self._frames[i], cells, memo)
        return memo[cells]

    # ------------------------------------------------------------------ combined
    @staticmethod
    def _combine_membership(per_camera: np.ndarray, full_view: np.ndarray) -> np.ndarray:
        """(n_cams, K) -> (K,): out only where some camera sees the whole arm there and
        none of its pixels says possibly occupied."""
        return np.all(per_camera | ~full_view, axis=0)

    @staticmethod
    def _combine_d_min(d_min: np.ndarray, full_view: np.ndarray) -> np.ndarray:
        """(n_cams, K) -> (K,): the largest d_min of the cameras seeing the whole arm, else
        the smallest."""
        if len(d_min) == 1:
            return d_min[0]
        seen = full_view.any(axis=0)
        return np.where(seen, np.max(np.where(full_view, d_min, -np.inf), axis=0), d_min.min(axis=0))

    def full_map(self) -> np.ndarray:
        """C-obstacle over the whole grid: bool (n_cells,)."""
        per = np.stack([self._camera_map(i) for i in range(len(self.tables))])
        return self._combine_membership(per, self._full_view)

    def d_min_full(self) -> np.ndarray:
        """d_min over the whole grid (n_cells,), m."""
        per = np.stack([self._camera_d_min_full(i) for i in range(len(self.tables))])
        return self._combine_d_min(per, self._full_view)

    def query_cells(self, cells: np.ndarray, with_d_min: bool = True) -> NeighbourhoodResult:
        """Membership and (if with_d_min; else NaN) d_min of the given cells."""
        cells = np.asarray(cells, dtype=np.int64)
        cams = range(len(self.tables))
        full_view = self._full_view[:, cells]
        in_obs = self._combine_membership(np.stack([self._camera_membership(i, cells) for i in cams]), full_view)
        if with_d_min:
            d_min = self._combine_d_min(np.stack([self._camera_d_min(i, cells) for i in cams]), full_view)
        else:
            d_min = np.full(len(cells), np.nan)
        return NeighbourhoodResult(cells, in_obs, d_min)

    def neighbourhood(self, q: np.ndarray, radius_rad: float, snap: bool = False,
                      with_d_min: bool = True) -> NeighbourhoodResult:
        """C-obstacle membership and d_min of the cells within radius_rad of q (of the
        centre of q's cell if snap, which is memoised and cheaper)."""
        cells = (self.grid.cell_neighbourhood(self.grid.nearest_cell(q), radius_rad) if snap
                 else self.grid.neighbourhood(q, radius_rad))
        return self.query_cells(cells, with_d_min)

    @property
    def empty(self) -> bool:
        """No camera's current frame has an obstacle pixel."""
        return all(self._empty)

    def d_min_at(self, q: np.ndarray) -> float:
        """d_min (m) of the cell nearest to q (combined over cameras as in query_cells)."""
        cells = np.array([self.grid.nearest_cell(q)])
        d = np.stack([self._camera_d_min(i, cells) for i in range(len(self.tables))])
        return float(self._combine_d_min(d, self._full_view[:, cells])[0])
