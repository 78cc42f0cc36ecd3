// The path tracer: one pixel sample's path, segment by segment, with next-event estimation at
// every Lambertian vertex and every interaction in a medium, MIS by the power heuristic for
// area lights and the environment, Russian roulette after three bounces and a cut at
// header.max_depth segments: the twin of src/cpu/integrator.rs and src/cpu/sample.rs, function
// for function (start_path, path_segment, next_segment, bounce_colour, surface_vertex,
// medium_vertex, scatter_medium, emitted, direct_light, roulette, spawn_ray).

const ROULETTE_DEPTH: u32 = 3u;
// The highest probability with which Russian roulette lets a path go on (as Mitsuba does).
const ROULETTE_MAX_SURVIVAL: f32 = 0.95;

// The rays the path started last (start_path) has cast: camera, bounce and shadow rays, as the
// CPU's Sample::rays; an invocation's own counter, for a caller that reports rays per second.
var<private> rays_traced: u32;

// What the path has gathered so far, and what MIS needs of its previous vertex.
struct Path {
    radiance: vec3<f32>,
    throughput: vec3<f32>,
    specular: bool,         // the previous vertex was specular (or the camera)
    prev_point: vec3<f32>,
    prev_pdf: f32,
    medium: u32,            // the MATERIAL_MEDIUM record the path travels in, or NONE
}

// A point where the path scatters: on a surface, or inside its medium.
struct Vertex {
    p: vec3<f32>,
    err: vec3<f32>,         // zero in a medium
    normal: vec3<f32>,      // geometric and shading normals on the arriving side; zero in a medium
    shading: vec3<f32>,
    albedo: vec3<f32>,      // the surface's, or the medium's single-scattering albedo
    in_medium: bool,
    g: f32,                 // in a medium: the phase function's asymmetry
    d: vec3<f32>,           // and the direction of travel
}

// A path under way: the ray of its next segment, what it has gathered, the key of its random
// numbers and the depth of its next segment (the twin of the CPU's PathState, whose rays and
// features this kernel keeps in `rays_traced` and `features`).
struct PathState {
    ray: Ray,
    path: Path,
    key: u32,
    depth: u32,
}

// Starts the path of sample `sample_index` (absolute) of pixel (px, py) (row 0 at the top): its
// camera ray. The sample's rays are counted in `rays_traced`, its traversal stack's overflows
// in `bvh_overflows` and its feature values gathered in `features` (features.wgsl) as the path
// goes.
fn start_path(px: u32, py: u32, sample_index: u32) -> PathState {
    rays_traced = 0u;
    bvh_overflows = 0u;
    features_begin();
    let key = path_key(header.seed, px, py, sample_index);
    let ray = camera_ray(px, py, key);
    let path = Path(vec3<f32>(0.0), vec3<f32>(1.0), true, ray.origin, 0.0, start_medium());
    return PathState(ray, path, key, 0u);
}

// Moves the path on to its next segment, along `ray`: whether it may trace it (a path has at
// most header.max_depth segments).
fn next_segment(state: ptr<function, PathState>, ray: Ray) -> bool {
    (*state).ray = ray;
    (*state).depth += 1u;
    return (*state).depth < header.max_depth;
}

