"""Generated meshes of the head: lid shells, teeth arches, and the cranium that closes the head behind the face."""

import numpy as np

CM = 0.01
HEAD_CENTER = np.array([0.0, 0.5, -4.5]) * CM
HEAD_RADII = np.array([7.9, 10.0, 9.5]) * CM


def sphere_patch(radius: float, elev: tuple[float, float], azim: tuple[float, float], n: int = 10) -> tuple:
    """A double-sided spherical patch (lid shell) around the origin; angles in radians.

    Elevation is measured up from the horizontal +z direction, azimuth from +z towards +x.
    Returns (vertices (k, 3), faces (m, 3)).
    """
    th = np.linspace(elev[0], elev[1], n)
    ph = np.linspace(azim[0], azim[1], 2 * n)
    verts = [
        (radius * np.cos(t) * np.sin(p), radius * np.sin(t), radius * np.cos(t) * np.cos(p)) for t in th for p in ph
    ]
    faces = []
    w = len(ph)
    for i in range(n - 1):
        for j in range(w - 1):
            a, b, c, d = i * w + j, i * w + j + 1, (i + 1) * w + j, (i + 1) * w + j + 1
            faces += [(a, b, d), (a, d, c), (a, d, b), (a, c, d)]
    return np.array(verts), np.array(faces)


def teeth_arch(front_z: float, y: tuple[float, float], half_width: float, depth: float, n: int = 12) -> tuple:
    """A curved band of teeth (closed box swept along an arch), metres. Returns (vertices, faces)."""
    phi = np.linspace(-1.0, 1.0, n)
    xs = half_width * np.sin(phi)
    zs = front_z - depth * (1 - np.cos(phi)) / (1 - np.cos(1.0))
    thick = 0.003
    verts = []
    for x, z, p in zip(xs, zs, phi, strict=True):
        nx, nz = np.sin(p), np.cos(p)
        for yy in y:
            verts.append((x, yy, z))
            verts.append((x - thick * nx, yy, z - thick * nz))
    verts = np.array(verts)
    faces = []
    for k in range(n - 1):
        a = 4 * k
        b = a + 4
        # order per station: (top front, top back, bottom front, bottom back)
        tf, tb, bf, bb = a, a + 1, a + 2, a + 3
        tf2, tb2, bf2, bb2 = b, b + 1, b + 2, b + 3
        faces += [(tf, bf, bf2), (tf, bf2, tf2), (tb, tb2, bb2), (tb, bb2, bb)]
        faces += [(tf, tf2, tb2), (tf, tb2, tb), (bf, bb, bb2), (bf, bb2, bf2)]
    faces += [
        (0, 1, 3),
        (0, 3, 2),
        (4 * (n - 1), 4 * (n - 1) + 2, 4 * (n - 1) + 3),
        (4 * (n - 1), 4 * (n - 1) + 3, 4 * (n - 1) + 1),
    ]
    return verts, np.array(faces)


def _slerp(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    omega = np.arccos(np.clip(a @ b, -1.0, 1.0))
    if omega < 1e-6:
        return a
    return (np.sin((1 - t) * omega) * a + np.sin(t * omega) * b) / np.sin(omega)


def head_shell(ring: np.ndarray, *, rows: int = 10, inset: float = 0.0008) -> tuple[np.ndarray, np.ndarray]:
    """Close the head behind the face: sweep each point of the face's outer ring back to the occiput.

    Every ring point travels along a great circle (about :data:`HEAD_CENTER`) towards the back pole
    while its distance blends into the head ellipsoid (:data:`HEAD_RADII`). The first row sits
    ``inset`` metres inside the skin's edge so there is no visible seam. Returns a double-sided mesh
    (vertices (k, 3) metres, faces (m, 3)).
    """
    back = np.array([0.0, 0.0, -1.0])
    n = len(ring)
    verts = []
    for k in range(rows):
        t = k / rows
        w = min(1.0, t / 0.4)
        w = w * w * (3 - 2 * w)
        for b in ring:
            d = b - HEAD_CENTER
            r0 = np.linalg.norm(d) - inset
            u = _slerp(d / np.linalg.norm(d), back, t)
            r_e = 1.0 / np.sqrt(((u / HEAD_RADII) ** 2).sum())
            verts.append(HEAD_CENTER + u * ((1 - w) * r0 + w * r_e))
    verts.append(HEAD_CENTER + back * HEAD_RADII[2])
    pole = len(verts) - 1
    faces = []
    for k in range(rows - 1):
        for i in range(n):
            a, b = k * n + i, k * n + (i + 1) % n
            c, d = a + n, b + n
            faces += [(a, b, d), (a, d, c)]
    for i in range(n):
        faces.append(((rows - 1) * n + i, (rows - 1) * n + (i + 1) % n, pole))
    faces = np.array(faces)
    return np.array(verts), np.concatenate([faces, faces[:, ::-1]])
