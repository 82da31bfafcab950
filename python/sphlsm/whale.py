"""A minke whale as a lattice body: an analytic shape (a body of revolution
with flukes and flippers), filled with the cubic lattice of spacing L, its
particles given one of three tissues by depth below the skin (the seed's
skin, blubber and bone/muscle core), and the Cubic-II connections.

Shape (simplified; documented in doc/whale.md):
* body of revolution about x, length `length` from the snout (x = 0); radius
  R(s) = R_max g(s), s = x/length, g = (s/s_m)^a ((1 - s)/(1 - s_m))^b with
  its maximum 1 at s_m = 1/3 (the girth is largest about a third of the
  length from the snout: a/(a + b) = 1/3), a = 0.6 (a blunt head), b = 1.2 (the tapering tail
  stock), but at least 0.015 length (the tail stock that carries the
  flukes) up to s = 0.985; R_max from the mass M = 49.6 L^2.31 kg of a minke
  whale of that length at the mean tissue density;
* flukes: a flat ellipsoid across the tail (span 0.26 length, chord 0.06
  length, thickness 0.015 length) centred at s = 0.97;
* flippers: two flat ellipsoids (length 0.13, width 0.035, thickness 0.012
  of the body length) from the flanks at s = 0.28, swept back and down.
Inside the shape: for the body, R(s) above the distance from the axis; for
the appendages, inside their ellipsoids.  The depth of a lattice particle
below the surface comes from the lattice itself (see build).
"""

import math

import numpy as np

# Published minke tissue thicknesses (m): skin, blubber; the rest is the core
SKIN, BLUBBER = 0.003, 0.033
S_MAX, A_HEAD, B_TAIL = 1.0 / 3.0, 0.6, 1.2    # the maximum of s^a (1 - s)^b is at a / (a + b) = 1/3


def minke_mass(length):
    """Body mass (kg) from length (m): M = 49.6 L^2.31 (minke whales)."""
    return 49.6 * length ** 2.31


def profile(s):
    """Radius over the largest radius along the body, s = x / length in [0, 1]."""
    s = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
    return (s / S_MAX) ** A_HEAD * ((1.0 - s) / (1.0 - S_MAX)) ** B_TAIL


def max_radius(length, density=1000.0):
    """R_max such that the body of revolution holds the mass minke_mass(length) at `density`."""
    s = np.linspace(0.0, 1.0, 20001)
    g2 = profile(s) ** 2
    integral = float(np.sum(0.5 * (g2[1:] + g2[:-1]) * np.diff(s)))
    return math.sqrt(minke_mass(length) / density / (math.pi * length * integral))


def _ellipsoid_depth(p, centre, axes, semi):
    """Depth inside an ellipsoid with orthonormal `axes` (rows) and semi-axes `semi`,
    the last axis its thickness: how far inside along the thickness; -inf outside."""
    q = (p - centre) @ axes.T / semi
    inside = (q ** 2).sum(axis=1) <= 1.0
    half = semi[2] * np.sqrt(np.clip(1.0 - q[:, 0] ** 2 - q[:, 1] ** 2, 0.0, None))
    return np.where(inside, half - np.abs(q[:, 2] * semi[2]), -np.inf)


def _rotation(yaw, pitch):
    """Rows: the ellipsoid's length, width and thickness directions."""
    cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
    u = np.array([cy * cp, sy * cp, sp])
    w = np.array([-sp * cy, -sp * sy, cp])
    return np.array([u, np.cross(w, u), w])


def shapes(length, min_half=0.0):
    """The appendages: (centre, axes, semi-axes) of the flukes and both flippers, their half-thickness at
    least min_half (so that a coarse lattice keeps them: build() asks for one spacing)."""
    out = [(np.array([0.97 * length, 0.0, 0.0]), np.eye(3)[[0, 1, 2]],
            np.array([0.03 * length, 0.13 * length, max(0.0075 * length, min_half)]))]
    r = max_radius(length)
    for side in (1.0, -1.0):
        centre = np.array([0.28 * length + 0.03 * length, side * (0.85 * r + 0.05 * length), -0.45 * r])
        out.append((centre, _rotation(side * math.radians(-60.0), math.radians(-25.0)),
                    np.array([0.065 * length, 0.0175 * length, max(0.006 * length, min_half)])))
    return out


