//! Material and texture records: one `MaterialRecord` per scene material, in the scene's order
//! (so a `MaterialId` is a material index), and one `TextureRecord` per texture it holds. No
//! deduplication: scenes hold few materials. It knows nothing of primitives.

use super::*;
use crate::scene::{Material, Texture};
use glam::Vec3;

/// Appends the record of `texture` and returns its index.
pub fn push_texture(textures: &mut Vec<TextureRecord>, texture: &Texture) -> u32 {
    let record = match *texture {
        Texture::Solid(c) => TextureRecord {
            even: c.to_array(),
            kind: TEXTURE_SOLID,
            odd: c.to_array(),
            scale: 1.0,
        },
        Texture::Checker { even, odd, scale } => TextureRecord {
            even: even.to_array(),
            kind: TEXTURE_CHECKER,
            odd: odd.to_array(),
            scale,
        },
    };
    textures.push(record);
    (textures.len() - 1) as u32
}

/// Appends the record of `material` (and of its texture) and returns the material's index.
pub fn push_material(
    materials: &mut Vec<MaterialRecord>,
    textures: &mut Vec<TextureRecord>,
    material: &Material,
) -> u32 {
    let (kind, texture, param) = match material {
        Material::Lambertian { albedo } => {
            (MATERIAL_LAMBERTIAN, push_texture(textures, albedo), 0.0)
        }
        Material::Metal { albedo, fuzz } => (MATERIAL_METAL, push_texture(textures, albedo), *fuzz),
        Material::Dielectric { ref_idx } => (MATERIAL_DIELECTRIC, NONE, *ref_idx),
        Material::DiffuseLight { emit } => {
            (MATERIAL_DIFFUSE_LIGHT, push_texture(textures, emit), 0.0)
        }
    };
    materials.push(MaterialRecord {
        kind,
        texture,
        param,
        _pad: 0,
    });
    (materials.len() - 1) as u32
}

/// The mean radiance a material emits over its surface, for choosing lights by power: the
/// texture's colour for a solid emitter, the mean of the two colours for a checkered one (the
/// two cells cover equal areas on average). Zero for every material that does not emit.
pub fn mean_emission(material: &MaterialRecord, textures: &[TextureRecord]) -> Vec3 {
    if material.kind != MATERIAL_DIFFUSE_LIGHT {
        return Vec3::ZERO;
    }
    let t = &textures[material.texture as usize];
    match t.kind {
        TEXTURE_SOLID => Vec3::from(t.even),
        TEXTURE_CHECKER => 0.5 * (Vec3::from(t.even) + Vec3::from(t.odd)),
        other => unreachable!("push_texture writes only solid and checker textures, not {other}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn materials_point_at_their_textures() {
        let (mut m, mut t) = (Vec::new(), Vec::new());
        let glass = push_material(&mut m, &mut t, &Material::Dielectric { ref_idx: 1.5 });
        let metal = push_material(
            &mut m,
            &mut t,
            &Material::Metal {
                albedo: Texture::Solid(Vec3::new(0.1, 0.2, 0.3)),
                fuzz: 0.4,
            },
        );
        let light = push_material(
            &mut m,
            &mut t,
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
            m[0],
            MaterialRecord {
                kind: MATERIAL_DIELECTRIC,
                texture: NONE,
                param: 1.5,
                _pad: 0
            }
        );
        assert_eq!(
            m[1],
            MaterialRecord {
                kind: MATERIAL_METAL,
                texture: 0,
                param: 0.4,
                _pad: 0
            }
        );
        assert_eq!(t[0].even, [0.1, 0.2, 0.3]);
        assert_eq!(t[1].kind, TEXTURE_CHECKER);
        assert_eq!(t[1].scale, 0.5);
        assert_eq!(mean_emission(&m[2], &t), Vec3::splat(1.0));
        assert_eq!(mean_emission(&m[1], &t), Vec3::ZERO);
    }
}
