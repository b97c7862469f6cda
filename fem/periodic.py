"""Rotational (cyclic) periodicity: solve on one sector of a body that repeats under rotation.

A body made of ``n`` identical sectors, each the previous one rotated by ``angle = 2π/n`` about
a centre, loaded identically in every sector, has a cyclically symmetric response: scalar fields
repeat, ``T(Q x) = T(x)``, and vector fields rotate with the body, ``u(Q x) = Q u(x)``
(Q the rotation by ``angle``). On a sector mesh whose ``image`` boundary is the ``source``
boundary rotated by ``angle`` (matching nodes) this is imposed by eliminating the image dofs
(Zienkiewicz, Taylor & Zhu, *The Finite Element Method*, 7th ed., vol. 1, §9.11 "cyclic
symmetry"; the master–slave elimination of linear multipoint constraints, Cook et al.,
*Concepts and Applications of FEA*, 4th ed., §9.2):

    x = P x_r,   P = [I on the kept dofs; (1 or Q) on the image rows],
    K_r = Pᵀ K P,   f_r = Pᵀ f,

which keeps K_r symmetric positive (semi-)definite. A rigid rotation about the centre is the
only rigid motion compatible with cyclic symmetry (a translation c would need Q c = c).

Fields of the sector are evaluated anywhere on the whole body by rotating the point into the
sector, x = Qᵏ x_s: T(x) = T_s(x_s), u(x) = Qᵏ u_s(x_s), ∇u(x) = Qᵏ ∇u_s(x_s) Qᵏᵀ.

3D (tetrahedral meshes): the rotation is about the axis through ``center_m`` parallel to z,
Q = [[c, −s, 0], [s, c, 0], [0, 0, 1]], so u_x, u_y rotate and u_z is equal on the two cuts.
The cyclically symmetric rigid motions are then the rotation about that axis and the translation
along it (Q t = t and Q ω = ω only for t, ω ∥ z).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

from planetherm.errors import InputError

from .boundary import boundary_facets

__all__ = ["Periodicity", "PeriodicConstraint", "PeriodicField", "vertex_pairs",
           "rotate_tensor", "rotate_voigt"]


@dataclass(frozen=True)
class Periodicity:
    """The mesh is one sector of a body repeated by rotations of ``angle_rad``.

    Attributes
    ----------
    angle_rad : float
        Sector angle 2π/n [rad], n >= 2 an integer (e.g. one tooth pitch 2π/z).
    source, image : str
        Boundary names: the ``image`` cut is the ``source`` cut rotated by ``+angle_rad`` about
        ``center_m`` (counter-clockwise), node for node. Both must be straight radial lines
        (the sector is the wedge between them).
    center_m : (float, float)
        Rotation centre [m] (3D meshes: the rotation axis passes through it, parallel to z).
    """

    angle_rad: float
    source: str
    image: str
    center_m: tuple = (0.0, 0.0)

    def __post_init__(self):
        a = self.angle_rad
        if isinstance(a, bool) or not isinstance(a, (int, float, np.floating)) or not math.isfinite(a):
            raise InputError("Periodicity.angle_rad", a, "2π/n [rad] with n >= 2 an integer")
        n = 2 * math.pi / a if a > 0 else 0.0
        if not (n >= 2 - 1e-9 and abs(n - round(n)) < 1e-9 * n):
            raise InputError("Periodicity.angle_rad", a, "2π/n [rad] with n >= 2 an integer")
        for name in ("source", "image"):
            if not isinstance(getattr(self, name), str):
                raise InputError(f"Periodicity.{name}", getattr(self, name), "a boundary name")
        if self.source == self.image:
            raise InputError("Periodicity.image", self.image, "a boundary other than the source")
        c = tuple(float(v) for v in self.center_m)
        if len(c) != 2 or not all(map(math.isfinite, c)):
            raise InputError("Periodicity.center_m", self.center_m, "two finite numbers [m]")
        object.__setattr__(self, "center_m", c)

    @property
    def n_sectors(self) -> int:
        """Number of sectors of the whole body, 2π / angle."""
        return int(round(2 * math.pi / self.angle_rad))


def _rotation(angle, dim=2):
    """Rotation by ``angle`` about the z axis, (dim, dim)."""
    c, s = np.cos(angle), np.sin(angle)
    Q = np.eye(dim)
    Q[:2, :2] = [[c, -s], [s, c]]
    return Q


def _rotate_points(x, angle, center):
    """Points (dim, N) rotated by ``angle`` about the axis through ``center`` (x, y) ∥ z."""
    c = np.zeros((x.shape[0], 1))
    c[:2, 0] = center
    return _rotation(angle, x.shape[0]) @ (x - c) + c


def vertex_pairs(mesh, periodicity: Periodicity):
    """Mesh vertices (image, source) of the two cuts, image = source rotated by the angle."""
    per = periodicity
    src = np.unique(mesh.facets[:, boundary_facets(mesh, per.source)])
    img = np.unique(mesh.facets[:, boundary_facets(mesh, per.image)])
    rot = _rotate_points(mesh.p[:, src], per.angle_rad, per.center_m)
    d, j = cKDTree(mesh.p[:, img].T).query(rot.T)
    if src.size != img.size or d.max() > 1e-9 * float(np.ptp(mesh.p, axis=1).max()):
        raise ValueError(f"periodicity: the vertices of {per.image!r} are not those of "
                         f"{per.source!r} rotated by {per.angle_rad:.6g} rad")
    return img[j], src


def rotate_voigt(s, angle):
    """Q σ Qᵀ of 3D stresses in Voigt order (xx, yy, zz, yz, xz, xy), (6, N); Q about z."""
    c, sn = np.cos(angle), np.sin(angle)
    sxx, syy, sxy = rotate_tensor(s[0], s[1], s[5], angle)
    return np.array([sxx, syy, s[2], sn * s[4] + c * s[3], c * s[4] - sn * s[3], sxy])


def rotate_tensor(sxx, syy, sxy, angle):
    """In-plane components of Q σ Qᵀ, Q the rotation by ``angle`` [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return (c * c * sxx + s * s * syy - 2 * c * s * sxy,
            s * s * sxx + c * c * syy + 2 * c * s * sxy,
            c * s * (sxx - syy) + (c * c - s * s) * sxy)


class PeriodicConstraint:
    """The elimination x = P x_r of a periodicity on one basis (scalar or 2-vector).

    Attributes
    ----------
    P : scipy.sparse.csr_matrix (n, n_r)
    kept : ndarray (n_r,)
        Full dof index of each reduced dof (every dof that is not on the image cut).
    reduced : ndarray (n,)
        Reduced index of each kept dof, -1 on the image dofs.
    image_dofs : ndarray
    """

    def __init__(self, basis, periodicity: Periodicity, components=None):
        mesh = basis.mesh
        per = periodicity
        n = basis.N
        x = basis.doflocs
        dim = x.shape[0]
        src = basis.get_dofs(facets=boundary_facets(mesh, per.source)).all()
        img = basis.get_dofs(facets=boundary_facets(mesh, per.image)).all()
        if np.intersect1d(src, img).size:
            raise ValueError(f"periodicity: boundaries {per.source!r} and {per.image!r} share dofs")
        comp = np.zeros(n, dtype=np.int64) if components is None else components
        scale = float(np.ptp(mesh.p, axis=1).max())
        Q = _rotation(per.angle_rad, dim)
        pairs = []  # per component: (image dofs, matching source dofs)
        for k in np.unique(comp[src]):
            s_k, i_k = src[comp[src] == k], img[comp[img] == k]
            if s_k.size != i_k.size:
                raise ValueError(f"periodicity: {per.source!r} has {s_k.size} dofs of component "
                                 f"{k}, {per.image!r} has {i_k.size}; the cuts must match")
            rot = _rotate_points(x[:, s_k], per.angle_rad, per.center_m)
            d, j = cKDTree(x[:, i_k].T).query(rot.T)
            if d.max() > 1e-9 * scale or np.unique(j).size != j.size:
                raise ValueError(
                    f"periodicity: the nodes of {per.image!r} are not those of {per.source!r} "
                    f"rotated by {per.angle_rad:.6g} rad (max distance {d.max():.2e} m)")
            pairs.append((i_k[j], s_k))
        self.image_dofs = np.sort(np.concatenate([p[0] for p in pairs]))
        reduced = np.full(n, -1, dtype=np.int64)
        keep = np.ones(n, dtype=bool)
        keep[self.image_dofs] = False
        self.kept = np.nonzero(keep)[0]
        reduced[self.kept] = np.arange(self.kept.size)
        self.reduced = reduced
        rows = [self.kept]
        cols = [reduced[self.kept]]
        vals = [np.ones(self.kept.size)]
        if components is None:
            i_d, s_d = pairs[0]
            rows.append(i_d), cols.append(reduced[s_d]), vals.append(np.ones(i_d.size))
        else:
            (ix, sx), *others = pairs
            # pair the y (and z) dofs with the x dofs of the same node (same location)
            src_c, img_c = [sx], [ix]
            for ic, sc in others:
                src_c.append(sc[cKDTree(x[:, sc].T).query(x[:, sx].T)[1]])
                img_c.append(ic[cKDTree(x[:, ic].T).query(x[:, ix].T)[1]])
            # u_image = Q u_source (u_z equal in 3D)
            for a in range(dim):
                for b in range(dim):
                    if Q[a, b] != 0.0:
                        rows.append(img_c[a])
                        cols.append(reduced[src_c[b]])
                        vals.append(np.full(img_c[a].size, Q[a, b]))
        rows, cols, vals = map(np.concatenate, (rows, cols, vals))
        nz = vals != 0.0
        self.P = sp.csr_matrix((vals[nz], (rows[nz], cols[nz])), shape=(n, self.kept.size))
        self.periodicity = per

    @property
    def n_reduced(self) -> int:
        return self.kept.size

    def reduce_matrix(self, A):
        """Pᵀ A P (CSR)."""
        P = self.P
        return (P.T @ (A @ P)).tocsr()

    def reduce_vector(self, b):
        """Pᵀ b."""
        return self.P.T @ b

    def expand(self, x_r):
        """P x_r: the full sector dofs of a reduced vector."""
        return self.P @ x_r

    def reduce_fixed(self, dofs, values):
        """Dirichlet data in reduced numbering.

        Fixed image dofs are dropped (their values follow from the source dofs); raises if the
        prescribed values there contradict the periodicity.
        """
        dofs = np.asarray(dofs, dtype=np.int64)
        values = np.asarray(values, dtype=float)
        red = self.reduced[dofs]
        on_img = red < 0
        if on_img.any():
            x = np.zeros(self.P.shape[0])
            x[dofs] = values
            mapped = self.P[dofs[on_img]]
            # every source dof of a fixed image dof must be fixed, with consistent values
            fixed_red = np.zeros(self.n_reduced, dtype=bool)
            fixed_red[red[~on_img]] = True
            used = np.unique(mapped.indices)
            x_r = np.zeros(self.n_reduced)
            x_r[red[~on_img]] = values[~on_img]
            implied = mapped @ x_r
            tol = 1e-12 * max(1.0, float(np.abs(values).max()))
            if not fixed_red[used].all() or np.abs(implied - values[on_img]).max() > tol:
                raise ValueError(
                    f"periodicity: prescribed values on {self.periodicity.image!r} do not follow "
                    f"from those on {self.periodicity.source!r} by the rotation; prescribe them on "
                    "both cuts consistently or on neither")
        return red[~on_img], values[~on_img]


class PeriodicField:
    """A sector field evaluated anywhere on the whole body (module docstring).

    Same interface as :class:`planetherm.fem.points.FEField` (``values``, ``gradients``,
    ``values_and_gradients``; ``on_element_vertices`` stays on the sector).
    """

    def __init__(self, field, periodicity: Periodicity, vector: bool, mesh):
        self.field = field
        self.basis = field.basis
        self.dofs = field.dofs
        self.locator = field.locator
        self.periodicity = periodicity
        self.vector = vector
        c = np.asarray(periodicity.center_m)
        self.dim = mesh.p.shape[0]
        nodes = np.unique(mesh.facets[:, boundary_facets(mesh, periodicity.source)])
        ang = np.arctan2(mesh.p[1, nodes] - c[1], mesh.p[0, nodes] - c[0])
        mean = float(np.angle(np.mean(np.exp(1j * ang))))
        spread = float(np.max(np.abs(np.angle(np.exp(1j * (ang - mean))))))
        if spread > 1e-9:
            raise ValueError(f"periodicity: boundary {periodicity.source!r} is not a radial line "
                             f"through the centre (polar angles spread {spread:.2e} rad)")
        self.start = mean  # the sector is start <= θ < start + angle

    def _to_sector(self, points):
        x = np.asarray(points, dtype=float)
        dim = self.dim
        if x.ndim == 1 and x.shape[0] == dim:
            x = x[:, None]
        if x.ndim != 2 or x.shape[0] != dim:
            raise ValueError(f"points must have shape ({dim}, N); got {x.shape}")
        c = np.asarray(self.periodicity.center_m)[:, None]
        d = x[:2] - c
        phi = np.arctan2(d[1], d[0])
        k = np.floor((phi - self.start) / self.periodicity.angle_rad)
        a = k * self.periodicity.angle_rad
        cs, sn = np.cos(a), np.sin(a)
        xs = np.vstack((cs * d[0] + sn * d[1], -sn * d[0] + cs * d[1])) + c
        if dim == 3:
            xs = np.vstack((xs, x[2:]))
        return xs, cs, sn

    @staticmethod
    def _rotate_vectors(v, cs, sn):
        """Q v for vectors (dim, …) (the z component, if any, unchanged)."""
        return np.concatenate((np.stack((cs * v[0] - sn * v[1], sn * v[0] + cs * v[1])), v[2:]))

    def _rotate_gradients(self, g, cs, sn):
        if not self.vector:
            return self._rotate_vectors(g, cs, sn)
        # Q G Qᵀ: rotate the rows (components), then the columns (derivatives)
        rows = self._rotate_vectors(g, cs, sn)
        return np.stack([self._rotate_vectors(rows[i], cs, sn) for i in range(self.dim)], axis=0)

    def values(self, points, outside: str = "nearest"):
        xs, cs, sn = self._to_sector(points)
        v = self.field.values(xs, outside=outside)
        return self._rotate_vectors(v, cs, sn) if self.vector else v

    def gradients(self, points, outside: str = "nearest"):
        xs, cs, sn = self._to_sector(points)
        return self._rotate_gradients(self.field.gradients(xs, outside=outside), cs, sn)

    def values_and_gradients(self, points, outside: str = "nearest"):
        xs, cs, sn = self._to_sector(points)
        v, g = self.field.values_and_gradients(xs, outside=outside)
        if self.vector:
            v = self._rotate_vectors(v, cs, sn)
        return v, self._rotate_gradients(g, cs, sn)

    def on_element_vertices(self):
        return self.field.on_element_vertices()
