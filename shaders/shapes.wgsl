// Rays off surfaces with error bounds, transforms with the error they add, and ray-shape
// intersection in object space, one routine per shape kind: the twin of src/cpu/ray.rs,
// src/cpu/transform.rs and src/cpu/shapes/. The error model and every bound's derivation are
// in the Rust twins' comments; the formulas here are the same, in the same order.

const F32_EPSILON: f32 = 1.1920929e-7;
// The largest f32 stands for "no bound" (WGSL constants cannot be infinite), written exactly
// in hexadecimal: a decimal literal above it (3.40282347e38) is refused by Tint.
const T_FAR: f32 = 0x1.fffffep+127f;
// The unit roundoff of f32, 2^-24.
const UNIT_ROUNDOFF: f32 = 5.9604645e-8;
// A shadow ray stops this fraction of its length short of its target.
const SHADOW_EPSILON: f32 = 1.0e-4;

// gamma_n = n u / (1 - n u): the relative bound of n rounding units.
fn gamma(n: f32) -> f32 {
    return n * UNIT_ROUNDOFF / (1.0 - n * UNIT_ROUNDOFF);
}

// The smallest f32 above x, by the bit pattern (infinities and NaN unchanged; +0 and -0 step
// to the smallest denormal).
fn next_float_up(x: f32) -> f32 {
    let bits = bitcast<u32>(x);
    if (bits & 0x7f800000u) == 0x7f800000u {
        return x;
    }
    if x == 0.0 {
        return bitcast<f32>(1u);
    }
    if x > 0.0 {
        return bitcast<f32>(bits + 1u);
    }
    return bitcast<f32>(bits - 1u);
}

fn next_float_down(x: f32) -> f32 {
    return -next_float_up(-x);
}

// x one float further in the direction of offset's sign (unchanged for a zero offset).
fn away(x: f32, offset: f32) -> f32 {
    if offset > 0.0 {
        return next_float_up(x);
    }
    if offset < 0.0 {
        return next_float_down(x);
    }
    return x;
}

// The origin of a ray leaving the surface point p (error err, unit normal n) in direction w:
// p moved along n to w's side by |n|.err, each moved coordinate rounded one float further.
fn offset_ray_origin(p: vec3<f32>, err: vec3<f32>, n: vec3<f32>, w: vec3<f32>) -> vec3<f32> {
    let d = dot(abs(n), err);
    var offset = n * d;
    if dot(w, n) < 0.0 {
        offset = -offset;
    }
    let moved = p + offset;
    return vec3<f32>(away(moved.x, offset.x), away(moved.y, offset.y), away(moved.z, offset.z));
}

// The ray from the surface point `start` to the point `end`, both ends moved off their
// surfaces toward each other; it runs from t = 0 to t = 1, at `time`.
fn spawn_ray_to(start: vec3<f32>, start_err: vec3<f32>, start_n: vec3<f32>, end: vec3<f32>, end_err: vec3<f32>, end_n: vec3<f32>, time: f32) -> Ray {
    let origin = offset_ray_origin(start, start_err, start_n, end - start);
    let target_point = offset_ray_origin(end, end_err, end_n, origin - end);
    return Ray(origin, target_point - origin, time);
}

fn safe_inverse(x: f32) -> f32 {
    if abs(x) <= F32_EPSILON {
        if x < 0.0 {
            return -1.0 / F32_EPSILON;
        }
        return 1.0 / F32_EPSILON;
    }
    return 1.0 / x;
}

fn ray_at(ray: Ray, t: f32) -> vec3<f32> {
    return ray.origin + ray.direction * t;
}

// The affine map of three 3x4 rows applied to a point, and its linear part to a vector.
fn transform_point(m: array<vec4<f32>, 3>, p: vec3<f32>) -> vec3<f32> {
    let h = vec4<f32>(p, 1.0);
    return vec3<f32>(dot(m[0], h), dot(m[1], h), dot(m[2], h));
}

fn transform_vector(m: array<vec4<f32>, 3>, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(m[0].xyz, v), dot(m[1].xyz, v), dot(m[2].xyz, v));
}

// |M| v + |t| for the non-negative v: the scale of each output coordinate's terms.
fn abs_point(m: array<vec4<f32>, 3>, v: vec3<f32>) -> vec3<f32> {
    let h = vec4<f32>(v, 1.0);
    return vec3<f32>(dot(abs(m[0]), h), dot(abs(m[1]), h), dot(abs(m[2]), h));
}

fn abs_vector(m: array<vec4<f32>, 3>, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(abs(m[0].xyz), v), dot(abs(m[1].xyz), v), dot(abs(m[2].xyz), v));
}

// The transpose of object_from_world's 3x3 part: object normals to world.
fn normal_to_world(m: array<vec4<f32>, 3>, n: vec3<f32>) -> vec3<f32> {
    return m[0].xyz * n.x + m[1].xyz * n.y + m[2].xyz * n.z;
}

// The error bound of the object-space origin of a world ray mapped by object_from_world.
fn object_origin_error(m: array<vec4<f32>, 3>, origin: vec3<f32>) -> vec3<f32> {
    return gamma(5.0) * abs_point(m, abs(origin));
}

