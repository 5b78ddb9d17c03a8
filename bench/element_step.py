#!/usr/bin/env python3
"""The FE element step against the exact bound: a side study behind fem/solid.cc's step.

For one mean-dilatation Q1 element (deviatoric stress at the 2^dim Gauss points, one pressure per
element from the mean dilatation; plane strain in 2D) with row-sum lumped mass, omega_max is the
largest eigenvalue of M^-1/2 K M^-1/2; the leapfrog is stable for dt < 2 / omega_max, and by
Irons and Treharne's theorem the element bound holds for any mesh of such elements. The code's
step length is the larger of two:
  - l = V / (sqrt(dim) x the largest face), times sqrt(smallest / mean nodal mass share);
  - 2 c_L / omega_s, omega_s^2 = K b.M^-1 b / V + (4/3) G sum_q dV_q sum_a |grad N_a(q)|^2 / m_a
    (b_a = int grad N_a dV): the mean dilatation's frequency exactly, plus a bound of the
    deviatoric one (Weyl: the largest eigenvalue of a sum is at most the sum of the largest).
This prints the largest ratio step / (2 / omega_max) over random convex elements for the first
length with equal nodal masses (a mesh that starts as a grid of parallelograms), with the true
lumped masses, with the mass factor, for the second length, and for the step taken (the larger);
then both lengths on rectangles and boxes flattened in one direction. A ratio over 1 is an
unstable step at CFL 1.

usage: /usr/bin/python3 bench/element_step.py [QUADS [HEXES]]   (defaults 60000, 6000)
"""
import itertools
import sys

import numpy as np

RHO = 7850.0
K = RHO * 3630.0**2  # iron's bulk modulus, rho c0^2
GAUSS = 1.0 / np.sqrt(3.0)


def reference_nodes(dim):
    """Q1 reference nodes on [-1, 1]^dim, lexicographic (x fastest, as deal.II)."""
    return np.array([p[::-1] for p in itertools.product((-1.0, 1.0), repeat=dim)])


def element_bound(X, G):
    """step / (2 / omega_max) for: the face length with equal masses, with lumped masses, with the
    mass factor; the stiffness length; the step taken (the larger of the two lengths)."""
    dim = X.shape[1]
    R = reference_nodes(dim)
    n = len(R)
    nv = {2: 4, 3: 6}[dim]  # components of the strain (plane strain keeps e_zz = 0 in 2D)
    Kdev = np.zeros((dim * n, dim * n))
    b = np.zeros(dim * n)
    mass = np.zeros(n)
    grad2 = np.zeros(n)  # sum_q dV_q |grad N_a(q)|^2
    V = 0.0
    for q in itertools.product((-GAUSS, GAUSS), repeat=dim):
        q = np.array(q)
        N = np.prod(1 + R * q, axis=1) / 2**dim
        dN = np.array([[R[a, k] * np.prod([1 + R[a, j] * q[j] for j in range(dim) if j != k])
                        / 2**dim for k in range(dim)] for a in range(n)])
        J = X.T @ dN
        det = np.linalg.det(J)
        if det <= 0:
            return None
        B = dN @ np.linalg.inv(J)
        V += det
        mass += RHO * N * det
        grad2 += det * (B**2).sum(axis=1)
        # engineering strain rows: e_xx, e_yy, e_zz, then the shears
        shears = [(0, 1)] if dim == 2 else [(0, 1), (1, 2), (0, 2)]
        Bm = np.zeros((nv, dim * n))
        for a in range(n):
            for k in range(dim):
                Bm[k, dim * a + k] = B[a, k]
            for s, (i, j) in enumerate(shears):
                Bm[3 + s, dim * a + i] = B[a, j]
                Bm[3 + s, dim * a + j] = B[a, i]
        D = np.zeros((nv, nv))
        D[:3, :3] = 2 * G * (np.eye(3) - np.ones((3, 3)) / 3)
        for s in range(len(shears)):
            D[3 + s, 3 + s] = G
        Kdev += Bm.T @ D @ Bm * det
        b += (B * det).reshape(-1)
    Kt = Kdev + K * np.outer(b, b) / V
    if dim == 2:
        face = max(np.linalg.norm(X[i] - X[j]) for i, j in ((0, 1), (2, 3), (0, 2), (1, 3)))
    else:
        faces = ((0, 2, 4, 6), (1, 3, 5, 7), (0, 1, 4, 5), (2, 3, 6, 7), (0, 1, 2, 3), (4, 5, 6, 7))
        face = max(0.5 * np.linalg.norm(np.cross(X[f[3]] - X[f[0]], X[f[2]] - X[f[1]]))
                   for f in faces)
    c_l = np.sqrt((K + 4 * G / 3) / RHO)
    l_face = V / (np.sqrt(dim) * face)
    factor = np.sqrt(mass.min() / mass.mean())
    omega_s2 = K * (b**2 / np.repeat(mass, dim)).sum() / V + 4 / 3 * G * (grad2 / mass).sum()
    l_stiff = 2 * c_l / np.sqrt(omega_s2)

    def ratio(length, m):
        s = np.repeat(1 / np.sqrt(m), dim)
        return length / c_l * np.sqrt(np.linalg.eigvalsh(s[:, None] * Kt * s[None, :]).max()) / 2

    return (ratio(l_face, np.full(n, mass.mean())), ratio(l_face, mass),
            ratio(l_face * factor, mass), ratio(l_stiff, mass),
            ratio(max(l_face * factor, l_stiff), mass))


def convex(X):
    ring = X[[0, 1, 3, 2]]
    e = np.roll(ring, -1, axis=0) - ring
    return all(np.cross(e[i], e[(i + 1) % 4]) > 0 for i in range(4))


COLUMNS = ("face length, equal masses", "face length, lumped masses", "with the mass factor",
           "stiffness length", "the step (the larger)")


def study(dim, count, seed):
    rng = np.random.default_rng(seed)
    R = reference_nodes(dim)
    for G, what in ((80e9, "iron, G = 80 GPa"), (0.0, "a fluid, G = 0")):
        worst = [0.0] * len(COLUMNS)
        for _ in range(count):
            spread = 0.35 if dim == 2 else 0.12
            X = 0.5 * R + rng.normal(0, spread, R.shape) * rng.uniform(0, 1)
            X = X @ np.diag([1.0] + list(rng.uniform(0.05, 1.0, dim - 1)))
            if dim == 2 and not convex(X):
                continue
            r = element_bound(X, G)
            if r is not None:
                worst = [max(w, v) for w, v in zip(worst, r)]
        print(f"{dim}D, {count} random elements, {what}: largest step / (2 / omega_max): " +
              ", ".join(f"{c} {w:.4f}" for c, w in zip(COLUMNS, worst)))
    # how close each length comes on elements flattened in one direction (iron)
    for thin in (1.0, 0.5, 0.2, 0.05):
        r = element_bound(0.5 * R @ np.diag([1.0] * (dim - 1) + [thin]), 80e9)
        print(f"{dim}D, iron, {' x '.join(['1'] * (dim - 1) + [str(thin)])} element: "
              f"face length {r[2]:.3f}, stiffness length {r[3]:.3f} of 2 / omega_max")


if __name__ == "__main__":
    quads = int(sys.argv[1]) if len(sys.argv) > 1 else 60000
    hexes = int(sys.argv[2]) if len(sys.argv) > 2 else 6000
    study(2, quads, 1)
    study(3, hexes, 2)
