"""Point location in affine tetrahedral meshes (the 3D counterpart of :class:`PointLocator`).

Same interface as :class:`planetherm.fem.points.PointLocator`: ``locate(points (3, N))`` returns
the cell of every point and its reference coordinates, testing the ``k`` elements with the nearest
centroids (KD-tree) by their barycentric coordinates; a point just outside the discrete boundary
(a flank sampled on the exact involute) is taken to the closest candidate with its barycentric
coordinates clamped onto it. :func:`locator_for` picks the 2D or the 3D locator for a mesh.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["TetLocator", "locator_for"]


def locator_for(mesh, mapping=None):
    """:class:`PointLocator` for a triangle mesh, :class:`TetLocator` for a tetrahedral one."""
    if mesh.dim() == 3:
        return TetLocator(mesh, mapping)
    from .points import PointLocator

    return PointLocator(mesh, mapping)


class TetLocator:
    """Find the element and reference coordinates of points in an affine tetrahedral mesh.

    Parameters
    ----------
    mesh : skfem.MeshTet1
    mapping : skfem mapping, optional (only kept for the interface of ``FEField``).
    candidates : int
        Nearest element centroids tested per point.
    """

    def __init__(self, mesh, mapping=None, candidates: int = 16):
        self.mesh = mesh
        self.mapping = mapping if mapping is not None else mesh._mapping()
        x = mesh.p[:, mesh.t]                       # (3, 4, ne)
        self._a = x[:, 0]
        J = np.stack([x[:, 1] - x[:, 0], x[:, 2] - x[:, 0], x[:, 3] - x[:, 0]], axis=1)  # (3,3,ne)
        self._Jinv = np.linalg.inv(np.moveaxis(J, -1, 0))  # (ne, 3, 3)
        self._tree = cKDTree(x.mean(axis=1).T)
        self._k = int(min(candidates, mesh.t.shape[1]))
        edge = np.linalg.norm(x[:, 1] - x[:, 0], axis=0)
        self._h = float(np.median(edge))

    def _reference(self, x, cells):
        return np.einsum("nij,jn->in", self._Jinv[cells], x - self._a[:, cells])

    def locate(self, points, outside: str = "nearest", max_distance: float = None):
        """``(cells (N,), X (3, N))`` for ``points`` (3, N) [m]; see the module notes.

        Points farther than ``max_distance`` (default two median edge lengths) from their
        nearest candidate raise ``ValueError`` even with ``outside="nearest"``.
        """
        if outside not in ("nearest", "raise"):
            raise ValueError(f"outside={outside!r}; allowed: 'nearest', 'raise'")
        x = np.asarray(points, dtype=float)
        if x.ndim == 1:
            x = x[:, None]
        if x.ndim != 2 or x.shape[0] != 3:
            raise ValueError(f"points must have shape (3, N); got {x.shape}")
        n = x.shape[1]
        best_score = np.full(n, -np.inf)
        best_cell = np.zeros(n, dtype=np.int64)
        best_X = np.zeros((3, n))
        # the k nearest centroids first; points not inside any of them (elements long across the
        # layers, e.g. one layer over the face width, have far centroids) get 8x more
        todo_all, k, first = np.arange(n), self._k, 0
        for _ in range(2):
            _, cand = self._tree.query(x[:, todo_all].T, k=k)
            cand = np.asarray(cand).reshape(todo_all.size, k)
            if first == 0:
                best_cell[todo_all] = cand[:, 0]
            for j in range(first, k):
                sub = np.nonzero(best_score[todo_all] < -1e-10)[0]
                if not sub.size:
                    break
                todo, c = todo_all[sub], cand[sub, j]
                X = self._reference(x[:, todo], c)
                score = np.minimum(1.0 - X.sum(axis=0), X.min(axis=0))
                better = score > best_score[todo]
                idx = todo[better]
                best_score[idx], best_cell[idx], best_X[:, idx] = score[better], c[better], X[:, better]
            todo_all = np.nonzero(best_score < -1e-10)[0]
            first, k = k, int(min(8 * k, self.mesh.t.shape[1]))
            if not todo_all.size or first >= k:
                break
        out = np.nonzero(best_score < -1e-10)[0]
        if out.size:
            if outside == "raise":
                raise ValueError(f"{out.size} point(s) lie outside the mesh, first at "
                                 f"x = {x[:, out[0]].tolist()} m")
            lam = np.vstack([1.0 - best_X[:, out].sum(axis=0), best_X[:, out]])
            lam = np.clip(lam, 0.0, None)
            lam /= lam.sum(axis=0)
            best_X[:, out] = lam[1:]
            t = self.mesh.t[:, best_cell[out]]
            xc = np.einsum("kn,ikn->in", lam, self.mesh.p[:, t])
            dist = np.linalg.norm(xc - x[:, out], axis=0)
            limit = 2.0 * self._h if max_distance is None else max_distance
            if np.any(dist > limit):
                k = out[np.argmax(dist)]
                raise ValueError(f"{int(np.sum(dist > limit))} point(s) lie farther than "
                                 f"{limit:.3g} m from the mesh, first at x = {x[:, k].tolist()} m")
        return best_cell, best_X
