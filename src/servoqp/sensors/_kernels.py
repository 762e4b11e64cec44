"""The sensors' per-beam and per-point arithmetic, compiled (numba).

The laser's ray casting on circles, its echoes, the scan's cleaning, its runs of echoes and the
local fit of an obstacle's closest point; the camera's projection of the target's points and the
rows that keep them in its image (the field of view); the circles' clearance to the base's
outline.

:mod:`servoqp.sensors.laser` states what each step means and holds the public API; these functions
are its loops over beams, written once, in the order of operations documented there. They take
arrays and scalars only and check nothing: their callers validated every input where it entered.
Compiled on first use and cached beside this file (``cache=True``), so that a process pays for
the compilation once per installation, not once per run; a division by zero gives ``inf`` or
NaN as in numpy (``error_model="numpy"``), never an exception from inside a loop.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numba import njit, types
from numba.extending import intrinsic

if TYPE_CHECKING:

    def fma(a: float, b: float, c: float) -> float:
        """``a b + c`` rounded once."""
        ...

else:

    @intrinsic
    def fma(typingctx, a, b, c):  # pragma: no cover - compiled
        """``a b + c`` rounded once (LLVM's ``llvm.fma.f64``, exact on every CPU)."""

        def codegen(context, builder, signature, args):
            return builder.fma(*args)

        return types.float64(types.float64, types.float64, types.float64), codegen


MOMENT_BLOCK = 256
"""Points per block of the fit's moments: the BLAS's blocking of a product's inner dimension."""


@njit(cache=True, error_model="numpy")
def hypot(x: float, y: float) -> float:  # pragma: no cover - compiled
    """``sqrt(x^2 + y^2)`` correctly rounded, by the same steps as Python's ``math.hypot``.

    Scaled to the larger magnitude's binade, the squares summed with their rounding errors
    kept (exact products by :func:`fma`, compensated sums), then one step of differential
    correction of the root. (The C library's ``hypot`` differs in the last bit of about 1 in
    200 results.)
    """
    ax, ay = abs(x), abs(y)
    if math.isinf(ax) or math.isinf(ay):
        return math.inf
    largest = max(ax, ay)
    if math.isnan(largest) or largest == 0.0:
        return largest
    exponent = math.frexp(largest)[1]
    if exponent < -1021:  # subnormal inputs: no extra precision needed
        return math.hypot(ax, ay)
    scale = math.ldexp(1.0, -exponent)
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for value in (ax, ay):
        value *= scale
        square = value * value
        frac1 += fma(value, value, -square)
        total = csum + square
        frac2 += (csum - total) + square
        csum = total
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    square = -h * h
    frac1 += fma(-h, h, -square)
    total = csum + square
    frac2 += (csum - total) + square
    csum = total
    h += (csum - 1.0 + (frac1 + frac2)) / (2.0 * h)
    return h / scale


@njit(cache=True, error_model="numpy")
def pairwise_sum(values: np.ndarray) -> float:  # pragma: no cover - compiled
    """The sum of ``values`` in numpy's pairwise order, to the last bit of ``np.add.reduce``.

    Below 8 values one by one; up to 128, eight partial sums; above, the two halves apart.
    """
    n = len(values)
    if n < 8:
        total = 0.0
        for i in range(n):
            total += values[i]
        return total
    if n <= 128:
        r = values[:8].copy()
        i = 8
        while i < n - n % 8:
            for j in range(8):
                r[j] += values[i + j]
            i += 8
        total = float(((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7])))
        while i < n:
            total += values[i]
            i += 1
        return total
    half = n // 2
    half -= half % 8
    return pairwise_sum(values[:half]) + pairwise_sum(values[half:])


@njit(cache=True, error_model="numpy")
def cast_circles(  # pragma: no cover - compiled
    count: int,
    circles: np.ndarray,
    x: float,
    y: float,
    c: float,
    s: float,
    first: float,
    step: float,
    full_circle: bool,
    directions: np.ndarray,
) -> np.ndarray:
    """The ``count`` beams' ranges to the circles ``(cx, cy, radius)``, ``inf`` where none is hit.

    Only the beams of a circle's sector (within ``asin(R / rho)`` of its centre's bearing) are
    cast; on a full-circle scan the sector may cross the seam at ``-pi``. A laser inside a
    circle sees nothing beyond it: every range 0.
    """
    ranges = np.full(count, np.inf)
    for k in range(len(circles)):
        wx, wy = circles[k, 0] - x, circles[k, 1] - y
        radius = circles[k, 2]
        fx, fy = c * wx + s * wy, -s * wx + c * wy  # centre in the laser frame
        rho = hypot(fx, fy)
        if rho <= radius:
            ranges[:] = 0.0
            return ranges
        half = math.asin(radius / rho)
        bearing = math.atan2(fy, fx)
        lo = math.ceil((bearing - half - first) / step - 1e-9)
        hi = math.floor((bearing + half - first) / step + 1e-9) + 1
        if full_circle and lo < 0:
            lo, hi = lo + count, hi + count
        if not full_circle:
            lo, hi = max(lo, 0), min(hi, count)
        c_sq = rho * rho - radius * radius
        # The sector as at most two runs of beams, across the seam at -pi; each run's distances
        # to the centre's foot as numpy's matrix-vector product rounds them (one beam: a dot).
        for start, stop in ((lo, min(hi, count)), (0, hi - count)):
            single = stop - start == 1
            for beam in range(start, stop):
                ux, uy = directions[beam, 0], directions[beam, 1]
                b = ux * fx + uy * fy if single else fma(ux, fx, uy * fy)
                t = b - math.sqrt(max(b * b - c_sq, 0.0))
                if t < ranges[beam]:
                    ranges[beam] = t
    return ranges


