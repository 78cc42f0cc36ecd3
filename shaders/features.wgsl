// One path's feature values, the auxiliary images a denoiser is guided by: the albedo and the
// shading normal of the first non-specular surface the camera path meets, seen through mirrors
// and glass, and the depth of the first hit along the viewing axis. The twin of
// src/cpu/features.rs, where the definitions are given in full.

// The feature values of one sample, as the CPU's Features.
struct Features {
    albedo: vec3<f32>,
    normal: vec3<f32>,
    depth: f32,           // meaningful only where hit
    hit: bool,            // the camera ray hit anything
    emission: vec3<f32>,  // radiance emitted towards the camera by what the camera ray meets
}

// The features being gathered along the current path (the CPU's FeatureTrack): the product of
// the specular attenuations so far, whether albedo and normal are recorded, and the values.
var<private> feature_through: vec3<f32>;
var<private> feature_done: bool;
var<private> features: Features;

// Whether a material reflects or transmits only in one direction (a mirror or glass).
fn is_specular(material: MaterialRecord) -> bool {
    return material.kind == MATERIAL_DIELECTRIC || (material.kind == MATERIAL_METAL && material.param == 0.0);
}

fn features_begin() {
    feature_through = vec3<f32>(1.0);
    feature_done = false;
    features = Features(vec3<f32>(0.0), vec3<f32>(0.0), 0.0, false, vec3<f32>(0.0));
}

// The camera ray (unit direction) hit at distance t.
fn features_first_hit(direction: vec3<f32>, t: f32) {
    // The viewing axis is up × right.
    let forward = cross(camera.v, camera.u);
    features.depth = t * dot(direction, forward);
    features.hit = true;
}

// What the camera ray met emits radiance towards the camera.
fn features_emitted(radiance: vec3<f32>) {
    features.emission = radiance;
}

// The path left the scene and sees background.
fn features_miss(background: vec3<f32>) {
    if !feature_done {
        features.albedo = clamp(feature_through * background, vec3<f32>(0.0), vec3<f32>(1.0));
        feature_done = true;
    }
}

// The path met a non-specular surface (or an emitter) of colour albedo and front normal normal,
// coming along direction.
// `normal` (geometric) tells the side the path came from; `shading` is recorded.
fn features_surface(albedo: vec3<f32>, normal: vec3<f32>, shading: vec3<f32>, direction: vec3<f32>) {
    if !feature_done {
        features.albedo = clamp(feature_through * albedo, vec3<f32>(0.0), vec3<f32>(1.0));
        var n = -shading;
        if dot(direction, normal) < 0.0 {
            n = shading;
        }
        features.normal = n;
        feature_done = true;
    }
}

// The path went on through a specular surface that multiplied it by attenuation.
fn features_through(attenuation: vec3<f32>) {
    feature_through *= attenuation;
}
