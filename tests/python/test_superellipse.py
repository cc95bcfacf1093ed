"""2D superellipses and poly-superellipses (paper Eqs. 10-11) against independent numpy oracles.

1. area, mass centre and polar second moment against the Dirichlet (Gamma-function) closed forms, themselves
   checked against tanh-sinh quadratures of the Cartesian and of the polar boundary (1e-12) - 1e-9 relative
   over eps in {0.1, ..., 1.9}, aspect ratios up to 5, poly shapes included; mass = density * z_dim * area.
2. `dim2.contact2d` penetration depth against a brute-force minimum translation distance: f(n) =
   h_A(n) + h_B(-n) - n·(oB - oA) on 4096 direction angles, the lowest neighbourhood minima refined by golden
   section, h from the Hölder closed form of the superellipse support (checked against dense boundary
   sampling; the brute force against disks and a point-in-shape overlap test).  10,000 fixed-seed pairs for
   superellipse-superellipse, poly-poly and superellipse-disk, 2,000 for poly-disk and superellipse-poly.
   Tolerance tol = 1e-3 * the smaller half-width of the two shapes; 99.9 % of the pairs within it, no miss
   of a contact deeper than tol, no contact reported for pairs separated by more than tol, both call orders.
3. ValueError for eps outside [0.1, 1.9] or nan (naming eps) and for negative half-lengths (naming them).

Clean-room: written from the paper's shape definitions only; nothing here derives from SudoDEM/YADE source.
"""
import math
import re

import numpy as np
import pytest

from sudodem import dim2
from sudodem import _superellipse_utils as se

# ---------------------------------------------------------------------------------------------
# Independent oracles (numpy only; nothing here calls sudodem)
# ---------------------------------------------------------------------------------------------
#
# Shape frame of a (poly-)superellipse with exponent p = 2/eps: quadrant Q(sx, sy) (sx, sy = ±1) is
#   { (sx*a*u, sy*b*v) : u, v >= 0, u^p + v^p <= 1 },  a = rx+ if sx > 0 else rx-,  b = ry+ if sy > 0 else ry-.
# The symmetric superellipse is rx+ = rx- = rx, ry+ = ry- = ry.  A disk of radius r is the case
# eps = 1, all four half-lengths = r (support h(n) = r|n| exactly).
#
# Mass properties: the Dirichlet integral
#   D(al, be) = ∫∫_{u,v>=0, u^p+v^p<=1} u^(al-1) v^(be-1) du dv = Γ(al/p) Γ(be/p) / (p² Γ((al+be)/p + 1))
# gives per quadrant  A = ab D(1,1),  ∫|x| = a²b D(2,1),  ∫|y| = ab² D(1,2),  ∫x² = a³b D(3,1),
# ∫y² = ab³ D(1,3).
# The same five integrals are also computed by tanh-sinh quadrature of the Cartesian boundary
# y = b (1 - u^p)^(1/p) and of the polar radius r(phi) (self-checks of the closed form).
#
# Support: in the quadrant of sign(n), with A = a|nx|, B = b|ny| and q = p/(p-1) = 2/(2-eps),
# Hölder's inequality gives  h(n) = (A^q + B^q)^(1/q), attained at u = (A^q/S)^(1/p), v = (B^q/S)^(1/p),
# S = A^q + B^q.  (The piecewise shape is convex and C¹ — each quadrant arc meets the axes
# perpendicularly for p > 1 — so the support point for a direction lies in that direction's quadrant.)
#
# Penetration depth (MTD) of A and B:  f(n) = h_A^w(n) + h_B^w(-n), with h^w(n) = h(R(-θ) n) + n·o;
# ref = min_{|n|=1} f(n) is the signed distance from 0 to the boundary of the Minkowski difference A - B
# (> 0: overlapping, value = depth; < 0: separated by -ref); the minimiser is the normal A -> B.

# ---- mass properties --------------------------------------------------------------------------


def _dirichlet(al, be, p):
    return math.exp(math.lgamma(al / p) + math.lgamma(be / p) - math.lgamma((al + be) / p + 1.0)) / (p * p)


def quadrant_integrals_closed(eps):
    """(I_A, I_x, I_y, I_xx, I_yy) of the unit quadrant u^p + v^p <= 1, p = 2/eps (closed form)."""
    p = 2.0 / eps
    return (_dirichlet(1, 1, p), _dirichlet(2, 1, p), _dirichlet(1, 2, p), _dirichlet(3, 1, p), _dirichlet(1, 3, p))


def _tanh_sinh_nodes(h=1.0 / 64, tmax=4.2):
    """Nodes on (0, 1): returns (x, 1 - x, w) with both distances to the ends computed without cancellation."""
    t = np.arange(-tmax, tmax + h / 2, h)
    s = 0.5 * math.pi * np.sinh(t)
    # x = (1 + tanh s)/2 ; 1 - x = (1 - tanh s)/2 ; use exp forms
    x = 1.0 / (1.0 + np.exp(-2.0 * s))
    xc = 1.0 / (1.0 + np.exp(2.0 * s))
    w = h * 0.5 * (0.5 * math.pi * np.cosh(t)) / np.cosh(s) ** 2
    keep = (x > 0) & (xc > 0) & (w > 0)
    return x[keep], xc[keep], w[keep]


def quadrant_integrals_cartesian(eps, h=1.0 / 64):
    """Same five integrals by tanh-sinh quadrature over u in (0, 1) of the Cartesian boundary."""
    p = 2.0 / eps
    u, uc, w = _tanh_sinh_nodes(h)
    # 1 - u^p computed from the distance uc = 1 - u to avoid cancellation at u -> 1
    g = np.where(u < 0.5, 1.0 - u ** p, -np.expm1(p * np.log1p(-np.minimum(uc, 0.5))))
    y1 = g ** (1.0 / p)
    return (np.sum(w * y1), np.sum(w * u * y1), np.sum(w * 0.5 * g ** (2.0 / p)), np.sum(w * u * u * y1),
            np.sum(w * g ** (3.0 / p) / 3.0))


def quadrant_integrals_polar(eps, h=1.0 / 64):
    """Same five integrals by tanh-sinh quadrature over the polar angle phi in (0, pi/2):
    r(phi) = (cos^p + sin^p)^(-1/p);  dA = r dr dphi."""
    p = 2.0 / eps
    t, tc, w = _tanh_sinh_nodes(h)
    phi = 0.5 * math.pi * t
    c = np.where(t < 0.5, np.cos(phi), np.sin(0.5 * math.pi * tc))
    s = np.where(t < 0.5, np.sin(phi), np.cos(0.5 * math.pi * tc))
    r = (c ** p + s ** p) ** (-1.0 / p)
    w = w * 0.5 * math.pi
    return (np.sum(w * r ** 2 / 2), np.sum(w * c * r ** 3 / 3), np.sum(w * s * r ** 3 / 3),
            np.sum(w * c * c * r ** 4 / 4), np.sum(w * s * s * r ** 4 / 4))


