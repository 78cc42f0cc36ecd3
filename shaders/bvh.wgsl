// Traversal of obvhs's compressed wide BVH (CWBVH, Ylitie et al. 2017) with a short fixed
// stack, and the scene queries built on it (closest hit, any hit): the twin of
// src/cpu/bvh.rs and src/cpu/intersect.rs.

// Entries of the traversal stack. A tree deeper than this overflows it: the walk drops the node
// group it cannot push and counts one overflow in `bvh_overflows` (the twin of the CPU's
// per-thread counter), which render.wgsl reads after each sample. The source holds the largest
// size; each scene's kernel is built with this line set to the entries its trees need
// (`gpu::shader::source`, `layout::bvh::stack_entries`), the CPU twin's number.
const BVH_STACK_SIZE: u32 = 32u;

// Whether the scene has mesh instances, unbounded primitives, and transforms
// (`layout::variant::FLAGS`).
override USE_MESH: bool = true;
override USE_UNBOUNDED: bool = true;
override USE_TRANSFORM: bool = true;

// Walks whose stack overflowed since render.wgsl last cleared it.
var<private> bvh_overflows: u32;

fn octant_inv4(d: vec3<f32>) -> u32 {
    var oct = 0u;
    if !(d.x < 0.0) {
        oct |= 0x04040404u;
    }
    if !(d.y < 0.0) {
        oct |= 0x02020202u;
    }
    if !(d.z < 0.0) {
        oct |= 0x01010101u;
    }
    return oct;
}

// The ray's terms for the slab test against a node's quantised child boxes.
struct NodeRay {
    origin: vec3<f32>,
    inv_direction: vec3<f32>,
    negative: vec3<bool>,
    oct_inv4: u32,
}

fn make_node_ray(ray: Ray) -> NodeRay {
    let d = ray.direction;
    return NodeRay(
        ray.origin,
        vec3<f32>(safe_inverse(d.x), safe_inverse(d.y), safe_inverse(d.z)),
        vec3<bool>(d.x < 0.0, d.y < 0.0, d.z < 0.0),
        octant_inv4(d),
    );
}

// The node's hit mask: inner children at bit 24 + (slot ^ octant), leaf primitives in unary
// at their offsets in bits 0..24. Every slab is widened by its rounding, gamma_9 (255
// |adjusted_inv| + |adjusted_origin|), so that no box the exact ray meets is missed. The
// children are tested four at a time in vec4s (`quad_hits`), children 0..4 then 4..8: each
// child's the CPU twin's formulas, with no loop (a software adapter runs a loop's iterations
// one after another, with its bookkeeping, and counts them against its loop cap).
fn intersect_node(node: CwBvhNode, ray: NodeRay, t_max: f32) -> u32 {
    let extent = vec3<f32>(
        bitcast<f32>((node.e_imask & 0xffu) << 23u),
        bitcast<f32>(((node.e_imask >> 8u) & 0xffu) << 23u),
        bitcast<f32>(((node.e_imask >> 16u) & 0xffu) << 23u),
    );
    let adjusted_inv = extent * ray.inv_direction;
    let adjusted_origin = (node.p - ray.origin) * ray.inv_direction;
    let slack = gamma(9.0) * (255.0 * abs(adjusted_inv) + abs(adjusted_origin));
    let slabs = SlabTerms(adjusted_inv, adjusted_origin, slack);
    return quad_hits(node, 0u, ray, slabs, t_max) | quad_hits(node, 1u, ray, slabs, t_max);
}

// A node's slab terms for a ray: its quantised grid's step and origin in ray distance, and the
// rounding each slab is widened by.
struct SlabTerms {
    adjusted_inv: vec3<f32>,
    adjusted_origin: vec3<f32>,
    slack: vec3<f32>,
}

// The four bytes of `v`, lowest first: WGSL's `unpack4xU8`, written out so that no language
// extension is needed (a browser may lack packed_4x8_integer_dot_product).
fn bytes4(v: u32) -> vec4<u32> {
    return (vec4<u32>(v) >> vec4<u32>(0u, 8u, 16u, 24u)) & vec4<u32>(0xffu);
}

