// The two-level walk of the traced scene: a binary BVH over the instances' world boxes, and in
// each instance a binary BVH over its triangles (or one exact sphere). Nearest child first for
// closest hits; the first hit ends an occlusion query; a cut-out's cuts are no hits (the
// any-hit test, `material::cutout`). The twin of `TraceScene::{intersect, occluded}` (which walk the same trees collapsed to 8-wide nodes on the CPU).
//
// The stack: one private array per level, `STACK_SIZE` entries. A walk pushes at most one node
// per level of the tree and the builder caps every tree's depth at `bvh::MAX_DEPTH` (63), so it
// cannot overflow (an overflow would silently drop hits); the host refuses a deeper tree.

const STACK_SIZE: u32 = 64u;
const NONE: u32 = 0xffffffffu;

// 32 bytes (`bvh::Node`): interior: left child at index + 1, right at `offset`; leaf (count
// in the low 16 bits of `count_axis` > 0): primitives `offset .. offset + count`.
struct Node {
    lo: vec3<f32>,
    offset: u32,
    hi: vec3<f32>,
    count_axis: u32,
}

// 48 bytes: one triangle of a leaf, in the mesh's frame (the walk reads positions only; a
// hit's normals and uvs come from the vertex pool); v0.w holds the triangle's index in its
// mesh (bits).
struct LeafTriangle {
    v0: vec4<f32>,
    v1: vec4<f32>,
    v2: vec4<f32>,
}

// 256 bytes (`trace::gpu::scene`).
struct Instance {
    world_from_object: mat4x4<f32>,
    object_from_world: mat4x4<f32>,
    normal_matrix: mat3x3<f32>,
    // The mesh's root node (NONE for a sphere), its material, and where its triangles' light
    // indices start in `lookup` (NONE: it emits nothing that light sampling draws).
    root: u32,
    material: u32,
    emitters: u32,
    is_sphere: u32,
    // xyz centre, w radius (spheres).
    sphere: vec4<f32>,
    bounds_lo: vec4<f32>,
    bounds_hi: vec4<f32>,
    // x: where the mesh's triangles start in the vertex pool (`pool_indices`); y: 1 when it
    // casts shadows (shadow rays, the any-hit walks, pass it otherwise: `NotShadowCaster`).
    pool: vec4<u32>,
}

// A closest hit: `slot` indexes `triangles` (0 for a sphere).
struct Hit {
    ok: bool,
    t: f32,
    instance: u32,
    slot: u32,
    b: vec3<f32>,
}

fn no_hit() -> Hit {
    return Hit(false, 0.0, 0u, 0u, vec3<f32>(0.0));
}

fn leaf_count(n: Node) -> u32 {
    return n.count_axis & 0xffffu;
}

// The nodes still to visit.
struct NodeStack {
    entries: array<u32, STACK_SIZE>,
    top: u32,
}

fn pop(stack: ptr<function, NodeStack>) -> u32 {
    if (*stack).top == 0u {
        return NONE;
    }
    (*stack).top -= 1u;
    return (*stack).entries[(*stack).top];
}

// The walk's next node after interior node `index`: the nearer child the ray enters before
// t_max (the farther one pushed, if entered too), else the next node popped; NONE when done.
fn descend(index: u32, origin: vec3<f32>, inv_dir: vec3<f32>, t_max: f32, stack: ptr<function, NodeStack>) -> u32 {
    let left = index + 1u;
    let right = nodes[index].offset;
    let tl = intersect_aabb(origin, inv_dir, nodes[left].lo, nodes[left].hi, t_max);
    let tr = intersect_aabb(origin, inv_dir, nodes[right].lo, nodes[right].hi, t_max);
    if tl >= 0.0 && tr >= 0.0 {
        let near_is_left = tl <= tr;
        (*stack).entries[(*stack).top] = select(left, right, near_is_left);
        (*stack).top += 1u;
        return select(right, left, near_is_left);
    }
    if tl >= 0.0 {
        return left;
    }
    if tr >= 0.0 {
        return right;
    }
    return pop(stack);
}

// The ray in instance `index`'s frame. (Records are read field by field here and below, only
// what a test needs.)
fn local_ray(index: u32, ray: Ray) -> Ray {
    let m = instances[index].object_from_world;
    return Ray((m * vec4<f32>(ray.origin, 1.0)).xyz, (m * vec4<f32>(ray.dir, 0.0)).xyz);
}

