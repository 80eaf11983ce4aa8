"""An analytic depth renderer of a scene of primitives: every pixel's ray cast exactly
against capsules, spheres, capped cylinders and oriented boxes in one compiled loop.

It stands in for pybullet's TinyRenderer wherever the scene is primitives (the arm's
column, housing and links, the people's parts, the table, the floor): the same pinhole
model (`PinholeCamera`: pixel (row, col) samples x = 2 col / W - 1, y = 1 - 2 (row + 1) / H,
as TinyRenderer does), the same z-depth (distance along the optical axis, m), the same
clipping (a surface counts between the near and far planes), and a segmentation of body
ids (-1: nothing) as getCameraImage gives. TinyRenderer draws tessellated meshes, this
draws the exact surfaces: depths differ by the tessellation (millimetres) and pixels at
silhouettes may change class (see bench/renderer_check.py).

A primitive is a row of (kind, body id, centre (3,), frame (3, 3) whose columns are its
local axes in the world, dims (3,)):
- capsule, cylinder: dims (radius, half length along local z, -); the cylinder is capped flat;
- sphere: dims (radius, -, -);
- box: dims (half extents along local x, y, z).
Each primitive is tested only at the pixels of the projection of its bounding box, so the
cost grows with the pixels it covers, not with the image.
"""

from __future__ import annotations

import numpy as np

from ..compiled import compiled
from ..perception.camera_model import PinholeCamera

CAPSULE, SPHERE, CYLINDER, BOX = 0, 1, 2, 3
KIND_OF_SHAPE = {"capsule": CAPSULE, "sphere": SPHERE, "cylinder": CYLINDER, "box": BOX}
_PARALLEL = 1e-12  # relative size below which a ray counts as parallel to an axis or a face


# ------------------------------------------------------------------ frames of the primitives
@compiled
def frames_from_quaternions(quaternions_xyzw: np.ndarray) -> np.ndarray:
    """Rotation matrices (N, 3, 3) (columns: the local axes in the world) of unit
    quaternions (N, 4) given as (x, y, z, w)."""
    n = quaternions_xyzw.shape[0]
    out = np.empty((n, 3, 3))
    for i in range(n):
        x, y, z, w = quaternions_xyzw[i, 0], quaternions_xyzw[i, 1], quaternions_xyzw[i, 2], quaternions_xyzw[i, 3]
        out[i, 0, 0] = 1.0 - 2.0 * (y * y + z * z)
        out[i, 0, 1] = 2.0 * (x * y - z * w)
        out[i, 0, 2] = 2.0 * (x * z + y * w)
        out[i, 1, 0] = 2.0 * (x * y + z * w)
        out[i, 1, 1] = 1.0 - 2.0 * (x * x + z * z)
        out[i, 1, 2] = 2.0 * (y * z - x * w)
        out[i, 2, 0] = 2.0 * (x * z - y * w)
        out[i, 2, 1] = 2.0 * (y * z + x * w)
        out[i, 2, 2] = 1.0 - 2.0 * (x * x + y * y)
    return out