@njit(cache=True, error_model="numpy")
def cast_segments(  # pragma: no cover - compiled
    starts: np.ndarray, edges: np.ndarray, x: float, y: float, directions: np.ndarray
) -> np.ndarray:
    """Each unit ray ``(x, y) + t u`` (``directions``, the world's) to the first segment it meets.

    The segments ``start + s edge``, ``s`` in [0, 1] (any polygons' edges stacked); ``inf``
    where a ray meets none. Per ray and segment, with ``w = start - (x, y)``: ``denom = u x
    edge``, ``t = (w x edge) / denom``, ``s = (w x u) / denom``; a hit where ``|denom| >
    1e-12``, ``t >= 0`` and ``0 <= s <= 1``. Each product and difference as numpy's
    elementwise arithmetic rounds it (no fused multiply-add).
    """
    count = len(directions)
    ranges = np.full(count, np.inf)
    for k in range(len(starts)):
        wx, wy = starts[k, 0] - x, starts[k, 1] - y
        ex, ey = edges[k, 0], edges[k, 1]
        across = wx * ey - wy * ex
        for beam in range(count):
            ux, uy = directions[beam, 0], directions[beam, 1]
            denom = ux * ey - uy * ex
            if not abs(denom) > 1e-12:
                continue
            t = across / denom
            s = (wx * uy - wy * ux) / denom
            if t >= 0.0 and s >= 0.0 and s <= 1.0 and t < ranges[beam]:
                ranges[beam] = t
    return ranges


@njit(cache=True, error_model="numpy")
def echoes(  # pragma: no cover - compiled
    ranges: np.ndarray,
    min_range: float,
    max_range: float,
    noise: np.ndarray,
    lost: np.ndarray,
    dropout: float,
    ghosts: np.ndarray,
    spurious: float,
    ghost_ranges: np.ndarray,
) -> np.ndarray:
    """Which beams return an echo; ``ranges`` made the measured ranges in place.

    A beam whose surface lies within ``[min_range, max_range]`` echoes; its range gets the
    noise (``noise``, one draw per beam, or none), not below ``min_range``. Faults, each from
    one uniform draw per beam (or none): a beam whose ``lost`` draw is below ``dropout`` loses
    its echo; one whose ``ghosts`` draw is below ``spurious`` echoes at ``ghost_ranges``. A
    beam without an echo reads ``max_range``.
    """
    count = len(ranges)
    hit = np.empty(count, dtype=np.bool_)
    for i in range(count):
        r = ranges[i]
        echo = min_range <= r <= max_range
        if echo and len(noise):
            r = max(r + noise[i], min_range)
        if len(lost) and lost[i] < dropout:
            echo = False
        if len(ghosts) and ghosts[i] < spurious:
            r, echo = ghost_ranges[i], True
        hit[i] = echo
        ranges[i] = r if echo else max_range
    return hit


