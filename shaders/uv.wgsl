// Texture coordinates of a hit from its object-space point, normal and face, after the closest
// hit is known: the twin of src/cpu/uv.rs.

const INV_TWO_PI: f32 = 0.15915494;
const INV_PI: f32 = 0.31830987;

fn surface_uv(prim: PrimitiveRecord, hit: ShapeHit) -> vec2<f32> {
    let d0 = prim.data[0];
    let d1 = prim.data[1];
    let c = d0.xyz;
    let r = d0.w;
    let h = d1.x;
    let p = hit.p;
    switch prim.kind & SHAPE_KIND_MASK {
        case SHAPE_SPHERE: {
            return sphere_uv(p - c);
        }
        case SHAPE_PLANE: {
            return plane_uv(u32(d0.x), p);
        }
        case SHAPE_CYLINDER: {
            return vec2<f32>(around_y(p - c), (p.y - c.y) * INV_TWO_PI / r);
        }
        case SHAPE_LIMITED_CYLINDER, SHAPE_CONE, SHAPE_LIMITED_CONE: {
            if hit.n.x == 0.0 && hit.n.z == 0.0 {
                return cap_uv(p - c, r);
            }
            return vec2<f32>(around_y(p - c), (p.y - c.y) / h);
        }
        case SHAPE_CUBOID: {
            let lo = c;
            let hi = d1.xyz;
            return box_uv(hit.face / 2u, p, vec4<f32>(lo.x, hi.x, lo.y, hi.y), vec4<f32>(lo.z, hi.z, 0.0, 0.0));
        }
        case SHAPE_RECT: {
            return rect_uv(u32(d1.y), p, d0);
        }
        case SHAPE_TRIANGLE: {
            let w = barycentrics(c, d1.xyz, prim.data[2].xyz, p);
            return vec2<f32>(w.y, w.z);
        }
        case SHAPE_MESH: {
            return mesh_surface(prim, hit).uv;
        }
        default: {
            return vec2<f32>(0.0);
        }
    }
}

fn sphere_uv(d: vec3<f32>) -> vec2<f32> {
    let u = (atan2_poly(-d.z, d.x) + PI) * INV_TWO_PI;
    let v = atan2_poly(sqrt(d.x * d.x + d.z * d.z), -d.y) * INV_PI;
    return vec2<f32>(u, v);
}

fn around_y(d: vec3<f32>) -> f32 {
    return (atan2_poly(-d.z, d.x) + PI) * INV_TWO_PI;
}

fn cap_uv(d: vec3<f32>, r: f32) -> vec2<f32> {
    return vec2<f32>(0.5 + 0.5 * d.x / r, 0.5 + 0.5 * d.z / r);
}

fn plane_uv(axis: u32, p: vec3<f32>) -> vec2<f32> {
    let ij = rect_axes(axis);
    let s = p[ij.x] / PLANE_TILE;
    let t = p[ij.y] / PLANE_TILE;
    return vec2<f32>(s - floor(s), t - floor(t));
}

fn rect_uv(axis: u32, p: vec3<f32>, b: vec4<f32>) -> vec2<f32> {
    let ij = rect_axes(axis);
    return vec2<f32>((p[ij.x] - b.x) / (b.y - b.x), (p[ij.y] - b.z) / (b.w - b.z));
}

fn box_uv(axis: u32, p: vec3<f32>, xy: vec4<f32>, z: vec4<f32>) -> vec2<f32> {
    let bounds = array<vec2<f32>, 3>(xy.xy, xy.zw, z.xy);
    let ij = rect_axes(axis);
    let b = vec4<f32>(bounds[ij.x].x, bounds[ij.x].y, bounds[ij.y].x, bounds[ij.y].y);
    return rect_uv(axis, p, b);
}

fn barycentrics(a: vec3<f32>, b: vec3<f32>, c: vec3<f32>, p: vec3<f32>) -> vec3<f32> {
    let n = cross(b - a, c - a);
    let w = vec3<f32>(dot(cross(c - b, p - b), n), dot(cross(a - c, p - c), n), dot(cross(b - a, p - a), n));
    return w / (w.x + w.y + w.z);
}