// Traces the next segment of the path `state`, and returns whether the path goes on. Its
// radiance, when it ends, is (*state).path.radiance as traced: render.wgsl drops and counts an
// invalid one. The entry point runs a lane's samples one segment at a time, starting the next
// path in a lane whose path ended (render.wgsl).
fn path_segment(state: ptr<function, PathState>) -> bool {
    let path = &(*state).path;
    let ray = (*state).ray;
    let key = (*state).key;
    let depth = (*state).depth;
    // Counted here, when traced: the ray spawned at the last bounce never is.
    rays_traced += 1u;
    let hit = closest_hit(ray, T_FAR);
    let bounce = depth + 1u;
    // In a medium, a free-flight distance short of the surface ahead is an interaction.
    var interaction = -1.0;
    if USE_MEDIA && (*path).medium != NONE {
        var t_end = T_FAR;
        if hit.valid {
            t_end = hit.t;
        }
        interaction = free_flight(load_material((*path).medium).param, t_end, random_f32(key, bounce, DIM_MEDIUM_DISTANCE));
    }
    let in_medium = USE_MEDIA && interaction >= 0.0;
    let colour = bounce_colour(in_medium, (*path).medium, ray, interaction, hit);
    var vertex: Vertex;
    var material: MaterialRecord;
    if in_medium {
        vertex = medium_vertex((*path).medium, ray, interaction, colour);
    } else {
        if !hit.valid {
            let e = escaped(ray.direction, (*path).specular, (*path).prev_pdf);
            (*path).radiance += (*path).throughput * e.weighted;
            features_miss(e.seen);
            if depth == 0u {
                features_emitted(e.seen);
            }
            return false;
        }
        material = load_material(hit.material);
        if USE_INTERFACE && material.kind == MATERIAL_INTERFACE {
            // Straight through, into the medium on the other side; nothing else changes.
            (*path).medium = crossed_medium(material, hit.front);
            return next_segment(state, spawn_ray(hit, ray.direction, ray.time));
        }
        if depth == 0u {
            features_first_hit(ray.direction, hit.t);
        }
        if USE_DIFFUSE_LIGHT && material.kind == MATERIAL_DIFFUSE_LIGHT {
            // Emitters do not scatter; seen from behind, one is black.
            let e = emitted(*path, hit, ray.time, colour);
            (*path).radiance += (*path).throughput * e.xyz * e.w;
            features_surface(e.xyz, hit.normal, hit.shading_normal, ray.direction);
            if depth == 0u {
                features_emitted(e.xyz);
            }
            return false;
        }
        let albedo = colour;
        if !is_specular(material) {
            features_surface(albedo, hit.normal, hit.shading_normal, ray.direction);
        }
        vertex = surface_vertex(hit, albedo);
    }
    // Light sampling, only where the path may still continue.
    let lit = in_medium || (USE_LAMBERTIAN && material.kind == MATERIAL_LAMBERTIAN);
    if lit && header.light_count > 0u && bounce < header.max_depth {
        (*path).radiance += (*path).throughput * direct_light(vertex, (*path).medium, ray.time, key, bounce);
    }
    var s: Scatter;
    if in_medium {
        s = scatter_medium(vertex, key, bounce);
    } else {
        s = scatter(material, vertex.albedo, ray.direction, hit.normal, hit.shading_normal, hit.front, key, bounce);
    }
    if !s.valid {
        return false;
    }
    (*path).throughput *= s.attenuation;
    if in_medium {
        // An absorbing medium (albedo 0) ends the path.
        if max_component((*path).throughput) <= 0.0 {
            return false;
        }
    } else {
        // A refraction (leaving on the other side) crosses into the medium there.
        if USE_MEDIA && header.media != 0u && material.kind == MATERIAL_DIELECTRIC && (dot(s.direction, hit.normal) < 0.0) == hit.front {
            (*path).medium = crossed_medium(material, hit.front);
        }
        if is_specular(material) {
            features_through(s.attenuation);
        }
    }
    (*path).specular = s.specular;
    (*path).prev_point = vertex.p;
    (*path).prev_pdf = s.pdf;
    if depth >= ROULETTE_DEPTH {
        let survival = roulette((*path).throughput, key, bounce);
        if survival == 0.0 {
            return false;
        }
        (*path).throughput /= survival;
    }
    if in_medium {
        // From the point in the medium itself: there is no surface to leave.
        return next_segment(state, Ray(vertex.p, s.direction, ray.time));
    }
    return next_segment(state, spawn_ray(hit, s.direction, ray.time));
}

// The vertex of a surface hit with `albedo`: its normals on the side the path arrived on.
fn surface_vertex(hit: Hit, albedo: vec3<f32>) -> Vertex {
    var normal = -hit.normal;
    var shading = -hit.shading_normal;
    if hit.front {
        normal = hit.normal;
        shading = hit.shading_normal;
    }
    return Vertex(hit.p, hit.err, normal, shading, albedo, false, 0.0, vec3<f32>(0.0));
}

// The one texture lookup of a bounce (a software adapter runs every inlined copy whatever its
// lanes meet, so there is one): at an interaction in the medium `medium`, at distance s along
// `ray`, the medium's albedo (a world-space texture: a medium has no texture coordinates); else
// at the surface `hit` the emitter's emission, or the albedo (1 without a texture); else 1.
fn bounce_colour(in_medium: bool, medium: u32, ray: Ray, s: f32, hit: Hit) -> vec3<f32> {
    var looks = false;
    var texture: MaterialRecord;
    var p = hit.p;
    var uv = hit.uv;
    if in_medium {
        looks = true;
        texture = load_material(medium);
        p = ray_at(ray, s);
        uv = vec2<f32>(0.0);
    } else if hit.valid {
        texture = load_material(hit.material);
        looks = texture.texture != NONE || (USE_DIFFUSE_LIGHT && texture.kind == MATERIAL_DIFFUSE_LIGHT);
    }
    if !looks {
        return vec3<f32>(1.0);
    }
    return texture_value(texture, p, uv);
}

// The vertex of an interaction of `ray` at distance s in the medium `medium`, of albedo
// `albedo` (bounce_colour).
fn medium_vertex(medium: u32, ray: Ray, s: f32, albedo: vec3<f32>) -> Vertex {
    let record = load_material(medium);
    let zero = vec3<f32>(0.0);
    return Vertex(ray_at(ray, s), zero, zero, zero, albedo, true, record.g, ray.direction);
}

