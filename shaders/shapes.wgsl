// Rays off surfaces, transforms, and ray-shape intersection in object space, one routine per
// shape kind: the twin of src/cpu/ray.rs, src/cpu/transform.rs and src/cpu/shapes/.

const OFFSET_ORIGIN: f32 = 0.03125;
const OFFSET_FLOAT_SCALE: f32 = 1.52587890625e-5;
const OFFSET_INT_SCALE: f32 = 256.0;
const F32_EPSILON: f32 = 1.1920929e-7;
// The largest f32 stands for "no bound" (WGSL constants cannot be infinite), written exactly
// in hexadecimal: a decimal literal above it (3.40282347e38) is refused by Tint.
const T_FAR: f32 = 0x1.fffffep+127f;

// Wächter and Binder's offset (Ray Tracing Gems ch. 6): a fixed number of ulps per
// coordinate, a small absolute step near the origin.
fn offset_coordinate(p: f32, n: f32) -> f32 {
    let of_i = i32(OFFSET_INT_SCALE * n);
    var step = of_i;
    if p < 0.0 {
        step = -of_i;
    }
    let p_i = bitcast<f32>(bitcast<i32>(p) + step);
    if abs(p) < OFFSET_ORIGIN {
        return p + OFFSET_FLOAT_SCALE * n;
    }
    return p_i;
}