// A world point and its error bound.
struct WorldPoint {
    p: vec3<f32>,
    err: vec3<f32>,
}

// An object-space point with error bound err in world space: the object error through the
// linear part, the map's rounding, and the two matrices not being exact inverses.
fn point_to_world(t: TransformRecord, p: vec3<f32>, err: vec3<f32>) -> WorldPoint {
    let w = t.world_from_object;
    let world = transform_point(w, p);
    let scale = abs_point(w, abs(p) + err);
    let mismatch = abs_point(w, abs_point(t.object_from_world, scale));
    let bound = abs_vector(w, err) + gamma(5.0) * scale + gamma(3.0) * mismatch;
    return WorldPoint(world, bound);
}

// The world point of a still object moved by `shift` (its motion's translation at some
// time), with the rounding of the move in its error bound.
fn move_point(w: WorldPoint, shift: vec3<f32>) -> WorldPoint {
    return WorldPoint(w.p + shift, w.err + gamma(3.0) * (abs(w.p) + abs(shift)));
}

// Whether the scene has moving transforms (`layout::variant::FLAGS`): without, every
// transform is taken as still, as its `moving` 0 says.
override USE_MOTION: bool = true;

// point_to_world for a transform taken at `time`: a moving one is followed by its translation.
fn point_to_world_at(t: TransformRecord, p: vec3<f32>, err: vec3<f32>, time: f32) -> WorldPoint {
    let w = point_to_world(t, p, err);
    if USE_MOTION && t.moving != 0u {
        return move_point(w, t.velocity * time);
    }
    return w;
}

// A hit in object space; `valid` false is a miss.
struct ShapeHit {
    valid: bool,
    t: f32,
    p: vec3<f32>,
    n: vec3<f32>,   // toward the front (outward) side, not necessarily unit
    err: vec3<f32>, // per-coordinate error bound of p
    front: bool,    // the ray meets the side n points to
    face: u32,      // cuboid face -X, +X, -Y, +Y, -Z, +Z as 0..6; 0 otherwise
}

fn no_hit() -> ShapeHit {
    return ShapeHit(false, 0.0, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), false, 0u);
}

// What a shape's test keeps of the root it found (the CPU's ShapeRoot): enough to compute the
// surface there (shape_surface) without testing again; `valid` false is a miss. `part` is a
// cuboid's face, a mesh's triangle, a closed cylinder's or cone's PART_SIDE, PART_BASE or
// PART_TOP; 0 otherwise.
struct ShapeRoot {
    valid: bool,
    t: f32,
    front: bool,
    part: u32,
}

const PART_SIDE: u32 = 0u;
const PART_BASE: u32 = 1u;
const PART_TOP: u32 = 2u;

fn no_root() -> ShapeRoot {
    return ShapeRoot(false, 0.0, false, 0u);
}

fn in_range(t: f32, t_max: f32) -> bool {
    return t > 0.0 && t < t_max;
}

// Whether x, computed within `bound` of its exact value, is certainly not zero.
fn certain(x: f32, bound: f32) -> bool {
    return abs(x) > bound;
}

fn axis_vector(axis: u32, s: f32) -> vec3<f32> {
    var v = vec3<f32>(0.0);
    v[axis] = s;
    return v;
}

// What a quadric routine knows of the signs of c (the implicit function at the origin) and
// half_b (its slope along the ray).
struct Signs {
    c: bool,
    half_b: bool,
}

// Whether root i of the sorted pair (t0 the smaller) is met from the front (outer) side.
fn quadric_front(signs: Signs, c: f32, half_b: f32, i: u32, t0: f32) -> bool {
    var outside = half_b > 0.0;
    if signs.c {
        outside = c > 0.0;
    }
    return outside != (i == 1u && t0 > 0.0);
}

// The usable roots of a t^2 + 2 half_b t + c = 0 given its quarter discriminant, smaller
// first, without cancellation; .z is 1 when there are real roots. A root that cannot be told
// from a crossing at the origin itself is -1: c/q without c's sign, q/a too without half_b's.
fn quadratic_roots(a: f32, half_b: f32, c: f32, disc: f32, signs: Signs) -> vec3<f32> {
    if disc < 0.0 || a == 0.0 {
        return vec3<f32>(0.0, 0.0, 0.0);
    }
    let root = sqrt(disc);
    var q = -half_b - root;
    if half_b < 0.0 {
        q = root - half_b;
    }
    if q == 0.0 {
        return vec3<f32>(0.0, 0.0, 1.0);
    }
    var t0 = -1.0;
    if signs.c || signs.half_b {
        t0 = q / a;
    }
    var t1 = -1.0;
    if signs.c {
        t1 = c / q;
    }
    if t0 < t1 {
        return vec3<f32>(t0, t1, 1.0);
    }
    return vec3<f32>(t1, t0, 1.0);
}

// A point of a shape with its normal and error bound.
struct SurfacePoint {
    p: vec3<f32>,
    n: vec3<f32>,
    err: vec3<f32>,
}

