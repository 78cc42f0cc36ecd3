//! The rule that maps a glTF 2.0 material onto this renderer's materials, the first that
//! applies winning (glTF factors are linear, as this renderer's colours are):
//!
//! 1. An emissive factor (times `KHR_materials_emissive_strength`, 1 when absent) with a
//!    component above 0: a `diffuseLight` of that radiance.
//! 2. A `KHR_materials_transmission` factor of 0.5 or more: a `Dielectric` of index
//!    `KHR_materials_ior` (1.5 when absent, glTF's own default).
//! 3. A metallic factor of 0.5 or more (glTF's default is 1): a `Metal` of albedo the base
//!    colour factor's RGB, fuzz the roughness factor.
//! 4. Otherwise a `Lambertian` of albedo the base colour factor's RGB.
//!
//! Alpha, `doubleSided` (every material but an emitter is two-sided here), clear coat, sheen
//! and the other extensions are not read. The base colour texture (`TEXCOORD_0`) multiplies the
//! base colour factor, as glTF says (`with_base_color_texture`); the other image textures are
//! not rendered: a note says so, and their factors are used.

use super::texture::image_texture;
use crate::scene::{ImageId, Material, Texture, Wrap};
use glam::Vec3;

/// The material `m` maps to, and notes about what it leaves out.
pub fn material(m: &::gltf::Material) -> (Material, Vec<String>) {
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    let base = Vec3::new(r, g, b).max(Vec3::ZERO);
    let emit =
        Vec3::from(m.emissive_factor()).max(Vec3::ZERO) * m.emissive_strength().unwrap_or(1.0);
    let transmission = m.transmission().map_or(0.0, |t| t.transmission_factor());
    let material = if emit.max_element() > 0.0 && emit.is_finite() {
        Material::DiffuseLight {
            emit: Texture::Solid(emit),
        }
    } else if transmission >= 0.5 {
        Material::Dielectric {
            ref_idx: m.ior().filter(|&n| n > 0.0 && n.is_finite()).unwrap_or(1.5),
        }
    } else if pbr.metallic_factor() >= 0.5 {
        Material::Metal {
            albedo: Texture::Solid(base),
            fuzz: pbr.roughness_factor().clamp(0.0, 1.0),
        }
    } else {
        Material::Lambertian {
            albedo: Texture::Solid(base),
        }
    };
    let name = match (m.index(), m.name()) {
        (Some(i), Some(n)) => format!("material {i} `{n}`"),
        (Some(i), None) => format!("material {i}"),
        (None, _) => "the default material".to_string(),
    };
    let mut notes = Vec::new();
    let textured = pbr.metallic_roughness_texture().is_some()
        || m.emissive_texture().is_some()
        || m.normal_texture().is_some();
    if textured {
        notes.push(format!(
            "{name} has image textures besides its base colour: they are not rendered, its \
             factors are used"
        ));
    }
    (material, notes)
}

/// `material` with the base colour texture `image` (read already) as the albedo of a Lambertian
/// or Metal: the base colour factor times the image, its sampler's horizontal wrap (mirrored
/// repeat read as repeat), glTF's downward v reversed. Other materials keep their colour.
pub fn with_base_color_texture(
    m: &::gltf::Material,
    material: Material,
    image: ImageId,
) -> Material {
    use ::gltf::texture::WrappingMode;
    let [r, g, b, _] = m.pbr_metallic_roughness().base_color_factor();
    let wrap = match m.pbr_metallic_roughness().base_color_texture() {
        Some(info) if info.texture().sampler().wrap_s() == WrappingMode::ClampToEdge => Wrap::Clamp,
        _ => Wrap::Repeat,
    };
    let albedo = image_texture(image, Vec3::new(r, g, b).max(Vec3::ZERO), wrap, true);
    match material {
        Material::Lambertian { .. } => Material::Lambertian { albedo },
        Material::Metal { fuzz, .. } => Material::Metal { albedo, fuzz },
        other => other,
    }
}
