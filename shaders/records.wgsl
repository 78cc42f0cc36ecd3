// The record tables' texels read back as records (src/gpu/records.rs): record i of a table of
// L texels a record is texel (i % 4096, (i / 4096) % 256) of layers (i / 2^20) * L + 0..L. A
// field the caller never reads is never fetched: an unused textureLoad is dead code to the
// backend.

// log2 of the records in a row of a page, and in a page (`gpu::records`).
const RECORD_ROW_BITS: u32 = 12u;
const RECORD_PAGE_BITS: u32 = 20u;

// Where record i lies in its page.
fn record_texel(i: u32) -> vec2<u32> {
    let rows = 1u << (RECORD_PAGE_BITS - RECORD_ROW_BITS);
    return vec2<u32>(i & ((1u << RECORD_ROW_BITS) - 1u), (i >> RECORD_ROW_BITS) & (rows - 1u));
}

// The first layer of record i in a table of `words` texels a record.
fn record_layer(i: u32, words: u32) -> u32 {
    return (i >> RECORD_PAGE_BITS) * words;
}

fn load_primitive(i: u32) -> PrimitiveRecord {
    let c = record_texel(i);
    let l = record_layer(i, 4u);
    let a = primitives_texel(c, l + 0u);
    let d0 = bitcast<vec4<f32>>(primitives_texel(c, l + 1u));
    let d1 = bitcast<vec4<f32>>(primitives_texel(c, l + 2u));
    let d2 = bitcast<vec4<f32>>(primitives_texel(c, l + 3u));
    return PrimitiveRecord(a.x, a.y, a.z, a.w, array<vec4<f32>, 3>(d0, d1, d2));
}

fn load_transform(i: u32) -> TransformRecord {
    let c = record_texel(i);
    let l = record_layer(i, 7u);
    let o0 = bitcast<vec4<f32>>(transforms_texel(c, l + 0u));
    let o1 = bitcast<vec4<f32>>(transforms_texel(c, l + 1u));
    let o2 = bitcast<vec4<f32>>(transforms_texel(c, l + 2u));
    let w0 = bitcast<vec4<f32>>(transforms_texel(c, l + 3u));
    let w1 = bitcast<vec4<f32>>(transforms_texel(c, l + 4u));
    let w2 = bitcast<vec4<f32>>(transforms_texel(c, l + 5u));
    let v = transforms_texel(c, l + 6u);
    return TransformRecord(
        array<vec4<f32>, 3>(o0, o1, o2),
        array<vec4<f32>, 3>(w0, w1, w2),
        bitcast<vec3<f32>>(v.xyz),
        v.w,
    );
}

fn load_material(i: u32) -> MaterialRecord {
    let c = record_texel(i);
    let l = record_layer(i, 6u);
    let a = materials_texel(c, l + 0u);
    let b = materials_texel(c, l + 1u);
    let t = materials_texel(c, l + 2u);
    let uv = bitcast<vec4<f32>>(materials_texel(c, l + 3u));
    let image = materials_texel(c, l + 4u);
    let m = materials_texel(c, l + 5u);
    return MaterialRecord(
        bitcast<vec3<f32>>(a.xyz), a.w,
        bitcast<vec3<f32>>(b.xyz), bitcast<f32>(b.w),
        t.x, bitcast<f32>(t.y), t.zw,
        uv.xy, uv.zw,
        image.x, image.y, image.z, image.w,
        m.x, bitcast<f32>(m.y), m.zw,
    );
}

fn load_light(i: u32) -> LightRecord {
    let c = record_texel(i);
    let l = record_layer(i, 5u);
    let a = lights_texel(c, l + 0u);
    let p = bitcast<vec4<f32>>(lights_texel(c, l + 1u));
    let e1 = bitcast<vec4<f32>>(lights_texel(c, l + 2u));
    let e2 = bitcast<vec4<f32>>(lights_texel(c, l + 3u));
    let emission = bitcast<vec4<f32>>(lights_texel(c, l + 4u));
    return LightRecord(a.x, a.y, a.z, bitcast<f32>(a.w), p.xyz, p.w, e1.xyz, e1.w, e2.xyz, e2.w, emission.xyz, emission.w);
}

fn load_node(i: u32) -> CwBvhNode {
    let c = record_texel(i);
    let l = record_layer(i, 5u);
    let a = bvh_nodes_texel(c, l + 0u);
    let b = bvh_nodes_texel(c, l + 1u);
    let x = bvh_nodes_texel(c, l + 2u);
    let y = bvh_nodes_texel(c, l + 3u);
    let z = bvh_nodes_texel(c, l + 4u);
    return CwBvhNode(bitcast<vec3<f32>>(a.xyz), a.w, b.x, b.y, b.zw, x.xy, x.zw, y.xy, y.zw, z.xy, z.zw);
}

fn load_geometry(i: u32) -> vec4<f32> {
    return bitcast<vec4<f32>>(geometry_texel(record_texel(i), record_layer(i, 1u)));
}