// The point of the sphere (center, radius) in the direction of q from its centre.
fn sphere_point(center: vec3<f32>, radius: f32, q: vec3<f32>) -> SurfacePoint {
    let v = q - center;
    let n = v / vec_length(v);
    let p = center + n * radius;
    let err = gamma(2.0) * abs(center) + gamma(20.0) * radius * abs(n);
    return SurfacePoint(p, n, err);
}

fn sphere_root(center: vec3<f32>, radius: f32, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    let oc = ray.origin - center;
    let d = ray.direction;
    let a = dot(d, d);
    let half_b = dot(oc, d);
    let c = dot(oc, oc) - radius * radius;
    // The discriminant a (r^2 - |l|^2) from the closest approach l (Ray Tracing Gems ch. 7).
    let l = oc - d * (half_b / a);
    let disc = a * (radius * radius - dot(l, l));
    let c_err = gamma(7.0) * (dot(oc, oc) + radius * radius) + 2.0 * dot(abs(oc), e);
    let b_err = gamma(5.0) * dot(abs(oc), abs(d)) + dot(abs(d), e);
    let signs = Signs(certain(c, c_err), certain(half_b, b_err));
    let roots = quadratic_roots(a, half_b, c, disc, signs);
    if roots.z == 0.0 {
        return no_root();
    }
    var t = roots.x;
    var i = 0u;
    if !in_range(roots.x, t_max) {
        if !in_range(roots.y, t_max) {
            return no_root();
        }
        t = roots.y;
        i = 1u;
    }
    return ShapeRoot(true, t, quadric_front(signs, c, half_b, i, roots.x), 0u);
}

// The surface of the sphere at its root: the ray's point moved onto the sphere.
fn sphere_surface(center: vec3<f32>, radius: f32, ray: Ray, root: ShapeRoot) -> ShapeHit {
    let s = sphere_point(center, radius, ray_at(ray, root.t));
    return ShapeHit(true, root.t, s.p, s.n, s.err, root.front, 0u);
}

// The root and side of a plane of coordinate k along axis a: kept only when the origin is
// certainly off the plane.
fn plane_root(axis: u32, position: f32, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    let gap = position - ray.origin[axis];
    if ray.direction[axis] == 0.0 || !certain(gap, e[axis]) {
        return no_root();
    }
    let t = gap / ray.direction[axis];
    if !in_range(t, t_max) {
        return no_root();
    }
    return ShapeRoot(true, t, gap < 0.0, 0u);
}

// The surface of a plane (or of a rectangle in it) at its root: the ray's point, put on the
// plane exactly.
fn plane_surface(axis: u32, position: f32, ray: Ray, root: ShapeRoot) -> ShapeHit {
    var p = ray_at(ray, root.t);
    p[axis] = position;
    return ShapeHit(true, root.t, p, axis_vector(axis, 1.0), vec3<f32>(0.0), root.front, 0u);
}

// The in-plane axes (u, v) of a rectangle of normal `axis`: YZ, XZ, XY.
fn rect_axes(axis: u32) -> vec2<u32> {
    if axis == 0u {
        return vec2<u32>(1u, 2u);
    }
    if axis == 1u {
        return vec2<u32>(0u, 2u);
    }
    return vec2<u32>(0u, 1u);
}

// The 2-D cross product (K - o) x d in the plane of axes i and j, for the line where axis i is
// ki and axis j is kj, the lower axis first: the same float whichever axis is the caller's.
fn edge_function(ray: Ray, i: u32, ki: f32, j: u32, kj: f32) -> f32 {
    var lo = i;
    var k_lo = ki;
    var hi = j;
    var k_hi = kj;
    if j < i {
        lo = j;
        k_lo = kj;
        hi = i;
        k_hi = ki;
    }
    return (k_lo - ray.origin[lo]) * ray.direction[hi] - (k_hi - ray.origin[hi]) * ray.direction[lo];
}

// (u - edge) sign(d_a) as a sign: the edge function of a rectangle's edge, oriented for its
// plane (axis a at k).
fn rect_side(ray: Ray, a: u32, k: f32, other: u32, edge: f32, s: f32) -> f32 {
    let f = edge_function(ray, a, k, other, edge);
    if a < other {
        return f * s;
    }
    return -f * s;
}

// The rectangle, with its bounds tested watertight by edge functions.
fn rect_root(bounds: vec4<f32>, k: f32, axis: u32, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    let gap = k - ray.origin[axis];
    if ray.direction[axis] == 0.0 || !certain(gap, e[axis]) {
        return no_root();
    }
    let t = gap / ray.direction[axis];
    if !in_range(t, t_max) {
        return no_root();
    }
    let uv = rect_axes(axis);
    let s = sign(ray.direction[axis]);
    if rect_side(ray, axis, k, uv.x, bounds.x, s) < 0.0 || rect_side(ray, axis, k, uv.x, bounds.y, s) > 0.0 || rect_side(ray, axis, k, uv.y, bounds.z, s) < 0.0 || rect_side(ray, axis, k, uv.y, bounds.w, s) > 0.0 {
        return no_root();
    }
    return ShapeRoot(true, t, gap < 0.0, 0u);
}