// `TraceScene::cuts`: whether instance `index`'s cut-out removes its triangle `prim` at
// barycentrics b for the ray `local` in its frame (the any-hit test).
fn cuts_triangle(index: u32, prim: u32, b: vec3<f32>, local: Ray) -> bool {
    let v = pool_triangle(index, prim);
    let at = pool_uv_and_color(v, b);
    return is_cut_by(materials[instances[index].material], at.uv, at.color, blend_threshold(local.origin, local.dir, prim));
}

// The closest hit in one instance before t_max (with `any_hit`, the first found); `instance`
// is left for the caller. A hit where the instance's material is cut is no hit.
fn hit_in_instance(index: u32, ray: Ray, t_max_in: f32, any_hit: bool) -> Hit {
    let local = local_ray(index, ray);
    let cutout = materials[instances[index].material].cutout.x >= 0.0;
    if instances[index].is_sphere != 0u {
        let sphere = instances[index].sphere;
        // Past a cut root, the other root (at most two: each try starts after the last).
        var t_min = 0.0;
        for (var root = 0u; root < 2u; root++) {
            let t = intersect_sphere(local, sphere.xyz, sphere.w, t_min, t_max_in);
            if t < 0.0 {
                return no_hit();
            }
            let n = (local.origin + local.dir * t - sphere.xyz) / sphere.w;
            let u = blend_threshold(local.origin, local.dir, 0u);
            if !cutout || !is_cut_by(materials[instances[index].material], sphere_uv(n).xyxy, vec4<f32>(1.0), u) {
                return Hit(true, t, index, 0u, vec3<f32>(0.0));
            }
            t_min = t;
        }
        return no_hit();
    }
    let root = instances[index].root;
    if root == NONE {
        return no_hit(); // A mesh without triangles.
    }
    let sh = ray_shear(local.dir);
    let inv_dir = safe_recip(local.dir);
    var t_max = t_max_in;
    var best = no_hit();
    var stack = NodeStack();
    var node = root;
    if intersect_aabb(local.origin, inv_dir, nodes[node].lo, nodes[node].hi, t_max) < 0.0 {
        return best;
    }
    loop {
        let n = nodes[node];
        let count = leaf_count(n);
        if count == 0u {
            node = descend(node, local.origin, inv_dir, t_max, &stack);
        } else {
            for (var i = 0u; i < count; i++) {
                let slot = n.offset + i;
                let h = intersect_triangle(local, sh, triangles[slot].v0.xyz, triangles[slot].v1.xyz, triangles[slot].v2.xyz, t_max);
                if h.ok && !(cutout && cuts_triangle(index, bitcast<u32>(triangles[slot].v0.w), h.b, local)) {
                    t_max = h.t;
                    best = Hit(true, h.t, index, slot, h.b);
                    if any_hit {
                        return best;
                    }
                }
            }
            node = pop(&stack);
        }
        if node == NONE {
            break;
        }
    }
    return best;
}

// The walk over the instances' boxes; `any_hit` (the shadow rays' walk) passes instances that
// cast no shadows and stops at the first hit.
fn walk_scene(ray: Ray, t_max_in: f32, any_hit: bool) -> Hit {
    if params.instances == 0u {
        return no_hit();
    }
    let inv_dir = safe_recip(ray.dir);
    var t_max = t_max_in;
    var best = no_hit();
    var stack = NodeStack();
    var node = params.tlas_root;
    if intersect_aabb(ray.origin, inv_dir, nodes[node].lo, nodes[node].hi, t_max) < 0.0 {
        return best;
    }
    loop {
        let n = nodes[node];
        let count = leaf_count(n);
        if count == 0u {
            node = descend(node, ray.origin, inv_dir, t_max, &stack);
        } else {
            for (var i = 0u; i < count; i++) {
                let index = lookup[n.offset + i];
                if any_hit && instances[index].pool.y == 0u {
                    continue;
                }
                if intersect_aabb(ray.origin, inv_dir, instances[index].bounds_lo.xyz, instances[index].bounds_hi.xyz, t_max) < 0.0 {
                    continue;
                }
                let h = hit_in_instance(index, ray, t_max, any_hit);
                if h.ok {
                    t_max = h.t;
                    best = h;
                    if any_hit {
                        return best;
                    }
                }
            }
            node = pop(&stack);
        }
        if node == NONE {
            break;
        }
    }
    return best;
}

fn scene_intersect(ray: Ray, t_max: f32) -> Hit {
    return walk_scene(ray, t_max, false);
}

fn scene_occluded(ray: Ray, t_max: f32) -> bool {
    return walk_scene(ray, t_max, true).ok;
}
