// Next-event estimation: the alias-table choice of a light, sampling it, and its solid-angle
// density for MIS: the twin of src/cpu/lights.rs. A point sampled on an area light's record is
// moved onto the surface its primitive's intersection sees, with an error bound.

struct LightSample {
    valid: bool,
    wi: vec3<f32>,
    radiance: vec3<f32>,
    pdf: f32,          // light choice included; solid angle for area lights
    is_delta: bool,
    point: vec3<f32>,  // the shadow ray's end: on the light's surface, or the point light
    point_err: vec3<f32>,
    normal: vec3<f32>, // the light surface's unit normal at `point`; zero for a point light
    infinite: bool,
}

fn no_light_sample() -> LightSample {
    return LightSample(false, vec3<f32>(0.0), vec3<f32>(0.0), 0.0, false, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), false);
}

// The point of the rectangle or cuboid face behind entry `index` at the record's point y, set
// exactly onto the face's plane in object space, with its error bound and unit normal.
fn on_face(index: u32, y: vec3<f32>) -> SurfacePoint {
    let light = load_light(index);
    let prim = load_primitive(light.primitive);
    var q = y;
    if has_transform(prim) {
        q = transform_point(load_transform(prim.transform).object_from_world, y);
    }
    var axis = u32(prim.data[1].y);
    var position = prim.data[1].x;
    var s = 1.0;
    if (prim.kind & SHAPE_KIND_MASK) != SHAPE_RECT {
        // A cuboid: entries follow the faces -X, +X, -Y, +Y, -Z, +Z from `prim.light`.
        let face = index - prim.light;
        axis = face / 2u;
        var corner = prim.data[0];
        s = -1.0;
        if face % 2u == 1u {
            corner = prim.data[1];
            s = 1.0;
        }
        position = corner[axis];
    }
    q[axis] = position;
    let n = axis_vector(axis, s);
    if !has_transform(prim) {
        return SurfacePoint(q, n, vec3<f32>(0.0));
    }
    let t = load_transform(prim.transform);
    let w = point_to_world(t, q, vec3<f32>(0.0));
    let nw = normal_to_world(t.object_from_world, n);
    return SurfacePoint(w.p, nw / vec_length(nw), w.err);
}

// The point of the sphere light's primitive in the direction of q from its centre.
fn on_sphere(light: LightRecord, q: vec3<f32>) -> SurfacePoint {
    let prim = load_primitive(light.primitive);
    let center = prim.data[0].xyz;
    let radius = prim.data[0].w;
    if !has_transform(prim) {
        return sphere_point(center, radius, q);
    }
    let t = load_transform(prim.transform);
    let s = sphere_point(center, radius, transform_point(t.object_from_world, q));
    let w = point_to_world(t, s.p, s.err);
    let nw = normal_to_world(t.object_from_world, s.n);
    return SurfacePoint(w.p, nw / vec_length(nw), w.err);
}

// Whether the scene's light table has each kind (`layout::variant::FLAGS`).
override USE_LIGHT_PARALLELOGRAM: bool = true;
override USE_LIGHT_TRIANGLE: bool = true;
override USE_LIGHT_SPHERE: bool = true;
override USE_LIGHT_POINT: bool = true;
override USE_LIGHT_DIRECTIONAL: bool = true;
override USE_ENVIRONMENT: bool = true;

fn pick_light(count: u32, u: f32, v: f32) -> u32 {
    let i = min(u32(u * f32(count)), count - 1u);
    let light = load_light(i);
    if v < light.alias_prob {
        return i;
    }
    return light.alias_index;
}

// The emitted radiance of area light `index` at the world-space point p, with the texture
// coordinates of `still`, the point where the light is at time 0 (p itself for a still light),
// taken to object space when the texture reads them.
fn area_emission(index: u32, light: LightRecord, p: vec3<f32>, still: vec3<f32>) -> vec3<f32> {
    let prim = load_primitive(light.primitive);
    let material = load_material(prim.material);
    var uv = vec2<f32>(0.0);
    if reads_uv(material) {
        var object_p = still;
        if has_transform(prim) {
            object_p = transform_point(load_transform(prim.transform).object_from_world, still);
        }
        let hit = ShapeHit(true, 0.0, object_p, vec3<f32>(0.0), vec3<f32>(0.0), true, index - prim.light);
        uv = surface_uv(prim, hit);
    }
    return texture_value(material, p, uv);
}