// The side of the vertical cylinder through `center`, roots kept with y in y_range.
fn cylinder_side_root(center: vec3<f32>, radius: f32, ray: Ray, e: vec3<f32>, t_max: f32, y_range: vec2<f32>) -> ShapeRoot {
    let ox = ray.origin.x - center.x;
    let oz = ray.origin.z - center.z;
    let dx = ray.direction.x;
    let dz = ray.direction.z;
    let a = dx * dx + dz * dz;
    let half_b = ox * dx + oz * dz;
    let c = ox * ox + oz * oz - radius * radius;
    if a == 0.0 {
        return no_root();
    }
    let lx = ox - dx * (half_b / a);
    let lz = oz - dz * (half_b / a);
    let disc = a * (radius * radius - (lx * lx + lz * lz));
    let c_err = gamma(7.0) * (ox * ox + oz * oz + radius * radius) + 2.0 * (abs(ox) * e.x + abs(oz) * e.z);
    let b_err = gamma(5.0) * (abs(ox * dx) + abs(oz * dz)) + abs(dx) * e.x + abs(dz) * e.z;
    let signs = Signs(certain(c, c_err), certain(half_b, b_err));
    let roots = quadratic_roots(a, half_b, c, disc, signs);
    if roots.z == 0.0 {
        return no_root();
    }
    // The two roots, nearer first, written out: no loop for a software adapter to count.
    if side_keeps(ray, roots.x, t_max, y_range) {
        return ShapeRoot(true, roots.x, quadric_front(signs, c, half_b, 0u, roots.x), PART_SIDE);
    }
    if side_keeps(ray, roots.y, t_max, y_range) {
        return ShapeRoot(true, roots.y, quadric_front(signs, c, half_b, 1u, roots.x), PART_SIDE);
    }
    return no_root();
}

// Whether a quadric side keeps its root t: within the ray's range, its point's y in y_range.
fn side_keeps(ray: Ray, t: f32, t_max: f32, y_range: vec2<f32>) -> bool {
    if !in_range(t, t_max) {
        return false;
    }
    let y = ray_at(ray, t).y;
    return !(y < y_range.x || y > y_range.y);
}

// The surface of the cylinder's side at its root: the ray's point moved radially onto it.
fn cylinder_side_surface(center: vec3<f32>, radius: f32, ray: Ray, root: ShapeRoot) -> ShapeHit {
    let p = ray_at(ray, root.t);
    let rx = p.x - center.x;
    let rz = p.z - center.z;
    let len = sqrt(rx * rx + rz * rz);
    let n = vec3<f32>(rx / len, 0.0, rz / len);
    let err = vec3<f32>(gamma(2.0) * abs(center.x) + gamma(20.0) * radius * abs(n.x), 0.0, gamma(2.0) * abs(center.z) + gamma(20.0) * radius * abs(n.z));
    let q = vec3<f32>(center.x + n.x * radius, p.y, center.z + n.z * radius);
    return ShapeHit(true, root.t, q, n, err, root.front, 0u);
}

// The root on the horizontal disc of `radius` at `center`, facing s * Y: its part PART_BASE
// facing down, else PART_TOP.
fn cap_root(center: vec3<f32>, radius: f32, s: f32, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    let gap = center.y - ray.origin.y;
    if ray.direction.y == 0.0 || !certain(gap, e.y) {
        return no_root();
    }
    let t = gap / ray.direction.y;
    if !in_range(t, t_max) {
        return no_root();
    }
    let p = ray_at(ray, t);
    let dx = p.x - center.x;
    let dz = p.z - center.z;
    if dx * dx + dz * dz > radius * radius {
        return no_root();
    }
    var part = PART_TOP;
    if s < 0.0 {
        part = PART_BASE;
    }
    return ShapeRoot(true, t, gap * s < 0.0, part);
}

// The surface of a disc at its root, the disc's plane at height y, facing s * Y: the ray's
// point put on the plane exactly.
fn cap_surface(y: f32, s: f32, ray: Ray, root: ShapeRoot) -> ShapeHit {
    let p = ray_at(ray, root.t);
    return ShapeHit(true, root.t, vec3<f32>(p.x, y, p.z), vec3<f32>(0.0, s, 0.0), vec3<f32>(0.0), root.front, 0u);
}

fn nearer(a: ShapeRoot, b: ShapeRoot) -> ShapeRoot {
    if a.valid && b.valid {
        if b.t < a.t {
            return b;
        }
        return a;
    }
    if a.valid {
        return a;
    }
    return b;
}

fn root_t_or(h: ShapeRoot, t_max: f32) -> f32 {
    if h.valid {
        return h.t;
    }
    return t_max;
}

fn cylinder_root(center: vec3<f32>, radius: f32, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    return cylinder_side_root(center, radius, ray, e, t_max, vec2<f32>(-T_FAR, T_FAR));
}

fn limited_cylinder_root(center: vec3<f32>, radius: f32, height: f32, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    let top = center.y + height;
    let side = cylinder_side_root(center, radius, ray, e, t_max, vec2<f32>(center.y, top));
    let t_side = root_t_or(side, t_max);
    let base = cap_root(center, radius, -1.0, ray, e, t_side);
    let t_base = root_t_or(base, t_side);
    let top_cap = cap_root(vec3<f32>(center.x, top, center.z), radius, 1.0, ray, e, t_base);
    return nearer(nearer(side, base), top_cap);
}