fn offset_point(p: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(offset_coordinate(p.x, n.x), offset_coordinate(p.y, n.y), offset_coordinate(p.z, n.z));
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

// The transpose of object_from_world's 3x3 part: object normals to world.
fn normal_to_world(m: array<vec4<f32>, 3>, n: vec3<f32>) -> vec3<f32> {
    return m[0].xyz * n.x + m[1].xyz * n.y + m[2].xyz * n.z;
}

// A hit in object space; `valid` false is a miss.
struct ShapeHit {
    valid: bool,
    t: f32,
    p: vec3<f32>,
    n: vec3<f32>,   // toward the front (outward) side, not necessarily unit
    face: u32,      // cuboid face -X, +X, -Y, +Y, -Z, +Z as 0..6; 0 otherwise
}

fn no_hit() -> ShapeHit {
    return ShapeHit(false, 0.0, vec3<f32>(0.0), vec3<f32>(0.0), 0u);
}

fn in_range(t: f32, t_max: f32) -> bool {
    return t > 0.0 && t < t_max;
}

fn axis_vector(axis: u32, s: f32) -> vec3<f32> {
    var v = vec3<f32>(0.0);
    v[axis] = s;
    return v;
}

// The roots of a t^2 + 2 half_b t + c = 0, smaller first, without cancellation; .z is 1 when
// there are real roots.
fn solve_quadratic(a: f32, half_b: f32, c: f32) -> vec3<f32> {
    return quadratic_roots(a, half_b, c, half_b * half_b - a * c);
}

// The same given the quarter discriminant disc = half_b^2 - a c, computed by the caller.
fn quadratic_roots(a: f32, half_b: f32, c: f32, disc: f32) -> vec3<f32> {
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
    let t0 = q / a;
    let t1 = c / q;
    if t0 < t1 {
        return vec3<f32>(t0, t1, 1.0);
    }
    return vec3<f32>(t1, t0, 1.0);
}

fn intersect_sphere(center: vec3<f32>, radius: f32, ray: Ray, t_max: f32) -> ShapeHit {
    let oc = ray.origin - center;
    let a = dot(ray.direction, ray.direction);
    let half_b = dot(oc, ray.direction);
    let c = dot(oc, oc) - radius * radius;
    // The discriminant a (r^2 - |l|^2) from the closest approach l (Ray Tracing Gems ch. 7).
    let l = oc - ray.direction * (half_b / a);
    let roots = quadratic_roots(a, half_b, c, a * (radius * radius - dot(l, l)));
    if roots.z == 0.0 {
        return no_hit();
    }
    var t = roots.x;
    if !in_range(roots.x, t_max) {
        if !in_range(roots.y, t_max) {
            return no_hit();
        }
        t = roots.y;
    }
    let r = ray_at(ray, t) - center;
    let n = r / vec_length(r);
    return ShapeHit(true, t, center + n * radius, n, 0u);
}

fn intersect_plane(axis: u32, position: f32, ray: Ray, t_max: f32) -> ShapeHit {
    if ray.direction[axis] == 0.0 {
        return no_hit();
    }
    let t = (position - ray.origin[axis]) / ray.direction[axis];
    if !in_range(t, t_max) {
        return no_hit();
    }
    var p = ray_at(ray, t);
    p[axis] = position;
    return ShapeHit(true, t, p, axis_vector(axis, 1.0), 0u);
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

fn intersect_rect(bounds: vec4<f32>, k: f32, axis: u32, ray: Ray, t_max: f32) -> ShapeHit {
    if ray.direction[axis] == 0.0 {
        return no_hit();
    }
    let t = (k - ray.origin[axis]) / ray.direction[axis];
    if !in_range(t, t_max) {
        return no_hit();
    }
    var p = ray_at(ray, t);
    let uv = rect_axes(axis);
    if p[uv.x] < bounds.x || p[uv.x] > bounds.y || p[uv.y] < bounds.z || p[uv.y] > bounds.w {
        return no_hit();
    }
    p[axis] = k;
    return ShapeHit(true, t, p, axis_vector(axis, 1.0), 0u);
}

// The side of the vertical cylinder through `center`, roots kept with y in [y_min, y_max].
fn intersect_cylinder_side(center: vec3<f32>, radius: f32, ray: Ray, t_max: f32, y_min: f32, y_max: f32) -> ShapeHit {
    let ox = ray.origin.x - center.x;
    let oz = ray.origin.z - center.z;
    let a = ray.direction.x * ray.direction.x + ray.direction.z * ray.direction.z;
    let half_b = ox * ray.direction.x + oz * ray.direction.z;
    let c = ox * ox + oz * oz - radius * radius;
    if a == 0.0 {
        return no_hit();
    }
    let lx = ox - ray.direction.x * (half_b / a);
    let lz = oz - ray.direction.z * (half_b / a);
    let roots = quadratic_roots(a, half_b, c, a * (radius * radius - (lx * lx + lz * lz)));
    if roots.z == 0.0 {
        return no_hit();
    }
    for (var i = 0u; i < 2u; i++) {
        let t = roots[i];
        if !in_range(t, t_max) {
            continue;
        }
        let p = ray_at(ray, t);
        if p.y < y_min || p.y > y_max {
            continue;
        }
        let rx = p.x - center.x;
        let rz = p.z - center.z;
        let len = sqrt(rx * rx + rz * rz);
        let n = vec3<f32>(rx / len, 0.0, rz / len);
        return ShapeHit(true, t, vec3<f32>(center.x + n.x * radius, p.y, center.z + n.z * radius), n, 0u);
    }
    return no_hit();
}

// The horizontal disc of `radius` at `center`, facing s * Y.
fn intersect_cap(center: vec3<f32>, radius: f32, s: f32, ray: Ray, t_max: f32) -> ShapeHit {
    if ray.direction.y == 0.0 {
        return no_hit();
    }
    let t = (center.y - ray.origin.y) / ray.direction.y;
    if !in_range(t, t_max) {
        return no_hit();
    }
    let p = ray_at(ray, t);
    let dx = p.x - center.x;
    let dz = p.z - center.z;
    if dx * dx + dz * dz > radius * radius {
        return no_hit();
    }
    return ShapeHit(true, t, vec3<f32>(p.x, center.y, p.z), vec3<f32>(0.0, s, 0.0), 0u);
}

fn nearer(a: ShapeHit, b: ShapeHit) -> ShapeHit {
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

fn hit_t_or(h: ShapeHit, t_max: f32) -> f32 {
    if h.valid {
        return h.t;
    }
    return t_max;
}

fn intersect_cylinder(center: vec3<f32>, radius: f32, ray: Ray, t_max: f32) -> ShapeHit {
    return intersect_cylinder_side(center, radius, ray, t_max, -T_FAR, T_FAR);
}

fn intersect_limited_cylinder(center: vec3<f32>, radius: f32, height: f32, ray: Ray, t_max: f32) -> ShapeHit {
    let top = center.y + height;
    let side = intersect_cylinder_side(center, radius, ray, t_max, center.y, top);
    let t_side = hit_t_or(side, t_max);
    let base = intersect_cap(center, radius, -1.0, ray, t_side);
    let t_base = hit_t_or(base, t_side);
    let top_cap = intersect_cap(vec3<f32>(center.x, top, center.z), radius, 1.0, ray, t_base);
    return nearer(nearer(side, base), top_cap);
}

// The side of the double cone x^2 + z^2 = k^2 y^2 about the apex `height` above `center`.
fn intersect_cone_side(center: vec3<f32>, radius: f32, height: f32, ray: Ray, t_max: f32, y_min: f32, y_max: f32) -> ShapeHit {
    let k = radius / height;
    let k2 = k * k;
    let apex_y = center.y + height;
    let ox = ray.origin.x - center.x;
    let oy = ray.origin.y - apex_y;
    let oz = ray.origin.z - center.z;
    let d = ray.direction;
    let a = d.x * d.x + d.z * d.z - k2 * d.y * d.y;
    let half_b = ox * d.x + oz * d.z - k2 * oy * d.y;
    let c = ox * ox + oz * oz - k2 * oy * oy;
    var roots: vec2<f32>;
    if a == 0.0 {
        // Parallel to a generating line: one crossing, where the equation is linear.
        if half_b == 0.0 {
            return no_hit();
        }
        let t = -c / (2.0 * half_b);
        roots = vec2<f32>(t, t);
    } else {
        let q = solve_quadratic(a, half_b, c);
        if q.z == 0.0 {
            return no_hit();
        }
        roots = q.xy;
    }
    for (var i = 0u; i < 2u; i++) {
        let t = roots[i];
        if !in_range(t, t_max) {
            continue;
        }
        let p = ray_at(ray, t);
        if p.y < y_min || p.y > y_max {
            continue;
        }
        let rx = p.x - center.x;
        let rz = p.z - center.z;
        if rx * rx + rz * rz == 0.0 {
            continue;
        }
        let n = vec3<f32>(rx, -k2 * (p.y - apex_y), rz);
        return ShapeHit(true, t, p, n / vec_length(n), 0u);
    }
    return no_hit();
}

fn intersect_cone(center: vec3<f32>, radius: f32, height: f32, ray: Ray, t_max: f32) -> ShapeHit {
    return intersect_cone_side(center, radius, height, ray, t_max, -T_FAR, T_FAR);
}

fn intersect_limited_cone(center: vec3<f32>, radius: f32, height: f32, ray: Ray, t_max: f32) -> ShapeHit {
    let side = intersect_cone_side(center, radius, height, ray, t_max, center.y, center.y + height);
    let t_side = hit_t_or(side, t_max);
    let base = intersect_cap(center, radius, -1.0, ray, t_side);
    return nearer(side, base);
}

fn intersect_cuboid(box_min: vec3<f32>, box_max: vec3<f32>, ray: Ray, t_max: f32) -> ShapeHit {
    var t_near = -T_FAR;
    var t_far = T_FAR;
    var face_near = 0u;
    var face_far = 0u;
    for (var axis = 0u; axis < 3u; axis++) {
        let o = ray.origin[axis];
        let d = ray.direction[axis];
        if d == 0.0 {
            if o < box_min[axis] || o > box_max[axis] {
                return no_hit();
            }
            continue;
        }
        let inv = 1.0 / d;
        var t0 = (box_min[axis] - o) * inv;
        var t1 = (box_max[axis] - o) * inv;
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
        if t0 > t_near {
            t_near = t0;
            face_near = f0;
        }
        if t1 < t_far {
            t_far = t1;
            face_far = f1;
        }
    }
    if t_near > t_far {
        return no_hit();
    }
    var t = t_near;
    var face = face_near;
    if !in_range(t_near, t_max) {
        if !in_range(t_far, t_max) {
            return no_hit();
        }
        t = t_far;
        face = face_far;
    }
    let axis = face / 2u;
    let is_max = face % 2u == 1u;
    var p = ray_at(ray, t);
    var s = -1.0;
    if is_max {
        p[axis] = box_max[axis];
        s = 1.0;
    } else {
        p[axis] = box_min[axis];
    }
    return ShapeHit(true, t, p, axis_vector(axis, s), face);
}

// Möller-Trumbore; degenerate triangles and parallel rays never hit.
fn intersect_triangle(a: vec3<f32>, b: vec3<f32>, c: vec3<f32>, ray: Ray, t_max: f32) -> ShapeHit {
    let e1 = b - a;
    let e2 = c - a;
    let n = cross(e1, e2);
    if dot(n, n) == 0.0 {
        return no_hit();
    }
    let pv = cross(ray.direction, e2);
    let det = dot(e1, pv);
    if det == 0.0 {
        return no_hit();
    }
    let inv_det = 1.0 / det;
    let tv = ray.origin - a;
    let u = dot(tv, pv) * inv_det;
    if !(u >= 0.0 && u <= 1.0) {
        return no_hit();
    }
    let qv = cross(tv, e1);
    let v = dot(ray.direction, qv) * inv_det;
    if v < 0.0 || u + v > 1.0 {
        return no_hit();
    }
    let t = dot(e2, qv) * inv_det;
    if !in_range(t, t_max) {
        return no_hit();
    }
    return ShapeHit(true, t, a + e1 * u + e2 * v, n / vec_length(n), 0u);
}

// One primitive's shape against an object-space ray.
fn intersect_shape(prim: PrimitiveRecord, ray: Ray, t_max: f32) -> ShapeHit {
    let d0 = prim.data[0];
    let d1 = prim.data[1];
    let d2 = prim.data[2];
    switch prim.kind & SHAPE_KIND_MASK {
        case SHAPE_SPHERE: {
            return intersect_sphere(d0.xyz, d0.w, ray, t_max);
        }
        case SHAPE_PLANE: {
            return intersect_plane(u32(d0.x), d0.y, ray, t_max);
        }
        case SHAPE_CYLINDER: {
            return intersect_cylinder(d0.xyz, d0.w, ray, t_max);
        }
        case SHAPE_LIMITED_CYLINDER: {
            return intersect_limited_cylinder(d0.xyz, d0.w, d1.x, ray, t_max);
        }
        case SHAPE_CONE: {
            return intersect_cone(d0.xyz, d0.w, d1.x, ray, t_max);
        }
        case SHAPE_LIMITED_CONE: {
            return intersect_limited_cone(d0.xyz, d0.w, d1.x, ray, t_max);
        }
        case SHAPE_CUBOID: {
            return intersect_cuboid(d0.xyz, d1.xyz, ray, t_max);
        }
        case SHAPE_RECT: {
            return intersect_rect(d0, d1.x, u32(d1.y), ray, t_max);
        }
        case SHAPE_TRIANGLE: {
            return intersect_triangle(d0.xyz, d1.xyz, d2.xyz, ray, t_max);
        }
        default: {
            return no_hit();
        }
    }
}