// The quantised slab bounds of four children along one axis (bytes of `q_min`, `q_max`),
// swapped for a negative direction: where the ray enters, where it leaves.
struct QuadSlab {
    enter: vec4<f32>,
    exit: vec4<f32>,
}

fn quad_slab(q_min: u32, q_max: u32, negative: bool) -> QuadSlab {
    let lo = vec4<f32>(bytes4(q_min));
    let hi = vec4<f32>(bytes4(q_max));
    if negative {
        return QuadSlab(hi, lo);
    }
    return QuadSlab(lo, hi);
}

// The hit bits of children 4 half .. 4 half + 4 of `node` (intersect_node).
fn quad_hits(node: CwBvhNode, half: u32, ray: NodeRay, s: SlabTerms, t_max: f32) -> u32 {
    let child_meta = bytes4(node.child_meta[half]);
    // Inner children have meta 24..32, the only values with both bits 3 and 4 set.
    let is_inner = ((child_meta & (child_meta << vec4<u32>(1u))) & vec4<u32>(0x10u)) != vec4<u32>(0u);
    let flip = select(vec4<u32>(0u), vec4<u32>(ray.oct_inv4 & 0xffu), is_inner);
    let bit_index = (child_meta ^ flip) & vec4<u32>(0x1fu);
    let child_bits = (child_meta >> vec4<u32>(5u)) & vec4<u32>(0x7u);
    let x = quad_slab(node.child_min_x[half], node.child_max_x[half], ray.negative.x);
    let y = quad_slab(node.child_min_y[half], node.child_max_y[half], ray.negative.y);
    let z = quad_slab(node.child_min_z[half], node.child_max_z[half], ray.negative.z);
    let t_enter = max(max(max(
        x.enter * s.adjusted_inv.x + s.adjusted_origin.x - s.slack.x,
        y.enter * s.adjusted_inv.y + s.adjusted_origin.y - s.slack.y),
        z.enter * s.adjusted_inv.z + s.adjusted_origin.z - s.slack.z), vec4<f32>(0.0));
    let t_exit = min(min(min(
        x.exit * s.adjusted_inv.x + s.adjusted_origin.x + s.slack.x,
        y.exit * s.adjusted_inv.y + s.adjusted_origin.y + s.slack.y),
        z.exit * s.adjusted_inv.z + s.adjusted_origin.z + s.slack.z), vec4<f32>(t_max));
    let bits = select(vec4<u32>(0u), child_bits << bit_index, t_enter <= t_exit);
    return bits.x | bits.y | bits.z | bits.w;
}

// A walk of one tree in progress (the twin of the CPU's `Walk`): the ray's slab terms, the
// stack of node groups still to visit, the node group (first child node, hit bits 24..32 |
// imask 0..8) and the primitive group (first primitive, unvisited primitive bits 0..24).
struct Walk {
    ray: NodeRay,
    stack: array<vec2<u32>, BVH_STACK_SIZE>,
    stack_len: u32,
    current: vec2<u32>,
    prims: vec2<u32>,
    overflowed: bool,
}

fn start_walk(root: u32, ray: Ray) -> Walk {
    var w: Walk;
    w.ray = make_node_ray(ray);
    w.stack_len = 0u;
    w.current = vec2<u32>(root, 0x80000000u);
    w.prims = vec2<u32>(0u, 0u);
    w.overflowed = false;
    return w;
}

