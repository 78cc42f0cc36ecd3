// The one texture lookup: the twin of src/cpu/texture.rs.

// Whether the scene has each texture kind (`layout::variant::FLAGS`); a solid colour is always
// compiled.
override USE_CHECKER: bool = true;
override USE_CHECKER_UV: bool = true;
override USE_IMAGE: bool = true;
override USE_NOISE: bool = true;

fn reads_uv(texture: MaterialRecord) -> bool {
    return (USE_IMAGE && texture.texture == TEXTURE_IMAGE) || (USE_CHECKER_UV && texture.texture == TEXTURE_CHECKER_UV);
}

fn parity(texture: MaterialRecord, cells: f32) -> vec3<f32> {
    let half_cells = cells * 0.5;
    if half_cells == floor(half_cells) {
        return texture.even;
    }
    return texture.odd;
}

fn texture_value(texture: MaterialRecord, p: vec3<f32>, uv: vec2<f32>) -> vec3<f32> {
    let s = texture.scale;
    switch texture.texture {
        case TEXTURE_CHECKER: {
            if !USE_CHECKER {
                return texture.even;
            }
            return parity(texture, floor(p.x / s) + floor(p.y / s) + floor(p.z / s));
        }
        case TEXTURE_CHECKER_UV: {
            if !USE_CHECKER_UV {
                return texture.even;
            }
            return parity(texture, floor(uv.x / s) + floor(uv.y / s));
        }
        case TEXTURE_IMAGE: {
            if !USE_IMAGE {
                return texture.even;
            }
            return texture.even * image_value(texture, uv);
        }
        case TEXTURE_NOISE: {
            if !USE_NOISE {
                return texture.even;
            }
            return texture.even * noise_value(texture, p);
        }
        default: {
            return texture.even;
        }
    }
}
