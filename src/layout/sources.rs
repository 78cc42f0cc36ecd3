//! Where the primitives of the flattened scene come from: one function per source (the scene's
//! objects, then the emissive spheres its spherical point lights become, then the mesh
//! instances), each giving, for an index, the primitive as `flatten` places it. `flatten` reads primitives only through
//! `Sources::get`, twice (once for the BVH's boxes, once for the records in BVH order), so a new
//! source of primitives is a new range here and nothing else. It knows nothing of records.

use super::material::push_material;
use super::texels::Texels;
use super::LayoutError;
use super::MaterialRecord;
use crate::scene::{Material, MeshInstance, Object, PointLight, Scene, Shape, Texture};
use glam::{Affine3A, Vec3};
use std::f32::consts::PI;

/// One primitive as placed in the world: its object-space shape, its material (an index into
/// the flattened materials), the map from object to world space (at time 0), its front-side
/// flag and its velocity (zero when still).
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    pub shape: Shape,
    pub material: u32,
    pub world_from_object: Affine3A,
    pub flip_face: bool,
    pub velocity: Vec3,
}

/// Every primitive of a scene, numbered: the scene's objects in order (index i is object i, so
/// an error can name it), then one emissive sphere per spherical point light with energy, then
/// the mesh instances (`instance`: they are not shapes, and `get` has no placement for them).
pub struct Sources<'s> {
    objects: &'s [Object],
    /// The emissive spheres of the point lights, with their materials' indices.
    light_spheres: Vec<(Shape, u32)>,
    instances: &'s [MeshInstance],
}

impl<'s> Sources<'s> {
    /// The sources of `scene`, appending the emissive spheres' materials to `materials` (which
    /// already holds the scene's own).
    pub fn new(
        scene: &'s Scene,
        materials: &mut Vec<MaterialRecord>,
    ) -> Result<Sources<'s>, LayoutError> {
        check_materials(&scene.objects, scene.materials.len())?;
        let light_spheres = scene
            .lights
            .points
            .iter()
            .filter_map(|p| light_sphere(p, scene.lights.diffuse))
            .map(|(shape, material)| {
                (
                    shape,
                    push_material(materials, &material, &[], &Texels::default()),
                )
            })
            .collect();
        Ok(Sources {
            objects: &scene.objects,
            light_spheres,
            instances: &scene.instances,
        })
    }

    /// How many primitives there are.
    pub fn len(&self) -> usize {
        self.shapes() + self.instances.len()
    }

    /// How many of them are shapes (objects and light spheres), the first indices.
    fn shapes(&self) -> usize {
        self.objects.len() + self.light_spheres.len()
    }

    /// Primitive `index` when it is a mesh instance: the instance, and its number among them.
    pub fn instance(&self, index: usize) -> Option<(usize, &'s MeshInstance)> {
        let n = index.checked_sub(self.shapes())?;
        self.instances.get(n).map(|i| (n, i))
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Primitive `index`: object `index`, or, past the objects, a point light's sphere. Not for
    /// a mesh instance (see `instance`).
    pub fn get(&self, index: usize) -> Placement {
        match self.objects.get(index) {
            Some(object) => object_placement(object),
            None => {
                let (shape, material) = &self.light_spheres[index - self.objects.len()];
                Placement {
                    shape: shape.clone(),
                    material: *material,
                    world_from_object: Affine3A::IDENTITY,
                    flip_face: false,
                    velocity: Vec3::ZERO,
                }
            }
        }
    }
}

/// An object as placed: its material index is the scene's.
fn object_placement(object: &Object) -> Placement {
    Placement {
        shape: object.shape.clone(),
        material: object.material.0,
        world_from_object: object.world_from_object(),
        flip_face: object.flip_face,
        velocity: object.velocity(),
    }
}

/// An error when an object names a material the scene does not have (a scene built by hand:
/// the loader only makes objects of its own materials).
fn check_materials(objects: &[Object], count: usize) -> Result<(), LayoutError> {
    match objects.iter().position(|o| o.material.0 as usize >= count) {
        Some(object) => Err(LayoutError::MissingMaterial {
            object,
            material: objects[object].material.0,
            count,
        }),
        None => Ok(()),
    }
}

/// The emissive sphere a point light of radius r > 0 and non-zero intensity I becomes: a
/// `diffuseLight` of radiance `diffuse · I / (π r²)`, which radiates the same power as the point
/// light it stands for (4π·I = π·L·4πr²). None for a point (radius 0) or a light without energy.
fn light_sphere(point: &PointLight, diffuse: f32) -> Option<(Shape, Material)> {
    if point.radius <= 0.0 || point.intensity == Vec3::ZERO {
        return None;
    }
    let radiance = diffuse * point.intensity / (PI * point.radius * point.radius);
    let shape = Shape::Sphere {
        center: point.position,
        radius: point.radius,
    };
    let material = Material::DiffuseLight {
        emit: Texture::Solid(radiance),
    };
    Some((shape, material))
}