@njit(cache=True, error_model="numpy")
def scan(  # pragma: no cover - compiled
    count: int,
    circles: np.ndarray,
    floor: np.ndarray,
    x: float,
    y: float,
    yaw: float,
    first: float,
    step: float,
    full_circle: bool,
    directions: np.ndarray,
    min_range: float,
    max_range: float,
    noise: np.ndarray,
    lost: np.ndarray,
    dropout: float,
    ghosts: np.ndarray,
    spurious: float,
    ghost_ranges: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """One scan from the pose ``(x, y, yaw)``: the ranges and which beams echo.

    :func:`cast_circles`, then no farther than ``floor`` (the other obstacles' ranges, or
    none), then :func:`echoes`.
    """
    ranges = cast_circles(
        count, circles, x, y, math.cos(yaw), math.sin(yaw), first, step, full_circle, directions
    )
    for i in range(len(floor)):
        ranges[i] = min(ranges[i], floor[i])
    hit = echoes(
        ranges, min_range, max_range, noise, lost, dropout, ghosts, spurious, ghost_ranges
    )
    return ranges, hit


@njit(cache=True, error_model="numpy")
def circle_clearances(  # pragma: no cover - compiled
    x: float,
    y: float,
    theta: float,
    circles: np.ndarray,
    vertices: np.ndarray,
    edges: np.ndarray,
    edge_norms: np.ndarray,
) -> np.ndarray:
    """Each circle's ``(cx, cy, radius)`` distance to a convex outline (negative inside).

    The outline is at the pose ``(x, y, theta)``. The circle's centre in the outline's frame
    (``R(theta)^T (c - p)``, as numpy's matrix product rounds it), its distance to the
    nearest point of each edge, signed by whether it lies inside every edge, less the radius.
    """
    c, s = math.cos(theta), math.sin(theta)
    count = len(vertices)
    out = np.empty(len(circles))
    for i in range(len(circles)):
        dx, dy = circles[i, 0] - x, circles[i, 1] - y
        if len(circles) == 1:  # a single row: numpy's vector-matrix product, each term rounded
            lx, ly = dx * c + dy * s, dx * -s + dy * c
        else:
            lx, ly = fma(dy, s, dx * c), fma(dy, c, dx * -s)
        nearest, inside = math.inf, True
        for k in range(count):
            px, py = lx - vertices[k, 0], ly - vertices[k, 1]
            ex, ey = edges[k, 0], edges[k, 1]
            along = min(max((px * ex + py * ey) / edge_norms[k], 0.0), 1.0)
            gx, gy = px - along * ex, py - along * ey
            nearest = min(nearest, gx * gx + gy * gy)
            inside = inside and ey * px - ex * py <= 0.0
        gap = math.sqrt(nearest)
        out[i] = (-gap if inside else gap) - circles[i, 2]
    return out


@njit(cache=True, error_model="numpy")
def box_clearances(  # pragma: no cover - compiled
    x: float, y: float, theta: float, circles: np.ndarray, box: np.ndarray
) -> np.ndarray:
    """Each circle's ``(cx, cy, radius)`` distance to a rectangle (negative inside).

    The rectangle ``box = (x_min, x_max, y_min, y_max)`` in its own frame, at the pose ``(x, y,
    theta)``: the circle's centre in that frame (each term rounded), its distance to the box by
    :func:`hypot`, or minus its depth inside, less the radius. Python's ``max`` and ``min``
    (the first of equal values kept), as :meth:`servoqp.sim.scene.Footprint.clearance` writes
    it.
    """
    c, s = math.cos(theta), math.sin(theta)
    x_min, x_max, y_min, y_max = box[0], box[1], box[2], box[3]
    out = np.empty(len(circles))
    for i in range(len(circles)):
        dx, dy = circles[i, 0] - x, circles[i, 1] - y
        px, py = c * dx + s * dy, -s * dx + c * dy
        ox = x_min - px
        ox = 0.0 if ox < 0.0 else ox
        ox = px - x_max if px - x_max > ox else ox
        oy = y_min - py
        oy = 0.0 if oy < 0.0 else oy
        oy = py - y_max if py - y_max > oy else oy
        if ox == 0.0 and oy == 0.0:
            inside = px - x_min
            for depth in (x_max - px, py - y_min, y_max - py):
                inside = depth if depth < inside else inside
            out[i] = -inside - circles[i, 2]
        else:
            out[i] = hypot(ox, oy) - circles[i, 2]
    return out


@njit(cache=True, error_model="numpy")
def clearances(  # pragma: no cover - compiled
    x: float,
    y: float,
    theta: float,
    circles: np.ndarray,
    box: np.ndarray,
    boxed: bool,
    vertices: np.ndarray,
    edges: np.ndarray,
    edge_norms: np.ndarray,
    out: np.ndarray,
) -> float:
    """Each circle's clearance to the outline into ``out``; returns the least of them.

    :func:`box_clearances` where the outline is the rectangle ``box`` (``boxed``), else
    :func:`circle_clearances`. The least is Python's ``min`` of them (the first of equal
    values): one float handed back, the values in the caller's array.
    """
    if boxed:
        values = box_clearances(x, y, theta, circles, box)
    else:
        values = circle_clearances(x, y, theta, circles, vertices, edges, edge_norms)
    least: float = values[0]
    for i in range(len(values)):
        out[i] = values[i]
        if values[i] < least:
            least = values[i]
    return least


@njit(cache=True, error_model="numpy")
def project(  # pragma: no cover - compiled
    pose: np.ndarray,
    points: np.ndarray,
    bounds: np.ndarray,
    min_depth: float,
    s: np.ndarray,
    depths: np.ndarray,
    in_image: np.ndarray,
) -> bool:
    """The points' normalised coordinates ``s`` (2n,), depths, and which are in the image.

    Written into the caller's ``s``, ``depths`` and ``in_image`` (a compiled function that
    returns a new array pays more for handing it to Python than these loops cost).

    ``p_c = R^T (p - t)`` for the camera pose ``(R, t)`` (the matrix product's fused
    multiply-adds, in order), ``s = (X / Z, Y / Z)``; a point is in the image when in front
    (``Z > 0``) and within ``bounds = (x_min, x_max, y_min, y_max)``. The last value: whether a
    point lies within ``min_depth`` of the focal plane (no image).
    """
    n = len(points)
    flat = False
    for i in range(n):
        wx, wy, wz = (
            points[i, 0] - pose[0, 3],
            points[i, 1] - pose[1, 3],
            points[i, 2] - pose[2, 3],
        )
        c = np.empty(3)
        for j in range(3):
            if n == 1:  # a single row: numpy's vector-matrix product, each term rounded
                c[j] = wx * pose[0, j] + wy * pose[1, j] + wz * pose[2, j]
            else:
                c[j] = fma(wz, pose[2, j], fma(wy, pose[1, j], wx * pose[0, j]))
        depths[i] = c[2]
        flat = flat or abs(c[2]) < min_depth
        x, y = c[0] / c[2], c[1] / c[2]
        s[2 * i], s[2 * i + 1] = x, y
        in_image[i] = (
            c[2] > 0.0 and bounds[0] <= x and bounds[1] >= x and bounds[2] <= y and bounds[3] >= y
        )
    return flat


@njit(
    "Tuple((f8[:, :], f8[:]))(f8[:], f8[:], f8[:, :], b1, f8, f8[:], f8[:])",
    cache=True,
    error_model="numpy",
)
def view_rows(  # pragma: no cover - compiled
    s: np.ndarray,
    depths: np.ndarray,
    J: np.ndarray,
    reduced: bool,
    gain: float,
    high: np.ndarray,
    low: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The field of view's rows ``G = [R; -R]``, ``h = [high - gain s; gain s - low]``.

    ``R = L(s, Z) J`` (2n x nu), the features' rates over the inputs: ``L`` the interaction
    matrix of each point (``reduced``: its columns ``V_x, V_z, Omega_y``, 3; else all 6), its
    entries as :mod:`servoqp.sensors.visual` writes them, and the product as the BLAS sums a
    matrix product of two columns or more (each entry's terms by fused multiply-adds, in
    order; its caller computes a one-column product with numpy). Compiled when this module is
    imported, for arrays of any layout.
    """
    n = len(depths)
    m, nu, k = 2 * n, J.shape[1], J.shape[0]
    G = np.empty((2 * m, nu))
    h = np.empty(2 * m)
    row = np.zeros(6)
    for i in range(n):
        X, Y = s[2 * i], s[2 * i + 1]
        inv_z = 1.0 / depths[i]
        for c in range(2):
            if reduced:  # [-1/Z, X/Z, -(1 + X^2)] and [0, Y/Z, -X Y]
                row[0] = -inv_z if c == 0 else 0.0
                row[1] = X * inv_z if c == 0 else Y * inv_z
                row[2] = -1.0 - X * X if c == 0 else -X * Y
            elif c == 0:  # [-1/Z, 0, X/Z, X Y, -(1 + X^2), Y]
                row[0], row[1], row[2] = -inv_z, 0.0, X * inv_z
                row[3], row[4], row[5] = X * Y, -(1.0 + X * X), Y
            else:  # [0, -1/Z, Y/Z, 1 + Y^2, -X Y, -X]
                row[0], row[1], row[2] = 0.0, -inv_z, Y * inv_z
                row[3], row[4], row[5] = 1.0 + Y * Y, -X * Y, -X
            r = 2 * i + c
            for j in range(nu):
                total = row[0] * J[0, j]
                for q in range(1, k):
                    total = fma(row[q], J[q, j], total)
                G[r, j] = total
                G[m + r, j] = -total
    for r in range(m):
        gain_s = gain * s[r]
        h[r] = high[r] - gain_s
        h[m + r] = gain_s - low[r]
    return G, h


@njit(cache=True, error_model="numpy")
def runs(  # pragma: no cover - compiled
    ranges: np.ndarray,
    directions: np.ndarray,
    beams: np.ndarray,
    full_circle: bool,
    window: float,
    missing_beams: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The runs of the echoes of ``beams``, one per obstacle, as ``(order, bounds)``.

    Run ``j`` is the positions ``order[bounds[j]:bounds[j + 1]]`` in ``beams``. Consecutive
    echoes belong to one run while at most ``missing_beams`` beams without an echo lie
    between them and they are at most ``2 window`` apart; on a full-circle scan whose first and
    last beams both return an echo, the last run continues into the first (it is listed first).
    """
    n = len(beams)
    count = len(ranges)
    gap_sq = (2.0 * window) ** 2
    starts = np.empty(n + 1, dtype=np.int64)
    m = 0
    if n:
        starts[0] = 0
        m = 1
    for i in range(1, n):
        a, b = beams[i - 1], beams[i]
        dx = ranges[b] * directions[b, 0] - ranges[a] * directions[a, 0]
        dy = ranges[b] * directions[b, 1] - ranges[a] * directions[a, 1]
        if b - a > 1 + missing_beams or dx * dx + dy * dy > gap_sq:
            starts[m] = i
            m += 1
    order = np.arange(n)
    bounds = np.empty(m + 1, dtype=np.int64)
    bounds[:m] = starts[:m]
    bounds[m] = n
    if full_circle and m > 1 and beams[0] == 0 and beams[n - 1] == count - 1:
        a, b = beams[0], beams[n - 1]
        dx = ranges[a] * directions[a, 0] - ranges[b] * directions[b, 0]
        dy = ranges[a] * directions[a, 1] - ranges[b] * directions[b, 1]
        if dx * dx + dy * dy <= gap_sq:  # the last run, then the first, as one
            last = bounds[m - 1]
            tail = n - last
            order = np.concatenate((order[last:], order[:last]))
            merged = np.empty(m, dtype=np.int64)
            merged[0] = 0
            for j in range(1, m):
                merged[j] = bounds[j] + tail
            merged[m - 1] = n
            bounds = merged
    return order, bounds


@njit(cache=True, error_model="numpy")
def clean(  # pragma: no cover - compiled
    ranges: np.ndarray,
    hit: np.ndarray,
    directions: np.ndarray,
    full_circle: bool,
    window: float,
    min_echoes: int,
    spike_gap: float,
    missing_beams: int,
) -> np.ndarray:
    """The beams whose echoes are no obstacle: spikes, then runs shorter than ``min_echoes``.

    A spike is an echo farther than ``spike_gap`` from both its neighbours while they are
    closer to each other; the runs are those of :func:`runs` over the echoes left.
    """
    beams = np.flatnonzero(hit)
    n = len(beams)
    drop = np.zeros(n, dtype=np.bool_)
    px = ranges[beams] * directions[beams, 0]
    py = ranges[beams] * directions[beams, 1]
    for i in range(1, n - 1):
        before = math.sqrt((px[i] - px[i - 1]) ** 2 + (py[i] - py[i - 1]) ** 2)
        after = math.sqrt((px[i + 1] - px[i]) ** 2 + (py[i + 1] - py[i]) ** 2)
        across = math.sqrt((px[i + 1] - px[i - 1]) ** 2 + (py[i + 1] - py[i - 1]) ** 2)
        nearest = min(before, after)
        drop[i] = nearest > spike_gap and across < nearest
    kept = np.flatnonzero(~drop)
    order, bounds = runs(ranges, directions, beams[kept], full_circle, window, missing_beams)
    for j in range(len(bounds) - 1):
        if bounds[j + 1] - bounds[j] < min_echoes:
            for i in range(bounds[j], bounds[j + 1]):
                drop[kept[order[i]]] = True
    return beams[drop]


@njit(cache=True, error_model="numpy")
def smallest_eigenvector(  # pragma: no cover - compiled
    m00: float, m01: float, m02: float, m11: float, m12: float, m22: float
) -> tuple[float, float, float]:
    """Unit eigenvector of the smallest eigenvalue of a symmetric positive semi-definite 3x3.

    Closed form: the eigenvalue by the trigonometric solution of the characteristic cubic, the
    vector as the largest cross product of two rows of ``M - lambda I`` (the eigenvalue must be
    simple, which it is for three or more distinct points).
    """
    off = m01 * m01 + m02 * m02 + m12 * m12
    mean = (m00 + m11 + m22) / 3.0
    d0, d1, d2 = m00 - mean, m11 - mean, m22 - mean
    spread = math.sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * off) / 6.0)
    if spread == 0.0:
        return (1.0, 0.0, 0.0)
    det = (
        d0 * (d1 * d2 - m12 * m12) - m01 * (m01 * d2 - m12 * m02) + m02 * (m01 * m12 - d1 * m02)
    ) / math.pow(spread, 3.0)
    phi = math.acos(min(max(0.5 * det, -1.0), 1.0)) / 3.0
    lam = mean + 2.0 * spread * math.cos(phi + 2.0 * math.pi / 3.0)
    a0, a1, a2 = m00 - lam, m01, m02
    b0, b1, b2 = m01, m11 - lam, m12
    c0, c1, c2 = m02, m12, m22 - lam
    best0, best1, best2, size = 1.0, 0.0, 0.0, -1.0
    for pair in range(3):
        if pair == 0:
            u0, u1, u2, w0, w1, w2 = a0, a1, a2, b0, b1, b2
        elif pair == 1:
            u0, u1, u2, w0, w1, w2 = a0, a1, a2, c0, c1, c2
        else:
            u0, u1, u2, w0, w1, w2 = b0, b1, b2, c0, c1, c2
        v0, v1, v2 = u1 * w2 - u2 * w1, u2 * w0 - u0 * w2, u0 * w1 - u1 * w0
        norm = v0 * v0 + v1 * v1 + v2 * v2
        if norm > size:
            best0, best1, best2, size = v0, v1, v2, norm
    root = math.sqrt(size)
    return (best0 / root, best1 / root, best2 / root)