def centroidal_second_moments(eps, rxy):
    """(Sxx, Syy, Sxy) = ∫(x-cx)², ∫(y-cy)², ∫(x-cx)(y-cy) over the shape (closed form; ∫xy per quadrant is
    sx*sy*a²b² D(2, 2))."""
    rxp, rxm, ryp, rym = map(float, rxy)
    p = 2.0 / eps
    IA, Ix, Iy, Ixx, Iyy = quadrant_integrals_closed(eps)
    Ixy = _dirichlet(2, 2, p)
    area, c, _ = mass_props(eps, rxy)
    sxx = syy = sxy = 0.0
    for a, sgx in ((rxp, 1.0), (rxm, -1.0)):
        for b, sgy in ((ryp, 1.0), (rym, -1.0)):
            sxx += a ** 3 * b * Ixx
            syy += a * b ** 3 * Iyy
            sxy += sgx * sgy * a * a * b * b * Ixy
    return sxx - area * c[0] ** 2, syy - area * c[1] ** 2, sxy - area * c[0] * c[1]


def mass_props(eps, rxy, integrals=quadrant_integrals_closed):
    """Area, centroid (2,) and polar second moment about the centroid of the poly-superellipse
    with half-lengths rxy = (rx+, rx-, ry+, ry-) (thickness 1, density 1)."""
    rxp, rxm, ryp, rym = map(float, rxy)
    IA, Ix, Iy, Ixx, Iyy = integrals(eps)
    area = sx = sy = j0 = 0.0
    for a, sgx in ((rxp, 1.0), (rxm, -1.0)):
        for b, sgy in ((ryp, 1.0), (rym, -1.0)):
            area += a * b * IA
            sx += sgx * a * a * b * Ix
            sy += sgy * a * b * b * Iy
            j0 += a ** 3 * b * Ixx + a * b ** 3 * Iyy
    c = np.array([sx / area, sy / area])
    return area, c, j0 - area * float(c @ c)


# ---- support function, vectorised ------------------------------------------------------------


def support_local(nx, ny, eps, rxp, rxm, ryp, rym):
    """Support value h and point (px, py) of the shape in its own frame for direction (nx, ny)
    (not necessarily unit); all arguments broadcast as numpy arrays."""
    nx = np.asarray(nx, float)
    ny = np.asarray(ny, float)
    a = np.where(nx >= 0, rxp, rxm)
    b = np.where(ny >= 0, ryp, rym)
    A = a * np.abs(nx)
    B = b * np.abs(ny)
    m = np.maximum(A, B)
    q = 2.0 / (2.0 - np.asarray(eps, float))
    with np.errstate(divide="ignore", invalid="ignore"):
        ra = np.where(m > 0, A / m, 0.0)
        rb = np.where(m > 0, B / m, 0.0)
        la = np.where(ra > 0, np.log(np.where(ra > 0, ra, 1.0)), -np.inf)
        lb = np.where(rb > 0, np.log(np.where(rb > 0, rb, 1.0)), -np.inf)
        qa = np.exp(q * la)
        qb = np.exp(q * lb)
        S = qa + qb
        h = m * S ** (1.0 / q)
        e2 = 0.5 * np.asarray(eps, float)
        u = np.where(S > 0, (qa / S) ** e2, 0.0)
        v = np.where(S > 0, (qb / S) ** e2, 0.0)
    return h, np.sign(nx) * a * u, np.sign(ny) * b * v


def support_dense(n, eps, rxy, npts=200001):
    """Support by dense boundary sampling (parametric angle, x = ±a|cos t|^eps, y = ±b|sin t|^eps) with
    local refinement: independent of the Hölder closed form; for self-checks only."""
    rxp, rxm, ryp, rym = rxy
    n = np.asarray(n, float)

    def pts(t):
        c, s = np.cos(t), np.sin(t)
        x = np.abs(c) ** eps * np.where(c >= 0, rxp, -rxm)
        y = np.abs(s) ** eps * np.where(s >= 0, ryp, -rym)
        return x, y

    t = np.linspace(0, 2 * math.pi, npts, endpoint=False)
    x, y = pts(t)
    k = int(np.argmax(n[0] * x + n[1] * y))
    lo, hi = t[k] - 2 * math.pi / npts, t[k] + 2 * math.pi / npts
    for _ in range(6):
        tt = np.linspace(lo, hi, 2001)
        x, y = pts(tt)
        k = int(np.argmax(n[0] * x + n[1] * y))
        lo, hi = tt[max(k - 1, 0)], tt[min(k + 1, 2000)]
    return float(n[0] * x[k] + n[1] * y[k]), np.array([x[k], y[k]])


def implicit_radius(px, py, eps, rxp, rxm, ryp, rym):
    """(|x/a|^p + |y/b|^p)^(1/p) in the shape frame: 1 on the boundary (radial scale factor)."""
    p = 2.0 / np.asarray(eps, float)
    a = np.where(px >= 0, rxp, rxm)
    b = np.where(py >= 0, ryp, rym)
    X = np.abs(px) / a
    Y = np.abs(py) / b
    m = np.maximum(X, Y)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(m > 0, m * ((X / m) ** p + (Y / m) ** p) ** (1.0 / p), 0.0)


# ---- brute-force MTD ---------------------------------------------------------------------------

def _world_support(P, nx, ny):
    """h^w(n) for shapes described by dict-of-arrays P (one entry per pair, broadcast along axis 1)."""
    c = np.cos(P["th"])[:, None]
    s = np.sin(P["th"])[:, None]
    lx = c * nx + s * ny
    ly = -s * nx + c * ny
    h, _, _ = support_local(lx, ly, P["eps"][:, None], P["rxp"][:, None], P["rxm"][:, None], P["ryp"][:, None],
                            P["rym"][:, None])
    return h + nx * P["ox"][:, None] + ny * P["oy"][:, None]


def world_support_point(P, nx, ny):
    """World support point (x, y) of each shape in P along the per-pair unit direction (nx, ny) (1-D)."""
    c, s = np.cos(P["th"]), np.sin(P["th"])
    lx = c * nx + s * ny
    ly = -s * nx + c * ny
    h, px, py = support_local(lx, ly, P["eps"], P["rxp"], P["rxm"], P["ryp"], P["rym"])
    return P["ox"] + c * px - s * py, P["oy"] + s * px + c * py, h + nx * P["ox"] + ny * P["oy"]


def f_mtd(PA, PB, th):
    """f(θ) = h_A^w(n) + h_B^w(-n), n = (cos θ, sin θ); th has shape (npairs, k)."""
    nx, ny = np.cos(th), np.sin(th)
    return _world_support(PA, nx, ny) + _world_support(PB, -nx, -ny)


def _h32(P, nx, ny):
    """Grid-stage support value (float32, for candidate selection only): h = M (1 + (m/M)^q)^(1/q) with
    M, m the larger and smaller of a|n_x|, b|n_y| in the shape frame.  P holds (chunk, 1) float32 arrays."""
    lx = P["c"] * nx + P["s"] * ny
    ly = P["c"] * ny - P["s"] * nx
    A = np.where(lx >= 0, P["rxp"], P["rxm"]) * np.abs(lx)
    B = np.where(ly >= 0, P["ryp"], P["rym"]) * np.abs(ly)
    M = np.maximum(A, B)
    r = np.minimum(A, B) / M
    return M * np.exp(np.log1p(np.exp(P["q"] * np.log(r))) / P["q"])


def _to32(P, idx):
    d = {k: P[k][idx].astype(np.float32)[:, None] for k in ("rxp", "rxm", "ryp", "rym")}
    d["c"] = np.cos(P["th"][idx]).astype(np.float32)[:, None]
    d["s"] = np.sin(P["th"][idx]).astype(np.float32)[:, None]
    d["q"] = (2.0 / (2.0 - P["eps"][idx])).astype(np.float32)[:, None]
    return d