// Advances the walk to its next primitive group, the primitives of the leaves whose box test a
// node's visit passed within (0, t_max), left in `prims` (their bits set); false when the walk
// is over. Groups come in near-to-far order of their nodes. The caller tests a group's
// primitives (walk_take) in a loop of their own before it asks for the next group: a software
// adapter runs a node visit, masked, wherever a loop holds one, so the visits are not in the
// loop over primitives.
fn walk_next_group(w: ptr<function, Walk>, t_max: f32) -> bool {
    loop {
        if ((*w).current.y & 0xff000000u) != 0u {
            let hits_imask = (*w).current.y;
            let child_offset = firstLeadingBit(hits_imask);
            (*w).current.y &= ~(1u << child_offset);
            if ((*w).current.y & 0xff000000u) != 0u {
                if (*w).stack_len < BVH_STACK_SIZE {
                    (*w).stack[(*w).stack_len] = (*w).current;
                    (*w).stack_len += 1u;
                } else if !(*w).overflowed {
                    // The group's remaining children are dropped: count it, once per walk.
                    (*w).overflowed = true;
                    bvh_overflows += 1u;
                }
            }
            let slot = (child_offset - 24u) ^ ((*w).ray.oct_inv4 & 0xffu);
            let relative = countOneBits(hits_imask & ~(0xffffffffu << slot));
            let node = load_node((*w).current.x + relative);
            let hit_mask = intersect_node(node, (*w).ray, t_max);
            (*w).current = vec2<u32>(node.child_base_idx, (hit_mask & 0xff000000u) | (node.e_imask >> 24u));
            (*w).prims = vec2<u32>(node.primitive_base_idx, hit_mask & 0x00ffffffu);
        } else {
            (*w).current = vec2<u32>(0u, 0u);
        }
        // The next node group, popped now rather than at the next call: each turn then visits
        // a node (a software adapter runs a turn's visit masked wherever a lane has none).
        if ((*w).current.y & 0xff000000u) == 0u && (*w).stack_len > 0u {
            (*w).stack_len -= 1u;
            (*w).current = (*w).stack[(*w).stack_len];
        }
        if (*w).prims.y != 0u {
            return true;
        }
        if ((*w).current.y & 0xff000000u) == 0u {
            return false;
        }
    }
    // Not reached: the loop ends only by returning.
    return false;
}

// Whether the walk has no node left to visit, so that it hands out no group after its
// current one (walk_next_group would return false at once): its caller stops there rather than
// run one more turn of its loop to learn it (a software adapter runs a turn no lane needs,
// with walk_next_group's node visit, masked).
fn walk_is_over(w: ptr<function, Walk>) -> bool {
    return ((*w).current.y & 0xff000000u) == 0u && (*w).stack_len == 0u;
}

// Whether the walk has handed out its last primitive (walk_next would return NONE): the twin
// of the CPU's Walk::is_done.
fn walk_is_done(w: ptr<function, Walk>) -> bool {
    return (*w).prims.y == 0u && walk_is_over(w);
}

// The next primitive of the walk's group (its bits in `prims` not all clear), taken from it.
fn walk_take(w: ptr<function, Walk>) -> u32 {
    let offset = firstLeadingBit((*w).prims.y);
    (*w).prims.y &= ~(1u << offset);
    return (*w).prims.x + offset;
}

// The walk's next primitive, one at a time: its group's next, else the next group's first; NONE
// when the walk is over. A mesh's walk takes its triangles so (mesh_root):
// measured, testing a mesh's groups in a loop of their own was slower there, the lanes' groups of
// triangles being of unequal sizes.
fn walk_next(w: ptr<function, Walk>, t_max: f32) -> u32 {
    if (*w).prims.y == 0u && !walk_next_group(w, t_max) {
        return NONE;
    }
    return walk_take(w);
}

// A world ray in the object space of `prim`, and the error bound of its origin there (zero
// without a transform): the twin of the CPU's `ray_to_object`. A moving transform is taken at
// the ray's time: the world origin moved back by time * velocity, with that rounding.
struct ObjectRay {
    ray: Ray,
    err: vec3<f32>,
}

// Whether `prim` has a transform: never in a kernel of a scene without any, which so compiles
// none of the transforms' reads and arithmetic.
fn has_transform(prim: PrimitiveRecord) -> bool {
    return USE_TRANSFORM && prim.transform != NONE;
}

fn object_ray_of(prim: PrimitiveRecord, ray: Ray) -> ObjectRay {
    if !has_transform(prim) {
        return ObjectRay(ray, vec3<f32>(0.0));
    }
    return object_ray_in(load_transform(prim.transform), ray);
}

// The world ray in the object space of `transform`: the twin of the CPU's `ray_to_object`.
fn object_ray_in(transform: TransformRecord, ray: Ray) -> ObjectRay {
    let m = transform.object_from_world;
    if USE_MOTION && transform.moving != 0u {
        let shift = transform.velocity * ray.time;
        let origin = ray.origin - shift;
        let shift_err = gamma(3.0) * (abs(ray.origin) + abs(shift));
        let object = Ray(transform_point(m, origin), transform_vector(m, ray.direction), ray.time);
        return ObjectRay(object, object_origin_error(m, origin) + abs_vector(m, shift_err));
    }
    let object = Ray(transform_point(m, ray.origin), transform_vector(m, ray.direction), ray.time);
    return ObjectRay(object, object_origin_error(m, ray.origin));
}

