// The path tracer: one pixel sample's path, with next-event estimation at every Lambertian
// vertex, MIS by the power heuristic for area lights, Russian roulette after three bounces and
// a cut at header.max_depth: the twin of src/cpu/integrator.rs and src/cpu/sample.rs.

const ROULETTE_DEPTH: u32 = 3u;

// The rays the last call of trace_sample cast (camera, bounce and shadow rays), as the CPU's
// Sample::rays: an invocation's own counter, for a caller that reports rays per second.
var<private> rays_traced: u32;

// Traces one sample of pixel (px, py) (row 0 at the top) with the absolute sample index. The
// radiance is returned as traced: render.wgsl drops and counts an invalid one. The sample's
// feature values are left in `features` (features.wgsl).
fn trace_sample(px: u32, py: u32, sample_index: u32) -> vec3<f32> {
    rays_traced = 0u;
    features_begin();
    let key = path_key(header.seed, px, py, sample_index);
    var ray = camera_ray(px, py, key);
    var radiance = vec3<f32>(0.0);
    var throughput = vec3<f32>(1.0);
    var specular = true;
    var prev_point = ray.origin;
    var prev_pdf = 0.0;
    for (var depth = 0u; depth < header.max_depth; depth++) {
        // Counted here, when traced: the ray spawned at the last bounce never is.
        rays_traced += 1u;
        let hit = closest_hit(ray, T_FAR);
        if !hit.valid {
            radiance += throughput * header.ambient;
            features_miss(header.ambient);
            if depth == 0u {
                features_emitted(header.ambient);
            }
            break;
        }
        if depth == 0u {
            features_first_hit(ray.direction, hit.t);
        }
        let prim = primitives[hit.primitive];
        let material = materials[prim.material];
        if material.kind == MATERIAL_DIFFUSE_LIGHT {
            // Emitters emit from the front side only, and do not scatter.
            if dot(ray.direction, hit.normal) < 0.0 {
                let emitted = texture_value(material.texture, hit.p);
                var weight = 1.0;
                if !specular && prim.light != NONE {
                    let pdf = light_pdf(prim.light + hit.face, prev_point, hit.p);
                    weight = power_heuristic(prev_pdf, pdf);
                }
                radiance += throughput * emitted * weight;
                features_surface(emitted, hit.normal, ray.direction);
                if depth == 0u {
                    features_emitted(emitted);
                }
            }
            // Seen from behind, an emitter is black.
            features_surface(vec3<f32>(0.0), hit.normal, ray.direction);
            break;
        }
        var albedo = vec3<f32>(1.0);
        if material.texture != NONE {
            albedo = texture_value(material.texture, hit.p);
        }
        let specular_surface = is_specular(material);
        if !specular_surface {
            features_surface(albedo, hit.normal, ray.direction);
        }
        let bounce = depth + 1u;
        // Light sampling, only where the path may still continue.
        if material.kind == MATERIAL_LAMBERTIAN && header.light_count > 0u && bounce < header.max_depth {
            var facing = -hit.normal;
            if dot(ray.direction, hit.normal) < 0.0 {
                facing = hit.normal;
            }
            let index = pick_light(header.light_count, random_f32(key, bounce, DIM_LIGHT_PICK), random_f32(key, bounce, DIM_LIGHT_ALIAS));
            let ls = sample_light(index, hit.p, random_f32(key, bounce, DIM_LIGHT_U), random_f32(key, bounce, DIM_LIGHT_V));
            if ls.valid {
                let cos_wi = dot(ls.wi, facing);
                let energetic = max_component(ls.radiance) > 0.0;
                if cos_wi > 0.0 && ls.pdf > 0.0 && energetic {
                    let origin = offset_point(hit.p, facing);
                    rays_traced += 1u;
                    var blocked: bool;
                    if ls.infinite {
                        blocked = occluded(Ray(origin, ls.wi), T_FAR);
                    } else {
                        blocked = occluded(Ray(origin, ls.target_point - origin), 1.0);
                    }
                    if !blocked {
                        var weight = 1.0;
                        if !ls.is_delta {
                            weight = power_heuristic(ls.pdf, cos_wi * FRAC_1_PI);
                        }
                        radiance += throughput * (albedo * FRAC_1_PI) * ls.radiance * (cos_wi * weight / ls.pdf);
                    }
                }
            }
        }
        let s = scatter(material, albedo, ray.direction, hit.normal, key, bounce);
        if !s.valid {
            break;
        }
        throughput *= s.attenuation;
        if specular_surface {
            features_through(s.attenuation);
        }
        specular = s.specular;
        prev_point = hit.p;
        prev_pdf = s.pdf;
        if depth >= ROULETTE_DEPTH {
            let survival = min(max_component(throughput), 1.0);
            if random_f32(key, bounce, DIM_ROULETTE) >= survival {
                break;
            }
            throughput /= survival;
        }
        // Leave on the side the new direction goes to.
        var side = -hit.normal;
        if dot(s.direction, hit.normal) > 0.0 {
            side = hit.normal;
        }
        ray = Ray(offset_point(hit.p, side), s.direction);
    }
    return radiance;
}