def grid_f32(PA, PB, idx, ngrid):
    """f on the world-angle grid 2πk/ngrid for the pairs idx (float32, shape (len(idx), ngrid))."""
    g = np.arange(ngrid) * (2 * math.pi / ngrid)
    nx = np.cos(g).astype(np.float32)
    ny = np.sin(g).astype(np.float32)
    dx = (PB["ox"][idx] - PA["ox"][idx]).astype(np.float32)[:, None]
    dy = (PB["oy"][idx] - PA["oy"][idx]).astype(np.float32)[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        return _h32(_to32(PA, idx), nx, ny) + _h32(_to32(PB, idx), -nx, -ny) - (nx * dx + ny * dy)


def brute_mtd(PA, PB, ngrid=4096, ncand=8, win=4, chunk=64, golden_iters=48):
    """Reference MTD for every pair: f on a dense grid of ngrid direction angles (float32), then the ncand
    lowest grid local minima each refined in float64 by golden section over ±1 grid step (the grid value
    itself, recomputed in float64, is kept if lower).  Returns (ref, theta, second): ref the signed minimum
    of f (the depth when > 0), theta the minimising direction angle, second the lowest refined local minimum
    at a direction more than 0.05 rad away from theta (inf if none) - flags near-ties of the MTD."""
    npairs = len(PA["eps"])
    dt = 2 * math.pi / ngrid
    ref = np.empty(npairs)
    theta = np.empty(npairs)
    second = np.empty(npairs)
    gr = (math.sqrt(5) - 1) / 2
    cands = np.empty((npairs, ncand), dtype=np.int64)
    valid = np.empty((npairs, ncand), dtype=bool)
    for i0 in range(0, npairs, chunk):
        idx = np.arange(i0, min(i0 + chunk, npairs))
        F = grid_f32(PA, PB, idx, ngrid)
        # candidates: grid points that are the minimum of their ±win neighbourhood (strictly lower than the
        # win samples before them, so a run of equal float32 values yields one), the ncand lowest of them.
        # One candidate per basin, so a broad basin cannot crowd out a narrow (kink) minimum elsewhere; two
        # local minima of the support function f of the (convex) Minkowski difference closer than win*dt
        # differ by at most f*(win*dt)² (f'' >= -f), far below the test tolerance.
        isc = np.ones(F.shape, dtype=bool)
        for j in range(1, win + 1):
            isc &= (F < np.roll(F, j, axis=1)) & (F <= np.roll(F, -j, axis=1))
        Fm = np.where(isc, F, np.inf)
        c = np.argsort(Fm, axis=1)[:, :ncand]
        v = np.isfinite(np.take_along_axis(Fm, c, axis=1))
        # an all-equal grid (cannot happen for these shapes) would leave no candidate: keep the grid argmin
        c[:, 0] = np.where(v[:, 0], c[:, 0], np.argmin(F, axis=1))
        v[:, 0] = True
        cands[idx] = c
        valid[idx] = v
    # float64 polish of each candidate: the best of its ±win grid neighbours (float32 rounding can shift the
    # grid argmin by a few samples where f is flat), then golden section over ±1 grid step around it
    off = np.arange(-win, win + 1)
    tn = (cands[:, :, None] + off) * dt
    fnb = f_mtd(PA, PB, tn.reshape(npairs, -1)).reshape(tn.shape)
    tg = np.take_along_axis(tn, np.argmin(fnb, axis=2)[:, :, None], axis=2)[:, :, 0]
    lo = tg - dt
    hi = tg + dt
    x1 = hi - gr * (hi - lo)
    x2 = lo + gr * (hi - lo)
    f1 = f_mtd(PA, PB, x1)
    f2 = f_mtd(PA, PB, x2)
    for _ in range(golden_iters):
        left = f1 < f2  # the minimum is in [lo, x2]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        nx1 = np.where(left, hi - gr * (hi - lo), x2)
        nx2 = np.where(left, x1, lo + gr * (hi - lo))
        fn = f_mtd(PA, PB, np.where(left, nx1, nx2))
        f1, f2 = np.where(left, fn, f2), np.where(left, f1, fn)
        x1, x2 = nx1, nx2
    tc = 0.5 * (lo + hi)
    fc = f_mtd(PA, PB, tc)
    fg = f_mtd(PA, PB, tg)
    better = fg < fc
    fc = np.where(better, fg, fc)
    tc = np.where(better, tg, tc)
    fc = np.where(valid, fc, np.inf)
    k = np.argmin(fc, axis=1)
    r = np.arange(npairs)
    ref[:] = fc[r, k]
    theta[:] = np.mod(tc[r, k], 2 * math.pi)
    dang = np.abs(np.angle(np.exp(1j * (tc - theta[:, None]))))
    second[:] = np.min(np.where(dang > 0.05, fc, np.inf), axis=1)
    return ref, theta, second


def gauge(PA, PB, ux, uy, ngrid=1024, chunk=256):
    """Approximate distance t* along the unit direction u at which B (shape-frame origin at oA + t u) just
    touches A: t* = min over n with n·u > 0 of (h_A(n) + h_B(-n)) / n·u (grid, float32; placement only)."""
    n = len(PA["eps"])
    out = np.empty(n)
    g = np.arange(ngrid) * (2 * math.pi / ngrid)
    nx = np.cos(g).astype(np.float32)
    ny = np.sin(g).astype(np.float32)
    for i0 in range(0, n, chunk):
        idx = np.arange(i0, min(i0 + chunk, n))
        with np.errstate(divide="ignore", invalid="ignore"):
            hs = _h32(_to32(PA, idx), nx, ny) + _h32(_to32(PB, idx), -nx, -ny)
            nu = nx * ux[idx].astype(np.float32)[:, None] + ny * uy[idx].astype(np.float32)[:, None]
            out[idx] = np.min(np.where(nu > 1e-3, hs / nu, np.inf), axis=1)
    return out


# ---- random pair samples ------------------------------------------------------------------------

EPS_SET = np.array([0.1, 0.2, 0.25, 0.3, 0.4, 0.7, 1.0, 1.3, 1.6, 1.9])


def random_shapes(rng, n, kind, scale=0.01):
    """Dict of arrays (eps, rxp, rxm, ryp, rym) for n shapes of kind 'se' (superellipse), 'poly' or 'disk'.
    Sizes vary by a factor 3 around `scale`; aspect ratios up to 5; half of the exponents are drawn from
    EPS_SET (flat sides 0.2-0.4 included), the other half uniformly in [0.1, 1.9]."""
    size = scale * rng.uniform(0.5, 1.5, n)
    eps = np.where(rng.random(n) < 0.5, rng.choice(EPS_SET, n), rng.uniform(0.1, 1.9, n))
    if kind == "disk":
        return dict(eps=np.ones(n), rxp=size, rxm=size.copy(), ryp=size.copy(), rym=size.copy())
    asp = np.where(rng.random(n) < 0.25, 5.0, rng.uniform(1.0, 5.0, n))
    rx = size
    ry = size / asp
    swap = rng.random(n) < 0.5
    rx, ry = np.where(swap, ry, rx), np.where(swap, rx, ry)
    if kind == "se":
        return dict(eps=eps, rxp=rx, rxm=rx.copy(), ryp=ry, rym=ry.copy())
    # poly: each half-length is the symmetric one times a factor in [0.4, 1]
    f = rng.uniform(0.4, 1.0, (4, n))
    return dict(eps=eps, rxp=rx * f[0], rxm=rx * f[1], ryp=ry * f[2], rym=ry * f[3])


def shape_size(P):
    """Characteristic size of a shape: its smaller half-width min((rx+ + rx-)/2, (ry+ + ry-)/2)."""
    return np.minimum(0.5 * (P["rxp"] + P["rxm"]), 0.5 * (P["ryp"] + P["rym"]))


def random_pairs(seed, n, kindA, kindB, scale=0.01):
    """n random placed pairs (PA, PB, regime).  Both shapes get random angles; B's shape-frame origin is put
    along a random unit direction u from A's at t* - δ, t* the touching distance along u (`gauge`) and the
    overlap along u δ = g * min(size_A, size_B) with g drawn per regime: 'shallow' [-0.02, 0.05] (60 %),
    'moderate' [0.05, 0.3] (25 %), 'deep' [0.3, 1] (5 %), 'axis' [-0.02, 0.1] (10 %; both angles multiples
    of π/2, half of them perturbed by up to 1e-9 rad, u along an axis: flat-on-flat, corner-on-flat)."""
    rng = np.random.default_rng(seed)
    PA = random_shapes(rng, n, kindA, scale)
    PB = random_shapes(rng, n, kindB, scale)
    reg = rng.choice(4, n, p=[0.6, 0.25, 0.05, 0.1])
    thA = rng.uniform(0, 2 * math.pi, n)
    thB = rng.uniform(0, 2 * math.pi, n)
    phi = rng.uniform(0, 2 * math.pi, n)
    ax = reg == 3
    na = int(ax.sum())
    thA[ax] = 0.5 * math.pi * rng.integers(0, 4, na) + rng.uniform(-1e-9, 1e-9, na) * (rng.random(na) < 0.5)
    thB[ax] = 0.5 * math.pi * rng.integers(0, 4, na) + rng.uniform(-1e-9, 1e-9, na) * (rng.random(na) < 0.5)
    phi[ax] = 0.5 * math.pi * rng.integers(0, 4, na)
    lo = np.choose(reg, [-0.02, 0.05, 0.3, -0.02])
    hi = np.choose(reg, [0.05, 0.3, 1.0, 0.1])
    g = rng.uniform(lo, hi)
    PA.update(ox=rng.uniform(-0.05, 0.05, n), oy=rng.uniform(-0.05, 0.05, n), th=thA)
    PB.update(ox=np.zeros(n), oy=np.zeros(n), th=thB)
    ux, uy = np.cos(phi), np.sin(phi)
    PA0 = dict(PA, ox=np.zeros(n), oy=np.zeros(n))
    t = gauge(PA0, PB, ux, uy)
    d = np.maximum(t - g * np.minimum(shape_size(PA), shape_size(PB)), 0.1 * t)
    PB["ox"] = PA["ox"] + d * ux
    PB["oy"] = PA["oy"] + d * uy
    return PA, PB, np.array(["shallow", "moderate", "deep", "axis"])[reg]


def boundary_points(P, i, npts):
    """Boundary samples (world) of shape i of P: x = ±a|cos t|^eps, y = ±b|sin t|^eps, rotated and placed."""
    t = np.linspace(0, 2 * math.pi, npts, endpoint=False)
    c, s = np.cos(t), np.sin(t)
    e = P["eps"][i]
    x = np.abs(c) ** e * np.where(c >= 0, P["rxp"][i], -P["rxm"][i])
    y = np.abs(s) ** e * np.where(s >= 0, P["ryp"][i], -P["rym"][i])
    ct, st = math.cos(P["th"][i]), math.sin(P["th"][i])
    return P["ox"][i] + ct * x - st * y, P["oy"][i] + st * x + ct * y


def inside(P, i, X, Y):
    """Whether the world points (X, Y) (any shape) are strictly inside shape i of P (implicit function)."""
    ct, st = math.cos(P["th"][i]), math.sin(P["th"][i])
    dx, dy = X - P["ox"][i], Y - P["oy"][i]
    return implicit_radius(ct * dx + st * dy, -st * dx + ct * dy, P["eps"][i], P["rxp"][i], P["rxm"][i],
                           P["ryp"][i], P["rym"][i]) < 1.0


def overlap_after_shift(PA, PB, i, tx, ty, npts=8000):
    """Point-in-shape overlap test (independent of the support function) of pair i after moving B by each
    of the translations (tx[k], ty[k]): some boundary sample of either shape strictly inside the other."""
    ax, ay = boundary_points(PA, i, npts)
    bx, by = boundary_points(PB, i, npts)
    tx = np.asarray(tx, float)[:, None]
    ty = np.asarray(ty, float)[:, None]
    b_in_a = inside(PA, i, bx[None, :] + tx, by[None, :] + ty).any(axis=1)
    # A in (B + t)  <=>  (A - t) in B
    a_in_b = inside(PB, i, ax[None, :] - tx, ay[None, :] - ty).any(axis=1)
    return b_in_a | a_in_b


# ---------------------------------------------------------------------------------------------
# Tests of sudodem against the oracles
# ---------------------------------------------------------------------------------------------

EPS_LIST = [0.1, 0.2, 0.4, 0.7, 1.0, 1.3, 1.6, 1.9]
RHO = 2000.0
# symmetric (rx, ry): aspect ratios 1, 2.5 and 5 both ways
SYM = [(0.01, 0.01), (0.01, 0.004), (0.004, 0.01), (0.02, 0.004), (0.004, 0.02)]
# poly (rx+, rx-, ry+, ry-): aspect ratios up to 5, every half-length different in some shape
POLY = [(0.01, 0.006, 0.004, 0.007), (0.02, 0.004, 0.004, 0.002), (0.003, 0.012, 0.005, 0.005),
        (0.004, 0.02, 0.004, 0.004), (0.008, 0.008, 0.0016, 0.0064)]


@pytest.fixture
def mat():
    return dim2.O.materials.append(dim2.SuperellipseMat(Kn=1e5, Ks=5e4, frictionAngle=0.5, density=RHO))


def _v2(v):
    return np.array([float(v[0]), float(v[1])])


def _ang_mod(x, period):
    """Distance of the angle x to the nearest multiple of period."""
    r = math.fmod(x, period)
    r = r + period if r < 0 else r
    return min(r, period - r)


# ---- oracle self-checks (no sudodem call) -----------------------------------------------------


@pytest.mark.parametrize("eps", EPS_LIST)
def test_oracle_mass_closed_form_vs_quadratures(eps):
    """Dirichlet closed form == tanh-sinh quadrature of the Cartesian boundary == of the polar radius."""
    c = np.array(quadrant_integrals_closed(eps))
    assert np.array(quadrant_integrals_cartesian(eps)) == pytest.approx(c, rel=1e-12)
    assert np.array(quadrant_integrals_polar(eps)) == pytest.approx(c, rel=1e-12)
    # the symmetric pairs of the quadrant integrals agree with each other (∫u = ∫v, ∫u² = ∫v²)
    assert c[1] == pytest.approx(c[2], rel=1e-14) and c[3] == pytest.approx(c[4], rel=1e-14)


def test_oracle_mass_analytic_limits():
    a, b = 0.03, 0.01
    area, c, J = mass_props(1.0, (a, a, b, b))  # ellipse
    assert area == pytest.approx(math.pi * a * b, rel=1e-14)
    assert J == pytest.approx(math.pi * a * b * (a * a + b * b) / 4, rel=1e-14)
    assert np.abs(c).max() == 0.0
    # half-ellipse (a = 2, x > 0) glued to a half-disk (x < 0)
    area, c, J = mass_props(1.0, (2.0, 1.0, 1.0, 1.0))
    A1, A2 = math.pi, math.pi / 2
    x1, x2 = 8 / (3 * math.pi), -4 / (3 * math.pi)
    cx = (A1 * x1 + A2 * x2) / (A1 + A2)
    J0 = math.pi * 2 * (4 + 1) / 8 + math.pi / 4
    assert area == pytest.approx(A1 + A2, rel=1e-14) and c[0] == pytest.approx(cx, rel=1e-13) and c[1] == 0
    assert J == pytest.approx(J0 - (A1 + A2) * cx * cx, rel=1e-13)
    # towards the rectangle / the rhombus (outside the accepted eps range, oracle only)
    assert mass_props(1e-3, (a, a, b, b))[0] == pytest.approx(4 * a * b, rel=1e-6)
    assert mass_props(1.999, (a, a, b, b))[0] == pytest.approx(2 * a * b, rel=1e-3)


def test_oracle_mass_monte_carlo():
    rng = np.random.default_rng(1)
    rxy, e = (0.5, 0.2, 0.3, 0.1), 0.4
    N = 1_000_000
    X = rng.uniform(-0.2, 0.5, N)
    Y = rng.uniform(-0.1, 0.3, N)
    ins = implicit_radius(X, Y, e, *rxy) <= 1
    box = 0.7 * 0.4
    area, c, J = mass_props(e, rxy)
    assert ins.mean() * box == pytest.approx(area, rel=5e-3)
    assert [X[ins].mean(), Y[ins].mean()] == pytest.approx(c, abs=2e-3)
    sxx, syy, sxy = centroidal_second_moments(e, rxy)
    assert box * np.mean(ins * (X - c[0]) ** 2) == pytest.approx(sxx, rel=1e-2)
    assert box * np.mean(ins * (Y - c[1]) ** 2) == pytest.approx(syy, rel=1e-2)
    assert box * np.mean(ins * (X - c[0]) * (Y - c[1])) == pytest.approx(sxy, rel=3e-2)
    assert sxx + syy == pytest.approx(J, rel=1e-13)


def test_oracle_support_closed_form_vs_dense_sampling():
    rng = np.random.default_rng(2)
    for e in EPS_LIST:
        for _ in range(6):
            rxy = tuple(rng.uniform(0.1, 1.0, 4))
            n = rng.normal(size=2) * rng.uniform(0.1, 3)
            h, px, py = support_local(n[0], n[1], e, *rxy)
            hd, _ = support_dense(n, e, rxy, npts=20001)
            assert hd <= h * (1 + 1e-13) and h == pytest.approx(hd, rel=1e-12)
            assert float(implicit_radius(px, py, e, *rxy)) == pytest.approx(1.0, abs=1e-12)
            assert n[0] * px + n[1] * py == pytest.approx(h, rel=1e-13)


def test_oracle_mtd_disks_and_independent_overlap_test():
    """Brute-force MTD: disk pairs against r1 + r2 - |d|; a few pairs of every kind against a point-in-shape
    overlap test independent of the support function: moved by (ref - tol) along any of 64 directions the
    shapes still overlap; moved by (ref + tol) along the reference normal they do not."""
    rng = np.random.default_rng(3)
    n = 500
    PA = random_shapes(rng, n, "disk")
    PB = random_shapes(rng, n, "disk")
    for P in (PA, PB):
        P.update(ox=rng.uniform(-0.02, 0.02, n), oy=rng.uniform(-0.02, 0.02, n), th=rng.uniform(0, 7, n))
    ref, th, _ = brute_mtd(PA, PB)
    dx, dy = PB["ox"] - PA["ox"], PB["oy"] - PA["oy"]
    assert ref == pytest.approx(PA["rxp"] + PB["rxp"] - np.hypot(dx, dy), abs=1e-15)
    assert np.abs(np.angle(np.exp(1j * (th - np.arctan2(dy, dx))))).max() < 1e-5
    m = np.linspace(0, 2 * math.pi, 64, endpoint=False)
    for kA, kB in (("se", "se"), ("poly", "poly"), ("se", "disk")):
        PA, PB, _ = random_pairs(11, 300, kA, kB)
        ref, th, _ = brute_mtd(PA, PB)
        tol = 1e-3 * np.minimum(shape_size(PA), shape_size(PB))
        for i in np.flatnonzero(ref > 2 * tol)[:5]:
            r = ref[i] - tol[i]
            assert overlap_after_shift(PA, PB, i, r * np.cos(m), r * np.sin(m), npts=6000).all(), (kA, kB, i)
            r = ref[i] + tol[i]
            assert not overlap_after_shift(PA, PB, i, [r * math.cos(th[i])], [r * math.sin(th[i])], npts=6000)[0]
        for i in np.flatnonzero(ref < -tol)[:5]:
            assert not overlap_after_shift(PA, PB, i, [0.0], [0.0], npts=6000)[0], (kA, kB, i)


# ---- 1. mass properties -------------------------------------------------------------------------


def _check_mass(b, s, eps, rxy, z_dim, what):
    area, c, J = mass_props(eps, rxy)
    R = max(rxy)
    assert s.getArea() == pytest.approx(area, rel=1e-9), what
    assert _v2(s.getCentroid()) == pytest.approx(c, abs=1e-9 * R), what
    assert s.getInertia() == pytest.approx(J, rel=1e-9), what
    assert b.state.mass == pytest.approx(RHO * z_dim * area, rel=1e-9), what
    assert b.state.mass == pytest.approx(RHO * z_dim * s.getArea(), rel=1e-12), what
    assert b.state.inertia == pytest.approx(RHO * z_dim * J, rel=1e-9), what


@pytest.mark.parametrize("eps", EPS_LIST)
def test_superellipse_area_centroid_inertia(eps, mat):
    for rx, ry in SYM:
        for z_dim in (1.0, 0.3):
            b = se.NewSuperellipse(rx, ry, eps, mat, z_dim=z_dim)
            s = b.shape
            assert (s.rx, s.ry) == (rx, ry) and s.eps == pytest.approx(eps, rel=1e-15)
            assert [float(v) for v in s.rxy] == [rx, rx, ry, ry]
            _check_mass(b, s, eps, (rx, rx, ry, ry), z_dim, f"superellipse rx={rx} ry={ry} eps={eps} z={z_dim}")
            assert np.abs(_v2(s.getCentroid())).max() <= 1e-12 * max(rx, ry)


@pytest.mark.parametrize("eps", EPS_LIST)
def test_poly_superellipse_area_centroid_inertia(eps, mat):
    for rxy in POLY:
        for z_dim in (1.0, 0.3):
            b = se.NewPolySuperellipse(eps, list(rxy), mat, z_dim=z_dim)
            s = b.shape
            assert [float(v) for v in s.rxy] == list(rxy)
            assert (s.rx, s.ry) == (rxy[0], rxy[2]) and s.eps == pytest.approx(eps, rel=1e-15)
            _check_mass(b, s, eps, rxy, z_dim, f"poly-superellipse rxy={rxy} eps={eps} z={z_dim}")


def test_circle_and_ellipse_limits(mat):
    r = 0.01
    b = se.NewSuperellipse(r, r, 1.0, mat)
    assert b.shape.getArea() == pytest.approx(math.pi * r * r, rel=1e-12)
    assert b.shape.getInertia() == pytest.approx(math.pi * r ** 4 / 2, rel=1e-12)
    b = se.NewPolySuperellipse(1.0, [r, r, 0.5 * r, 0.5 * r], mat)
    assert b.shape.getArea() == pytest.approx(math.pi * r * r / 2, rel=1e-12)
    assert b.shape.getInertia() == pytest.approx(math.pi * r * r / 2 * (r * r + r * r / 4) / 4, rel=1e-12)


def test_rotated_and_randomly_rotated_constructors(mat):
    for eps in (0.3, 1.0, 1.7):
        ref = mass_props(eps, (0.01, 0.01, 0.004, 0.004))
        for ang in (0.0, 0.3, -1.2, 2.9):
            b = se.NewSuperellipse_rot(0.01, 0.004, eps, mat, ang)
            assert b.shape.getArea() == pytest.approx(ref[0], rel=1e-9)
            assert b.state.inertia == pytest.approx(RHO * ref[2], rel=1e-9)
            # the shape frame of a symmetric superellipse is a principal frame
            assert _ang_mod(b.state.ori - ang, math.pi / 2) < 1e-9, (eps, ang, b.state.ori)
        for rot in (False, True):
            b = se.NewSuperellipse(0.01, 0.004, eps, mat, rotate=rot)
            assert b.state.mass == pytest.approx(RHO * ref[0], rel=1e-9)
            b = se.NewPolySuperellipse(eps, list(POLY[0]), mat, rotate=rot)
            assert b.state.mass == pytest.approx(RHO * mass_props(eps, POLY[0])[0], rel=1e-9)


def test_poly_superellipse_frame_is_the_shape_frame(mat):
    """A 2D body's inertia is a scalar: its orientation is the shape frame's (no principal axes to
    find, even for a poly-superellipse with a product of inertia); the state sits at the mass centre."""
    for eps in (0.2, 1.0, 1.6):
        for rxy in POLY:
            b = se.NewPolySuperellipse(eps, list(rxy), mat)
            assert b.state.ori == 0.0
            b = se.NewPolySuperellipse_rot(eps, list(rxy), mat, 0.7)
            assert b.state.ori == pytest.approx(0.7, abs=1e-15)


def test_support_function(mat):
    rng = np.random.default_rng(4)
    dirs = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0), (2.0, 2.0), (-0.3, 0.7)]
    dirs += [tuple(float(x) for x in rng.normal(size=2) * rng.uniform(0.2, 5)) for _ in range(30)]
    for eps in EPS_LIST:
        shapes = [(se.NewSuperellipse(rx, ry, eps, mat).shape, (rx, rx, ry, ry)) for rx, ry in SYM[:3]]
        shapes += [(se.NewPolySuperellipse(eps, list(rxy), mat).shape, rxy) for rxy in POLY[:3]]
        for s, rxy in shapes:
            R = max(rxy)
            for n in dirs:
                h, px, py = support_local(n[0], n[1], eps, *rxy)
                p = _v2(s.support(n))
                what = (eps, rxy, n, p, (float(px), float(py)))
                assert n[0] * p[0] + n[1] * p[1] == pytest.approx(float(h), rel=1e-12, abs=1e-15), what
                assert p == pytest.approx([float(px), float(py)], abs=1e-9 * R), what


