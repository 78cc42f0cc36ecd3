// Scattering (Lambertian, metal with fuzz, dielectric with the exact Fresnel
// reflectance and total internal reflection): the twin of src/cpu/material.rs.

// Whether the scene has each material kind (`layout::variant::FLAGS`).
override USE_LAMBERTIAN: bool = true;
override USE_METAL: bool = true;
override USE_DIELECTRIC: bool = true;
override USE_DIFFUSE_LIGHT: bool = true;
override USE_INTERFACE: bool = true;

// A sampled continuation; `valid` false is an absorbed path.
struct Scatter {
    valid: bool,
    direction: vec3<f32>,
    attenuation: vec3<f32>,
    pdf: f32,        // solid angle for Lambertian, 0 for specular
    specular: bool,
}

fn absorbed() -> Scatter {
    return Scatter(false, vec3<f32>(0.0), vec3<f32>(0.0), 0.0, false);
}

// The mirror reflection of d, arriving on n's side, about n: it leaves on n's side even when
// rounding gave a grazing d.n the wrong sign.
fn reflect_about(d: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return d + n * (2.0 * abs(dot(d, n)));
}

fn fresnel_dielectric(cos_i: f32, ratio: f32) -> f32 {
    let sin_t2 = ratio * ratio * (1.0 - cos_i * cos_i);
    if sin_t2 >= 1.0 {
        return 1.0;
    }
    let cos_t = sqrt(1.0 - sin_t2);
    let rs = (ratio * cos_i - cos_t) / (ratio * cos_i + cos_t);
    let rp = (cos_i - ratio * cos_t) / (cos_i + ratio * cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

// `normal` is the shape's outer geometric normal, `shading` the shading normal on its side,
// and `front` says the ray arrived on their side (from the intersection, robustly). The BSDF is
// the shading normal's; a reflection that would leave below the surface itself (the geometric
// normal's side) is absorbed. A dielectric's medium is the shape's inside whatever FlipFace
// says.
fn scatter(material: MaterialRecord, albedo: vec3<f32>, d: vec3<f32>, normal: vec3<f32>, shading: vec3<f32>, front: bool, key: u32, bounce: u32) -> Scatter {
    // Two-sided: the normals on the side the ray came from.
    var geometric = -normal;
    var n = -shading;
    if front {
        geometric = normal;
        n = shading;
    }
    let u = random_f32(key, bounce, DIM_BSDF_U);
    let v = random_f32(key, bounce, DIM_BSDF_V);
    let w = random_f32(key, bounce, DIM_BSDF_W);
    switch material.kind {
        case MATERIAL_LAMBERTIAN: {
            if !USE_LAMBERTIAN {
                return absorbed();
            }
            let wi = cosine_hemisphere(n, u, v);
            let cos_wi = dot(wi, n);
            if cos_wi <= 0.0 || dot(wi, geometric) <= 0.0 {
                return absorbed();
            }
            return Scatter(true, wi, albedo, cos_wi * FRAC_1_PI, false);
        }
        case MATERIAL_METAL: {
            if !USE_METAL {
                return absorbed();
            }
            let r = reflect_about(d, n);
            let s = r / vec_length(r) + unit_ball(u, v, w) * material.param;
            if dot(s, n) <= 0.0 || dot(s, geometric) <= 0.0 {
                return absorbed();
            }
            return Scatter(true, s / vec_length(s), albedo, 0.0, true);
        }
        case MATERIAL_DIELECTRIC: {
            if !USE_DIELECTRIC {
                return absorbed();
            }
            // Entering through the front side goes from air (1) into the medium.
            var ratio = material.param;
            if front {
                ratio = 1.0 / material.param;
            }
            let cos_i = min(abs(dot(d, n)), 1.0);
            let sin_i = sqrt(max(1.0 - cos_i * cos_i, 0.0));
            var direction: vec3<f32>;
            if ratio * sin_i > 1.0 || fresnel_dielectric(cos_i, ratio) > w {
                direction = reflect_about(d, n);
            } else {
                let perp = (d + n * cos_i) * ratio;
                let parallel = n * -sqrt(abs(1.0 - dot(perp, perp)));
                direction = perp + parallel;
            }
            return Scatter(true, direction / vec_length(direction), vec3<f32>(1.0), 0.0, true);
        }
        default: {
            return absorbed();
        }
    }
}
