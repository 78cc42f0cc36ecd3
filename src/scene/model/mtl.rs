//! The rule that maps a Wavefront MTL material onto this renderer's materials, the first that
//! applies winning (colours are used as written, as linear values):
//!
//! 1. `Ke` with a component above 0: a `diffuseLight` of radiance `Ke`.
//! 2. `d` below 1, `Tr` above 0, or `illum` 4, 6, 7 or 9 (the transparent illumination models):
//!    a `Dielectric` of index `Ni` (1.5 when `Ni` is absent or not above 0).
//! 3. `Pm` (the PBR extension's metallic) of 0.5 or more: a `Metal` of albedo `Kd`; or `illum`
//!    3 or 5 (ray-traced reflection): a `Metal` of albedo `Ks` (`Kd` when `Ks` is absent). Its
//!    fuzz is `Pr` (roughness) when given, else `sqrt(2 / (Ns + 2))` from the Phong exponent
//!    `Ns` (0 when `Ns` is absent), clamped to [0, 1].
//! 4. Otherwise a `Lambertian` of albedo `Kd` (0.8 grey when absent).
//!
//! Image textures (`map_Kd` and the others) are not rendered yet: a note says so, and the
//! colour above is used.

use super::texture::image_texture;
use crate::scene::{ImageId, Material, Texture, Wrap};
use glam::Vec3;

/// The albedo of a material whose library gives no `Kd`.
const DEFAULT_ALBEDO: f32 = 0.8;

/// Checks what `tobj` cannot be trusted with: a colour statement (`Ka`, `Kd`, `Ks`, `Ke`) with
/// fewer than three values makes it panic. Returns the 1-based line and the problem.
pub fn check(text: &str) -> Result<(), (u32, String)> {
    for (n, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        if ["Ka", "Kd", "Ks", "Ke"].contains(&keyword) && words.count() < 3 {
            return Err((
                n as u32 + 1,
                format!("`{keyword}` must be followed by three numbers (r g b)"),
            ));
        }
    }
    Ok(())
}

/// A number of the material that must be finite and not negative.
fn number(m: &tobj::Material, key: &str, value: Option<f32>) -> Result<Option<f32>, String> {
    match value {
        Some(x) if !x.is_finite() || x < 0.0 => Err(format!(
            "`{key}` must be a finite number not below 0, found {x} (material `{}`)",
            m.name
        )),
        other => Ok(other),
    }
}

/// A colour of the material, checked like `number`.
fn colour(m: &tobj::Material, key: &str, value: Option<[f32; 3]>) -> Result<Option<Vec3>, String> {
    match value {
        Some(c) => {
            for x in c {
                number(m, key, Some(x))?;
            }
            Ok(Some(Vec3::from(c)))
        }
        None => Ok(None),
    }
}

/// A number from the statements `tobj` does not know (`Pm`, `Pr`, `Tr`).
fn extra(m: &tobj::Material, key: &str) -> Result<Option<f32>, String> {
    match m.unknown_param.get(key) {
        Some(text) => match text.trim().parse::<f32>() {
            Ok(x) => number(m, key, Some(x)),
            Err(_) => Err(format!(
                "`{key}` must be a number, found `{text}` (material `{}`)",
                m.name
            )),
        },
        None => Ok(None),
    }
}

/// The material `m` maps to by the rule above, and notes about what it leaves out.
pub fn material(m: &tobj::Material) -> Result<(Material, Vec<String>), String> {
    let kd = colour(m, "Kd", m.diffuse)?;
    let ks = colour(m, "Ks", m.specular)?;
    let ke = colour(m, "Ke", m.emissive)?;
    let ns = number(m, "Ns", m.shininess)?;
    let ni = number(m, "Ni", m.optical_density)?;
    let d = number(m, "d", m.dissolve)?;
    let (pm, pr, tr) = (extra(m, "Pm")?, extra(m, "Pr")?, extra(m, "Tr")?);
    let illum = m.illumination_model;
    let albedo = kd.unwrap_or(Vec3::splat(DEFAULT_ALBEDO));
    let fuzz = pr
        .unwrap_or_else(|| ns.map_or(0.0, |ns| (2.0 / (ns + 2.0)).sqrt()))
        .clamp(0.0, 1.0);
    let transparent = d.is_some_and(|d| d < 1.0)
        || tr.is_some_and(|t| t > 0.0)
        || matches!(illum, Some(4 | 6 | 7 | 9));
    let material = if let Some(emit) = ke.filter(|e| e.max_element() > 0.0) {
        Material::DiffuseLight {
            emit: Texture::Solid(emit),
        }
    } else if transparent {
        Material::Dielectric {
            ref_idx: ni.filter(|&n| n > 0.0).unwrap_or(1.5),
        }
    } else if pm.is_some_and(|pm| pm >= 0.5) {
        Material::Metal {
            albedo: Texture::Solid(albedo),
            fuzz,
        }
    } else if matches!(illum, Some(3 | 5)) {
        Material::Metal {
            albedo: Texture::Solid(ks.unwrap_or(albedo)),
            fuzz,
        }
    } else {
        Material::Lambertian {
            albedo: Texture::Solid(albedo),
        }
    };
    let mut notes = Vec::new();
    // `map_Kd` is read by the OBJ loader (`with_diffuse_map`).
    let textures = [
        ("map_Ka", &m.ambient_texture),
        ("map_Ks", &m.specular_texture),
        ("map_Bump", &m.normal_texture),
    ];
    if let Some((key, Some(file))) = textures.iter().find(|(_, t)| t.is_some()) {
        notes.push(format!(
            "material `{}` names the image texture `{file}` (`{key}`): image textures are not \
             rendered yet, its colour is used",
            m.name
        ));
    }
    if let Material::Lambertian {
        albedo: Texture::Solid(a),
    }
    | Material::Metal {
        albedo: Texture::Solid(a),
        ..
    } = &material
    {
        if a.max_element() > 1.0 {
            notes.push(format!(
                "material `{}` has an albedo above 1 ({}, {}, {}): it reflects more light than it \
                 receives",
                m.name, a.x, a.y, a.z
            ));
        }
    }
    Ok((material, notes))
}