# ---- 3. bad input ---------------------------------------------------------------------------------


@pytest.mark.parametrize("eps", [0.05, 2.5, float("nan")])
def test_eps_out_of_range(eps, mat):
    with pytest.raises(ValueError, match="eps"):
        se.NewSuperellipse(0.01, 0.005, eps, mat)
    with pytest.raises(ValueError, match="eps"):
        se.NewSuperellipse_rot(0.01, 0.005, eps, mat, 0.3)
    with pytest.raises(ValueError, match="eps"):
        se.NewPolySuperellipse(eps, [0.01, 0.008, 0.005, 0.004], mat)


def test_negative_radii(mat):
    with pytest.raises(ValueError, match="rx"):
        se.NewSuperellipse(-0.01, 0.005, 1.0, mat)
    with pytest.raises(ValueError, match="ry"):
        se.NewSuperellipse(0.01, -0.005, 1.0, mat)
    with pytest.raises(ValueError, match="rx"):
        se.NewSuperellipse_rot(-0.01, 0.005, 1.0, mat, 0.3)
    with pytest.raises(ValueError, match="ry"):
        se.NewSuperellipse_rot(0.01, -0.005, 1.0, mat, 0.3)
    for k, name in enumerate(("rx+", "rx-", "ry+", "ry-")):
        rxy = [0.01, 0.008, 0.005, 0.004]
        rxy[k] = -rxy[k]
        with pytest.raises(ValueError, match=re.escape(name) + "|rxy"):
            se.NewPolySuperellipse(1.0, rxy, mat)