// Solid-angle density at x of the point y chosen uniformly by area; zero on the back side.
fn planar_pdf(light: LightRecord, x: vec3<f32>, y: vec3<f32>) -> f32 {
    let nn = cross(light.e1, light.e2);
    let n = nn / vec_length(nn);
    let to = y - x;
    let dist2 = dot(to, to);
    let cos_light = -dot(to / sqrt(dist2), n);
    if cos_light > 0.0 {
        return dist2 / (cos_light * light.radius_or_area);
    }
    return 0.0;
}

// The cone a sphere light subtends at x: (axis, distance to the centre, 1 - cos theta_max);
// `valid` false when x is inside.
struct SphereCone {
    valid: bool,
    axis: vec3<f32>,
    dist: f32,
    one_minus_cos_max: f32,
}

fn sphere_cone(light: LightRecord, x: vec3<f32>) -> SphereCone {
    let to = light.p - x;
    let dist = vec_length(to);
    let r = light.radius_or_area;
    if dist <= r {
        return SphereCone(false, vec3<f32>(0.0), 0.0, 0.0);
    }
    let sin2_max = (r * r) / (dist * dist);
    let cos_max = sqrt(max(1.0 - sin2_max, 0.0));
    return SphereCone(true, to / dist, dist, sin2_max / (1.0 + cos_max));
}

// The translation at `time` of the moving primitive behind an area light: zero (and `moving`
// false) for a still one and for delta lights.
struct LightShift {
    moving: bool,
    shift: vec3<f32>,
}

fn light_shift(light: LightRecord, time: f32) -> LightShift {
    if light.primitive == NONE {
        return LightShift(false, vec3<f32>(0.0));
    }
    let prim = load_primitive(light.primitive);
    if !USE_MOTION || !has_transform(prim) || load_transform(prim.transform).moving == 0u {
        return LightShift(false, vec3<f32>(0.0));
    }
    return LightShift(true, load_transform(prim.transform).velocity * time);
}

// Light `index` sampled toward x at `time`: sampled where it is at time 0 from x moved back by
// its translation, and the point moved forward by it. An area light's emission is looked up
// here, once, where the point is at `time` (area_emission is the largest part of light sampling:
// one call, so that it is compiled once).
fn sample_light(index: u32, x: vec3<f32>, time: f32, u: f32, v: f32) -> LightSample {
    let light = load_light(index);
    let sh = light_shift(light, time);
    // One call either way (x - 0 is x exactly).
    var ls = sample_still(index, x - sh.shift, u, v);
    if !ls.valid || light.primitive == NONE {
        return ls;
    }
    var moved = WorldPoint(ls.point, ls.point_err);
    if sh.moving {
        moved = move_point(moved, sh.shift);
    }
    ls.radiance = area_emission(index, light, moved.p, ls.point);
    ls.point = moved.p;
    ls.point_err = moved.err;
    return ls;
}

