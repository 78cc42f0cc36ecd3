// Mesh instances: the walk of a mesh's bottom-level BVH for an object-space ray, and the
// surface at a hit (the shading normal interpolated from the vertex normals, the texture
// coordinates), from the `geometry` records of src/layout/mesh.rs: the twin of
// src/cpu/mesh.rs.

// The four words of a mesh instance's data[0]: BVH root, first triangle record, first vertex
// record, triangle count.
fn mesh_words(prim: PrimitiveRecord) -> vec4<u32> {
    return bitcast<vec4<u32>>(prim.data[0]);
}

// The nearest triangle of a mesh instance that the object-space ray (its origin within
// origin_err) meets within (0, t_max), by the watertight test of the triangles list: its root,
// the triangle's index (in BVH order) its `part`, its side reversed under FLAG_FLIP_WINDING.
// Its surface is mesh_triangle of that triangle. With `any` (a shadow ray's), it stops at the
// first triangle it meets.
fn mesh_root(prim: PrimitiveRecord, ray: Ray, origin_err: vec3<f32>, t_max_in: f32, any: bool) -> ShapeRoot {
    let words = mesh_words(prim);
    var best = no_root();
    var t_max = t_max_in;
    var walk = start_walk(words.x, ray);
    loop {
        let index = walk_next(&walk, t_max);
        if index == NONE {
            break;
        }
        let h = mesh_triangle_root(prim, ray, origin_err, index, t_max);
        if h.valid {
            best = h;
            t_max = h.t;
            if any {
                break;
            }
        }
        // The last triangle: no turn more to find it out.
        if walk_is_done(&walk) {
            break;
        }
    }
    return best;
}

// The vertices of triangle `index` of a mesh instance.
struct Triangle {
    a: vec3<f32>,
    b: vec3<f32>,
    c: vec3<f32>,
}

fn mesh_triangle_vertices(prim: PrimitiveRecord, index: u32) -> Triangle {
    let r = mesh_words(prim).y + 3u * index;
    return Triangle(load_geometry(r).xyz, load_geometry(r + 1u).xyz, load_geometry(r + 2u).xyz);
}

// The root of triangle `index` of a mesh instance within (0, t_max), as mesh_root tests each:
// its `part` the index, its side reversed under FLAG_FLIP_WINDING.
fn mesh_triangle_root(prim: PrimitiveRecord, ray: Ray, origin_err: vec3<f32>, index: u32, t_max: f32) -> ShapeRoot {
    let v = mesh_triangle_vertices(prim, index);
    var h = triangle_root(v.a, v.b, v.c, ray, origin_err, t_max);
    h.part = index;
    if (prim.kind & FLAG_FLIP_WINDING) != 0u {
        h.front = !h.front;
    }
    return h;
}

// Triangle `index` of a mesh instance against the object-space ray within (0, t_max), its
// surface: its `face` the index, its normal and side reversed under FLAG_FLIP_WINDING. The
// surface of a root mesh_root found is this test of its triangle with no bound on the
// distance, which meets the same root.
fn mesh_triangle(prim: PrimitiveRecord, ray: Ray, origin_err: vec3<f32>, index: u32, t_max: f32) -> ShapeHit {
    let v = mesh_triangle_vertices(prim, index);
    var h = intersect_triangle(v.a, v.b, v.c, ray, origin_err, t_max);
    h.face = index;
    if (prim.kind & FLAG_FLIP_WINDING) != 0u {
        h.n = -h.n;
        h.front = !h.front;
    }
    return h;
}

// The object-space shading normal (not unit) and texture coordinates at a mesh hit.
struct MeshSurface {
    shading: vec3<f32>,
    uv: vec2<f32>,
}

fn mesh_surface(prim: PrimitiveRecord, hit: ShapeHit) -> MeshSurface {
    let words = mesh_words(prim);
    let r = words.y + 3u * hit.face;
    let ra = load_geometry(r);
    let rb = load_geometry(r + 1u);
    let rc = load_geometry(r + 2u);
    let a = ra.xyz;
    let b = rb.xyz;
    let c = rc.xyz;
    let n = cross(b - a, c - a);
    let p = hit.p;
    let w0 = vec3<f32>(dot(cross(c - b, p - b), n), dot(cross(a - c, p - c), n), dot(cross(b - a, p - a), n));
    let w = w0 / (w0.x + w0.y + w0.z);
    if (prim.kind & (FLAG_SMOOTH | FLAG_UV)) == 0u {
        // The mesh has no vertex records: its texture coordinates are the barycentrics.
        return MeshSurface(hit.n, w.yz);
    }
    let va = load_geometry(words.z + bitcast<u32>(ra.w));
    let vb = load_geometry(words.z + bitcast<u32>(rb.w));
    let vc = load_geometry(words.z + bitcast<u32>(rc.w));
    var shading = hit.n;
    if (prim.kind & FLAG_SMOOTH) != 0u {
        var s = oct_decode(va.xy) * w.x + oct_decode(vb.xy) * w.y + oct_decode(vc.xy) * w.z;
        if (prim.kind & FLAG_FLIP_WINDING) != 0u {
            s = -s;
        }
        // Interpolated normals can cancel: keep the geometric one then.
        if dot(s, s) > 0.0 {
            shading = s;
        }
    }
    var uv = w.yz;
    if (prim.kind & FLAG_UV) != 0u {
        uv = va.zw * w.x + vb.zw * w.y + vc.zw * w.z;
    }
    return MeshSurface(shading, uv);
}

fn sign_not_zero(x: f32) -> f32 {
    if x >= 0.0 {
        return 1.0;
    }
    return -1.0;
}

// The unit vector of an octahedral encoding (the inverse of layout::mesh::oct_encode).
fn oct_decode(e: vec2<f32>) -> vec3<f32> {
    let z = 1.0 - abs(e.x) - abs(e.y);
    var x = e.x;
    var y = e.y;
    if z < 0.0 {
        x = (1.0 - abs(e.y)) * sign_not_zero(e.x);
        y = (1.0 - abs(e.x)) * sign_not_zero(e.y);
    }
    let v = vec3<f32>(x, y, z);
    return v / vec_length(v);
}