# ---- 2. contact depth ----------------------------------------------------------------------------


def test_disk_disk_analytic():
    rng = np.random.default_rng(5)
    for _ in range(2000):
        r1, r2 = rng.uniform(0.002, 0.02, 2)
        o1 = rng.uniform(-0.05, 0.05, 2)
        u = rng.normal(size=2)
        u /= np.linalg.norm(u)
        d = (r1 + r2) * rng.uniform(0.3, 1.1)
        o2 = o1 + d * u
        a1, a2 = rng.uniform(-4, 4, 2)
        res = dim2.contact2d(float(r1), tuple(o1), a1, float(r2), tuple(o2), a2)
        dist = float(np.linalg.norm(o2 - o1))
        what = (r1, r2, tuple(o1), tuple(o2), res)
        if dist > r1 + r2:
            assert res is None, what
            continue
        assert res is not None, what
        n = (o2 - o1) / dist
        assert res["depth"] == pytest.approx(r1 + r2 - dist, abs=1e-12 * (r1 + r2)), what
        assert _v2(res["normal"]) == pytest.approx(n, abs=1e-9), what
        assert _v2(res["point1"]) == pytest.approx(o1 + r1 * n, abs=1e-9 * r1), what
        assert _v2(res["point2"]) == pytest.approx(o2 - r2 * n, abs=1e-9 * r2), what
        assert _v2(res["contactPoint"]) == pytest.approx(o1 + (r1 + 0.5 * (dist - r1 - r2)) * n, abs=1e-9 * r1), what
    # just separated / circle superellipse against a disk
    assert dim2.contact2d(0.01, (0, 0), 0.0, 0.02, (0.03 * (1 + 1e-9), 0), 0.0) is None


