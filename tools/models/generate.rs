//! Generated models for tests, scenes and benchmarks: an icosphere, a terrain, boxes, and
//! writers for Wavefront OBJ, glTF 2.0 (`.gltf` with an embedded buffer, and `.glb`) and the
//! scene format's own `triangles` list. Everything here is computed, so no third-party model
//! is ever needed; values are written so that they read back as exactly the same f32.
//!
//! Shared by `tools/models/main.rs` (which writes `scenes/models/`), the tests and the
//! benchmarks through `#[path]`.

#![allow(dead_code)]

use std::collections::HashMap;
use std::fmt::Write as _;

/// A triangle mesh: positions, optional per-vertex normals and texture coordinates, and
/// counter-clockwise (seen from outside) triangles.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Geometry {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub uvs: Vec<[f32; 2]>,
    pub triangles: Vec<[u32; 3]>,
}

/// The unit icosphere: a regular icosahedron whose faces are split in four `subdivisions`
/// times, every vertex pushed onto the unit sphere; 20·4^s triangles, 10·4^s + 2 vertices.
/// Its normals are its positions (the sphere's normals) and its texture coordinates the
/// longitude and latitude over [0, 1].
pub fn icosphere(subdivisions: u32) -> Geometry {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut points: Vec<[f64; 3]> = vec![
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let unit = |p: [f64; 3]| {
        let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        [p[0] / l, p[1] / l, p[2] / l]
    };
    for p in &mut points {
        *p = unit(*p);
    }
    for _ in 0..subdivisions {
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut next = Vec::with_capacity(triangles.len() * 4);
        let mut midpoint = |a: u32, b: u32, points: &mut Vec<[f64; 3]>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let (p, q) = (points[a as usize], points[b as usize]);
                points.push(unit([p[0] + q[0], p[1] + q[1], p[2] + q[2]]));
                points.len() as u32 - 1
            })
        };
        for [a, b, c] in triangles {
            let ab = midpoint(a, b, &mut points);
            let bc = midpoint(b, c, &mut points);
            let ca = midpoint(c, a, &mut points);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        triangles = next;
    }
    let positions: Vec<[f32; 3]> = points.iter().map(|p| p.map(|x| x as f32)).collect();
    let uvs = points
        .iter()
        .map(|p| {
            let u = 0.5 + p[2].atan2(p[0]) / (2.0 * std::f64::consts::PI);
            let v = 0.5 + p[1].clamp(-1.0, 1.0).asin() / std::f64::consts::PI;
            [u as f32, v as f32]
        })
        .collect();
    Geometry {
        normals: positions.clone(),
        positions,
        uvs,
        triangles,
    }
}

/// A terrain of n × n squares over [-1, 1]² in x and z, each cut into two triangles facing up
/// (+Y), with heights from a sum of sines (smooth, deterministic) and normals from the
/// height field's gradient.
pub fn terrain(n: u32) -> Geometry {
    let height = |x: f64, z: f64| {
        0.15 * (3.0 * x + 1.0).sin() * (2.0 * z).cos()
            + 0.05 * (7.0 * x * z).sin()
            + 0.03 * (11.0 * x - 5.0 * z).cos()
    };
    let mut g = Geometry::default();
    for j in 0..=n {
        for i in 0..=n {
            let (x, z) = (
                2.0 * i as f64 / n as f64 - 1.0,
                2.0 * j as f64 / n as f64 - 1.0,
            );
            let e = 1e-4;
            let dx = (height(x + e, z) - height(x - e, z)) / (2.0 * e);
            let dz = (height(x, z + e) - height(x, z - e)) / (2.0 * e);
            let l = (dx * dx + 1.0 + dz * dz).sqrt();
            g.positions.push([x as f32, height(x, z) as f32, z as f32]);
            g.normals
                .push([(-dx / l) as f32, (1.0 / l) as f32, (-dz / l) as f32]);
            g.uvs.push([i as f32 / n as f32, j as f32 / n as f32]);
        }
    }
    let at = |i: u32, j: u32| j * (n + 1) + i;
    for j in 0..n {
        for i in 0..n {
            // Seen from above (+Y), x right and z down: counter-clockwise is a → c → b.
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
            g.triangles.push([a, c, b]);
            g.triangles.push([b, c, d]);
        }
    }
    g
}

/// An axis-aligned box between `lo` and `hi` as 12 outward-facing triangles over 8 shared
/// corners (no normals: a box is shaded flat).
pub fn cuboid(lo: [f32; 3], hi: [f32; 3]) -> Geometry {
    let corner = |i: u32| {
        [
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        ]
    };
    // Each face as four corners counter-clockwise seen from outside.
    let faces: [[u32; 4]; 6] = [
        [0, 4, 6, 2], // -X
        [1, 3, 7, 5], // +X
        [0, 1, 5, 4], // -Y
        [2, 6, 7, 3], // +Y
        [0, 2, 3, 1], // -Z
        [4, 5, 7, 6], // +Z
    ];
    Geometry {
        positions: (0..8).map(corner).collect(),
        triangles: faces
            .iter()
            .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
            .collect(),
        ..Geometry::default()
    }
}

