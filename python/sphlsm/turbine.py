"""A three-blade horizontal-axis tidal-turbine rotor as boundary particles.

Simplified (documented in doc/whale-turbine.md): the rotor turns about the x
axis through the origin, the hub is a cylinder along x with a hemispherical
nose upstream (-x), and each blade is a straight, twisted, tapered blade of
elliptical cross-section from the hub to the tip:
* chord c(r) tapering linearly from `root_chord` at the hub to `tip_chord`;
* twist beta(r), the angle of the chord out of the rotor plane, from
  `root_twist` at the hub to `tip_twist` at the tip (linear: a real blade
  follows the inflow angle atan(U/(omega r)), which this brackets for tip
  speed ratios of 4-6);
* thickness 0.25 c at the root to 0.12 c at the tip, but at least
  `min_layers` particle spacings, so that the fluid meets a wall of several
  layers of boundary particles (DualSPHysics' dynamic boundaries need it).
Blade k points along (0, -sin theta_k, cos theta_k), theta_k = phase + 2 pi k / n
(a rotation by theta_k about +x of the z axis); turning at omega > 0 about +x it moves along
-y when it points up.  Particles are placed on each part's own grid of
spacing dp and thinned where parts overlap (no two closer than 0.6 dp)."""

import math

import numpy as np

RADIUS = 9.0        # m: the rotor's tip radius (18 m across)


def blade_direction(theta):
    """Unit vector along a blade at angle theta (a rotation about +x of the z axis)."""
    return np.array([0.0, -math.sin(theta), math.cos(theta)])


def _blade(dp, radius, hub_radius, root_chord, tip_chord, root_twist, tip_twist, min_layers, r_min=None):
    """Particles of one blade pointing along +z (its motion at omega > 0 about +x: -y)."""
    r = np.arange(hub_radius if r_min is None else r_min, radius + 1e-9, dp)
    pts = []
    for rk in r:
        f = (rk - hub_radius) / (radius - hub_radius)
        c = root_chord + f * (tip_chord - root_chord)
        t = max((0.25 + f * (0.12 - 0.25)) * c, min_layers * dp)
        beta = math.radians(root_twist + f * (tip_twist - root_twist))
        # chordwise along the motion (-y) tilted by beta towards -x (the leading edge forward and upstream)
        ec = np.array([-math.sin(beta), -math.cos(beta), 0.0])
        et = np.array([math.cos(beta), -math.sin(beta), 0.0])
        a = np.arange(-0.5 * c, 0.5 * c + 1e-9, dp)
        b = np.arange(-0.5 * t, 0.5 * t + 1e-9, dp)
        A, B = np.meshgrid(a - a.mean(), b - b.mean(), indexing="ij")
        keep = (A / (0.5 * c + 0.5 * dp)) ** 2 + (B / (0.5 * t + 0.5 * dp)) ** 2 <= 1.0
        sec = A[keep, None] * ec + B[keep, None] * et
        sec[:, 2] += rk
        pts.append(sec)
    return np.concatenate(pts)


def _hub(dp, hub_radius, hub_length, layers):
    """A shell `layers` spacings thick of a cylinder along x (x in [-hub_length/2, hub_length/2]) with a
    hemispherical nose at -x."""
    lo = np.array([-0.5 * hub_length - hub_radius, -hub_radius, -hub_radius])
    hi = np.array([0.5 * hub_length, hub_radius, hub_radius])
    axes = [np.arange(a, b + 1e-9, dp) for a, b in zip(lo, hi)]
    g = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    rho = np.hypot(g[:, 1], g[:, 2])
    nose = np.minimum(g[:, 0] + 0.5 * hub_length, 0.0)      # distance ahead of the cylinder
    depth = np.minimum(hub_radius - np.hypot(rho, nose), 0.5 * hub_length - g[:, 0])
    return g[(depth >= 0.0) & (depth < layers * dp)]


def rotor(dp, radius=RADIUS, hub_radius=1.0, hub_length=3.0, blades=3, phase=0.0, root_chord=1.6, tip_chord=0.6,
          root_twist=20.0, tip_twist=4.0, min_layers=3, r_min=None):
    """Boundary-particle positions (n x 3) of the rotor and the blade index of each (-1 for the hub).
    r_min: build the blades only from that radius out (a scene whose fluid is far from the hub)."""
    from scipy.spatial import cKDTree
    parts, owner = [], []
    if r_min is None or r_min <= hub_radius:
        hub = _hub(dp, hub_radius, hub_length, min_layers)
        parts.append(hub)
        owner.append(np.full(len(hub), -1))
    one = _blade(dp, radius, hub_radius, root_chord, tip_chord, root_twist, tip_twist, min_layers, r_min)
    for k in range(blades):
        theta = phase + 2.0 * math.pi * k / blades
        c, s = math.cos(theta), math.sin(theta)
        rot = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
        parts.append(one @ rot.T)
        owner.append(np.full(len(one), k))
    x, owner = np.concatenate(parts), np.concatenate(owner)
    close = cKDTree(x).query_pairs(0.6 * dp, output_type="ndarray")
    keep = np.ones(len(x), dtype=bool)
    keep[np.unique(close[:, 1])] = False
    return x[keep], owner[keep]