def test_circle_superellipse_vs_disk(mat):
    s = se.NewSuperellipse(0.01, 0.01, 1.0, mat).shape
    for ang in (0.0, 0.7, 2.0):
        res = dim2.contact2d(s, (0.001, 0.002), ang, 0.005, (0.001 + 0.014 * 0.6, 0.002 + 0.014 * 0.8), 1.0)
        assert res["depth"] == pytest.approx(0.001, abs=1e-12)
        assert _v2(res["normal"]) == pytest.approx([0.6, 0.8], abs=1e-6)


@pytest.mark.parametrize("eps", [0.1, 0.2, 0.4, 1.0])
def test_aligned_face_to_face_depth(eps, mat):
    """Two aligned symmetric superellipses, B displaced along a symmetry axis of both: by symmetry and the
    local shape of f near the axis direction the MTD is exactly the axial overlap δ (for δ below the summed
    tip curvature radii when eps = 1)."""
    sa = se.NewSuperellipse(0.01, 0.004, eps, mat).shape
    sb = se.NewSuperellipse(0.006, 0.003, eps, mat).shape
    oa = np.array([0.003, -0.002])
    for axis, reach in ((np.array([1.0, 0.0]), 0.016), (np.array([0.0, 1.0]), 0.007),
                        (np.array([-1.0, 0.0]), 0.016), (np.array([0.0, -1.0]), 0.007)):
        for delta, angB in ((1e-5, 0.0), (1e-4, math.pi), (4e-4, 0.0)):
            ob = oa + (reach - delta) * axis
            for flip in (False, True):
                if flip:
                    res = dim2.contact2d(sb, tuple(ob), angB, sa, tuple(oa), 0.0)
                    nref = -axis
                else:
                    res = dim2.contact2d(sa, tuple(oa), 0.0, sb, tuple(ob), angB)
                    nref = axis
                what = (eps, axis, delta, angB, flip, res)
                assert res is not None, what
                assert res["depth"] == pytest.approx(delta, abs=1e-8), what
                if eps < 1:
                    assert _v2(res["normal"]) == pytest.approx(nref, abs=1e-3), what
            ob = oa + (reach + 1e-6) * axis
            assert dim2.contact2d(sa, tuple(oa), 0.0, sb, tuple(ob), angB) is None