// The root of one primitive for a world ray, in its object space (object_ray_of), nearest
// within (0, t_max): a mesh instance walks its mesh's own tree, and with `any` stops at the
// first triangle it meets.
fn primitive_root(index: u32, ray: Ray, t_max: f32, any: bool) -> ShapeRoot {
    let prim = load_primitive(index);
    let o = object_ray_of(prim, ray);
    if USE_MESH && (prim.kind & SHAPE_KIND_MASK) == SHAPE_MESH {
        return mesh_root(prim, o.ray, o.err, t_max, any);
    }
    return shape_root(prim, o.ray, o.err, t_max);
}

// The object-space surface of primitive `prim` at the root primitive_root found for the
// same world ray: a mesh instance's the test of its triangle once more, with no bound on the
// distance, which meets the same root (an invalid surface is not reached).
fn primitive_surface(prim: PrimitiveRecord, ray: Ray, root: ShapeRoot) -> ShapeHit {
    let o = object_ray_of(prim, ray);
    if USE_MESH && (prim.kind & SHAPE_KIND_MASK) == SHAPE_MESH {
        return mesh_triangle(prim, o.ray, o.err, root.part, T_FAR);
    }
    return shape_surface(prim, o.ray, o.err, root);
}

// What a query keeps of the nearest primitive met (of an any-hit query, the first): its index
// (NONE: none) and its root. The surface is computed from it once, after the walk
// (primitive_surface).
struct SceneQuery {
    primitive: u32,
    root: ShapeRoot,
}

// Whether a query has tested every unbounded primitive, the next being `unbounded`.
fn unbounded_done(unbounded: u32) -> bool {
    return !USE_UNBOUNDED || unbounded >= header.primitive_count;
}

// The next group of primitives a query tests (left in the walk's `prims`): the tree's next
// (walk_next_group) while `*walking`, then each unbounded primitive alone, from `*unbounded`
// on; false when none is left.
fn next_group(walk: ptr<function, Walk>, walking: ptr<function, bool>, unbounded: ptr<function, u32>, t_max: f32) -> bool {
    if *walking {
        *walking = walk_next_group(walk, t_max);
    }
    if *walking {
        return true;
    }
    if unbounded_done(*unbounded) {
        return false;
    }
    (*walk).prims = vec2<u32>(*unbounded, 1u);
    *unbounded += 1u;
    return true;
}

// Walks the tree, then the unbounded primitives, for the nearest root; with `any`, an any-hit
// query (a shadow ray's: mesh instances stop at their first triangle), it stops at the first
// primitive met. The scene's tree is at node 0 when it has bounded primitives; without any,
// node 0 is a mesh's root (the meshes' trees follow the scene's), so only
// `header.bounded_count` says whether there is a tree to walk. One loop over all of it, with one
// call of primitive_root, so that the intersection code is inlined once per query (a
// software adapter compiles every inlined copy): the walk keeps of each test only its root,
// and no surface is computed in it (a software adapter runs every inlined line for every lane
// and test): the caller computes the nearest's, once (closest_hit, boundary_hit). The twin of
// the CPU's `query_scene`.
fn query_scene(ray: Ray, t_max_in: f32, any: bool) -> SceneQuery {
    var best = SceneQuery(NONE, no_root());
    var t_max = t_max_in;
    var walk = start_walk(0u, ray);
    var walking = header.bounded_count > 0u;
    var unbounded = header.bounded_count;
    loop {
        if !next_group(&walk, &walking, &unbounded, t_max) {
            break;
        }
        loop {
            if walk.prims.y == 0u {
                break;
            }
            let index = walk_take(&walk);
            let h = primitive_root(index, ray, t_max, any);
            if h.valid {
                best = SceneQuery(index, h);
                t_max = h.t;
                if any {
                    return best;
                }
            }
        }
        // Nothing left: no turn more to find it out (walk_is_over).
        if (!walking || walk_is_over(&walk)) && unbounded_done(unbounded) {
            break;
        }
    }
    return best;
}

