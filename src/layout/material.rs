//! Material records: one `MaterialRecord` per scene material, in the scene's order (so a
//! `MaterialId` is a material index), each with its texture folded in. No deduplication:
//! scenes hold few materials. It knows nothing of primitives.

use super::texels::Texels;
use super::*;
use crate::scene::{CheckerSpace, Image, Material, Medium, NoisePattern, Texture, Wrap};
use glam::Vec3;

/// The texture fields of a record: everything but the material's kind and parameter.
fn texture_record(texture: &Texture, images: &[Image], texels: &Texels) -> MaterialRecord {
    let plain = |texture, even: Vec3, odd: Vec3, scale| MaterialRecord {
        even: even.to_array(),
        odd: odd.to_array(),
        texture,
        scale,
        uv_scale: [1.0; 2],
        ..MaterialRecord::default()
    };
    match *texture {
        Texture::Solid(c) => plain(TEXTURE_SOLID, c, c, 1.0),
        Texture::Checker {
            even,
            odd,
            scale,
            space,
        } => {
            let kind = match space {
                CheckerSpace::World => TEXTURE_CHECKER,
                CheckerSpace::Uv => TEXTURE_CHECKER_UV,
            };
            plain(kind, even, odd, scale)
        }
        Texture::Noise {
            color,
            scale,
            pattern,
        } => MaterialRecord {
            wrap: match pattern {
                NoisePattern::Marble => NOISE_MARBLE,
                NoisePattern::Smooth => NOISE_SMOOTH,
                NoisePattern::Turbulence => NOISE_TURBULENCE,
            },
            ..plain(TEXTURE_NOISE, color, color, scale)
        },
        Texture::Image {
            image,
            factor,
            wrap,
            scale,
            offset,
        } => {
            let size = &images[image.0 as usize];
            MaterialRecord {
                uv_scale: scale.to_array(),
                uv_offset: offset.to_array(),
                image: texels.first_row(image.0),
                width: size.width,
                height: size.height,
                wrap: match wrap {
                    Wrap::Repeat => WRAP_REPEAT,
                    Wrap::Clamp => WRAP_CLAMP,
                },
                ..plain(TEXTURE_IMAGE, factor, factor, 1.0)
            }
        }
    }
}

/// The record of `material`, whose image textures index `images`, laid out in `texels`. A noise texture's tables are
/// linked by `link_noise` once `geometry` is laid out.
pub fn material_record(material: &Material, images: &[Image], texels: &Texels) -> MaterialRecord {
    let (kind, texture, param) = match material {
        Material::Lambertian { albedo } => (MATERIAL_LAMBERTIAN, Some(albedo), 0.0),
        Material::Metal { albedo, fuzz } => (MATERIAL_METAL, Some(albedo), *fuzz),
        Material::Dielectric { ref_idx } => (MATERIAL_DIELECTRIC, None, *ref_idx),
        Material::DiffuseLight { emit } => (MATERIAL_DIFFUSE_LIGHT, Some(emit), 0.0),
        Material::MediumBoundary { ref_idx, .. } => match ref_idx {
            Some(ref_idx) => (MATERIAL_DIELECTRIC, None, *ref_idx),
            None => (MATERIAL_INTERFACE, None, 0.0),
        },
    };
    let record = texture.map_or(
        MaterialRecord {
            texture: NONE,
            scale: 1.0,
            uv_scale: [1.0; 2],
            ..MaterialRecord::default()
        },
        |t| texture_record(t, images, texels),
    );
    MaterialRecord {
        kind,
        param,
        medium: NONE,
        ..record
    }
}

/// The MATERIAL_MEDIUM record of `medium`: its albedo's texture fields, its density and g.
pub fn medium_record(medium: &Medium, images: &[Image], texels: &Texels) -> MaterialRecord {
    MaterialRecord {
        kind: MATERIAL_MEDIUM,
        param: medium.density,
        g: medium.g,
        medium: NONE,
        ..texture_record(&medium.albedo, images, texels)
    }
}