// Scattering in a medium: a direction from the phase function, weighted by the albedo.
fn scatter_medium(vertex: Vertex, key: u32, bounce: u32) -> Scatter {
    let wi = sample_hg(vertex.g, vertex.d, random_f32(key, bounce, DIM_MEDIUM_PHASE_U), random_f32(key, bounce, DIM_MEDIUM_PHASE_V));
    return Scatter(true, wi.xyz, vertex.albedo, wi.w, false);
}

// The radiance a path finds when it hits an emitter by itself (.xyz) and its weight against
// light sampling (.w): from the emitter's front side only (its shape's outer side, the inner
// one with FLAG_FLIP_FACE), in full after a specular vertex or outside the light table, else
// with the power heuristic weight (the light taken where it is at the path's time). `emission`
// is the emitter's texture there (bounce_colour).
fn emitted(path: Path, hit: Hit, time: f32, emission: vec3<f32>) -> vec4<f32> {
    let prim = load_primitive(hit.primitive);
    if hit.front == ((prim.kind & FLAG_FLIP_FACE) != 0u) {
        return vec4<f32>(0.0);
    }
    if path.specular || prim.light == NONE {
        return vec4<f32>(emission, 1.0);
    }
    let pdf = light_pdf(prim.light + hit.face, path.prev_point, hit.p, time);
    return vec4<f32>(emission, power_heuristic(path.prev_pdf, pdf));
}

// Next-event estimation at a Lambertian vertex or in a medium: one light sampled, its shadow
// ray traced from the side the path arrived on (from the point itself in a medium) to a point
// moved off the light's surface (or to infinity), attenuated by the media it crosses. At a
// surface the BSDF's cosine is the shading normal's and the light must also be above the
// surface itself; in a medium the phase function weighs it. Returns the contribution before the
// path's throughput; counts the shadow rays it casts. A moving light is sampled where it is at
// the path's time, and the shadow ray travels then.
fn direct_light(vertex: Vertex, medium: u32, time: f32, key: u32, bounce: u32) -> vec3<f32> {
    let ls = light_sample(vertex.p, time, key, bounce);
    if !ls.valid {
        return vec3<f32>(0.0);
    }
    // The factor of the BSDF or phase function, and the density of sampling the direction.
    var f: vec3<f32>;
    var cos_wi: f32;
    var scatter_pdf: f32;
    if vertex.in_medium {
        let phase = phase_hg(vertex.g, dot(vertex.d, ls.wi));
        f = vertex.albedo;
        cos_wi = phase;
        scatter_pdf = phase;
    } else {
        cos_wi = dot(ls.wi, vertex.shading);
        if cos_wi <= 0.0 || dot(ls.wi, vertex.normal) <= 0.0 {
            return vec3<f32>(0.0);
        }
        f = vertex.albedo * FRAC_1_PI;
        scatter_pdf = cos_wi * FRAC_1_PI;
    }
    if ls.pdf <= 0.0 || max_component(ls.radiance) <= 0.0 {
        return vec3<f32>(0.0);
    }
    var shadow: Ray;
    if ls.infinite {
        shadow = Ray(offset_ray_origin(vertex.p, vertex.err, vertex.normal, ls.wi), ls.wi, time);
    } else {
        shadow = spawn_ray_to(vertex.p, vertex.err, vertex.normal, ls.point, ls.point_err, ls.normal, time);
    }
    let tr = shadow_transmittance(shadow, ls, medium);
    if tr <= 0.0 {
        return vec3<f32>(0.0);
    }
    var weight = 1.0;
    if !ls.is_delta {
        weight = power_heuristic(ls.pdf, scatter_pdf);
    }
    return f * ls.radiance * (cos_wi * weight / ls.pdf * tr);
}

// One light chosen by the alias table and sampled toward x at `time`, with the numbers of
// `bounce`.
fn light_sample(x: vec3<f32>, time: f32, key: u32, bounce: u32) -> LightSample {
    let index = pick_light(header.light_count, random_f32(key, bounce, DIM_LIGHT_PICK), random_f32(key, bounce, DIM_LIGHT_ALIAS));
    return sample_light(index, x, time, random_f32(key, bounce, DIM_LIGHT_U), random_f32(key, bounce, DIM_LIGHT_V));
}

// Russian roulette with the numbers of `bounce`: the path goes on with probability
// min(max throughput, ROULETTE_MAX_SURVIVAL). Returns that probability, by which the caller
// divides the throughput, or 0 when the path ends.
fn roulette(throughput: vec3<f32>, key: u32, bounce: u32) -> f32 {
    let survival = min(max_component(throughput), ROULETTE_MAX_SURVIVAL);
    if random_f32(key, bounce, DIM_ROULETTE) >= survival {
        return 0.0;
    }
    return survival;
}

// The ray that leaves the hit in `direction`, its origin moved off the surface by the hit's
// error bound to the side the direction goes to, at the path's time.
fn spawn_ray(hit: Hit, direction: vec3<f32>, time: f32) -> Ray {
    return Ray(offset_ray_origin(hit.p, hit.err, hit.normal, direction), direction, time);
}
