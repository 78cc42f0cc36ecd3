//! Material records: one `MaterialRecord` per scene material, in the scene's order (so a
//! `MaterialId` is a material index), each with its texture folded in. No deduplication:
//! scenes hold few materials. It knows nothing of primitives.

use super::*;
use crate::scene::{Material, Medium, Texture};
use glam::Vec3;

/// The texture kind and fields of `texture`: (kind, even, odd, scale).
fn texture_fields(texture: &Texture) -> (u32, Vec3, Vec3, f32) {
    match *texture {
        Texture::Solid(c) => (TEXTURE_SOLID, c, c, 1.0),
        Texture::Checker { even, odd, scale } => (TEXTURE_CHECKER, even, odd, scale),
    }
}

/// The record of `material`.
pub fn material_record(material: &Material) -> MaterialRecord {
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
    let (texture, even, odd, scale) =
        texture.map_or((NONE, Vec3::ZERO, Vec3::ZERO, 1.0), texture_fields);
    MaterialRecord {
        even: even.to_array(),
        kind,
        odd: odd.to_array(),
        param,
        texture,
        scale,
        _pad: [0; 2],
        medium: NONE,
        _pad_medium: [0; 3],
    }
}

/// The MATERIAL_MEDIUM record of `medium`.
pub fn medium_record(medium: &Medium) -> MaterialRecord {
    MaterialRecord {
        even: medium.albedo.to_array(),
        kind: MATERIAL_MEDIUM,
        odd: medium.albedo.to_array(),
        param: medium.density,
        texture: TEXTURE_SOLID,
        scale: medium.g,
        _pad: [0; 2],
        medium: NONE,
        _pad_medium: [0; 3],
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
) -> (u32, u32) {
    let first = materials.len();
    for (index, material) in scene_materials.iter().enumerate() {
        if let Material::MediumBoundary { medium, .. } = material {
            materials[index].medium = materials.len() as u32;
            materials.push(medium_record(medium));
        }
    }
    let fog = fog.map_or(NONE, |medium| {
        materials.push(medium_record(medium));
        (materials.len() - 1) as u32
    });
    (fog, (materials.len() - first) as u32)
}

/// Appends the record of `material` and returns its index.
pub fn push_material(materials: &mut Vec<MaterialRecord>, material: &Material) -> u32 {
    materials.push(material_record(material));
    (materials.len() - 1) as u32
}

/// The mean radiance a material emits over its surface, for choosing lights by power: the
/// texture's colour for a solid emitter, the mean of the two colours for a checkered one (the
/// two cells cover equal areas on average). Zero for every material that does not emit.
pub fn mean_emission(material: &MaterialRecord) -> Vec3 {
    if material.kind != MATERIAL_DIFFUSE_LIGHT {
        return Vec3::ZERO;
    }
    match material.texture {
        TEXTURE_SOLID => Vec3::from(material.even),
        TEXTURE_CHECKER => 0.5 * (Vec3::from(material.even) + Vec3::from(material.odd)),
        other => {
            unreachable!("material_record writes only solid and checker textures, not {other}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn materials_carry_their_textures() {
        let mut m = Vec::new();
        let glass = push_material(&mut m, &Material::Dielectric { ref_idx: 1.5 });
        let metal = push_material(
            &mut m,
            &Material::Metal {
                albedo: Texture::Solid(Vec3::new(0.1, 0.2, 0.3)),
                fuzz: 0.4,
            },
        );
        let light = push_material(
            &mut m,
            &Material::DiffuseLight {
                emit: Texture::Checker {
                    even: Vec3::splat(2.0),
                    odd: Vec3::ZERO,
                    scale: 0.5,
                },
            },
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
                _pad: [0; 2],
                medium: NONE,
                _pad_medium: [0; 3],
            }
        );
        assert_eq!((m[2].texture, m[2].scale), (TEXTURE_CHECKER, 0.5));
        assert_eq!(mean_emission(&m[2]), Vec3::splat(1.0));
        assert_eq!(mean_emission(&m[1]), Vec3::ZERO);
    }
}