/// The geometry moved by `offset` and scaled by `scale` (about the origin, scale first).
pub fn placed(mut g: Geometry, scale: f32, offset: [f32; 3]) -> Geometry {
    for p in &mut g.positions {
        for k in 0..3 {
            p[k] = p[k] * scale + offset[k];
        }
    }
    g
}

/// The geometry as a Wavefront OBJ text; `mtl` names a library and the material to use.
pub fn to_obj(g: &Geometry, mtl: Option<(&str, &str)>) -> String {
    let mut out = String::from("# generated by tools/models\n");
    if let Some((library, _)) = mtl {
        let _ = writeln!(out, "mtllib {library}");
    }
    for p in &g.positions {
        let _ = writeln!(out, "v {} {} {}", p[0], p[1], p[2]);
    }
    for t in &g.uvs {
        let _ = writeln!(out, "vt {} {}", t[0], t[1]);
    }
    for n in &g.normals {
        let _ = writeln!(out, "vn {} {} {}", n[0], n[1], n[2]);
    }
    if let Some((_, material)) = mtl {
        let _ = writeln!(out, "usemtl {material}");
    }
    let (has_uv, has_n) = (!g.uvs.is_empty(), !g.normals.is_empty());
    for t in &g.triangles {
        out.push('f');
        for &i in t {
            let i = i + 1;
            let _ = match (has_uv, has_n) {
                (true, true) => write!(out, " {i}/{i}/{i}"),
                (false, true) => write!(out, " {i}//{i}"),
                (true, false) => write!(out, " {i}/{i}"),
                (false, false) => write!(out, " {i}"),
            };
        }
        out.push('\n');
    }
    out
}

/// The geometry's triangles written as the scene format's `triangles` list entries (each
/// vertex by value), with `material` (a material group) on each.
pub fn to_triangles(g: &Geometry, material: &str) -> String {
    let v = |i: u32| {
        let p = g.positions[i as usize];
        format!("{{ x = {:?}; y = {:?}; z = {:?}; }}", p[0], p[1], p[2])
    };
    g.triangles
        .iter()
        .map(|t| {
            format!(
                "{{ pa = {}; pb = {}; pc = {}; material = {material}; }}",
                v(t[0]),
                v(t[1]),
                v(t[2])
            )
        })
        .collect::<Vec<_>>()
        .join(",\n")
}

/// A glTF material: base colour, metallic, roughness, emission, transmission and IOR.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GltfMaterial {
    pub base_color: [f32; 3],
    pub metallic: f32,
    pub roughness: f32,
    pub emissive: [f32; 3],
    pub transmission: f32,
    pub ior: f32,
}

impl GltfMaterial {
    /// A diffuse (non-metallic) material of colour `c`.
    pub fn diffuse(c: [f32; 3]) -> Self {
        GltfMaterial {
            base_color: c,
            metallic: 0.0,
            roughness: 1.0,
            emissive: [0.0; 3],
            transmission: 0.0,
            ior: 1.5,
        }
    }

    fn json(&self) -> String {
        let mut extensions = Vec::new();
        if self.transmission > 0.0 {
            extensions.push(format!(
                "\"KHR_materials_transmission\": {{ \"transmissionFactor\": {:?} }}",
                self.transmission
            ));
        }
        if self.ior != 1.5 {
            extensions.push(format!(
                "\"KHR_materials_ior\": {{ \"ior\": {:?} }}",
                self.ior
            ));
        }
        let c = self.base_color;
        let e = self.emissive;
        format!(
            "{{ \"pbrMetallicRoughness\": {{ \"baseColorFactor\": [{:?}, {:?}, {:?}, 1.0], \
             \"metallicFactor\": {:?}, \"roughnessFactor\": {:?} }}, \
             \"emissiveFactor\": [{:?}, {:?}, {:?}], \"extensions\": {{ {} }} }}",
            c[0],
            c[1],
            c[2],
            self.metallic,
            self.roughness,
            e[0],
            e[1],
            e[2],
            extensions.join(", ")
        )
    }
}

