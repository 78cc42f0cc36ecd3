// The path tracer: one pixel sample's path, with next-event estimation at every Lambertian
// vertex, MIS by the power heuristic for area lights and the environment, Russian roulette after three bounces and
// a cut at header.max_depth: the twin of src/cpu/integrator.rs and src/cpu/sample.rs, function
// for function (trace_sample, emitted, direct_light, roulette, spawn_ray).

const ROULETTE_DEPTH: u32 = 3u;
// The highest probability with which Russian roulette lets a path go on (as Mitsuba does).
const ROULETTE_MAX_SURVIVAL: f32 = 0.95;

// The rays the last call of trace_sample cast (camera, bounce and shadow rays), as the CPU's
// Sample::rays: an invocation's own counter, for a caller that reports rays per second.
var<private> rays_traced: u32;

// What the path has gathered so far, and what MIS needs of its previous vertex.
struct Path {
    radiance: vec3<f32>,
    throughput: vec3<f32>,
    specular: bool,         // the previous vertex was specular (or the camera)
    prev_point: vec3<f32>,
    prev_pdf: f32,
}

// Traces one sample of pixel (px, py) (row 0 at the top) with the absolute sample index. The
// radiance is returned as traced: render.wgsl drops and counts an invalid one. The sample's
// feature values are left in `features` (features.wgsl).
fn trace_sample(px: u32, py: u32, sample_index: u32) -> vec3<f32> {
    rays_traced = 0u;
    features_begin();
    let key = path_key(header.seed, px, py, sample_index);
    var ray = camera_ray(px, py, key);
    var path = Path(vec3<f32>(0.0), vec3<f32>(1.0), true, ray.origin, 0.0);
    for (var depth = 0u; depth < header.max_depth; depth++) {
        // Counted here, when traced: the ray spawned at the last bounce never is.
        rays_traced += 1u;
        let hit = closest_hit(ray, T_FAR);
        if !hit.valid {
            let e = escaped(ray.direction, path.specular, path.prev_pdf);
            path.radiance += path.throughput * e.weighted;
            features_miss(e.seen);
            if depth == 0u {
                features_emitted(e.seen);
            }
            break;
        }
        if depth == 0u {
            features_first_hit(ray.direction, hit.t);
        }
        let material = materials[hit.material];
        if material.kind == MATERIAL_DIFFUSE_LIGHT {
            // Emitters do not scatter; seen from behind, one is black.
            let e = emitted(path, hit, ray.time);
            path.radiance += path.throughput * e.xyz * e.w;
            features_surface(e.xyz, hit.normal, hit.shading_normal, ray.direction);
            if depth == 0u {
                features_emitted(e.xyz);
            }
            break;
        }
        var albedo = vec3<f32>(1.0);
        if material.texture != NONE {
            albedo = texture_value(material, hit.p, hit.uv);
        }
        let specular_surface = is_specular(material);
        if !specular_surface {
            features_surface(albedo, hit.normal, hit.shading_normal, ray.direction);
        }
        let bounce = depth + 1u;
        // Light sampling, only where the path may still continue.
        if material.kind == MATERIAL_LAMBERTIAN && header.light_count > 0u && bounce < header.max_depth {
            path.radiance += path.throughput * direct_light(hit, albedo, ray.time, key, bounce);
        }
        let s = scatter(material, albedo, ray.direction, hit.normal, hit.shading_normal, hit.front, key, bounce);
        if !s.valid {
            break;
        }
        path.throughput *= s.attenuation;
        if specular_surface {
            features_through(s.attenuation);
        }
        path.specular = s.specular;
        path.prev_point = hit.p;
        path.prev_pdf = s.pdf;
        if depth >= ROULETTE_DEPTH {
            let survival = roulette(path.throughput, key, bounce);
            if survival == 0.0 {
                break;
            }
            path.throughput /= survival;
        }
        ray = spawn_ray(hit, s.direction, ray.time);
    }
    return path.radiance;
}

// The radiance a path finds when it hits an emitter by itself (.xyz) and its weight against
// light sampling (.w): from the emitter's front side only (its shape's outer side, the inner
// one with FLAG_FLIP_FACE), in full after a specular vertex or outside the light table, else
// with the power heuristic weight (the light taken where it is at the path's time).
fn emitted(path: Path, hit: Hit, time: f32) -> vec4<f32> {
    let prim = primitives[hit.primitive];
    let material = materials[hit.material];
    if hit.front == ((prim.kind & FLAG_FLIP_FACE) != 0u) {
        return vec4<f32>(0.0);
    }
    let emission = texture_value(material, hit.p, hit.uv);
    if path.specular || prim.light == NONE {
        return vec4<f32>(emission, 1.0);
    }
    let pdf = light_pdf(prim.light + hit.face, path.prev_point, hit.p, time);
    return vec4<f32>(emission, power_heuristic(path.prev_pdf, pdf));
}

// Next-event estimation at a Lambertian vertex: one light sampled, its shadow ray traced from
// the side the path arrived on to a point moved off the light's surface (or to infinity). The
// BSDF's cosine is the shading normal's; the light must also be above the surface itself.
// A moving light is sampled where it is at the path's time, and the shadow ray travels then.
// Returns the contribution before the path's throughput; counts the shadow ray it casts.
fn direct_light(hit: Hit, albedo: vec3<f32>, time: f32, key: u32, bounce: u32) -> vec3<f32> {
    var facing = -hit.normal;
    var facing_shading = -hit.shading_normal;
    if hit.front {
        facing = hit.normal;
        facing_shading = hit.shading_normal;
    }
    let index = pick_light(header.light_count, random_f32(key, bounce, DIM_LIGHT_PICK), random_f32(key, bounce, DIM_LIGHT_ALIAS));
    let ls = sample_light(index, hit.p, time, random_f32(key, bounce, DIM_LIGHT_U), random_f32(key, bounce, DIM_LIGHT_V));
    if !ls.valid {
        return vec3<f32>(0.0);
    }
    let cos_wi = dot(ls.wi, facing_shading);
    let above = dot(ls.wi, facing) > 0.0;
    if cos_wi <= 0.0 || !above || ls.pdf <= 0.0 || max_component(ls.radiance) <= 0.0 {
        return vec3<f32>(0.0);
    }
    rays_traced += 1u;
    // One call, so that the scene query is inlined once here.
    var shadow: Ray;
    var shadow_t: f32;
    if ls.infinite {
        shadow = Ray(offset_ray_origin(hit.p, hit.err, hit.normal, ls.wi), ls.wi, time);
        shadow_t = T_FAR;
    } else {
        shadow = spawn_ray_to(hit.p, hit.err, hit.normal, ls.point, ls.point_err, ls.normal, time);
        shadow_t = 1.0 - SHADOW_EPSILON;
    }
    if occluded(shadow, shadow_t) {
        return vec3<f32>(0.0);
    }
    var weight = 1.0;
    if !ls.is_delta {
        weight = power_heuristic(ls.pdf, cos_wi * FRAC_1_PI);
    }
    return (albedo * FRAC_1_PI) * ls.radiance * (cos_wi * weight / ls.pdf);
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