// sample_light of a light where it is at time 0, an area light's radiance left zero (sample_light
// looks it up).
fn sample_still(index: u32, x: vec3<f32>, u: f32, v: f32) -> LightSample {
    let light = load_light(index);
    let p = light.p;
    switch light.kind {
        case LIGHT_PARALLELOGRAM, LIGHT_TRIANGLE: {
            if !USE_LIGHT_PARALLELOGRAM && !USE_LIGHT_TRIANGLE {
                return no_light_sample();
            }
            var s = u;
            var t = v;
            if USE_LIGHT_TRIANGLE && light.kind == LIGHT_TRIANGLE {
                let su = sqrt(u);
                s = su * (1.0 - v);
                t = su * v;
            }
            let y = p + light.e1 * s + light.e2 * t;
            let pdf = planar_pdf(light, x, y);
            if pdf <= 0.0 {
                return no_light_sample();
            }
            var sp: SurfacePoint;
            if USE_LIGHT_TRIANGLE && light.kind == LIGHT_TRIANGLE {
                // World-space vertices: y is on the triangle's plane within its terms' rounding;
                // a mesh triangle's vertices were placed by a transform, within point_err.
                let err = gamma(5.0) * (abs(p) + abs(light.e1) * s + abs(light.e2) * t) + vec3<f32>(light.point_err);
                let n = cross(light.e1, light.e2);
                sp = SurfacePoint(y, n / vec_length(n), err);
            } else if USE_LIGHT_PARALLELOGRAM {
                sp = on_face(index, y);
            }
            let to = sp.p - x;
            return LightSample(true, to / vec_length(to), vec3<f32>(0.0), light.pmf * pdf, false, sp.p, sp.err, sp.n, false);
        }
        case LIGHT_SPHERE: {
            if !USE_LIGHT_SPHERE {
                return no_light_sample();
            }
            if (load_primitive(light.primitive).kind & FLAG_FLIP_FACE) != 0u {
                return no_light_sample();
            }
            let cone = sphere_cone(light, x);
            if !cone.valid {
                return no_light_sample();
            }
            let one_minus_cos = u * cone.one_minus_cos_max;
            let cos_t = 1.0 - one_minus_cos;
            let sin_t = sqrt(max(one_minus_cos * (2.0 - one_minus_cos), 0.0));
            let phi = 2.0 * PI * v;
            let wl = to_world(cone.axis, vec3<f32>(sin_t * cos(phi), sin_t * sin(phi), cos_t));
            let wi = wl / vec_length(wl);
            let r = light.radius_or_area;
            let t = cone.dist * cos_t - sqrt(max(r * r - cone.dist * cone.dist * sin_t * sin_t, 0.0));
            // Projected onto the sphere, as its intersection's hits are.
            let sp = on_sphere(light, x + wi * t);
            return LightSample(true, wi, vec3<f32>(0.0), light.pmf / (2.0 * PI * cone.one_minus_cos_max), false, sp.p, sp.err, sp.n, false);
        }
        case LIGHT_POINT: {
            if !USE_LIGHT_POINT {
                return no_light_sample();
            }
            let to = p - x;
            let dist2 = dot(to, to);
            return LightSample(true, to / sqrt(dist2), light.emission / dist2, light.pmf, true, p, vec3<f32>(0.0), vec3<f32>(0.0), false);
        }
        case LIGHT_DIRECTIONAL: {
            if !USE_LIGHT_DIRECTIONAL {
                return no_light_sample();
            }
            return LightSample(true, -light.e1, light.emission, light.pmf, true, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), true);
        }
        case LIGHT_ENVIRONMENT: {
            if !USE_ENVIRONMENT {
                return no_light_sample();
            }
            return sample_environment(light, u, v);
        }
        default: {
            return no_light_sample();
        }
    }
}

// The density with which sample_light would have produced the point y of light `index` from
// x (choice included, solid angle), the light taken at `time` (both points moved back by its
// translation then).
fn light_pdf(index: u32, x_in: vec3<f32>, y_in: vec3<f32>, time: f32) -> f32 {
    let light = load_light(index);
    let sh = light_shift(light, time);
    let x = x_in - sh.shift;
    let y = y_in - sh.shift;
    if (USE_LIGHT_PARALLELOGRAM && light.kind == LIGHT_PARALLELOGRAM) || (USE_LIGHT_TRIANGLE && light.kind == LIGHT_TRIANGLE) {
        return light.pmf * planar_pdf(light, x, y);
    }
    if USE_LIGHT_SPHERE && light.kind == LIGHT_SPHERE {
        let cone = sphere_cone(light, x);
        if cone.valid {
            return light.pmf / (2.0 * PI * cone.one_minus_cos_max);
        }
    }
    return 0.0;
}