// The surface of the closed cylinder at its root, on the part it met.
fn limited_cylinder_surface(center: vec3<f32>, radius: f32, height: f32, ray: Ray, root: ShapeRoot) -> ShapeHit {
    if root.part == PART_BASE {
        return cap_surface(center.y, -1.0, ray, root);
    }
    if root.part == PART_TOP {
        return cap_surface(center.y + height, 1.0, ray, root);
    }
    return cylinder_side_surface(center, radius, ray, root);
}

// The cone's point at the height of p in its direction from the axis, with its error bound;
// n.x is 1 when it exists, 0 on the axis, where the direction is undefined (the caller
// computes the normal).
fn cone_project(center: vec3<f32>, k: f32, apex_y: f32, p: vec3<f32>) -> SurfacePoint {
    let rx = p.x - center.x;
    let rz = p.z - center.z;
    let len = sqrt(rx * rx + rz * rz);
    if len == 0.0 {
        return SurfacePoint(p, vec3<f32>(0.0), vec3<f32>(0.0));
    }
    let s = k * abs(p.y - apex_y) / len;
    let sx = rx * s;
    let sz = rz * s;
    let err = vec3<f32>(gamma(2.0) * abs(center.x) + gamma(22.0) * abs(sx), 0.0, gamma(2.0) * abs(center.z) + gamma(22.0) * abs(sz));
    return SurfacePoint(vec3<f32>(center.x + sx, p.y, center.z + sz), vec3<f32>(1.0, 0.0, 0.0), err);
}

// The side of the double cone x^2 + z^2 = k^2 y^2 about the apex `height` above `center`,
// with the cancellation-free discriminant k^2 ((ox dy - oy dx)^2 + (oy dz - oz dy)^2) -
// (ox dz - oz dx)^2.
fn cone_side_root(center: vec3<f32>, radius: f32, height: f32, ray: Ray, e: vec3<f32>, t_max: f32, y_range: vec2<f32>) -> ShapeRoot {
    let k = radius / height;
    let k2 = k * k;
    let apex_y = center.y + height;
    let o = vec3<f32>(ray.origin.x - center.x, ray.origin.y - apex_y, ray.origin.z - center.z);
    let d = ray.direction;
    let a = d.x * d.x + d.z * d.z - k2 * d.y * d.y;
    let half_b = o.x * d.x + o.z * d.z - k2 * o.y * d.y;
    let c = o.x * o.x + o.z * o.z - k2 * o.y * o.y;
    let c_err = gamma(7.0) * (o.x * o.x + o.z * o.z + k2 * o.y * o.y) + 2.0 * (abs(o.x) * e.x + abs(o.z) * e.z + k2 * abs(o.y) * e.y);
    let b_err = gamma(5.0) * (abs(o.x * d.x) + abs(o.z * d.z) + k2 * abs(o.y * d.y)) + (abs(d.x) * e.x + abs(d.z) * e.z + k2 * abs(d.y) * e.y);
    let signs = Signs(certain(c, c_err), certain(half_b, b_err));
    var roots: vec2<f32>;
    if a == 0.0 {
        // Parallel to a generating line: one crossing, where the equation is linear.
        if half_b == 0.0 || !signs.c {
            return no_root();
        }
        let t = -c / (2.0 * half_b);
        roots = vec2<f32>(t, t);
    } else {
        let xy = o.x * d.y - o.y * d.x;
        let yz = o.y * d.z - o.z * d.y;
        let xz = o.x * d.z - o.z * d.x;
        let disc = k2 * (xy * xy + yz * yz) - xz * xz;
        let q = quadratic_roots(a, half_b, c, disc, signs);
        if q.z == 0.0 {
            return no_root();
        }
        roots = q.xy;
    }
    // The two roots, nearer first, written out (as the cylinder's).
    if cone_keeps(center, k, apex_y, ray, roots.x, t_max, y_range) {
        return ShapeRoot(true, roots.x, quadric_front(signs, c, half_b, 0u, roots.x), PART_SIDE);
    }
    if cone_keeps(center, k, apex_y, ray, roots.y, t_max, y_range) {
        return ShapeRoot(true, roots.y, quadric_front(signs, c, half_b, 1u, roots.x), PART_SIDE);
    }
    return no_root();
}

// Whether the cone's side keeps its root t: as a cylinder's side (side_keeps), and its point
// off the axis, where the projection has a normal.
fn cone_keeps(center: vec3<f32>, k: f32, apex_y: f32, ray: Ray, t: f32, t_max: f32, y_range: vec2<f32>) -> bool {
    return side_keeps(ray, t, t_max, y_range) && cone_project(center, k, apex_y, ray_at(ray, t)).n.x != 0.0;
}