/// Appends a MATERIAL_MEDIUM record for each medium of the scene's materials (linked from its
/// boundary's record by `medium`) and for the fog; returns the fog's index (NONE without
/// one) and the number of medium records. They follow every surface material, so a
/// `MaterialId` stays a material index.
pub fn push_media(
    materials: &mut Vec<MaterialRecord>,
    scene_materials: &[Material],
    fog: Option<&Medium>,
    (images, texels): (&[Image], &Texels),
) -> (u32, u32) {
    let first = materials.len();
    for (index, material) in scene_materials.iter().enumerate() {
        if let Material::MediumBoundary { medium, .. } = material {
            materials[index].medium = materials.len() as u32;
            materials.push(medium_record(medium, images, texels));
        }
    }
    let fog = fog.map_or(NONE, |medium| {
        materials.push(medium_record(medium, images, texels));
        (materials.len() - 1) as u32
    });
    (fog, (materials.len() - first) as u32)
}

/// Appends the record of `material` and returns its index.
pub fn push_material(
    materials: &mut Vec<MaterialRecord>,
    material: &Material,
    images: &[Image],
    texels: &Texels,
) -> u32 {
    materials.push(material_record(material, images, texels));
    (materials.len() - 1) as u32
}

/// Appends the Perlin tables to `geometry` when a material uses noise, and points every
/// noise material at them.
pub fn link_noise(materials: &mut [MaterialRecord], geometry: &mut Vec<[f32; 4]>) {
    if !materials.iter().any(|m| m.texture == TEXTURE_NOISE) {
        return;
    }
    let first = geometry.len() as u32;
    geometry.extend(super::noise::noise_tables());
    for m in materials.iter_mut().filter(|m| m.texture == TEXTURE_NOISE) {
        m.image = first;
    }
}

/// The mean radiance a material emits over its surface, for choosing lights by power: the
/// texture's colour for a solid emitter, the mean of the two colours for a checkered one (the
/// two cells cover equal areas on average), the factor times the image's mean texel, half the
/// colour for noise (the mean of 0.5·(1 + sin)). Zero for every material that does not emit.
pub fn mean_emission(material: &MaterialRecord, texels: &Texels) -> Vec3 {
    if material.kind != MATERIAL_DIFFUSE_LIGHT {
        return Vec3::ZERO;
    }
    let even = Vec3::from(material.even);
    match material.texture {
        TEXTURE_SOLID => even,
        TEXTURE_CHECKER | TEXTURE_CHECKER_UV => 0.5 * (even + Vec3::from(material.odd)),
        TEXTURE_NOISE => 0.5 * even,
        TEXTURE_IMAGE => {
            even * Vec3::from(texels.mean(material.image, material.width, material.height))
        }
        other => unreachable!("material_record writes no texture kind {other}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn materials_carry_their_textures() {
        let mut m = Vec::new();
        let glass = push_material(
            &mut m,
            &Material::Dielectric { ref_idx: 1.5 },
            &[],
            &Texels::default(),
        );
        let metal = push_material(
            &mut m,
            &Material::Metal {
                albedo: Texture::Solid(Vec3::new(0.1, 0.2, 0.3)),
                fuzz: 0.4,
            },
            &[],
            &Texels::default(),
        );
        let light = push_material(
            &mut m,
            &Material::DiffuseLight {
                emit: Texture::Checker {
                    even: Vec3::splat(2.0),
                    odd: Vec3::ZERO,
                    scale: 0.5,
                    space: CheckerSpace::World,
                },
            },
            &[],
            &Texels::default(),
        );
        assert_eq!((glass, metal, light), (0, 1, 2));
        assert_eq!(
            (m[0].kind, m[0].texture, m[0].param),
            (MATERIAL_DIELECTRIC, NONE, 1.5)
        );
        assert_eq!(
            m[1],
            MaterialRecord {
                even: [0.1, 0.2, 0.3],
                kind: MATERIAL_METAL,
                odd: [0.1, 0.2, 0.3],
                param: 0.4,
                texture: TEXTURE_SOLID,
                scale: 1.0,
                uv_scale: [1.0; 2],
                medium: NONE,
                ..MaterialRecord::default()
            }
        );
        assert_eq!((m[2].texture, m[2].scale), (TEXTURE_CHECKER, 0.5));
        assert_eq!(mean_emission(&m[2], &Texels::default()), Vec3::splat(1.0));
        assert_eq!(mean_emission(&m[1], &Texels::default()), Vec3::ZERO);
    }
}
