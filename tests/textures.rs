//! Image, noise and UV-checker textures through the scene loader: keys, defaults, the files they
//! name (found relative to the scene, errors at the `file` with the path it resolved to), and
//! the base-colour textures of mesh files (MTL `map_Kd`, glTF `baseColorTexture`).

use glam::{Vec2, Vec3};
use raytracer::config::MemoryResolver;
use raytracer::layout::{self, TEXTURE_CHECKER_UV, TEXTURE_IMAGE, TEXTURE_NOISE, WRAP_CLAMP};
use raytracer::scene::{self, Material, Texture, Wrap};
use std::io::Cursor;

const CAMERA: &str = "camera = { look_from = { x = 0.0; y = 0.0; z = -5.0; };
  look_at = { x = 0.0; y = 0.0; z = 0.0; }; up = { x = 0.0; y = 1.0; z = 0.0; }; };
lights = { ambient = 0.5; };\n";

/// A 2 × 1 PNG: sRGB (255, 0, 0) and (0, 128, 255).
fn png() -> Vec<u8> {
    let img = image::RgbImage::from_fn(2, 1, |x, _| {
        image::Rgb(if x == 0 { [255, 0, 0] } else { [0, 128, 255] })
    });
    let mut out = Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

/// The error of a load that must fail.
fn fails(r: Result<scene::LoadedScene, String>) -> String {
    match r {
        Ok(_) => panic!("the scene loaded"),
        Err(e) => e,
    }
}

/// A sphere of the given texture, in `dir/scene.cfg`, with `files` beside it.
fn load(texture: &str, files: &[(&str, Vec<u8>)]) -> Result<scene::LoadedScene, String> {
    let text = format!(
        "{CAMERA}primitives = {{ spheres = ( {{ x = 0.0; y = 0.0; z = 0.0; r = 1.0;
           material = {{ name = \"Lambertian\"; texture = {texture}; }}; }} ); }};"
    );
    let mut resolver = MemoryResolver::new();
    for (name, bytes) in files {
        resolver = resolver.with_bytes(*name, bytes.clone());
    }
    scene::load_str("dir/scene.cfg", &text, &resolver).map_err(|e| e.to_string())
}

#[test]
fn an_image_texture_reads_its_file_beside_the_scene_with_its_keys() {
    let loaded = load(
        "{ name = \"image\"; file = \"maps/t.png\"; wrap = \"clamp\"; scale = { u = 2.0; v = 3.0; };
           offset = 0.5; factor = { r = 0.5; g = 0.5; b = 0.5; }; }",
        &[("dir/maps/t.png", png())],
    )
    .unwrap();
    let s = &loaded.scene;
    assert_eq!(s.images.len(), 1);
    assert_eq!((s.images[0].width, s.images[0].height), (2, 1));
    assert_eq!(s.images[0].texels[0], [1.0, 0.0, 0.0, 1.0]);
    let Material::Lambertian {
        albedo:
            Texture::Image {
                factor,
                wrap,
                scale,
                offset,
                ..
            },
    } = &s.materials[0]
    else {
        panic!("{:?}", s.materials[0]);
    };
    assert_eq!(
        (*factor, *wrap, *scale, *offset),
        (
            Vec3::splat(0.5),
            Wrap::Clamp,
            Vec2::new(2.0, 3.0),
            Vec2::splat(0.5)
        )
    );
    let b = layout::flatten(s).unwrap();
    let m = b.materials[0];
    assert_eq!(
        (m.texture, m.wrap, m.width, m.height),
        (TEXTURE_IMAGE, WRAP_CLAMP, 2, 1)
    );
    assert_eq!(
        (b.texels.width, b.texels.height, b.texels.layers),
        (2, 1, 1)
    );
}

#[test]
fn a_missing_or_broken_image_is_an_error_at_its_file_with_the_resolved_path() {
    let err = fails(load("{ name = \"image\"; file = \"maps/none.png\"; }", &[]));
    assert!(
        err.contains("cannot load the image `maps/none.png`"),
        "{err}"
    );
    assert!(
        err.contains("dir/scene.cfg:5:81"),
        "the place of `file`: {err}"
    );
    assert!(
        err.contains("dir/maps/none.png"),
        "the resolved path: {err}"
    );
    let mut broken = png();
    broken.truncate(broken.len() / 2);
    let err = fails(load(
        "{ name = \"image\"; file = \"t.png\"; }",
        &[("dir/t.png", broken)],
    ));
    assert!(
        err.contains("cannot load the image `t.png`") && err.contains("dir/t.png"),
        "{err}"
    );
    let err = fails(load(
        "{ name = \"image\"; file = \"t.png\"; wrap = \"mirror\"; }",
        &[("dir/t.png", png())],
    ));
    assert!(
        err.contains("`wrap` must be one of `repeat`, `clamp`"),
        "{err}"
    );
}

#[test]
fn noise_and_uv_checkers_lay_out_with_their_scales_and_the_noise_tables() {
    let loaded = load("{ name = \"noise\"; scale = 4.0; }", &[]).unwrap();
    let b = layout::flatten(&loaded.scene).unwrap();
    let m = b.materials[0];
    assert_eq!((m.texture, m.scale, m.even), (TEXTURE_NOISE, 4.0, [1.0; 3]));
    assert_eq!(
        b.geometry.len() as u32,
        m.image + 512,
        "the tables close the geometry"
    );
    let loaded = load(
        "{ name = \"checker\"; space = \"uv\"; scale = 0.1;
           even = { r = 1.0; g = 1.0; b = 1.0; }; odd = { r = 0.0; g = 0.0; b = 0.0; }; }",
        &[],
    )
    .unwrap();
    let b = layout::flatten(&loaded.scene).unwrap();
    assert_eq!(
        (b.materials[0].texture, b.materials[0].scale),
        (TEXTURE_CHECKER_UV, 0.1)
    );
}

/// Loads a scene whose one mesh entry names `model`, with `files` in `dir/`.
fn load_mesh(model: &str, files: &[(&str, Vec<u8>)]) -> Result<scene::LoadedScene, String> {
    let text = format!("{CAMERA}primitives = {{ meshes = ( {{ file = \"{model}\"; }} ); }};");
    let mut resolver = MemoryResolver::new();
    for (name, bytes) in files {
        resolver = resolver.with_bytes(*name, bytes.clone());
    }
    scene::load_str("dir/scene.cfg", &text, &resolver).map_err(|e| e.to_string())
}

const QUAD_OBJ: &str = "mtllib q.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n\
                        usemtl m\nf 1/1 2/2 3/3\n";

#[test]
fn an_mtl_map_kd_is_the_meshs_albedo_times_kd() {
    let files = [
        ("dir/q.obj", QUAD_OBJ.as_bytes().to_vec()),
        (
            "dir/q.mtl",
            b"newmtl m\nKd 0.5 0.25 1\nmap_Kd t.png\n".to_vec(),
        ),
        ("dir/t.png", png()),
    ];
    let loaded = load_mesh("q.obj", &files).unwrap();
    let s = &loaded.scene;
    assert_eq!(s.images.len(), 1);
    let material = &s.materials[s.meshes[0].material.unwrap().0 as usize];
    assert!(
        matches!(material, Material::Lambertian { albedo: Texture::Image { factor, scale, .. } }
            if *factor == Vec3::new(0.5, 0.25, 1.0) && *scale == Vec2::ONE),
        "{material:?}"
    );
    let missing = [files[0].clone(), files[1].clone()];
    // A model's missing texture leaves its colour, with a warning naming the resolved path.
    let loaded = load_mesh("q.obj", &missing).unwrap();
    let warnings = loaded.rendered_warnings();
    assert!(
        warnings.contains("`map_Kd`) cannot be loaded") && warnings.contains("dir/t.png"),
        "{warnings}"
    );
    assert!(loaded.scene.images.is_empty());
}

#[test]
fn a_gltf_base_colour_texture_multiplies_its_factor_with_v_reversed() {
    let uri = format!("data:image/png;base64,{}", base64(&png()));
    // One triangle: positions and texture coordinates in one base64 buffer.
    let mut data = Vec::new();
    for f in [
        0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0,
    ] {
        data.extend(f.to_le_bytes());
    }
    let gltf = format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"TEXCOORD_0":1}},"material":0}}]}}],
        "materials":[{{"pbrMetallicRoughness":{{"baseColorFactor":[0.5,1,1,1],"metallicFactor":0,
          "baseColorTexture":{{"index":0}}}}}}],
        "textures":[{{"source":0,"sampler":0}}],"samplers":[{{"wrapS":33071}}],
        "images":[{{"uri":"{uri}"}}],
        "buffers":[{{"byteLength":60,"uri":"data:application/octet-stream;base64,{}"}}],
        "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":24}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
          {{"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"}}]}}"#,
        base64(&data)
    );
    let loaded = load_mesh("m.gltf", &[("dir/m.gltf", gltf.into_bytes())]).unwrap();
    let s = &loaded.scene;
    let material = &s.materials[s.meshes[0].material.unwrap().0 as usize];
    assert!(
        matches!(material, Material::Lambertian { albedo: Texture::Image { factor, wrap, scale, offset, .. } }
            if *factor == Vec3::new(0.5, 1.0, 1.0) && *wrap == Wrap::Clamp
                && *scale == Vec2::new(1.0, -1.0) && *offset == Vec2::new(0.0, 1.0)),
        "{material:?}"
    );
    assert_eq!(s.images[0].texels[1][0], 0.0);
}

/// Standard base64 with padding.
fn base64(bytes: &[u8]) -> String {
    const A: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(A[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}