// The surface of the cone's side at its root: the ray's point projected onto it
// (cone_project), with the normal there. The projection exists: the root's point was off the
// axis.
fn cone_side_surface(center: vec3<f32>, radius: f32, height: f32, ray: Ray, root: ShapeRoot) -> ShapeHit {
    let k = radius / height;
    let k2 = k * k;
    let apex_y = center.y + height;
    let s = cone_project(center, k, apex_y, ray_at(ray, root.t));
    if s.n.x == 0.0 {
        return no_hit();
    }
    let n = vec3<f32>(s.p.x - center.x, -k2 * (s.p.y - apex_y), s.p.z - center.z);
    return ShapeHit(true, root.t, s.p, n / vec_length(n), s.err, root.front, 0u);
}

fn cone_root(center: vec3<f32>, radius: f32, height: f32, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    return cone_side_root(center, radius, height, ray, e, t_max, vec2<f32>(-T_FAR, T_FAR));
}

fn limited_cone_root(center: vec3<f32>, radius: f32, height: f32, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    let side = cone_side_root(center, radius, height, ray, e, t_max, vec2<f32>(center.y, center.y + height));
    let t_side = root_t_or(side, t_max);
    let base = cap_root(center, radius, -1.0, ray, e, t_side);
    return nearer(side, base);
}

// The surface of the closed cone at its root, on the part it met.
fn limited_cone_surface(center: vec3<f32>, radius: f32, height: f32, ray: Ray, root: ShapeRoot) -> ShapeHit {
    if root.part == PART_BASE {
        return cap_surface(center.y, -1.0, ray, root);
    }
    return cone_side_surface(center, radius, height, ray, root);
}

// One slab's root numerator: face - o, or 0 when the origin lies on that face within its
// error.
fn slab_gap(face: f32, o: f32, e: f32) -> f32 {
    let g = face - o;
    if certain(g, e) {
        return g;
    }
    return 0.0;
}

// The slabs of a cuboid clipped so far (`clip_slab`): the interval where the ray is within them
// all, and the faces through which it enters and leaves.
struct Slabs {
    t_near: f32,
    t_far: f32,
    face_near: u32,
    face_far: u32,
}

// `s` clipped by the slab of one axis: the ray's origin o and direction d along it, the faces
// lo and hi (faces 2 axis and 2 axis + 1), the origin's error e. A ray parallel to the slab
// and outside it empties the interval for good: later slabs only raise t_near and lower t_far.
fn clip_slab(s: Slabs, o: f32, d: f32, lo: f32, hi: f32, e: f32, axis: u32) -> Slabs {
    var r = s;
    if d == 0.0 {
        if o < lo || o > hi {
            r.t_near = T_FAR;
            r.t_far = -T_FAR;
        }
        return r;
    }
    let inv = 1.0 / d;
    var t0 = slab_gap(lo, o, e) * inv;
    var t1 = slab_gap(hi, o, e) * inv;
    var f0 = 2u * axis;
    var f1 = 2u * axis + 1u;
    if t0 > t1 {
        let ts = t0;
        t0 = t1;
        t1 = ts;
        let fs = f0;
        f0 = f1;
        f1 = fs;
    }
    if t0 > r.t_near {
        r.t_near = t0;
        r.face_near = f0;
    }
    if t1 < r.t_far {
        r.t_far = t1;
        r.face_far = f1;
    }
    return r;
}

// The three slabs clipped one axis after another, with no loop: each axis's components are
// named, not indexed.
fn cuboid_root(box_min: vec3<f32>, box_max: vec3<f32>, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    let o = ray.origin;
    let d = ray.direction;
    var slabs = Slabs(-T_FAR, T_FAR, 0u, 0u);
    slabs = clip_slab(slabs, o.x, d.x, box_min.x, box_max.x, e.x, 0u);
    slabs = clip_slab(slabs, o.y, d.y, box_min.y, box_max.y, e.y, 1u);
    slabs = clip_slab(slabs, o.z, d.z, box_min.z, box_max.z, e.z, 2u);
    let t_near = slabs.t_near;
    let t_far = slabs.t_far;
    if t_near > t_far {
        return no_root();
    }
    // Entering (from outside, the front) or leaving (from inside).
    var t = t_near;
    var face = slabs.face_near;
    var front = true;
    if !in_range(t_near, t_max) {
        if !in_range(t_far, t_max) {
            return no_root();
        }
        t = t_far;
        face = slabs.face_far;
        front = false;
    }
    return ShapeRoot(true, t, front, face);
}

// The surface of the cuboid at its root: the ray's point, put on its face (the root's part)
// exactly.
fn cuboid_surface(box_min: vec3<f32>, box_max: vec3<f32>, ray: Ray, root: ShapeRoot) -> ShapeHit {
    let face = root.part;
    let axis = face / 2u;
    let is_max = face % 2u == 1u;
    var p = ray_at(ray, root.t);
    var s = -1.0;
    if is_max {
        p[axis] = box_max[axis];
        s = 1.0;
    } else {
        p[axis] = box_min[axis];
    }
    return ShapeHit(true, root.t, p, axis_vector(axis, s), vec3<f32>(0.0), root.front, face);
}