def depth(points, length, min_half=0.0):
    """Depth of each point below the whale's surface (m, as the shapes give it); negative or -inf outside."""
    p = np.asarray(points, dtype=float)
    s = p[:, 0] / length
    r = np.hypot(p[:, 1], p[:, 2])
    radius = np.maximum(max_radius(length) * profile(s), np.where(s <= 0.985, max(0.015 * length, min_half), 0.0))
    d = np.where((s >= 0) & (s <= 1), radius - r, -np.inf)
    for centre, axes, semi in shapes(length, min_half):
        d = np.maximum(d, _ellipsoid_depth(p, centre, axes, semi))
    return d


def tissues(d, L, skin=SKIN, blubber=BLUBBER):
    """Tissue of each particle by its depth d below the surface: 0 skin, 1 blubber, 2 core.  At a coarse
    spacing L each layer keeps at least one particle: the skin is thickened to L/2 and the blubber to L
    (a particle owns L/2 either side), as `layer_thicknesses` reports."""
    t_skin, t_blub = layer_thicknesses(L, skin, blubber)
    return np.where(d <= t_skin, 0, np.where(d <= t_skin + t_blub, 1, 2))


def layer_thicknesses(L, skin=SKIN, blubber=BLUBBER):
    """The skin and blubber thicknesses used at spacing L (thickened to keep a particle each)."""
    return max(skin, 0.5 * L), max(blubber, L)


def build(length=7.0, L=0.1):
    """Lattice sites of spacing L inside the whale: positions (n x 3, snout at x = 0, axis along x),
    tissue per particle, the Cubic-II connections (pairs i < j at L and sqrt(2) L, kind 1 or 2), and the
    depth of each particle.  Kept: the sites of the complete lattice cubes inside the shape (every
    particle belongs to a cell of the elastic model); the tail stock, flukes and flippers are thickened to 3 L where
    thinner (0.21, 0.105 and 0.084 m at 7 m: below L = 0.028 m they keep their own thickness).  Depth: the distance to the nearest site outside
    (scipy's Euclidean distance transform) less L/2, the surface lying halfway; so the particles with an
    axial neighbour missing are at depth L/2, the skin at any spacing above 6 mm."""
    from scipy.ndimage import distance_transform_edt
    from scipy.spatial import cKDTree
    reach = max(max_radius(length), 0.15 * length)
    lo = np.array([0.0, -reach, -reach])
    hi = np.array([length, reach, reach])
    axes = [np.arange(math.floor(a / L) - 1, math.ceil(b / L) + 2) * L for a, b in zip(lo, hi)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    inside = depth(grid.reshape(-1, 3), length, 1.5 * L).reshape(grid.shape[:3]) >= 0.0    # a cell across
    cube = inside[:-1, :-1, :-1].copy()
    for di, dj, dk in [(a, b, c) for a in (0, 1) for b in (0, 1) for c in (0, 1)][1:]:
        cube &= inside[di:di + inside.shape[0] - 1, dj:dj + inside.shape[1] - 1, dk:dk + inside.shape[2] - 1]
    keep = np.zeros_like(inside)
    for di, dj, dk in [(a, b, c) for a in (0, 1) for b in (0, 1) for c in (0, 1)]:
        keep[di:di + cube.shape[0], dj:dj + cube.shape[1], dk:dk + cube.shape[2]] |= cube
    d = distance_transform_edt(keep) * L - 0.5 * L
    x, d = grid[keep], d[keep]
    pairs = cKDTree(x).query_pairs(1.01 * math.sqrt(2.0) * L, output_type="ndarray")
    dist = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
    kind = np.where(dist < 1.01 * L, 1, 2)
    return x, tissues(d, L), pairs, kind, d


def write_data(path, x, tissue, pairs, kind, L, masses=(1100.0, 930.0, 1000.0), box_margin=None):
    """A LAMMPS data file (atom_style bond) of the body: atom types 1, 3, 5 for skin, blubber and core (the
    even types 2, 4, 6 are their SPH-LSM twins for fix sphlsm/interface), bond types 1 (L) and 2 (sqrt(2) L),
    per-type masses rho L^3 (fix sphlsm/solid mass lumped replaces them)."""
    from . import scene
    margin = box_margin if box_margin is not None else 2 * L
    scene.write_data(path, x.min(axis=0) - margin, x.max(axis=0) + margin, x, 2 * np.asarray(tissue) + 1, 6,
                     [masses[t // 2] * L ** 3 for t in range(6)], pairs, kind, 2,
                     "SPH-LSM minke whale (python/sphlsm/whale.py)")
