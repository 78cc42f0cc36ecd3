//! A scene shared by `tests/mesh.rs` and `tests/gpu.rs`: a floor lit by an emissive mesh
//! written far from its file's origin and moved back, whose light entries carry the rounding of
//! that placement (`LightRecord::point_err`).

/// The scene text and model files of a floor (its `material` group `floor`) seen at (0, 0, 0)
/// under a square of half side 1 emitting radiance 2, tilted by 30° about X and centred at
/// height 2, written in its OBJ at `offset` (in x and z) from the file's origin and moved back
/// by the entry's transform.
pub fn scene(offset: f32, floor: &str) -> (String, Vec<(&'static str, Vec<u8>)>) {
    let o = offset;
    let square = format!(
        "v {} 0 {}\nv {} 0 {}\nv {} 0 {}\nv {} 0 {}\nf 1 4 3 2\n",
        o - 1.0,
        o - 1.0,
        o - 1.0,
        o + 1.0,
        o + 1.0,
        o + 1.0,
        o + 1.0,
        o - 1.0
    );
    let text = format!(
        "camera : {{ resolution = {{ width = 4; height = 4; }}; samples = 256; maxDepth = 64; \
           look_from = {{ x = 4.0; y = 1.0; z = 0.3; }}; look_at = {{ x = 0; y = 0; z = 0; }}; \
           up = {{ x = 0; y = 1; z = 0; }}; fieldOfView = 0.2; }};\n\
         primitives : {{ planes = ( {{ axis = \"Y\"; position = 0.0; {floor} }} );\n\
           meshes = ( {{ file = \"square.obj\"; \
             material = {{ name = \"diffuseLight\"; color = {{ r = 2.0; g = 2.0; b = 2.0; }}; }}; \
             transform = ( {{ translate = {{ x = {:?}; z = {:?}; }}; }}, {{ rotate = {{ x = 30.0; }}; }}, \
               {{ translate = {{ y = 2.0; }}; }} ); }} ); }};\n\
         lights : {{ ambient = 0.0; }};\n",
        -o, -o
    );
    (text, vec![("square.obj", square.into_bytes())])
}