def frames_from_quaternions_reference(quaternions_xyzw: np.ndarray) -> np.ndarray:
    """numpy reference of `frames_from_quaternions`."""
    x, y, z, w = np.moveaxis(np.asarray(quaternions_xyzw, dtype=float), -1, 0)
    rows = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def segment_primitives(p0_m: np.ndarray, p1_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centres (N, 3), frames (N, 3, 3) (local z along the segment; x, y unused) and half
    lengths (N,) in m of segments p0 -> p1 (N, 3); a zero-length segment gets local z = +z."""
    p0, p1 = np.asarray(p0_m, dtype=float), np.asarray(p1_m, dtype=float)
    axis = p1 - p0
    length = np.linalg.norm(axis, axis=1)
    frames = np.zeros((len(p0), 3, 3))
    frames[:, 2, 2] = 1.0
    moving = length > 0.0
    frames[moving, :, 2] = axis[moving] / length[moving, None]
    return 0.5 * (p0 + p1), frames, 0.5 * length


@compiled
def scene_arrays(
    segment_kinds: np.ndarray,
    segment_body: int,
    p0_m: np.ndarray,
    p1_m: np.ndarray,
    radius_m: np.ndarray,
    kinds: np.ndarray,
    bodies: np.ndarray,
    centres_m: np.ndarray,
    quaternions_xyzw: np.ndarray,
    dims_m: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One scene (kinds, bodies, centres, frames, dims) of S segment primitives (capsules or
    cylinders p0 -> p1 (S, 3) of radii (S,), all of body segment_body) followed by N posed
    ones (centres (N, 3), unit quaternions (N, 4)); see segment_primitives and
    frames_from_quaternions."""
    n_seg, n = segment_kinds.shape[0], kinds.shape[0]
    out_kinds = np.empty(n_seg + n, dtype=np.int64)
    out_bodies = np.empty(n_seg + n, dtype=np.int64)
    out_centres = np.empty((n_seg + n, 3))
    out_frames = np.zeros((n_seg + n, 3, 3))
    out_dims = np.zeros((n_seg + n, 3))
    for i in range(n_seg):
        out_kinds[i], out_bodies[i] = segment_kinds[i], segment_body
        ax, ay, az = p1_m[i, 0] - p0_m[i, 0], p1_m[i, 1] - p0_m[i, 1], p1_m[i, 2] - p0_m[i, 2]
        length = np.sqrt(ax * ax + ay * ay + az * az)
        for k in range(3):
            out_centres[i, k] = 0.5 * (p0_m[i, k] + p1_m[i, k])
        if length > 0.0:
            out_frames[i, 0, 2], out_frames[i, 1, 2], out_frames[i, 2, 2] = ax / length, ay / length, az / length
        else:
            out_frames[i, 2, 2] = 1.0
        out_dims[i, 0], out_dims[i, 1] = radius_m[i], 0.5 * length
    frames = frames_from_quaternions(quaternions_xyzw)
    for j in range(n):
        i = n_seg + j
        out_kinds[i], out_bodies[i] = kinds[j], bodies[j]
        for k in range(3):
            out_centres[i, k] = centres_m[j, k]
            out_dims[i, k] = dims_m[j, k]
            for m in range(3):
                out_frames[i, k, m] = frames[j, k, m]
    return out_kinds, out_bodies, out_centres, out_frames, out_dims


def scene_arrays_reference(
    segment_kinds, segment_body, p0_m, p1_m, radius_m, kinds, bodies, centres_m, quaternions_xyzw, dims_m
):
    """numpy reference of `scene_arrays`."""
    seg_centres, seg_frames, half = segment_primitives(p0_m, p1_m)
    seg_dims = np.stack([np.asarray(radius_m, float), half, np.zeros(len(half))], axis=1)
    return (
        np.concatenate([segment_kinds, kinds]).astype(np.int64),
        np.concatenate([np.full(len(segment_kinds), segment_body), bodies]).astype(np.int64),
        np.concatenate([seg_centres, centres_m]),
        np.concatenate([seg_frames, frames_from_quaternions_reference(quaternions_xyzw).reshape(-1, 3, 3)]),
        np.concatenate([seg_dims, dims_m]),
    )


# ------------------------------------------------------------------ one primitive, a window of pixels
# Each _fill_* casts the rays of the pixels in rows r0..r1, cols c0..c1 (ray p = r width + c,
# origin o, |ray|^2 = dd[p]) against one primitive and keeps, per pixel, the nearest
# crossing t in [near_m, far_m] (depth, and its body in seg). What depends on the origin
# alone is worked out once per primitive.


@compiled
def _fill_sphere(depth, seg, rays, dd, width, r0, r1, c0, c1, near_m, far_m, body, ocx, ocy, ocz, r):
    """Sphere of radius r; (ocx, ocy, ocz) = origin - centre."""
    c_term = ocx * ocx + ocy * ocy + ocz * ocz - r * r
    for row in range(r0, r1 + 1):
        for col in range(c0, c1 + 1):
            p = row * width + col
            b = rays[p, 0] * ocx + rays[p, 1] * ocy + rays[p, 2] * ocz
            h = b * b - dd[p] * c_term
            if h < 0.0:
                continue
            t = (-b - np.sqrt(h)) / dd[p]
            if near_m <= t <= far_m and t < depth[p]:
                depth[p] = t
                seg[p] = body


@compiled
def _sphere_t(b, dd, c_term):
    h = b * b - dd * c_term
    return np.inf if h < 0.0 else (-b - np.sqrt(h)) / dd


@compiled
def _fill_capsule(depth, seg, rays, dd, width, r0, r1, c0, c1, near_m, far_m, body, oax, oay, oaz, bax, bay, baz, r):
    """Capsule of radius r around the segment a -> a + ba; (oax, oay, oaz) = origin - a."""
    baba = bax * bax + bay * bay + baz * baz
    baoa = bax * oax + bay * oay + baz * oaz
    oaoa = oax * oax + oay * oay + oaz * oaz
    obx, oby, obz = oax - bax, oay - bay, oaz - baz  # origin - the segment's end
    c_a = oaoa - r * r  # the end spheres' constant terms
    c_b = obx * obx + oby * oby + obz * obz - r * r
    c = baba * oaoa - baoa * baoa - r * r * baba
    for row in range(r0, r1 + 1):
        for col in range(c0, c1 + 1):
            p = row * width + col
            dx, dy, dz, d2 = rays[p, 0], rays[p, 1], rays[p, 2], dd[p]
            bard = bax * dx + bay * dy + baz * dz
            rdoa = dx * oax + dy * oay + dz * oaz
            a = baba * d2 - bard * bard
            if a <= _PARALLEL * baba * d2:  # along the axis: an end sphere is met first
                t = min(_sphere_t(rdoa, d2, c_a), _sphere_t(dx * obx + dy * oby + dz * obz, d2, c_b))
            else:
                b = baba * rdoa - baoa * bard
                h = b * b - a * c
                if h < 0.0:
                    continue  # misses the infinite cylinder, so the capsule
                t = (-b - np.sqrt(h)) / a
                y = baoa + t * bard
                if y <= 0.0:
                    t = _sphere_t(rdoa, d2, c_a)
                elif y >= baba:
                    t = _sphere_t(dx * obx + dy * oby + dz * obz, d2, c_b)
            if near_m <= t <= far_m and t < depth[p]:
                depth[p] = t
                seg[p] = body


@compiled
def _fill_cylinder(depth, seg, rays, dd, width, r0, r1, c0, c1, near_m, far_m, body, ocx, ocy, ocz, bax, bay, baz, r):
    """Flat-capped cylinder of radius r around the segment a -> a + ba; (ocx, ocy, ocz) =
    origin - a."""
    baba = bax * bax + bay * bay + baz * baz
    if baba <= 0.0:
        return
    baoc = bax * ocx + bay * ocy + baz * ocz
    k0 = baba * (ocx * ocx + ocy * ocy + ocz * ocz) - baoc * baoc - r * r * baba
    for row in range(r0, r1 + 1):
        for col in range(c0, c1 + 1):
            p = row * width + col
            dx, dy, dz, d2 = rays[p, 0], rays[p, 1], rays[p, 2], dd[p]
            bard = bax * dx + bay * dy + baz * dz
            k2 = baba * d2 - bard * bard
            if k2 <= _PARALLEL * baba * d2:  # along the axis: a cap, if the ray runs inside the radius
                if k0 > 0.0:
                    continue
                t = min(-baoc / bard, (baba - baoc) / bard)
            else:
                k1 = baba * (ocx * dx + ocy * dy + ocz * dz) - baoc * bard
                h = k1 * k1 - k2 * k0
                if h < 0.0:
                    continue
                h = np.sqrt(h)
                t = (-k1 - h) / k2
                y = baoc + t * bard
                if not 0.0 < y < baba:
                    if bard == 0.0:
                        continue
                    t = ((0.0 if y <= 0.0 else baba) - baoc) / bard
                    if not abs(k1 + k2 * t) < h:
                        continue
            if near_m <= t <= far_m and t < depth[p]:
                depth[p] = t
                seg[p] = body


@compiled
def _slab(o, d, e, t_in, t_out):
    """(t_in, t_out) narrowed by the slab |o + t d| <= e (t_in > t_out: empty)."""
    if abs(d) <= _PARALLEL:
        return (t_in, t_out) if abs(o) <= e else (np.inf, -np.inf)
    t1, t2 = (-e - o) / d, (e - o) / d
    if t1 > t2:
        t1, t2 = t2, t1
    return max(t_in, t1), min(t_out, t2)


@compiled
def _fill_box(depth, seg, rays, dd, width, r0, r1, c0, c1, near_m, far_m, body, origin_local, frame, ex, ey, ez):
    """Box of half extents (ex, ey, ez) along frame's columns; origin_local (3,): the
    origin in the box's frame. The entry point counts (none if the origin is inside)."""
    ox, oy, oz = origin_local[0], origin_local[1], origin_local[2]
    f00, f10, f20 = frame[0, 0], frame[1, 0], frame[2, 0]
    f01, f11, f21 = frame[0, 1], frame[1, 1], frame[2, 1]
    f02, f12, f22 = frame[0, 2], frame[1, 2], frame[2, 2]
    for row in range(r0, r1 + 1):
        for col in range(c0, c1 + 1):
            p = row * width + col
            dx, dy, dz = rays[p, 0], rays[p, 1], rays[p, 2]
            t_in, t_out = _slab(ox, f00 * dx + f10 * dy + f20 * dz, ex, -np.inf, np.inf)
            t_in, t_out = _slab(oy, f01 * dx + f11 * dy + f21 * dz, ey, t_in, t_out)
            t_in, t_out = _slab(oz, f02 * dx + f12 * dy + f22 * dz, ez, t_in, t_out)
            if t_in > t_out or t_in < 0.0:
                continue
            if near_m <= t_in <= far_m and t_in < depth[p]:
                depth[p] = t_in
                seg[p] = body


@compiled
def _fill(depth, seg, rays, dd, width, r0, r1, c0, c1, near_m, far_m, body, kind, origin, centre, frame, dims):
    """Cast the window's pixels against one primitive (see the module's docstring)."""
    ox, oy, oz = origin[0] - centre[0], origin[1] - centre[1], origin[2] - centre[2]  # origin - centre
    if kind == BOX:
        local = np.empty(3)
        for k in range(3):
            local[k] = frame[0, k] * ox + frame[1, k] * oy + frame[2, k] * oz
        _fill_box(depth, seg, rays, dd, width, r0, r1, c0, c1, near_m, far_m, body, local, frame, dims[0], dims[1], dims[2])
        return
    half = dims[1]
    if kind == SPHERE or half <= 0.0:
        _fill_sphere(depth, seg, rays, dd, width, r0, r1, c0, c1, near_m, far_m, body, ox, oy, oz, dims[0])
        return
    ux, uy, uz = frame[0, 2] * half, frame[1, 2] * half, frame[2, 2] * half
    # origin - (centre - half u), and the segment's vector 2 half u
    oax, oay, oaz, bax, bay, baz = ox + ux, oy + uy, oz + uz, 2.0 * ux, 2.0 * uy, 2.0 * uz
    if kind == CAPSULE:
        _fill_capsule(depth, seg, rays, dd, width, r0, r1, c0, c1, near_m, far_m, body, oax, oay, oaz, bax, bay, baz, dims[0])
    else:
        _fill_cylinder(depth, seg, rays, dd, width, r0, r1, c0, c1, near_m, far_m, body, oax, oay, oaz, bax, bay, baz, dims[0])


@compiled
def _squared_norms(rays: np.ndarray) -> np.ndarray:
    out = np.empty(rays.shape[0])
    for p in range(rays.shape[0]):
        out[p] = rays[p, 0] * rays[p, 0] + rays[p, 1] * rays[p, 1] + rays[p, 2] * rays[p, 2]
    return out


@compiled
def hit_distances(origin: np.ndarray, rays: np.ndarray, kind: int, centre: np.ndarray, frame: np.ndarray, dims: np.ndarray):
    """Ray parameter t >= 0 (P,) of the first crossing of each ray origin + t rays (P, 3)
    with one primitive (+inf: a miss), for an origin outside it; with rays of forward
    component 1, t is the z-depth (m)."""
    n = rays.shape[0]
    depth = np.full(n, np.inf)
    seg = np.full(n, -1, dtype=np.int64)
    _fill(depth, seg, rays, _squared_norms(rays), n, 0, 0, 0, n - 1, 0.0, np.inf, 0, kind, origin, centre, frame, dims)
    return depth


# ------------------------------------------------------------------ the image
@compiled
def _pixel_window(
    centre, frame, dims, kind, origin, forward, right, up, tan_h, tan_v, width, height, near_m, far_m, out
) -> bool:
    """out = (row0, row1, col0, col1), inclusive, of the pixels whose rays can meet the
    primitive (the projection of its world bounding box, one pixel wider); False if none."""
    ext = np.empty(3)
    for a in range(3):
        if kind == BOX:
            ext[a] = abs(frame[a, 0]) * dims[0] + abs(frame[a, 1]) * dims[1] + abs(frame[a, 2]) * dims[2]
        elif kind == SPHERE:
            ext[a] = dims[0]
        else:
            ext[a] = abs(frame[a, 2]) * dims[1] + dims[0]
    x_lo, x_hi, y_lo, y_hi = np.inf, -np.inf, np.inf, -np.inf
    z_lo, z_hi = np.inf, -np.inf
    for corner in range(8):
        px = centre[0] + (ext[0] if corner & 1 else -ext[0]) - origin[0]
        py = centre[1] + (ext[1] if corner & 2 else -ext[1]) - origin[1]
        pz = centre[2] + (ext[2] if corner & 4 else -ext[2]) - origin[2]
        z = px * forward[0] + py * forward[1] + pz * forward[2]
        z_lo, z_hi = min(z_lo, z), max(z_hi, z)
        if z > 0.0:
            x = (px * right[0] + py * right[1] + pz * right[2]) / (z * tan_h)
            y = (px * up[0] + py * up[1] + pz * up[2]) / (z * tan_v)
            x_lo, x_hi, y_lo, y_hi = min(x_lo, x), max(x_hi, x), min(y_lo, y), max(y_hi, y)
    if z_hi < near_m or z_lo > far_m:
        return False
    if z_lo <= 0.5 * near_m:  # the box reaches behind the camera: every pixel may see it
        out[0], out[1], out[2], out[3] = 0, height - 1, 0, width - 1
        return True
    # pixel (row, col) samples x = 2 col / W - 1, y = 1 - 2 (row + 1) / H
    c0 = max(int(np.floor((x_lo + 1.0) * 0.5 * width)) - 1, 0)
    c1 = min(int(np.ceil((x_hi + 1.0) * 0.5 * width)) + 1, width - 1)
    r0 = max(int(np.floor((1.0 - y_hi) * 0.5 * height - 1.0)) - 1, 0)
    r1 = min(int(np.ceil((1.0 - y_lo) * 0.5 * height - 1.0)) + 1, height - 1)
    if c0 > c1 or r0 > r1:
        return False
    out[0], out[1], out[2], out[3] = r0, r1, c0, c1
    return True


@compiled
def cast_scene(
    origin: np.ndarray,
    rays: np.ndarray,
    dd: np.ndarray,
    forward: np.ndarray,
    right: np.ndarray,
    up: np.ndarray,
    tan_h: float,
    tan_v: float,
    width: int,
    height: int,
    near_m: float,
    far_m: float,
    max_range_m: float,
    kinds: np.ndarray,
    bodies: np.ndarray,
    centres: np.ndarray,
    frames: np.ndarray,
    dims: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """z-depth (H, W) in m of the first surface between near_m and far_m along each pixel's
    ray (rays (H*W, 3), forward component 1, from origin; dd (H*W,) their squared norms),
    +inf where there is none or it lies beyond max_range_m; and its body id (H, W) (-1: none; beyond max_range_m the id
    stays, as in getCameraImage). Primitives: kinds (N,), bodies (N,), centres (N, 3),
    frames (N, 3, 3), dims (N, 3)."""
    n_pix = width * height
    depth = np.full(n_pix, np.inf)
    seg = np.full(n_pix, -1, dtype=np.int64)
    window = np.empty(4, dtype=np.int64)
    for i in range(kinds.shape[0]):
        kind, c, f, d = kinds[i], centres[i], frames[i], dims[i]
        if _pixel_window(c, f, d, kind, origin, forward, right, up, tan_h, tan_v, width, height, near_m, far_m, window):
            r0, r1, c0, c1 = window[0], window[1], window[2], window[3]
            _fill(depth, seg, rays, dd, width, r0, r1, c0, c1, near_m, far_m, bodies[i], kind, origin, c, f, d)
    for p in range(n_pix):
        if depth[p] > max_range_m:
            depth[p] = np.inf
    return depth.reshape(height, width), seg.reshape(height, width)


# ------------------------------------------------------------------ numpy references
def hit_distances_reference(
    origin: np.ndarray, rays: np.ndarray, kind: int, centre: np.ndarray, frame: np.ndarray, dims: np.ndarray
) -> np.ndarray:
    """numpy reference of `hit_distances`: the smallest non-negative root over the
    primitive's surfaces (a box by its slabs), +inf if none."""
    o, d = np.asarray(origin, float), np.asarray(rays, float)
    c, f = np.asarray(centre, float), np.asarray(frame, float)
    if kind == BOX:
        lo, do = (o - c) @ f, d @ f  # ray in the box's frame
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t1, t2 = (-dims - lo) / do, (dims - lo) / do
        inside = np.abs(lo) <= dims
        # a slab the ray runs along: all t if it starts within it, none otherwise
        t1 = np.where(do == 0, np.where(inside, -np.inf, np.inf), t1)
        t2 = np.where(do == 0, np.inf, t2)
        t_in, t_out = np.minimum(t1, t2).max(axis=1), np.maximum(t1, t2).min(axis=1)
        return np.where((t_in <= t_out) & (t_in >= 0), t_in, np.inf)

    def sphere(at: np.ndarray) -> np.ndarray:
        roots = _roots(np.sum(d * d, axis=1), 2 * (d @ (o - at)), np.dot(o - at, o - at) - dims[0] ** 2)
        return np.where(roots >= 0, roots, np.inf).min(axis=1)

    if kind == SPHERE or dims[1] <= 0:
        return sphere(c)
    u, half, r = f[:, 2], dims[1], dims[0]
    a_end, b_end = c - half * u, c + half * u
    # the infinite cylinder's crossings, kept where they fall between the ends
    rel, du = o - a_end, d @ u
    perp_d, perp_o = d - du[:, None] * u, rel - np.dot(rel, u) * u
    roots = _roots(np.sum(perp_d**2, axis=1), 2 * (perp_d @ perp_o), np.dot(perp_o, perp_o) - r * r)
    along = np.dot(rel, u) + roots * du[:, None]
    side = np.where((roots >= 0) & (along >= 0) & (along <= 2 * half), roots, np.inf).min(axis=1)
    if kind == CAPSULE:
        return np.minimum(side, np.minimum(sphere(a_end), sphere(b_end)))
    caps = []
    for end in (a_end, b_end):  # flat caps: the plane's crossing within the radius
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t = (end - o) @ u / du
            at = o + t[:, None] * d - end
        caps.append(np.where((t >= 0) & (np.sum(at * at, axis=1) <= r * r), t, np.inf))
    return np.minimum(side, np.minimum(*caps))


def _roots(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Both real roots (P, 2) of a t^2 + b t + c (NaN where none or a = 0)."""
    disc = b * b - 4 * a * c
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.sqrt(disc)
        roots = np.stack([(-b - s) / (2 * a), (-b + s) / (2 * a)], axis=1)
    return np.where(((disc >= 0) & (a > 0))[:, None], roots, np.nan)


def cast_scene_reference(
    camera: PinholeCamera,
    max_range_m: float,
    kinds: np.ndarray,
    bodies: np.ndarray,
    centres: np.ndarray,
    frames: np.ndarray,
    dims: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """numpy reference of `cast_scene` for `camera`: every primitive against every pixel."""
    rays, origin = camera.ray_directions(), np.asarray(camera.position_m, float)
    shape = (camera.height_px, camera.width_px)
    if len(kinds) == 0:
        return np.full(shape, np.inf), np.full(shape, -1, dtype=np.int64)
    t = np.stack([hit_distances_reference(origin, rays, k, c, f, d) for k, c, f, d in zip(kinds, centres, frames, dims)])
    t = np.where((t >= camera.near_m) & (t <= camera.far_m), t, np.inf)
    first = np.argmin(t, axis=0)
    depth = t[first, np.arange(t.shape[1])]
    seg = np.where(np.isfinite(depth), np.asarray(bodies)[first], -1)
    return np.where(depth > max_range_m, np.inf, depth).reshape(shape), seg.reshape(shape).astype(np.int64)


# ------------------------------------------------------------------ a camera's view
class AnalyticRenderer:
    """Renders one pinhole camera's depth and segmentation of a primitive scene."""

    def __init__(self, camera: PinholeCamera, max_range_m: float) -> None:
        if not camera.near_m < max_range_m <= camera.far_m:
            raise ValueError(f"need near_m < max_range_m <= far_m, got {camera.near_m}, {max_range_m}, {camera.far_m}")
        self.camera = camera
        self.max_range_m = float(max_range_m)
        forward, right, up = camera.axes()
        self._view = (
            np.asarray(camera.position_m, dtype=float),
            np.ascontiguousarray(camera.ray_directions()),
            _squared_norms(np.ascontiguousarray(camera.ray_directions())),
            np.ascontiguousarray(forward),
            np.ascontiguousarray(right),
            np.ascontiguousarray(up),
            float(camera.tan_half_fov * camera.aspect),
            float(camera.tan_half_fov),
            int(camera.width_px),
            int(camera.height_px),
            float(camera.near_m),
            float(camera.far_m),
            self.max_range_m,
        )

    def render(
        self, kinds: np.ndarray, bodies: np.ndarray, centres: np.ndarray, frames: np.ndarray, dims: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """z-depth (H, W) in m (+inf: nothing within range) and body ids (H, W) (-1: none)."""
        return cast_scene(
            *self._view,
            np.ascontiguousarray(kinds, dtype=np.int64),
            np.ascontiguousarray(bodies, dtype=np.int64),
            np.ascontiguousarray(centres, dtype=np.float64),
            np.ascontiguousarray(frames, dtype=np.float64),
            np.ascontiguousarray(dims, dtype=np.float64),
        )


# ------------------------------------------------------------------ comparing two renders
def silhouette_edges(id_images: list[np.ndarray]) -> np.ndarray:
    """bool (H, W): pixels next to a silhouette in any of the id images (H, W) (body or
    primitive ids of each pixel's first surface): a 3x3 neighbour shows another id."""
    h, w = id_images[0].shape
    edge = np.zeros((h, w), dtype=bool)
    for ids in id_images:
        pad = np.pad(ids, 1, mode="edge")
        for dr in (0, 1, 2):
            for dc in (0, 1, 2):
                edge |= pad[dr : dr + h, dc : dc + w] != ids
    return edge