// The ray-space axes (kx, ky, kz) of a direction: kz that of its largest |component|, the
// other two cyclically after it, swapped when d_kz < 0.
fn ray_axes(d: vec3<f32>) -> vec3<u32> {
    let m = abs(d);
    var kz = 2u;
    if m.x > m.y {
        if m.x > m.z {
            kz = 0u;
        }
    } else if m.y > m.z {
        kz = 1u;
    }
    let kx = (kz + 1u) % 3u;
    let ky = (kx + 1u) % 3u;
    if d[kz] < 0.0 {
        return vec3<u32>(ky, kx, kz);
    }
    return vec3<u32>(kx, ky, kz);
}

// Whether p comes before q in lexicographic (x, y, z) order.
fn before(p: vec3<f32>, q: vec3<f32>) -> bool {
    return p.x < q.x || (p.x == q.x && (p.y < q.y || (p.y == q.y && p.z < q.z)));
}

// The 2-D edge function of the sheared vertices sp, sq of the edge p -> q, evaluated with the
// vertex of the smaller coordinates first (negated when that is q).
fn triangle_edge(p: vec3<f32>, sp: vec3<f32>, q: vec3<f32>, sq: vec3<f32>) -> f32 {
    if before(p, q) {
        return sp.x * sq.y - sp.y * sq.x;
    }
    return -(sq.x * sp.y - sq.y * sp.x);
}

// A vertex relative to the origin, in ray space, sheared in x and y.
fn shear_vertex(v: vec3<f32>, ray: Ray, k: vec3<u32>, sx: f32, sy: f32) -> vec3<f32> {
    let r = v - ray.origin;
    return vec3<f32>(r[k.x] + sx * r[k.z], r[k.y] + sy * r[k.z], r[k.z]);
}

// What the watertight test (triangle_test) found: the root, the edge functions and their sum,
// and the unnormalised normal (b - a) x (c - a); `valid` false is a miss.
struct TriangleTest {
    valid: bool,
    t: f32,
    det: f32,
    e: vec3<f32>,
    n: vec3<f32>,
}

// The watertight test of Woop, Benthin and Wald (2013), up to its root; degenerate triangles
// and rays in the triangle's plane never hit.
fn triangle_test(a: vec3<f32>, b: vec3<f32>, c: vec3<f32>, ray: Ray, e: vec3<f32>, t_max: f32) -> TriangleTest {
    let no_triangle = TriangleTest(false, 0.0, 0.0, vec3<f32>(0.0), vec3<f32>(0.0));
    let n = cross(b - a, c - a);
    if dot(n, n) == 0.0 {
        return no_triangle;
    }
    let d = ray.direction;
    let k = ray_axes(d);
    let dz = d[k.z];
    let sx = -d[k.x] / dz;
    let sy = -d[k.y] / dz;
    let sz = 1.0 / dz;
    let pa = shear_vertex(a, ray, k, sx, sy);
    let pb = shear_vertex(b, ray, k, sx, sy);
    let pc = shear_vertex(c, ray, k, sx, sy);
    let e0 = triangle_edge(b, pb, c, pc);
    let e1 = triangle_edge(c, pc, a, pa);
    let e2 = triangle_edge(a, pa, b, pb);
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return no_triangle;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return no_triangle;
    }
    let t = sz * (e0 * pa.z + e1 * pb.z + e2 * pc.z) / det;
    let max_x = max(max(abs(pa.x), abs(pb.x)), abs(pc.x));
    let max_y = max(max(abs(pa.y), abs(pb.y)), abs(pc.y));
    let max_z = max(max(abs(pa.z), abs(pb.z)), abs(pc.z));
    let max_e = max(max(abs(e0), abs(e1)), abs(e2));
    let origin_err = max(max(e.x, e.y), e.z);
    let dz_err = gamma(1.0) * max_z + origin_err;
    let dx_err = gamma(10.0) * (max_x + max_z) + 2.0 * origin_err;
    let dy_err = gamma(10.0) * (max_y + max_z) + 2.0 * origin_err;
    let de = 2.0 * (gamma(2.0) * max_x * max_y + max_y * dx_err + max_x * dy_err);
    let dt_num = 3.0 * (gamma(3.0) * max_e * max_z + de * max_z + max_e * dz_err);
    let dt = abs(dt_num * sz / det) + abs(t) * (gamma(13.0) + 3.0 * de / abs(det));
    if !(t > dt && in_range(t, t_max)) {
        return no_triangle;
    }
    return TriangleTest(true, t, det, vec3<f32>(e0, e1, e2), n);
}

// The root of the triangle and its side; its surface is the whole test once more
// (intersect_triangle: the barycentrics are not kept).
fn triangle_root(a: vec3<f32>, b: vec3<f32>, c: vec3<f32>, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    let test = triangle_test(a, b, c, ray, e, t_max);
    if !test.valid {
        return no_root();
    }
    return ShapeRoot(true, test.t, test.det < 0.0, 0u);
}

