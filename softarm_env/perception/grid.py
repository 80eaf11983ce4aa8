"""The discretised C-space: a regular grid of configurations over the joint limits."""

from __future__ import annotations

from collections import OrderedDict

import numpy as np

from .kernels import grid_cells_within

# memoised cell neighbourhoods: about 5 MB at the default grid and radius (667 cells each); an
# unbounded memo grew with every cell a long run visited, to 24,087 cells x 5 kB per env process
NEIGHBOURHOOD_MEMO_CELLS = 1024


class CSpaceGrid:
    """Cell centres on a regular grid; cell index = ravel of per-joint indices (C order).

    `resolution_rad` (3,) is the requested spacing; each axis gets the whole number of
    cells that covers [lower, upper] at no more than that spacing, ends included.
    """

    def __init__(self, lower_rad: np.ndarray, upper_rad: np.ndarray, resolution_rad: np.ndarray) -> None:
        self.lower_rad = np.asarray(lower_rad, float)
        self.upper_rad = np.asarray(upper_rad, float)
        span = self.upper_rad - self.lower_rad
        self.shape = tuple(int(n) for n in np.ceil(span / np.asarray(resolution_rad, float) - 1e-9) + 1)
        self.axes = [np.linspace(lo, hi, n) for lo, hi, n in zip(self.lower_rad, self.upper_rad, self.shape)]
        self.step_rad = span / (np.array(self.shape) - 1)
        self.n_cells = int(np.prod(self.shape))
        self._lower, self._step = self.lower_rad.tolist(), self.step_rad.tolist()
        self._shape_array = np.array(self.shape, dtype=np.int64)
        self._stencils: dict[float, np.ndarray] = {}  # radius -> index offsets
        self._cell_neighbourhoods: OrderedDict[tuple[int, float], np.ndarray] = OrderedDict()  # (cell, radius) -> cells

    def cells(self) -> np.ndarray:
        """All cell centres (n_cells, 3), rad."""
        mesh = np.meshgrid(*self.axes, indexing="ij")
        return np.stack([m.ravel() for m in mesh], axis=-1)

    def nearest_index(self, q: np.ndarray) -> np.ndarray:
        """Per-joint index (3,) of the cell nearest to q (clipped to the grid)."""
        idx = np.rint((np.asarray(q, float) - self.lower_rad) / self.step_rad).astype(int)
        return np.clip(idx, 0, np.array(self.shape) - 1)

    def nearest_cell(self, q: np.ndarray) -> int:
        """Flat index of the cell nearest to q (as nearest_index; in plain floats, which is
        quicker for one q, unless a coordinate is not finite or far off the grid)."""
        index = [(qj - lo) / step for qj, lo, step in zip(np.asarray(q, float).tolist(), self._lower, self._step)]
        if not all(abs(x) < 1e15 for x in index):  # NaN, inf, or beyond an exact int
            return int(np.ravel_multi_index(tuple(self.nearest_index(q)), self.shape))
        flat = 0
        for x, n in zip(index, self.shape):
            flat = flat * n + min(max(round(x), 0), n - 1)  # round: half to even, as np.rint
        return flat

    def _stencil(self, radius_rad: float) -> np.ndarray:
        """Index offsets (M, 3) of every cell that can lie within radius_rad of a point in
        the cell at offset 0 (cached per radius)."""
        cache = self._stencils
        if radius_rad not in cache:
            reach = np.ceil(radius_rad / self.step_rad + 0.5).astype(int)
            axes = [np.arange(-r, r + 1) for r in reach]
            offsets = np.stack([m.ravel() for m in np.meshgrid(*axes, indexing="ij")], axis=-1)
            gap = np.maximum(np.abs(offsets) - 0.5, 0.0) * self.step_rad
            cache[radius_rad] = offsets[np.sum(gap**2, axis=1) <= radius_rad**2 + 1e-12]
        return cache[radius_rad]

    def neighbourhood(self, q: np.ndarray, radius_rad: float) -> np.ndarray:
        """Flat indices of the cells whose centre lies within radius_rad of q (joint-space
        Euclidean norm), sorted."""
        q = np.asarray(q, float)
        return grid_cells_within(
            self.nearest_index(q),
            self._stencil(radius_rad),
            self._shape_array,
            self.lower_rad,
            self.step_rad,
            q,
            float(radius_rad**2),
        )

    def cell_neighbourhood(self, cell: int, radius_rad: float) -> np.ndarray:
        """Flat indices of the cells within radius_rad of the centre of `cell` (memoised for
        the NEIGHBOURHOOD_MEMO_CELLS most recently used cells: the online C-obstacle query
        snaps q to its cell, and an episode's arm revisits few)."""
        memo = self._cell_neighbourhoods
        key = (int(cell), float(radius_rad))
        found = memo.get(key)
        if found is not None:
            memo.move_to_end(key)
            return found
        found = memo[key] = self.neighbourhood(self.centres(np.array([cell]))[0], radius_rad)
        if len(memo) > NEIGHBOURHOOD_MEMO_CELLS:  # the least recently used goes
            memo.popitem(last=False)
        return found

    def centres(self, flat_index: np.ndarray) -> np.ndarray:
        """Cell centres (K, 3) of flat indices (K,)."""
        idx = np.stack(np.unravel_index(np.asarray(flat_index), self.shape), axis=-1)
        return self.lower_rad + idx * self.step_rad

    def key(self) -> dict:
        return {"lower_rad": self.lower_rad.tolist(), "upper_rad": self.upper_rad.tolist(), "shape": list(self.shape)}