def _make_shapes(P, kind, mat):
    out = []
    for i in range(len(P["eps"])):
        if kind == "disk":
            out.append(float(P["rxp"][i]))
        elif kind == "se":
            out.append(se.NewSuperellipse(float(P["rxp"][i]), float(P["ryp"][i]), float(P["eps"][i]), mat).shape)
        else:
            rxy = [float(P[k][i]) for k in ("rxp", "rxm", "ryp", "rym")]
            out.append(se.NewPolySuperellipse(float(P["eps"][i]), rxy, mat).shape)
    return out


def _run(SA, SB, PA, PB):
    n = len(SA)
    out = dict(hit=np.zeros(n, bool), depth=np.zeros(n), normal=np.full((n, 2), np.nan),
               p1=np.full((n, 2), np.nan), p2=np.full((n, 2), np.nan), cp=np.full((n, 2), np.nan),
               it=np.full(n, -1, dtype=np.int64))
    for i in range(n):
        r = dim2.contact2d(SA[i], (float(PA["ox"][i]), float(PA["oy"][i])), float(PA["th"][i]),
                           SB[i], (float(PB["ox"][i]), float(PB["oy"][i])), float(PB["th"][i]))
        if r is None:
            continue
        out["hit"][i] = True
        out["depth"][i] = r["depth"]
        out["normal"][i] = _v2(r["normal"])
        out["p1"][i] = _v2(r["point1"])
        out["p2"][i] = _v2(r["point2"])
        out["cp"][i] = _v2(r["contactPoint"])
        out["it"][i] = int(r["iterations"])
    return out


def _describe(kA, kB, PA, PB, reg, i, ref, theta, res, extra=""):
    def g(P, k):
        return repr(float(P[k][i]))

    def shp(k, P):
        if k == "disk":
            return f"Disk({g(P, 'rxp')})"
        if k == "se":
            return f"NewSuperellipse(rx={g(P, 'rxp')}, ry={g(P, 'ryp')}, eps={g(P, 'eps')})"
        return f"NewPolySuperellipse(eps={g(P, 'eps')}, [{g(P, 'rxp')}, {g(P, 'rxm')}, {g(P, 'ryp')}, {g(P, 'rym')}])"

    got = "None" if not res["hit"][i] else (f"depth={float(res['depth'][i])!r} normal="
                                            f"({float(res['normal'][i][0])!r}, {float(res['normal'][i][1])!r}) "
                                            f"iterations={int(res['it'][i])}")
    return (f"[{reg[i]} #{i}] A={shp(kA, PA)} at ({g(PA, 'ox')}, {g(PA, 'oy')}) angle {g(PA, 'th')}; "
            f"B={shp(kB, PB)} at ({g(PB, 'ox')}, {g(PB, 'oy')}) angle {g(PB, 'th')}; reference depth "
            f"{float(ref[i])!r} normal ({math.cos(theta[i])!r}, {math.sin(theta[i])!r}); got {got} {extra}")


def _one(P, i):
    return {k: v[i] for k, v in P.items()}


def _f_at(PA, PB, nx, ny):
    """f(n) of every pair at its own unit direction (nx[i], ny[i])."""
    th = np.arctan2(ny, nx)[:, None]
    return f_mtd(PA, PB, th)[:, 0]


def _check_one_order(label, kA, kB, PA, PB, reg, ref, theta, res, tol, size, fails, stats):
    """All per-pair checks of one call order; fails: dict name -> list of messages (0.1 % rule applied by the
    caller unless the name is in STRICT)."""
    hit = res["hit"]
    d = res["depth"]
    desc = lambda i, x="": _describe(kA, kB, PA, PB, reg, i, ref, theta, res, x)  # noqa: E731
    # false negatives / positives
    for i in np.flatnonzero(~hit & (ref > tol)):
        fails[f"{label}: false negative (reference depth > tol)"].append(desc(i))
    for i in np.flatnonzero(hit & (ref < -tol)):
        fails[f"{label}: false positive (separated by > tol)"].append(desc(i))
    for i in np.flatnonzero(hit & ~(d > 0)):
        fails[f"{label}: reported depth not > 0"].append(desc(i))
    # depth error
    cons = (ref > 0) | hit
    err = np.abs(np.where(hit, d, 0.0) - np.maximum(ref, 0.0))
    for i in np.flatnonzero(cons & (err > tol)):
        fails[f"{label}: |depth - reference| > tol"].append(desc(i, f"err/tol={err[i] / tol[i]:.3g}"))
    stats[f"{label} depth"] = (cons.sum(), err[cons] / tol[cons], reg[cons])
    # normal: unit, and it attains the MTD
    h = np.flatnonzero(hit)
    nrm = res["normal"][h]
    nlen = np.hypot(nrm[:, 0], nrm[:, 1])
    for j in np.flatnonzero(np.abs(nlen - 1) > 1e-9):
        fails[f"{label}: normal not unit"].append(desc(h[j], f"|n|={float(nlen[j])!r}"))
    PAh, PBh = _one(PA, h), _one(PB, h)
    nx, ny = nrm[:, 0] / nlen, nrm[:, 1] / nlen
    fn = _f_at(PAh, PBh, nx, ny)
    deep = ref[h] > tol[h]
    for j in np.flatnonzero(deep & (fn - ref[h] > tol[h])):
        fails[f"{label}: normal does not attain the MTD (f(n) - ref > tol)"].append(
            desc(h[j], f"f(n)-ref={float(fn[j] - ref[h][j])!r}"))
    stats[f"{label} normal-angle"] = np.abs(np.angle((nx + 1j * ny) * np.exp(-1j * theta[h])))[deep]
    stats[f"{label} n-considered"] = int(deep.sum())
    # points: supports of A along n and of B along -n, on the boundaries; midpoint; depth = n·(p1 - p2)
    p1, p2, cp = res["p1"][h], res["p2"][h], res["cp"][h]
    _, _, hA = world_support_point(PAh, nx, ny)
    _, _, hB = world_support_point(PBh, -nx, -ny)
    t = tol[h]
    for name, P, p, hh, sg in (("point1", PAh, p1, hA, 1.0), ("point2", PBh, p2, hB, -1.0)):
        c, s = np.cos(P["th"]), np.sin(P["th"])
        dx, dy = p[:, 0] - P["ox"], p[:, 1] - P["oy"]
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        rr = implicit_radius(lx, ly, P["eps"], P["rxp"], P["rxm"], P["ryp"], P["rym"])
        off = np.abs(rr - 1) * np.hypot(lx, ly)
        for j in np.flatnonzero(~(off <= t)):
            fails[f"{label}: {name} not on its boundary (> tol)"].append(
                desc(h[j], f"{name}=({float(p[j][0])!r}, {float(p[j][1])!r})"))
        sup = np.abs(sg * (nx * p[:, 0] + ny * p[:, 1]) - hh)
        for j in np.flatnonzero(~(sup <= t)):
            fails[f"{label}: {name} is not the support point along ±n (> tol)"].append(
                desc(h[j], f"{name}=({float(p[j][0])!r}, {float(p[j][1])!r}) |n·p - h|={float(sup[j])!r}"))
    mid = np.hypot(*(cp - 0.5 * (p1 + p2)).T)
    for j in np.flatnonzero(~(mid <= 1e-9 * size[h])):
        fails[f"{label}: contactPoint is not the midpoint"].append(
            desc(h[j], f"cp=({float(cp[j][0])!r}, {float(cp[j][1])!r})"))
    dd = np.abs(d[h] - (nx * (p1[:, 0] - p2[:, 0]) + ny * (p1[:, 1] - p2[:, 1])))
    for j in np.flatnonzero(~(dd <= t)):
        fails[f"{label}: depth != n·(point1 - point2) (> tol)"].append(desc(h[j], f"diff={float(dd[j])!r}"))
    stats[f"{label} hits"] = len(h)
    stats[f"{label} iterations"] = res["it"][h]