/// `material` with its `map_Kd` image (already read, `image`) as the albedo of a Lambertian or
/// Metal: `Kd` (1 when absent) times the image, as the MTL format says. Other materials keep
/// their colour.
pub fn with_diffuse_map(m: &tobj::Material, material: Material, image: ImageId) -> Material {
    let factor = m.diffuse.map_or(Vec3::ONE, Vec3::from);
    let albedo = image_texture(image, factor, Wrap::Repeat, false);
    match material {
        Material::Lambertian { .. } => Material::Lambertian { albedo },
        Material::Metal { fuzz, .. } => Material::Metal { albedo, fuzz },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mtl(text: &str) -> Material {
        check(text).unwrap();
        let (materials, _) = tobj::load_mtl_buf(&mut text.as_bytes()).unwrap();
        material(&materials[0]).unwrap().0
    }

    #[test]
    fn the_rule_picks_the_first_kind_that_applies() {
        let solid = |r, g, b| Texture::Solid(Vec3::new(r, g, b));
        assert_eq!(
            mtl("newmtl a\nKd 0.1 0.2 0.3\nKe 0 0 0\n"),
            Material::Lambertian {
                albedo: solid(0.1, 0.2, 0.3)
            }
        );
        assert_eq!(
            mtl("newmtl a\nKd 0.1 0.2 0.3\nKe 4 5 6\nd 0.5\n"),
            Material::DiffuseLight {
                emit: solid(4.0, 5.0, 6.0)
            }
        );
        assert_eq!(
            mtl("newmtl a\nKd 1 1 1\nNi 1.33\nd 0.2\n"),
            Material::Dielectric { ref_idx: 1.33 }
        );
        assert_eq!(
            mtl("newmtl a\nillum 7\n"),
            Material::Dielectric { ref_idx: 1.5 }
        );
        assert_eq!(
            mtl("newmtl a\nKd 0.9 0.8 0.7\nPm 1\nPr 0.25\n"),
            Material::Metal {
                albedo: solid(0.9, 0.8, 0.7),
                fuzz: 0.25
            }
        );
        // illum 3 reflects with Ks; Ns = 98 gives fuzz sqrt(2/100).
        let Material::Metal { albedo, fuzz } =
            mtl("newmtl a\nKd 0.1 0.1 0.1\nKs 0.5 0.6 0.7\nNs 98\nillum 3\n")
        else {
            panic!("not a metal");
        };
        assert_eq!(albedo, solid(0.5, 0.6, 0.7));
        assert!((fuzz - 0.02f32.sqrt()).abs() < 1e-6);
        assert_eq!(
            mtl("newmtl a\nNs 10\n"),
            Material::Lambertian {
                albedo: solid(0.8, 0.8, 0.8)
            }
        );
    }

    #[test]
    fn bad_values_are_errors_and_short_colours_never_reach_tobj() {
        assert_eq!(
            check("newmtl a\nKd 0.5 0.5\n"),
            Err((
                2,
                "`Kd` must be followed by three numbers (r g b)".to_string()
            ))
        );
        let (materials, _) = tobj::load_mtl_buf(&mut "newmtl a\nKd -1 0 0\n".as_bytes()).unwrap();
        assert!(material(&materials[0])
            .unwrap_err()
            .contains("`Kd` must be"));
        let (materials, _) = tobj::load_mtl_buf(&mut "newmtl a\nPm x\n".as_bytes()).unwrap();
        assert!(material(&materials[0])
            .unwrap_err()
            .contains("`Pm` must be a number"));
    }
}