/// The binary buffer of a glTF file for `g`: positions, then normals, then texture
/// coordinates, then u32 indices; and the JSON of its buffer views, accessors and mesh.
fn gltf_parts(
    g: &Geometry,
    material: Option<&GltfMaterial>,
    uri: Option<String>,
) -> (Vec<u8>, String) {
    let mut bin = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut attributes = Vec::new();
    let mut push = |bytes: Vec<u8>, accessor: String, bin: &mut Vec<u8>| {
        views.push(format!(
            "{{ \"buffer\": 0, \"byteOffset\": {}, \"byteLength\": {} }}",
            bin.len(),
            bytes.len()
        ));
        bin.extend(bytes);
        accessors.push(accessor.replace("VIEW", &(views.len() - 1).to_string()));
        accessors.len() - 1
    };
    let floats = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let flat3: Vec<f32> = g.positions.iter().flatten().copied().collect();
    let (lo, hi) = g
        .positions
        .iter()
        .fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1]), lo[2].min(p[2])],
                [hi[0].max(p[0]), hi[1].max(p[1]), hi[2].max(p[2])],
            )
        });
    let n = g.positions.len();
    let a = push(
        floats(&flat3),
        format!(
            "{{ \"bufferView\": VIEW, \"componentType\": 5126, \"count\": {n}, \"type\": \"VEC3\", \
             \"min\": [{:?}, {:?}, {:?}], \"max\": [{:?}, {:?}, {:?}] }}",
            lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
        ),
        &mut bin,
    );
    attributes.push(format!("\"POSITION\": {a}"));
    if !g.normals.is_empty() {
        let flat: Vec<f32> = g.normals.iter().flatten().copied().collect();
        let a = push(
            floats(&flat),
            format!("{{ \"bufferView\": VIEW, \"componentType\": 5126, \"count\": {n}, \"type\": \"VEC3\" }}"),
            &mut bin,
        );
        attributes.push(format!("\"NORMAL\": {a}"));
    }
    if !g.uvs.is_empty() {
        let flat: Vec<f32> = g.uvs.iter().flatten().copied().collect();
        let a = push(
            floats(&flat),
            format!("{{ \"bufferView\": VIEW, \"componentType\": 5126, \"count\": {n}, \"type\": \"VEC2\" }}"),
            &mut bin,
        );
        attributes.push(format!("\"TEXCOORD_0\": {a}"));
    }
    let indices: Vec<u8> = g
        .triangles
        .iter()
        .flatten()
        .flat_map(|i| i.to_le_bytes())
        .collect();
    let count = g.triangles.len() * 3;
    let index_accessor = push(
        indices,
        format!("{{ \"bufferView\": VIEW, \"componentType\": 5125, \"count\": {count}, \"type\": \"SCALAR\" }}"),
        &mut bin,
    );
    let (material_ref, materials) = match material {
        Some(m) => (
            ", \"material\": 0".to_string(),
            format!(", \"materials\": [{}]", m.json()),
        ),
        None => (String::new(), String::new()),
    };
    let uri = uri
        .map(|u| format!("\"uri\": \"{u}\", "))
        .unwrap_or_default();
    let json = format!(
        "{{ \"asset\": {{ \"version\": \"2.0\", \"generator\": \"tools/models\" }}, \
         \"extensionsUsed\": [\"KHR_materials_transmission\", \"KHR_materials_ior\"], \
         \"scene\": 0, \"scenes\": [{{ \"nodes\": [0] }}], \"nodes\": [{{ \"mesh\": 0 }}], \
         \"meshes\": [{{ \"primitives\": [{{ \"attributes\": {{ {} }}, \"indices\": {index_accessor}{material_ref} }}] }}]{materials}, \
         \"buffers\": [{{ {uri}\"byteLength\": {} }}], \"bufferViews\": [{}], \"accessors\": [{}] }}",
        attributes.join(", "),
        bin.len(),
        views.join(", "),
        accessors.join(", ")
    );
    (bin, json)
}

/// The geometry as a `.gltf` text with its buffer embedded as a base64 `data:` URI.
pub fn to_gltf(g: &Geometry, material: Option<&GltfMaterial>) -> String {
    let (bin, _) = gltf_parts(g, material, None);
    let uri = format!("data:application/octet-stream;base64,{}", base64(&bin));
    gltf_parts(g, material, Some(uri)).1
}

/// The geometry as a `.glb` file (JSON chunk and binary chunk).
pub fn to_glb(g: &Geometry, material: Option<&GltfMaterial>) -> Vec<u8> {
    let (mut bin, json) = gltf_parts(g, material, None);
    let mut json = json.into_bytes();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(bin);
    out
}

/// Standard base64 with padding.
pub fn base64(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let mut b = [0u8; 3];
        b[..chunk.len()].copy_from_slice(chunk);
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(DIGITS[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Every model of `scenes/models/`, by file name, as `tools/models/main.rs` writes them.
pub fn scene_models() -> Vec<(&'static str, Vec<u8>)> {
    let sphere = icosphere(2);
    let mtl = "# generated by tools/models\nnewmtl red\nKd 0.7 0.12 0.1\n";
    let lamp = GltfMaterial {
        emissive: [6.0, 5.5, 4.5],
        ..GltfMaterial::diffuse([0.0; 3])
    };
    let blue = GltfMaterial::diffuse([0.1, 0.3, 0.7]);
    vec![
        (
            "icosphere.obj",
            to_obj(&sphere, Some(("icosphere.mtl", "red"))).into_bytes(),
        ),
        ("icosphere.mtl", mtl.as_bytes().to_vec()),
        ("icosphere.gltf", to_gltf(&sphere, Some(&blue)).into_bytes()),
        ("lamp.glb", to_glb(&icosphere(1), Some(&lamp))),
        (
            "cube.obj",
            to_obj(&cuboid([0.0; 3], [1.0; 3]), None).into_bytes(),
        ),
        ("terrain.obj", to_obj(&terrain(12), None).into_bytes()),
    ]
}