STRICT = ("false negative", "false positive", "not > 0", "not unit", "not the midpoint")

CONTACT_KINDS = [("se", "se", 10000, 101), ("poly", "poly", 10000, 202), ("se", "disk", 10000, 303),
                 ("poly", "disk", 2000, 404), ("se", "poly", 2000, 505)]


@pytest.mark.parametrize("kA,kB,npairs,seed", CONTACT_KINDS, ids=[f"{a}-{b}" for a, b, _, _ in CONTACT_KINDS])
def test_contact_depth_vs_brute_force_mtd(kA, kB, npairs, seed, mat, capsys):
    import collections
    import time

    t0 = time.time()
    PA, PB, reg = random_pairs(seed, npairs, kA, kB)
    ref, theta, second = brute_mtd(PA, PB)
    t1 = time.time()
    size = np.minimum(shape_size(PA), shape_size(PB))
    tol = 1e-3 * size
    SA, SB = _make_shapes(PA, kA, mat), _make_shapes(PB, kB, mat)
    fwd = _run(SA, SB, PA, PB)
    rev = _run(SB, SA, PB, PA)
    t2 = time.time()
    fails = collections.defaultdict(list)
    stats = {}
    _check_one_order("A-B", kA, kB, PA, PB, reg, ref, theta, fwd, tol, size, fails, stats)
    theta_r = np.mod(theta + math.pi, 2 * math.pi)
    _check_one_order("B-A", kB, kA, PB, PA, reg, ref, theta_r, rev, tol, size, fails, stats)
    # symmetry: same depth, opposite normals (both attain the MTD; angle distribution printed)
    both = fwd["hit"] & rev["hit"]
    dsym = np.abs(fwd["depth"] - rev["depth"])
    for i in np.flatnonzero(both & (dsym > tol)):
        fails["symmetry: |depth(A,B) - depth(B,A)| > tol"].append(
            _describe(kA, kB, PA, PB, reg, i, ref, theta, fwd, f"depth(B,A)={float(rev['depth'][i])!r}"))
    with np.errstate(invalid="ignore", divide="ignore"):
        nsym = np.abs(np.angle((fwd["normal"][:, 0] + 1j * fwd["normal"][:, 1])
                               / -(rev["normal"][:, 0] + 1j * rev["normal"][:, 1])))
    untied = both & (ref > tol) & (second - ref > tol)
    with capsys.disabled():
        print(f"\n[{kA}-{kB}] {npairs} pairs: reference {t1 - t0:.1f} s, sudodem (both orders) {t2 - t1:.1f} s; "
              f"touching (reference depth > 0) {int((ref > 0).sum())}, deeper than tol {int((ref > tol).sum())}, "
              f"reported A-B {int(fwd['hit'].sum())} / B-A {int(rev['hit'].sum())}; near-tie MTDs "
              f"{int(((ref > tol) & (second - ref <= tol)).sum())}")
        for lab in ("A-B", "B-A"):
            ncons, e, rg = stats[f"{lab} depth"]
            parts = []
            for r_ in ("shallow", "moderate", "deep", "axis"):
                sel = rg == r_
                if sel.any():
                    parts.append(f"{r_}: n={int(sel.sum())} max={e[sel].max():.3g} "
                                 f"p99.9={np.percentile(e[sel], 99.9):.3g}")
            print(f"  {lab} depth error / tol: " + "; ".join(parts))
            ang = stats[f"{lab} normal-angle"]
            if len(ang):
                print(f"  {lab} angle(normal, reference normal) [rad] p50={np.median(ang):.2e} "
                      f"p99={np.percentile(ang, 99):.2e} max={ang.max():.2e}")
            it = stats[f"{lab} iterations"]
            if len(it):
                u, c = np.unique(it, return_counts=True)
                hist = ", ".join(f"{a}:{b}" for a, b in zip(u[:25], c[:25])) + (" ..." if len(u) > 25 else "")
                print(f"  {lab} iterations: min {it.min()} median {np.median(it):g} p90 {np.percentile(it, 90):g} "
                      f"p99 {np.percentile(it, 99):g} p99.9 {np.percentile(it, 99.9):g} max {it.max()}; counts {hist}")
        if untied.any():
            print(f"  symmetry angle(n(A,B), -n(B,A)) [rad] on {int(untied.sum())} untied pairs: "
                  f"p50={np.median(nsym[untied]):.2e} p99={np.percentile(nsym[untied], 99):.2e} "
                  f"max={nsym[untied].max():.2e}")
        for k, v in fails.items():
            print(f"  FAIL {k}: {len(v)}")
    msgs = []
    for k, v in fails.items():
        strict = any(s in k for s in STRICT)
        if "depth" in k and "symmetry" not in k and "n·" not in k:
            base = stats[f"{k.split(':')[0]} depth"][0]
        elif "symmetry" in k:
            base = int(both.sum())
        else:
            base = stats[f"{k.split(':')[0]} hits"]
        if strict or len(v) > 0.001 * base:
            msgs.append(f"{k}: {len(v)} of {base} pairs (allowed: {0 if strict else int(0.001 * base)})\n    "
                        + "\n    ".join(v[:12]))
    assert not msgs, "\n".join(msgs)