// The closest hit of a world ray, in world space.
struct Hit {
    valid: bool,
    primitive: u32,
    t: f32,
    p: vec3<f32>,
    err: vec3<f32>,             // per-coordinate error bound of p
    normal: vec3<f32>,          // unit, on the shape's outer side (FLAG_FLIP_FACE not applied)
    front: bool,                // the ray arrived on the side `normal` points to
    shading_normal: vec3<f32>,  // unit, on the side of `normal`: a smooth mesh's, else `normal`
    uv: vec2<f32>,              // texture coordinates (uv.wgsl): a mesh's, or when the texture reads them
    material: u32,
    face: u32,                  // cuboid face or mesh triangle: the light is prim.light + face
}

// The transform of `prim`, read when it has one (unused, and zero, when it has none).
fn transform_of(prim: PrimitiveRecord) -> TransformRecord {
    var transform: TransformRecord;
    if has_transform(prim) {
        transform = load_transform(prim.transform);
    }
    return transform;
}

fn miss_hit() -> Hit {
    return Hit(false, NONE, 0.0, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), false, vec3<f32>(0.0), vec2<f32>(0.0), NONE, 0u);
}

// An object-space surface `h` of `prim` in world space at `time`: its point, the point's error
// bound and the unit geometric normal. `transform` is the primitive's, unless it has none.
struct WorldSurface {
    p: vec3<f32>,
    err: vec3<f32>,
    n: vec3<f32>,
}

fn world_surface(prim: PrimitiveRecord, transform: TransformRecord, h: ShapeHit, time: f32) -> WorldSurface {
    if has_transform(prim) {
        let w = point_to_world_at(transform, h.p, h.err, time);
        let n = normal_to_world(transform.object_from_world, h.n);
        return WorldSurface(w.p, w.err, n / vec_length(n));
    }
    return WorldSurface(h.p, h.err, h.n / vec_length(h.n));
}

// The closest hit of a world ray within (0, t_max), its surface in world space with its
// shading normal and texture coordinates.
fn closest_hit(ray: Ray, t_max: f32) -> Hit {
    let q = query_scene(ray, t_max, false);
    if q.primitive == NONE {
        return miss_hit();
    }
    let prim = load_primitive(q.primitive);
    let h = primitive_surface(prim, ray, q.root);
    // Not reached: the same test meets the same root again.
    if !h.valid {
        return miss_hit();
    }
    let transform = transform_of(prim);
    var shading = h.n;
    var uv = vec2<f32>(0.0);
    if USE_MESH && (prim.kind & SHAPE_KIND_MASK) == SHAPE_MESH {
        let surface = mesh_surface(prim, h);
        shading = surface.shading;
        uv = surface.uv;
    } else if reads_uv(load_material(prim.material)) {
        uv = surface_uv(prim, h);
    }
    let w = world_surface(prim, transform, h, ray.time);
    var s = shading;
    if has_transform(prim) {
        s = normal_to_world(transform.object_from_world, shading);
    }
    // The shading normal on the geometric normal's side.
    s = s / vec_length(s);
    if dot(s, w.n) < 0.0 {
        s = -s;
    }
    return Hit(true, q.primitive, h.t, w.p, w.err, w.n, h.front, s, uv, prim.material, h.face);
}

// The hit of query `q` of a shadow ray as far as the ray needs it to cross a boundary (its
// distance, material, side, and point, error bound and normal in world space): no shading
// normal (the geometric one) or texture coordinates. The twin of the CPU's `boundary_hit`.
fn boundary_hit(q: SceneQuery, ray: Ray) -> Hit {
    if q.primitive == NONE {
        return miss_hit();
    }
    let prim = load_primitive(q.primitive);
    let h = primitive_surface(prim, ray, q.root);
    if !h.valid {
        return miss_hit();
    }
    let transform = transform_of(prim);
    let w = world_surface(prim, transform, h, ray.time);
    return Hit(true, q.primitive, h.t, w.p, w.err, w.n, h.front, w.n, vec2<f32>(0.0), prim.material, h.face);
}
