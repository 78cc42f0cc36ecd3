// Image textures: the bilinear filter over the texture array, written out: the twin of
// src/cpu/filter.rs.

fn texel_index(i: f32, n: u32, wrap: u32) -> u32 {
    let last = f32(n) - 1.0;
    var r: f32;
    if wrap == WRAP_CLAMP {
        r = min(i, last);
    } else {
        r = i - f32(n) * floor(i / f32(n));
    }
    if !(r >= 0.0) {
        r = 0.0;
    }
    return u32(min(r, last));
}

fn texel(first_row: u32, i: u32, j: u32) -> vec3<f32> {
    return textureLoad(texels, vec2<u32>(i, first_row + j), 0).xyz;
}

fn image_value(m: MaterialRecord, uv: vec2<f32>) -> vec3<f32> {
    let st = uv * m.uv_scale + m.uv_offset;
    let x = st.x * f32(m.width) - 0.5;
    let y = (1.0 - st.y) * f32(m.height) - 0.5;
    let x0 = floor(x);
    let y0 = floor(y);
    let fx = x - x0;
    let fy = y - y0;
    let i0 = texel_index(x0, m.width, m.wrap);
    let i1 = texel_index(x0 + 1.0, m.width, m.wrap);
    let j0 = texel_index(y0, m.height, m.wrap);
    let j1 = texel_index(y0 + 1.0, m.height, m.wrap);
    let top = texel(m.image, i0, j0) * (1.0 - fx) + texel(m.image, i1, j0) * fx;
    let bottom = texel(m.image, i0, j1) * (1.0 - fx) + texel(m.image, i1, j1) * fx;
    return top * (1.0 - fy) + bottom * fy;
}