// The triangle's test and its surface: the point from the barycentrics, with its error bound.
fn intersect_triangle(a: vec3<f32>, b: vec3<f32>, c: vec3<f32>, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeHit {
    let test = triangle_test(a, b, c, ray, e, t_max);
    if !test.valid {
        return no_hit();
    }
    let b0 = test.e.x / test.det;
    let b1 = test.e.y / test.det;
    let b2 = test.e.z / test.det;
    let p = a * b0 + b * b1 + c * b2;
    let err = gamma(11.0) * (abs(a * b0) + abs(b * b1) + abs(c * b2));
    return ShapeHit(true, test.t, p, test.n / vec_length(test.n), err, test.det < 0.0, 0u);
}

// Whether the scene holds each shape kind: pipeline-overridable constants set from
// `layout::variant::FLAGS`, so that a kernel compiles only the routines its scene can reach
// (`true`, every shape, when not set).
override USE_SPHERE: bool = true;
override USE_PLANE: bool = true;
override USE_CYLINDER: bool = true;
override USE_LIMITED_CYLINDER: bool = true;
override USE_CONE: bool = true;
override USE_LIMITED_CONE: bool = true;
override USE_CUBOID: bool = true;
override USE_RECT: bool = true;
override USE_TRIANGLE: bool = true;

// The root of one primitive's shape for an object-space ray whose origin has the error bound
// e, nearest within (0, t_max): the CPU's shape_root.
fn shape_root(prim: PrimitiveRecord, ray: Ray, e: vec3<f32>, t_max: f32) -> ShapeRoot {
    let d0 = prim.data[0];
    let d1 = prim.data[1];
    let d2 = prim.data[2];
    switch prim.kind & SHAPE_KIND_MASK {
        case SHAPE_SPHERE: {
            if USE_SPHERE {
                return sphere_root(d0.xyz, d0.w, ray, e, t_max);
            }
        }
        case SHAPE_PLANE: {
            if USE_PLANE {
                return plane_root(u32(d0.x), d0.y, ray, e, t_max);
            }
        }
        case SHAPE_CYLINDER: {
            if USE_CYLINDER {
                return cylinder_root(d0.xyz, d0.w, ray, e, t_max);
            }
        }
        case SHAPE_LIMITED_CYLINDER: {
            if USE_LIMITED_CYLINDER {
                return limited_cylinder_root(d0.xyz, d0.w, d1.x, ray, e, t_max);
            }
        }
        case SHAPE_CONE: {
            if USE_CONE {
                return cone_root(d0.xyz, d0.w, d1.x, ray, e, t_max);
            }
        }
        case SHAPE_LIMITED_CONE: {
            if USE_LIMITED_CONE {
                return limited_cone_root(d0.xyz, d0.w, d1.x, ray, e, t_max);
            }
        }
        case SHAPE_CUBOID: {
            if USE_CUBOID {
                return cuboid_root(d0.xyz, d1.xyz, ray, e, t_max);
            }
        }
        case SHAPE_RECT: {
            if USE_RECT {
                return rect_root(d0, d1.x, u32(d1.y), ray, e, t_max);
            }
        }
        case SHAPE_TRIANGLE: {
            if USE_TRIANGLE {
                return triangle_root(d0.xyz, d1.xyz, d2.xyz, ray, e, t_max);
            }
        }
        default: {}
    }
    return no_root();
}

// The surface of one primitive's shape at the root shape_root found for the same ray and
// origin error (the CPU's shape_surface); a triangle's is its test once more, with no bound on
// the distance, which meets the same root.
fn shape_surface(prim: PrimitiveRecord, ray: Ray, e: vec3<f32>, root: ShapeRoot) -> ShapeHit {
    let d0 = prim.data[0];
    let d1 = prim.data[1];
    let d2 = prim.data[2];
    switch prim.kind & SHAPE_KIND_MASK {
        case SHAPE_SPHERE: {
            if USE_SPHERE {
                return sphere_surface(d0.xyz, d0.w, ray, root);
            }
        }
        case SHAPE_PLANE: {
            if USE_PLANE {
                return plane_surface(u32(d0.x), d0.y, ray, root);
            }
        }
        case SHAPE_CYLINDER: {
            if USE_CYLINDER {
                return cylinder_side_surface(d0.xyz, d0.w, ray, root);
            }
        }
        case SHAPE_LIMITED_CYLINDER: {
            if USE_LIMITED_CYLINDER {
                return limited_cylinder_surface(d0.xyz, d0.w, d1.x, ray, root);
            }
        }
        case SHAPE_CONE: {
            if USE_CONE {
                return cone_side_surface(d0.xyz, d0.w, d1.x, ray, root);
            }
        }
        case SHAPE_LIMITED_CONE: {
            if USE_LIMITED_CONE {
                return limited_cone_surface(d0.xyz, d0.w, d1.x, ray, root);
            }
        }
        case SHAPE_CUBOID: {
            if USE_CUBOID {
                return cuboid_surface(d0.xyz, d1.xyz, ray, root);
            }
        }
        case SHAPE_RECT: {
            if USE_RECT {
                return plane_surface(u32(d1.y), d1.x, ray, root);
            }
        }
        case SHAPE_TRIANGLE: {
            if USE_TRIANGLE {
                return intersect_triangle(d0.xyz, d1.xyz, d2.xyz, ray, e, T_FAR);
            }
        }
        default: {}
    }
    return no_hit();
}