@njit(cache=True, error_model="numpy")
def fit_local(  # pragma: no cover - compiled
    px: np.ndarray, py: np.ndarray, rx: float, ry: float
) -> tuple[float, float, float, float]:
    """``(distance, nx, ny, curvature)`` from ``(rx, ry)`` to the curve through the points.

    The distance, the unit normal at its foot (towards the reference) and the signed curvature.

    Fits ``F(p) = a |p|^2 + b px + c py + e = 0`` by Taubin's method (exact on noise-free
    circles, and a line when ``a = 0``): on data centred at its mean it is the smallest
    eigenvector of a 3x3 symmetric problem. ``F`` is then scaled to Pratt's normalisation
    ``b^2 + c^2 - 4 a e = 1`` and signed so that ``F(reference) > 0``; the distance is then
    ``2F / (1 + sqrt(1 + 4 a F))`` (exact for circles and lines) and the signed curvature ``2a``.
    One point: the distance to it, no curvature; two: the line through them.
    """
    n = len(px)
    if n == 1:
        ox, oy = rx - px[0], ry - py[0]
        norm = hypot(ox, oy)
        return norm, ox / norm, oy / norm, 0.0
    # Coordinates relative to the middle point and scaled, for conditioning.
    ox, oy = px[n // 2], py[n // 2]
    squares = np.empty(2 * n)
    for i in range(n):
        squares[2 * i] = (px[i] - ox) * (px[i] - ox)
        squares[2 * i + 1] = (py[i] - oy) * (py[i] - oy)
    scale = math.sqrt(pairwise_sum(squares) / n)
    if scale == 0.0:
        scale = 1.0
    ux = (px - ox) / scale
    uy = (py - oy) / scale
    rx, ry = (rx - ox) / scale, (ry - oy) / scale
    if n == 2:
        dx, dy = ux[1] - ux[0], uy[1] - uy[0]
        norm = hypot(dx, dy)
        a, b, c = 0.0, -dy / norm, dx / norm
        e = -(b * ux[0] + c * uy[0])
    else:
        # The moments of Z = [x, y, x^2 + y^2] as the BLAS accumulates Z^T Z (a rank-k update):
        # each product added by one fused multiply-add, in order, within blocks of at most
        # MOMENT_BLOCK points (the last two blocks halved), the blocks' sums then added.
        sx = sy = sz = sxx = sxy = sxz = syy = syz = szz = 0.0
        start = 0
        while start < n:
            size = n - start
            if size >= 2 * MOMENT_BLOCK:
                size = MOMENT_BLOCK
            elif size > MOMENT_BLOCK:
                size = (size + 1) // 2
            bxx = bxy = bxz = byy = byz = bzz = 0.0
            for i in range(start, start + size):
                xi, yi = ux[i], uy[i]
                zi = xi * xi + yi * yi
                sx += xi
                sy += yi
                sz += zi
                bxx = fma(xi, xi, bxx)
                bxy = fma(xi, yi, bxy)
                bxz = fma(xi, zi, bxz)
                byy = fma(yi, yi, byy)
                byz = fma(yi, zi, byz)
                bzz = fma(zi, zi, bzz)
            if start == 0:
                sxx, sxy, sxz, syy, syz, szz = bxx, bxy, bxz, byy, byz, bzz
            else:
                sxx, sxy, sxz = sxx + bxx, sxy + bxy, sxz + bxz
                syy, syz, szz = syy + byy, syz + byz, szz + bzz
            start += size
        mx, my, mz = sx / n, sy / n, sz / n
        # Centre at the mean: x' = x - mx, z' = |p - m|^2 - mean = z - 2 mx x - 2 my y + k0.
        cxx, cyy, cxy = sxx / n - mx * mx, syy / n - my * my, sxy / n - mx * my
        czz_raw = szz / n - mz * mz
        cxz_raw, cyz_raw = sxz / n - mx * mz, syz / n - my * mz
        cxz = cxz_raw - 2.0 * (mx * cxx + my * cxy)
        cyz = cyz_raw - 2.0 * (mx * cxy + my * cyy)
        czz = (
            czz_raw
            - 4.0 * (mx * cxz_raw + my * cyz_raw)
            + 4.0 * (mx * mx * cxx + 2.0 * mx * my * cxy + my * my * cyy)
        )
        z_mean = cxx + cyy  # mean of |p - m|^2
        # Taubin: minimise sum F_i^2 subject to 4 a^2 z_mean + b^2 + c^2 = 1, with e fixed by
        # the centring; scaling a by k = 2 sqrt(z_mean) makes the problem symmetric.
        k = 2.0 * math.sqrt(z_mean)
        a, b, c = smallest_eigenvector(czz / (k * k), cxz / k, cyz / k, cxx, cxy, cyy)
        a /= k
        # Back from the centred coordinates: F = a |p - m|^2 + b (x - mx) + c (y - my) - a z_mean.
        e = a * (mx * mx + my * my - z_mean) - b * mx - c * my
        b, c = b - 2.0 * a * mx, c - 2.0 * a * my
        root = math.sqrt(b * b + c * c - 4.0 * a * e)
        a, b, c, e = a / root, b / root, c / root, e / root
    F = a * (rx * rx + ry * ry) + b * rx + c * ry + e
    if F < 0.0:
        a, b, c, e, F = -a, -b, -c, -e, -F
    distance = 2.0 * F / (1.0 + math.sqrt(max(1.0 + 4.0 * a * F, 0.0)))
    gx, gy = 2.0 * a * rx + b, 2.0 * a * ry + c
    norm = hypot(gx, gy)
    return distance * scale, gx / norm, gy / norm, 2.0 * a / scale


@njit(cache=True, error_model="numpy")
def _run(keep: np.ndarray, centre: int) -> tuple[int, int]:  # pragma: no cover - compiled
    """First and last positions of the run of kept positions around ``centre``."""
    lo = centre
    while lo > 0 and keep[lo - 1]:
        lo -= 1
    hi = centre
    if keep[centre]:
        while hi + 1 < len(keep) and keep[hi + 1]:
            hi += 1
    else:
        hi = centre - 1
    return lo, hi


@njit(cache=True, error_model="numpy")
def neighbourhood(  # pragma: no cover - compiled
    ranges: np.ndarray,
    hit: np.ndarray,
    directions: np.ndarray,
    step: float,
    full_circle: bool,
    beam: int,
    window: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The echoes around ``beam`` that the local fit uses, ``(px, py)`` in the laser frame.

    The run of consecutive beams that return an echo within ``window`` of the echo of ``beam``
    (on a full-circle scan the last and first beams are neighbours). When that run holds fewer
    than 3 echoes, the nearest consecutive echoes make it up to 3. Two obstacles closer to each
    other than ``window`` are seen as one.
    """
    count = len(ranges)
    spacing = max(ranges[beam] * step, 1e-6)
    # Echoes within the window are at most window / (r res) beams apart (normal incidence).
    half = min(int(window / spacing) + 3, (count - 1) // 2)
    lo, hi = beam - half, beam + half + 1
    if full_circle and (lo < 0 or hi > count):
        index = np.arange(lo, hi) % count
        centre = half
    else:
        lo, hi = max(lo, 0), min(hi, count)
        index = np.arange(lo, hi)
        centre = beam - lo
    size = len(index)
    px = np.empty(size)
    py = np.empty(size)
    keep = np.empty(size, dtype=np.bool_)
    echo = np.empty(size, dtype=np.bool_)
    for i in range(size):
        b = index[i]
        px[i] = ranges[b] * directions[b, 0]
        py[i] = ranges[b] * directions[b, 1]
    window_sq = window * window
    for i in range(size):
        echo[i] = hit[index[i]]
        dx, dy = px[i] - px[centre], py[i] - py[centre]
        keep[i] = echo[i] and dx * dx + dy * dy <= window_sq
    lo, hi = _run(keep, centre)
    if hi - lo < 2:
        lo, hi = _run(echo, centre)
        if hi - lo >= 2:
            lo, hi = max(lo, min(centre - 1, hi - 2)), min(hi, max(centre + 1, lo + 2))
    return px[lo : hi + 1].copy(), py[lo : hi + 1].copy()


@njit(cache=True, error_model="numpy")
def seen_through(  # pragma: no cover - compiled
    ranges: np.ndarray,
    hit: np.ndarray,
    first: float,
    step: float,
    last: float,
    full_circle: bool,
    x: float,
    y: float,
    margin: float,
) -> bool:
    """Whether the beams towards ``(x, y)`` (laser frame) pass it by more than ``margin``.

    The beam nearest to its direction and its two neighbours: if none returns an echo before
    ``|point| + margin``, the laser sees through the point. A point outside the field of view
    is not seen through.
    """
    count = len(ranges)
    if count < 2:
        return False
    offset = (math.atan2(y, x) - first) % (2.0 * math.pi)
    beam = round(offset / step)
    reach = hypot(x, y) + margin
    if not full_circle and (beam > count - 1 + 0.5 or offset > last - first + 0.5 * step):
        return False
    for k in range(-1, 2):
        b = beam + k
        if full_circle:
            b %= count
        elif b < 0 or b >= count:
            continue
        if hit[b] and ranges[b] <= reach:
            return False
    return True


@njit(cache=True, error_model="numpy")
def measure_at(  # pragma: no cover - compiled
    ranges: np.ndarray,
    hit: np.ndarray,
    directions: np.ndarray,
    first: float,
    step: float,
    last: float,
    full_circle: bool,
    beam: int,
    rx: float,
    ry: float,
    window: float,
) -> tuple[float, float, float, float, int]:
    """``(distance, nx, ny, curvature, n_points)`` of the obstacle whose nearest echo is ``beam``.

    The echo nearest to the reference ``(rx, ry)`` (laser frame); the normal in the laser frame.

    A fit whose foot point lies beyond its echoes, in space the laser sees as free (a few echoes
    at an obstacle's edge fitted by a wide circle), is false: the nearest echo decides. A foot in
    a closer obstacle's shadow (an edge continued) is kept.
    """
    px, py = neighbourhood(ranges, hit, directions, step, full_circle, beam, window)
    distance, nx, ny, curvature = fit_local(px, py, rx, ry)
    fx, fy = rx - distance * nx, ry - distance * ny
    nearest, best = math.inf, 0
    for i in range(len(px)):
        gap = (px[i] - fx) ** 2 + (py[i] - fy) ** 2
        if gap < nearest:
            nearest = gap
    if nearest > window * window and seen_through(
        ranges, hit, first, step, last, full_circle, fx, fy, window
    ):
        nearest = math.inf
        for i in range(len(px)):
            gap = (rx - px[i]) ** 2 + (ry - py[i]) ** 2
            if gap < nearest:
                nearest, best = gap, i
        ox, oy = rx - px[best], ry - py[best]
        norm = hypot(ox, oy)
        distance, nx, ny, curvature = norm, ox / norm, oy / norm, 0.0
    return distance, nx, ny, curvature, len(px)


@njit(cache=True, error_model="numpy")
def readings(  # pragma: no cover - compiled
    ranges: np.ndarray,
    hit: np.ndarray,
    directions: np.ndarray,
    first: float,
    step: float,
    last: float,
    full_circle: bool,
    rx: float,
    ry: float,
    window: float,
    every: bool,
    min_echoes: int,
    spike_gap: float,
    missing_beams: int,
    max_range: float,
    cos_yaw: float,
    sin_yaw: float,
    px: float,
    py: float,
) -> np.ndarray:
    """Each obstacle's reading in the base frame ``F_M``, a row each, from the cleaned scan.

    The scan without the echoes :func:`clean` leaves out (``min_echoes`` above 1). ``every``:
    one obstacle per run of :func:`runs` (so no fit straddles two obstacles), in the runs' order;
    else the one whose echo is the nearest to the reference (one row). The echo nearest to ``P``:
    ``|r u - P|^2 = r (r - 2 u . P) + |P|^2``; its obstacle measured by :func:`measure_at`.

    Each row ``(d, nx, ny, chi, n_points, alpha, side, tx, ty, qx, qy)``: the normal ``n``
    turned from the laser frame into ``F_M`` by the mount's yaw (``cos_yaw``, ``sin_yaw``); the
    tangent ``tau``, the normal turned by +90 deg and reversed where that puts ``alpha =
    atan2(tau)`` outside ``[-pi/2, pi/2]`` (Remark 1), ``side`` -1 then, else +1; the closest
    point ``Q = P - d n`` from the reference ``P = (px, py)`` in ``F_M`` (``(rx, ry)`` in the
    laser frame).
    """
    if min_echoes > 1:  # the scan without the echoes that are no obstacle
        dropped = clean(
            ranges, hit, directions, full_circle, window, min_echoes, spike_gap, missing_beams
        )
        if len(dropped):
            ranges, hit = ranges.copy(), hit.copy()
            ranges[dropped] = max_range
            hit[dropped] = False
    beams = np.flatnonzero(hit)
    n = len(beams)
    square = np.empty(n)
    for i in range(n):  # u . P as numpy's matrix-vector product rounds it (one beam: a dot)
        b = beams[i]
        r = ranges[b]
        ux, uy = directions[b, 0], directions[b, 1]
        along = ux * rx + uy * ry if n == 1 else fma(ux, rx, uy * ry)
        square[i] = r * (r - 2.0 * along)
    if every:
        order, bounds = runs(ranges, directions, beams, full_circle, window, missing_beams)
    else:
        order, bounds = np.arange(n), np.array([0, n])
    rows = np.empty((len(bounds) - 1 if n else 0, 11))
    for j in range(len(rows)):
        best, nearest = order[bounds[j]], math.inf
        for i in range(bounds[j], bounds[j + 1]):
            if square[order[i]] < nearest:
                nearest, best = square[order[i]], order[i]
        d, lx, ly, chi, points = measure_at(
            ranges, hit, directions, first, step, last, full_circle, beams[best], rx, ry, window
        )
        nx, ny = cos_yaw * lx - sin_yaw * ly, sin_yaw * lx + cos_yaw * ly
        tx, ty, side = -ny, nx, 1.0
        if abs(math.atan2(ty, tx)) > 0.5 * math.pi:
            tx, ty, side = -tx, -ty, -1.0
        rows[j, 0], rows[j, 1], rows[j, 2], rows[j, 3], rows[j, 4] = d, nx, ny, chi, points
        rows[j, 5], rows[j, 6], rows[j, 7], rows[j, 8] = math.atan2(ty, tx), side, tx, ty
        rows[j, 9], rows[j, 10] = px - d * nx, py - d * ny
    return rows


@njit(cache=True, error_model="numpy")
def nearest_first(rows: np.ndarray, reach: float) -> np.ndarray:  # pragma: no cover - compiled
    """The rows of :func:`readings` nearer than ``reach`` and the nearest, by ``d`` (stable).

    The nearest is numpy's ``argmin`` (the first of equals); the order is Python's ``sorted``
    by ``d``: rows of equal ``d`` keep theirs.
    """
    n = len(rows)
    keep = np.empty(n, dtype=np.bool_)
    nearest = 0
    for j in range(n):
        keep[j] = rows[j, 0] < reach
        if rows[j, 0] < rows[nearest, 0]:
            nearest = j
    if n:
        keep[nearest] = True
    order = np.flatnonzero(keep)
    for i in range(1, len(order)):  # insertion: stable
        k, j = order[i], i - 1
        while j >= 0 and rows[order[j], 0] > rows[k, 0]:
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = k
    return rows[order]


@njit(cache=True, error_model="numpy")
def scan_readings(  # pragma: no cover - compiled
    count: int,
    circles: np.ndarray,
    floor: np.ndarray,
    x: float,
    y: float,
    yaw: float,
    first: float,
    step: float,
    last: float,
    full_circle: bool,
    directions: np.ndarray,
    min_range: float,
    max_range: float,
    noise: np.ndarray,
    lost: np.ndarray,
    dropout: float,
    ghosts: np.ndarray,
    spurious: float,
    ghost_ranges: np.ndarray,
    rx: float,
    ry: float,
    window: float,
    every: bool,
    min_echoes: int,
    spike_gap: float,
    missing_beams: int,
    cos_yaw: float,
    sin_yaw: float,
    px: float,
    py: float,
    reach: float,
) -> np.ndarray:
    """:func:`scan` from the pose ``(x, y, yaw)``, then its :func:`readings`: one call a step.

    ``every``: the obstacles nearer than ``reach`` and the nearest, nearest first
    (:func:`nearest_first`).
    """
    ranges, hit = scan(
        count, circles, floor, x, y, yaw, first, step, full_circle, directions, min_range,
        max_range, noise, lost, dropout, ghosts, spurious, ghost_ranges,
    )  # fmt: skip
    rows = readings(
        ranges, hit, directions, first, step, last, full_circle, rx, ry, window, every,
        min_echoes, spike_gap, missing_beams, max_range, cos_yaw, sin_yaw, px, py,
    )  # fmt: skip
    return nearest_first(rows, reach) if every else rows


def compile_all() -> None:
    """Compile (or load from the cache) every kernel for the types the sensors call it with.

    ``make install`` and ``make run`` call it once, so that no run, test or campaign worker of a
    fresh installation spends its first seconds compiling.
    """
    count = 8
    angles = -math.pi + 2.0 * math.pi / count * np.arange(count, dtype=np.float64)
    directions = np.column_stack((np.cos(angles), np.sin(angles)))
    none = np.zeros(0)
    circles = np.array([[2.0, 0.0, 0.5]])
    first, step = float(angles[0]), float(angles[1] - angles[0])
    ranges, hit = scan(
        count, circles, none, 0.0, 0.0, 0.0, first, step, True, directions, 0.02, 10.0,
        none, none, 0.0, none, 0.0, none,
    )  # fmt: skip
    readings(
        ranges, hit, directions, first, step, float(angles[-1]), True, 0.0, 0.0, 0.25, True, 2,
        0.05, 2, 10.0, 1.0, 0.0, 0.0, 0.0,
    )  # fmt: skip
    scan_readings(
        count, circles, none, 0.0, 0.0, 0.0, first, step, float(angles[-1]), True, directions,
        0.02, 10.0, none, none, 0.0, none, 0.0, none, 0.0, 0.0, 0.25, False, 1, 0.05, 2, 1.0,
        0.0, 0.0, 0.0, math.inf,
    )  # fmt: skip
    clean(ranges, hit, directions, True, 0.25, 2, 0.05, 2)
    square = np.array([[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3]])
    edges = np.roll(square, -1, axis=0) - square
    cast_segments(square, edges, 1.0, 0.0, directions)
    circle_clearances(0.0, 0.0, 0.0, circles, square, edges, np.einsum("ij,ij->i", edges, edges))
    box_clearances(0.0, 0.0, 0.0, circles, np.array([-0.3, 0.3, -0.3, 0.3]))
    for boxed in (True, False):
        clearances(
            0.0, 0.0, 0.0, circles, np.array([-0.3, 0.3, -0.3, 0.3]), boxed, square, edges,
            np.einsum("ij,ij->i", edges, edges), np.empty(1),
        )  # fmt: skip
    pose = np.eye(4)
    project(
        pose, np.array([[0.0, 0.0, 1.0]]), np.array([-1.0, 1.0, -1.0, 1.0]), 1e-9, np.empty(2),
        np.empty(1), np.empty(1, dtype=np.bool_),
    )  # fmt: skip
    fit_local(np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 0.0]), 1.0, -1.0)
    smallest_eigenvector(2.0, 0.0, 0.0, 1.0, 0.0, 3.0)
    pairwise_sum(np.ones(3))
    hypot(3.0, 4.0)
