//! The traced scene as plain data: meshes with their BVHs, instances with their transforms and a
//! top-level BVH over them, materials and the light table; and the queries on it: the closest
//! hit, occlusion, and the interaction at a hit. Built by `extract`; knows nothing of the World.

use std::borrow::Cow;
use std::sync::Arc;

use candela_engine::assets::Assets;
use candela_engine::frame::BvhBuild;
use candela_engine::material::{Material, SurfaceUv, blend_threshold};
use candela_engine::math::Aabb;
use candela_engine::math::{bumped_normal, dual_basis, mapped_normal, plane_gradient};
use candela_engine::mesh::{AnalyticSphere, Mesh, uv_pair};
use candela_engine::texture::{Texture, UvSet};
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

use super::bvh::{Bvh, MAX_LEAF_PRIMITIVES, PADDING};
use super::footprint::FootprintModel;
use super::intersect::{
    PACKET_LANES, Ray, RayShear, TrianglePacket, gamma, intersect_aabb, intersect_sphere, intersect_triangle,
    safe_recip, sphere_point, transform_error, triangle_packets,
};
use super::lights::{LightSample, LightSet};

/// A mesh in its own frame with its BVH, or an exact sphere.
#[derive(Debug)]
pub struct TraceMesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub uvs1: Option<Vec<Vec2>>,
    /// The mesh's tangents (`Mesh::tangents`: MikkTSpace's, made once per mesh asset).
    pub tangents: Vec<Vec4>,
    /// The mesh's vertex colours, if it has them.
    pub colors: Option<Vec<Vec4>>,
    pub triangles: Vec<[u32; 3]>,
    pub bvh: Bvh,
    /// Each triangle's vertices in BVH leaf order (`bvh.order`), in packets of four (entry i is
    /// lane i % 4 of packet i / 4): a leaf's tests read contiguous memory, four at a time.
    leaf_packets: Vec<TrianglePacket>,
    pub sphere: Option<AnalyticSphere>,
    /// The mesh asset it was made from and the asset's change tick then (`None` for a mesh
    /// made without assets): the GPU tracer shares that asset's slice of the engine's vertex
    /// pool with the raster and shadow passes.
    pub source: Option<(usize, u64)>,
}

impl TraceMesh {
    pub fn new(mesh: &Mesh, method: BvhBuild) -> TraceMesh {
        let sphere = mesh.analytic_sphere();
        let bvh = if sphere.is_some() {
            Bvh::default()
        } else {
            let p = mesh.positions();
            let bounds: Vec<Aabb> =
                mesh.triangles().iter().map(|t| Aabb::from_points(t.iter().map(|&i| p[i as usize]))).collect();
            Bvh::build(&bounds, method)
        };
        let p = mesh.positions();
        // Padding between leaves becomes all-zero triangles, which never hit (and are masked off).
        let leaf_vertices: Vec<[Vec3; 3]> = bvh
            .order
            .iter()
            .map(|&t| if t == PADDING { [Vec3::ZERO; 3] } else { mesh.triangles()[t as usize].map(|i| p[i as usize]) })
            .collect();
        TraceMesh {
            leaf_packets: triangle_packets(&leaf_vertices),
            positions: mesh.positions().to_vec(),
            normals: mesh.normals().to_vec(),
            uvs: mesh.uvs().to_vec(),
            uvs1: mesh.uvs1().map(<[Vec2]>::to_vec),
            tangents: mesh.tangents().to_vec(),
            colors: mesh.colors().map(<[Vec4]>::to_vec),
            triangles: mesh.triangles().to_vec(),
            bvh,
            sphere,
            source: None,
        }
    }

    /// This mesh as made from `asset` at change tick `tick`.
    pub fn from_asset(mut self, asset: usize, tick: u64) -> TraceMesh {
        self.source = Some((asset, tick));
        self
    }

    /// Both uv sets of vertex `i` (`mesh::uv_pair`).
    pub fn uv_pair(&self, i: usize) -> Vec4 {
        uv_pair(&self.uvs, self.uvs1.as_deref(), i)
    }

    /// Both uv sets and the vertex colour (white without colours) at barycentrics `b` of
    /// triangle `prim`.
    pub fn uv_and_color(&self, prim: usize, b: [f32; 3]) -> (Vec4, Vec4) {
        let tri = self.triangles[prim];
        let uv = b[0] * self.uv_pair(tri[0] as usize)
            + b[1] * self.uv_pair(tri[1] as usize)
            + b[2] * self.uv_pair(tri[2] as usize);
        let color = self
            .colors
            .as_ref()
            .map_or(Vec4::ONE, |c| b[0] * c[tri[0] as usize] + b[1] * c[tri[1] as usize] + b[2] * c[tri[2] as usize]);
        (uv, color)
    }

    fn local_bounds(&self) -> Aabb {
        match self.sphere {
            Some(s) => Aabb { min: s.center - s.radius, max: s.center + s.radius },
            None => self.bvh.bounds(),
        }
    }
}

/// A hit in one instance: `slot` indexes its mesh's `bvh.order` (0 for a sphere).
#[derive(Clone, Copy, Debug)]
struct SlotHit {
    t: f32,
    slot: usize,
    b: [f32; 3],
}

#[derive(Clone, Debug)]
pub struct Instance {
    pub world_from_object: Mat4,
    pub object_from_world: Mat4,
    pub normal_matrix: Mat3,
    pub mesh: Arc<TraceMesh>,
    pub material: u32,
    /// The mesh's bounds in world space.
    pub world_bounds: Aabb,
    /// False for a `NotShadowCaster`: `occluded` (the shadow rays) passes it.
    pub casts_shadows: bool,
}

impl Instance {
    pub fn new(mesh: Arc<TraceMesh>, world_from_object: Mat4, material: u32) -> Instance {
        Instance {
            world_from_object,
            object_from_world: world_from_object.inverse(),
            normal_matrix: Mat3::from_mat4(world_from_object).inverse().transpose(),
            world_bounds: mesh.local_bounds().transformed(&world_from_object),
            mesh,
            material,
            casts_shadows: true,
        }
    }
}

/// The BVH over the instances' world boxes, and the scene's bounds.
pub(super) fn top_level(instances: &[Instance]) -> (Bvh, Aabb) {
    let world_bounds: Vec<Aabb> = instances.iter().map(|i| i.world_bounds).collect();
    let bounds = world_bounds.iter().fold(Aabb::EMPTY, |a, b| a.union(*b));
    (Bvh::build(&world_bounds, BvhBuild::Sah), bounds)
}

/// The closest hit of a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub instance: u32,
    pub prim: u32,
    pub b: [f32; 3],
}

/// Everything shading needs about a hit point, in world space.
#[derive(Clone, Copy, Debug)]
pub struct Interaction {
    pub p: Vec3,
    /// Bound on the absolute floating-point error of `p`, per axis.
    pub p_error: Vec3,
    /// Geometric normal (unit), on the front side of the surface.
    pub ng: Vec3,
    /// Interpolated shading normal (unit), on the same side as `ng`.
    pub ns: Vec3,
    /// Both uv sets (`mesh::uv_pair`): set 0 in xy, set 1 in zw.
    pub uv: Vec4,
    /// The world-space tangent and bitangent sign (`mesh::tangents`).
    pub tangent: Vec4,
    /// The vertex colour (white for a mesh without colours).
    pub color: Vec4,
    /// The point in its mesh's own frame, where solid textures are read.
    pub p_object: Vec3,
    pub material: u32,
    pub instance: u32,
    pub prim: u32,
}

#[derive(Debug, Default)]
pub struct TraceScene {
    pub instances: Vec<Instance>,
    pub tlas: Bvh,
    pub materials: Vec<Material>,
    /// The textures materials read (a copy of the asset store; texels are shared, not copied).
    pub textures: Assets<Texture>,
    pub lights: LightSet,
    pub bounds: Aabb,
}

impl TraceScene {
    /// A scene of one mesh instance and nothing else (benchmarks and tests).
    pub fn single_mesh(mesh: Arc<TraceMesh>, world_from_object: Mat4, material: Material) -> TraceScene {
        TraceScene::of_meshes(vec![(mesh, world_from_object)], material)
    }

    /// A scene of mesh instances sharing one material, without lights (benchmarks and tests).
    pub fn of_meshes(meshes: Vec<(Arc<TraceMesh>, Mat4)>, material: Material) -> TraceScene {
        let instances: Vec<Instance> = meshes.into_iter().map(|(mesh, m)| Instance::new(mesh, m, 0)).collect();
        let (tlas, bounds) = top_level(&instances);
        TraceScene { tlas, instances, materials: vec![material], bounds, ..TraceScene::default() }
    }

    /// The closest hit along the ray with t in (0, t_max).
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        // One instance needs no top level: its own tree's root boxes cull as tightly.
        if self.instances.len() == 1 {
            return self.intersect_instance(0, ray, t_max);
        }
        let mut best: Option<Hit> = None;
        let inv_dir = safe_recip(ray.dir);
        self.tlas.traverse(ray.origin, inv_dir, t_max, |_, leaf, t_max| {
            // Entering an instance costs a ray transform and a walk of its tree, so a leaf's
            // instances are entered only where the ray crosses their boxes, nearest first, and
            // skipped once a hit nearer than the box is known.
            let mut entries = [(0f32, 0u32); MAX_LEAF_PRIMITIVES];
            let mut n = 0;
            for &i in leaf {
                if let Some(entry) = self.enters_instance(i, ray.origin, inv_dir, t_max) {
                    entries[n] = (entry, i);
                    n += 1;
                }
            }
            entries[..n].sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let mut t_max = t_max;
            for &(entry, i) in &entries[..n] {
                // Widened as the slab test's far bound: a hit on a flat box's face may come out
                // a rounding error nearer than the box's computed entry.
                if entry > t_max * (1.0 + 2.0 * gamma(3)) {
                    break;
                }
                if let Some(h) = self.intersect_instance(i, ray, t_max) {
                    t_max = h.t;
                    best = Some(h);
                }
            }
            t_max
        });
        best
    }

    /// Where the ray enters instance `index`'s world box before t_max, if it does.
    fn enters_instance(&self, index: u32, origin: Vec3, inv_dir: Vec3, t_max: f32) -> Option<f32> {
        let b = &self.instances[index as usize].world_bounds;
        intersect_aabb(origin.into(), inv_dir.into(), b.min.into(), b.max.into(), t_max)
    }

    /// Whether anything that casts shadows blocks the ray before t_max (any hit; stops at the
    /// first): the shadow rays' test.
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        if self.instances.len() == 1 {
            return self.instances[0].casts_shadows && self.hit_in_instance(0, ray, t_max, true).is_some();
        }
        let mut blocked = false;
        let inv_dir = safe_recip(ray.dir);
        self.tlas.traverse_farthest_first(ray.origin, inv_dir, t_max, |_, leaf, t| {
            let blocks = |&i: &u32| {
                self.instances[i as usize].casts_shadows
                    && self.enters_instance(i, ray.origin, inv_dir, t).is_some()
                    && self.hit_in_instance(i, ray, t, true).is_some()
            };
            if leaf.iter().any(blocks) {
                blocked = true;
                return -1.0; // Every remaining box test fails: traversal ends.
            }
            t
        });
        blocked
    }

    /// The closest hit in one instance.
    fn intersect_instance(&self, index: u32, ray: &Ray, t_max: f32) -> Option<Hit> {
        let mesh = &self.instances[index as usize].mesh;
        self.hit_in_instance(index, ray, t_max, false).map(|h| Hit {
            t: h.t,
            instance: index,
            prim: if mesh.sphere.is_some() { 0 } else { mesh.bvh.order[h.slot] },
            b: h.b,
        })
    }

    /// The closest hit in one instance, or with `any_hit` the first one found, before its
    /// primitive id is looked up (only the final hit of a closest-hit query needs it).
    fn hit_in_instance(&self, index: u32, ray: &Ray, t_max: f32, any_hit: bool) -> Option<SlotHit> {
        let inst = &self.instances[index as usize];
        let local = Ray {
            origin: inst.object_from_world.transform_point3(ray.origin),
            dir: inst.object_from_world.transform_vector3(ray.dir),
        };
        let material = &self.materials[inst.material as usize];
        let cutout = material.has_cutout();
        if let Some(s) = inst.mesh.sphere {
            // Past a cut root, the other root (at most two: each try starts after the last).
            let mut t_min = 0.0;
            loop {
                let t = intersect_sphere(&local, s.center, s.radius, t_min, t_max)?;
                let cut = cutout && {
                    let uv = sphere_uv((local.origin + local.dir * t - s.center) / s.radius);
                    let u = blend_threshold(local.origin, local.dir, 0);
                    material.is_cut_by(&self.textures, Vec4::new(uv.x, uv.y, uv.x, uv.y), Vec4::ONE, u)
                };
                if !cut {
                    return Some(SlotHit { t, slot: 0, b: [0.0; 3] });
                }
                t_min = t;
            }
        }
        let shear = RayShear::new(local.dir);
        let packet_ray = shear.packet_ray(&local);
        let mut best = None;
        let mesh = &inst.mesh;
        let packets = &mesh.leaf_packets[..];
        let test_leaf = |first: usize, leaf: &[u32], t_max: f32| {
            let mut t_max = t_max;
            // The leaf's packets (leaves start on a packet); padding lanes of the last one are
            // left out of its test (they would defeat its early exit). Lanes are taken in index
            // order with t_max lowered after each hit, as a scalar loop over the triangles
            // would, so results are the same bits.
            let leaf_packets = &packets[first / PACKET_LANES..(first + leaf.len()).div_ceil(PACKET_LANES)];
            for (k, packet) in leaf_packets.iter().enumerate() {
                let in_leaf = (1u32 << (leaf.len() - PACKET_LANES * k).min(PACKET_LANES)) - 1;
                let tested = packet_ray.intersect(packet, t_max, in_leaf);
                let mut lanes = tested.hits | tested.undecided | tested.near;
                while lanes != 0 {
                    let lane = lanes.trailing_zeros() as usize;
                    lanes &= lanes - 1;
                    let hit = if tested.undecided & (1 << lane) != 0 {
                        intersect_triangle(&local, &shear, packet.triangle(lane), t_max)
                    } else if tested.near & (1 << lane) != 0 {
                        tested.near_hit(lane, t_max, &local, packet.triangle(lane))
                    } else {
                        tested.within(lane, t_max)
                    };
                    let slot = first + PACKET_LANES * k + lane;
                    // The any-hit test: a hit where the surface is cut is no hit.
                    let hit = hit
                        .filter(|h| !cutout || !self.cuts(mesh, mesh.bvh.order[slot] as usize, h.b, material, &local));
                    if let Some(h) = hit {
                        t_max = h.t;
                        best = Some(SlotHit { t: h.t, slot, b: h.b });
                        if any_hit {
                            return -1.0;
                        }
                    }
                }
            }
            t_max
        };
        let inv_dir = safe_recip(local.dir);
        if any_hit {
            mesh.bvh.traverse_farthest_first(local.origin, inv_dir, t_max, test_leaf);
        } else {
            mesh.bvh.traverse(local.origin, inv_dir, t_max, test_leaf);
        }
        best
    }

    /// Whether `material`'s cut-out removes the surface of triangle `prim` of `mesh` at
    /// barycentrics `b` for the ray `local` (in the mesh's frame: its threshold for blending).
    fn cuts(&self, mesh: &TraceMesh, prim: usize, b: [f32; 3], material: &Material, local: &Ray) -> bool {
        let (uv, color) = mesh.uv_and_color(prim, b);
        material.is_cut_by(&self.textures, uv, color, blend_threshold(local.origin, local.dir, prim as u32))
    }

    /// The hit's material, its textures (if any) read at the hit's footprint; a normal map
    /// (`math::mapped_normal`) or a bump map (`math::bumped_normal`) bends the hit's shading
    /// normal.
    pub fn material_at(&self, si: &mut Interaction, footprint: &FootprintModel) -> Cow<'_, Material> {
        let material = &self.materials[si.material as usize];
        // The footprint costs two ray-plane intersections: only textured materials need it.
        if !material.is_textured() {
            return material.at(&self.textures, &SurfaceUv { color: si.color, ..SurfaceUv::default() });
        }
        let at = footprint.surface_uv(self, si);
        if let Some(mapped) = material.normal_at(&self.textures, &at) {
            si.ns = mapped_normal(si.ns, si.tangent, si.ng, mapped);
        }
        if let Some((set, g)) = material.height_gradient(&self.textures, &at) {
            si.ns = bumped_normal(si.ns, si.ng, self.surface_gradient(si, set, g));
        }
        material.at(&self.textures, &at)
    }

    /// The radiance a light sample carries: its own, or for a textured emitter the emission
    /// read at the sampled point (`Material::emission_at`).
    pub fn light_radiance(&self, sample: &LightSample) -> Vec3 {
        match sample.emission {
            None => sample.radiance,
            Some((material, uv)) => self.materials[material as usize].emission_at(&self.textures, uv),
        }
    }

    /// How the hit's uvs (both sets) change when its point moves by `dp` (world, along the
    /// surface): on a triangle, dp written in its edges e₁, e₂ (least squares, the 2×2 normal
    /// equations) moves uv by the same combination of its uv edges; on an analytic sphere, the
    /// derivative of `sphere_uv`. Zero for degenerate triangles and at the sphere's poles, where
    /// uv has none.
    pub fn uv_differential(&self, si: &Interaction, dp: Vec3) -> Vec4 {
        let inst = &self.instances[si.instance as usize];
        let mesh = &inst.mesh;
        if let Some(s) = mesh.sphere {
            let n = (inst.object_from_world.transform_point3(si.p) - s.center) / s.radius;
            let dn = inst.object_from_world.transform_vector3(dp) / s.radius;
            let around = n.x * n.x + n.z * n.z;
            if around < 1e-12 {
                return Vec4::ZERO;
            }
            // u = atan2(−n.z, n.x)/2π and v = acos(n.y)/π, differentiated.
            let du = (n.z * dn.x - n.x * dn.z) / (around * std::f32::consts::TAU);
            let dv = -dn.y / (around.sqrt() * std::f32::consts::PI);
            return Vec4::new(du, dv, du, dv);
        }
        let ([e1, e2], [d1, d2]) = self.hit_edges(si);
        let Some([g1, g2]) = dual_basis(e1, e2) else { return Vec4::ZERO };
        d1 * g1.dot(dp) + d2 * g2.dot(dp)
    }

    /// A triangle hit's edges from its first corner placed in the world (as footprint.wgsl
    /// does), and the uv pairs' differences along them.
    fn hit_edges(&self, si: &Interaction) -> ([Vec3; 2], [Vec4; 2]) {
        let inst = &self.instances[si.instance as usize];
        let mesh = &inst.mesh;
        let tri = mesh.triangles[si.prim as usize];
        let [p0, p1, p2] = tri.map(|i| mesh.positions[i as usize]);
        let [t0, t1, t2] = tri.map(|i| mesh.uv_pair(i as usize));
        let m = &inst.world_from_object;
        ([m.transform_vector3(p1 - p0), m.transform_vector3(p2 - p0)], [t1 - t0, t2 - t0])
    }

    /// The world gradient along the surface of a function whose gradient in the hit's uv set
    /// `set` is `g` (a bump map's displacement, `Material::height_gradient`). On a triangle,
    /// `math::plane_gradient` of its change along the edges, as the CPU rasterizer takes it; on
    /// an analytic sphere, its change along each world axis through `uv_differential` (the
    /// part along the normal, which a sphere's differential does not remove, `bumped_normal`
    /// does).
    pub fn surface_gradient(&self, si: &Interaction, set: UvSet, g: Vec2) -> Vec3 {
        if self.instances[si.instance as usize].mesh.sphere.is_some() {
            let along = |axis: Vec3| g.dot(set.of(self.uv_differential(si, axis)));
            return Vec3::new(along(Vec3::X), along(Vec3::Y), along(Vec3::Z));
        }
        let ([e1, e2], [d1, d2]) = self.hit_edges(si);
        plane_gradient(e1, e2, g.dot(set.of(d1)), g.dot(set.of(d2)))
    }

    /// The surface at a hit, with world-space error bounds for spawning rays.
    pub fn interaction(&self, ray: &Ray, hit: &Hit) -> Interaction {
        let inst = &self.instances[hit.instance as usize];
        let m = &inst.world_from_object;
        let (p_obj, err_obj, n_obj, ns_obj, uv, t_obj, color) = match inst.mesh.sphere {
            Some(s) => {
                let local = Ray {
                    origin: inst.object_from_world.transform_point3(ray.origin),
                    dir: inst.object_from_world.transform_vector3(ray.dir),
                };
                let (p, err) = sphere_point(&local, hit.t, s.center, s.radius);
                let n = (p - s.center) / s.radius;
                let uv = sphere_uv(n);
                // An analytic sphere's two uv sets are its one parameterization, and its tangent
                // runs along +u (∂n/∂φ ∝ (n.z, 0, −n.x)), the bitangent up the image (w = 1).
                let t = Vec3::new(n.z, 0.0, -n.x).normalize_or(Vec3::X).extend(1.0);
                (p, err, n, n, Vec4::new(uv.x, uv.y, uv.x, uv.y), t, Vec4::ONE)
            }
            None => {
                let mesh = &inst.mesh;
                let tri = mesh.triangles[hit.prim as usize];
                let p = tri.map(|i| mesh.positions[i as usize]);
                let b = hit.b;
                let point = b[0] * p[0] + b[1] * p[1] + b[2] * p[2];
                // pbrt-v4 §6.8.6: barycentric reconstruction error.
                let err = gamma(7) * ((b[0] * p[0]).abs() + (b[1] * p[1]).abs() + (b[2] * p[2]).abs());
                let n = (p[1] - p[0]).cross(p[2] - p[0]);
                let ns = b[0] * mesh.normals[tri[0] as usize]
                    + b[1] * mesh.normals[tri[1] as usize]
                    + b[2] * mesh.normals[tri[2] as usize];
                let (uv, color) = mesh.uv_and_color(hit.prim as usize, b);
                let t = &mesh.tangents;
                let t = b[0] * t[tri[0] as usize] + b[1] * t[tri[1] as usize] + b[2] * t[tri[2] as usize];
                (point, err, n, ns, uv, t, color)
            }
        };
        let p = m.transform_point3(p_obj);
        let p_error = transform_error(m, p_obj, err_obj);
        let ng = (inst.normal_matrix * n_obj).normalize_or_zero();
        let ns = (inst.normal_matrix * ns_obj).try_normalize().unwrap_or(ng);
        // Shading normals point to the geometric normal's side.
        let ns = if ns.dot(ng) < 0.0 { -ns } else { ns };
        // A tangent runs along the surface (it transforms as the mesh's edges do); a mirroring
        // placement turns the bitangent around, which the sign turns back.
        let handedness = if m.determinant() < 0.0 { -1.0 } else { 1.0 };
        let tangent = m.transform_vector3(t_obj.truncate()).normalize_or_zero().extend(t_obj.w * handedness);
        Interaction {
            p,
            p_error,
            ng,
            ns,
            uv,
            tangent,
            color,
            p_object: p_obj,
            material: inst.material,
            instance: hit.instance,
            prim: hit.prim,
        }
    }
}

/// The uv of the unit-sphere direction `n`, as `mesh::sphere` lays it out: u = φ/2π with φ
/// from +x towards −z in [0, 2π), v = θ/π from the +y pole.
pub fn sphere_uv(n: Vec3) -> Vec2 {
    let phi = (-n.z).atan2(n.x).rem_euclid(std::f32::consts::TAU);
    Vec2::new(phi / std::f32::consts::TAU, n.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::intersect::offset_origin;
    use candela_engine::sampling::warp::square_to_uniform_sphere;
    use candela_engine::sampling::{hash_key, unit_float};

    /// A closed icosphere with shared vertices, each pushed in or out radially by up to 10%.
    fn perturbed_sphere(levels: u32) -> Mesh {
        let sphere = candela_engine::mesh::icosphere(1.0, levels);
        let v = sphere
            .positions()
            .iter()
            .enumerate()
            .map(|(i, p)| *p * (0.9 + 0.2 * unit_float(hash_key(3, i as u64, 0, 0))))
            .collect();
        Mesh::new(v, None, None, sphere.triangles().to_vec()).unwrap()
    }

    /// The analytic sphere's uv is the tessellated one's: every vertex away from the seam and the
    /// poles (where u is any value) reads its own uv (1e-5: f32 trigonometry).
    #[test]
    fn the_analytic_sphere_has_the_meshs_uv() {
        let mesh = candela_engine::mesh::sphere(Vec3::ZERO, 1.0, 3);
        for (n, uv) in mesh.normals().iter().zip(mesh.uvs()) {
            if uv.x == 0.0 || uv.x == 1.0 || uv.y == 0.0 || uv.y == 1.0 {
                continue;
            }
            assert!(sphere_uv(*n).abs_diff_eq(*uv, 1e-5), "{n}: {} vs {uv}", sphere_uv(*n));
        }
    }

    #[test]
    fn the_top_level_finds_the_same_hits_as_testing_every_instance() {
        // Overlapping cubes and spheres in random poses: closest hits across instances must not
        // depend on the order boxes are entered or on boxes skipped beyond a hit.
        let cube = Arc::new(TraceMesh::new(&candela_engine::mesh::cube(), BvhBuild::Sah));
        let ball = Arc::new(TraceMesh::new(&candela_engine::mesh::sphere(Vec3::ZERO, 1.0, 2), BvhBuild::Sah));
        let r = |i: u64, d: u64| unit_float(hash_key(11, i, 0, d));
        let meshes = (0..60)
            .map(|i| {
                let position = Vec3::new(r(i, 0), r(i, 1), r(i, 2)) * 10.0 - 5.0;
                let rotation = glam::Quat::from_axis_angle(
                    square_to_uniform_sphere(glam::Vec2::new(r(i, 3), r(i, 4))),
                    r(i, 5) * 6.0,
                );
                let scale = Vec3::new(r(i, 6), r(i, 7), r(i, 8)) * 1.5 + 0.05;
                let mesh = if i % 3 == 0 { ball.clone() } else { cube.clone() };
                (mesh, Mat4::from_scale_rotation_translation(scale, rotation, position))
            })
            .collect();
        let material = Material::reflective(candela_engine::material::Surface::Black, false, Default::default());
        let scene = TraceScene::of_meshes(meshes, material);
        let mut hits = 0;
        for i in 0..3000u64 {
            let origin = Vec3::new(r(i, 20), r(i, 21), r(i, 22)) * 16.0 - 8.0;
            // Every other ray is aimed at an instance's centre, so most of those hit.
            let dir = if i % 2 == 0 {
                square_to_uniform_sphere(glam::Vec2::new(r(i, 23), r(i, 24)))
            } else {
                (scene.instances[(i % 60) as usize].world_from_object.w_axis.truncate() - origin).normalize()
            };
            let ray = Ray { origin, dir };
            let brute = (0..scene.instances.len() as u32)
                .filter_map(|k| scene.intersect_instance(k, &ray, f32::INFINITY))
                .min_by(|a, b| a.t.total_cmp(&b.t));
            let found = scene.intersect(&ray, f32::INFINITY);
            assert_eq!(found.map(|h| h.t), brute.map(|h| h.t), "ray {i}");
            hits += found.is_some() as u32;
            let t = brute.map_or(20.0, |h| h.t * 1.001);
            assert_eq!(scene.occluded(&ray, t), brute.is_some(), "ray {i}");
        }
        assert!(hits > 1500, "{hits} rays hit something");
    }

    fn scene_of(mesh: &Mesh, world_from_object: Mat4) -> TraceScene {
        let material = Material::reflective(candela_engine::material::Surface::Black, false, Default::default());
        TraceScene::single_mesh(Arc::new(TraceMesh::new(mesh, BvhBuild::Sah)), world_from_object, material)
    }

    #[test]
    fn rays_from_inside_a_closed_perturbed_mesh_always_hit_even_at_vertices_and_edges() {
        let mesh = perturbed_sphere(4);
        let scene = scene_of(&mesh, Mat4::IDENTITY);
        let origin = Vec3::new(0.013, -0.021, 0.017);
        let mut targets: Vec<Vec3> = mesh.positions().to_vec();
        for t in mesh.triangles() {
            for k in 0..3 {
                targets.push(0.5 * (mesh.positions()[t[k] as usize] + mesh.positions()[t[(k + 1) % 3] as usize]));
            }
        }
        let random = 100_000 - targets.len().min(100_000);
        let mut misses = 0;
        let dirs = targets.iter().map(|&p| p - origin).chain((0..random as u64).map(|i| {
            square_to_uniform_sphere(glam::Vec2::new(
                unit_float(hash_key(8, i, 0, 0)),
                unit_float(hash_key(8, i, 0, 1)),
            ))
        }));
        let mut total = 0;
        for d in dirs {
            total += 1;
            if scene.intersect(&Ray { origin, dir: d }, f32::INFINITY).is_none() {
                misses += 1;
            }
        }
        assert!(total >= 100_000);
        assert_eq!(misses, 0, "{misses} of {total} rays escaped a closed mesh");
    }

    #[test]
    fn rays_leaving_a_surface_never_hit_it_again_far_away_or_tiny() {
        let mesh = candela_engine::mesh::quad();
        for m in
            [Mat4::from_translation(Vec3::new(1e5, -1e5, 1e5)), Mat4::from_scale(Vec3::splat(1e-4)), Mat4::IDENTITY]
        {
            let scene = scene_of(&mesh, m);
            let centre = m.transform_point3(Vec3::ZERO);
            let scale = m.transform_vector3(Vec3::X).length();
            let mut self_hits = 0;
            for i in 0..10_000u64 {
                let r = |d| unit_float(hash_key(2, i, 0, d));
                // A camera ray from above hits the quad somewhere …
                let target = centre + scale * Vec3::new(1.8 * r(0) - 0.9, 1.8 * r(1) - 0.9, 0.0);
                let origin = target + scale * Vec3::new(0.3, -0.2, 1.0);
                let ray = Ray { origin, dir: target - origin };
                let hit = scene.intersect(&ray, f32::INFINITY).expect("the quad is hit");
                let si = scene.interaction(&ray, &hit);
                // … and a ray leaving it upwards in a random direction must not hit it.
                let mut w = square_to_uniform_sphere(glam::Vec2::new(r(2), r(3)));
                if w.z < 0.0 {
                    w.z = -w.z;
                }
                let leave = Ray { origin: offset_origin(si.p, si.p_error, si.ng, w), dir: w };
                if scene.intersect(&leave, f32::INFINITY).is_some() {
                    self_hits += 1;
                }
            }
            assert_eq!(self_hits, 0, "transform {m}");
        }
    }

    /// Paths bouncing inside a closed box (as seen by a camera inside it, off its centre so no
    /// coordinate is round) never leave it, however close to a corner they bounce. Before the
    /// exact test of t's sign (`intersect::ahead_of_origin`), 4 bounces in 2·10⁶ left within
    /// micrometres of an edge: the next wall's hit was nearer than pbrt's bound on t's error.
    #[test]
    fn bounces_off_the_inside_of_a_closed_box_never_leave_it() {
        let cube = candela_engine::mesh::cube();
        for (scale, shift) in
            [(1.0f32, Vec3::new(-0.1, -0.05, -0.2)), (1e-4, Vec3::new(3e-6, 0.0, -1e-5)), (1e4, Vec3::ZERO)]
        {
            let m = Mat4::from_translation(shift) * Mat4::from_scale(Vec3::splat(scale));
            let scene = scene_of(&cube, m);
            let mut escapes = 0;
            for i in 0..300_000u64 {
                let r = |d| unit_float(hash_key(9, i, 0, d));
                let inside = Vec3::new(1.8 * r(0) - 0.9, 1.8 * r(1) - 0.9, 1.8 * r(2) - 0.9);
                let ray = Ray {
                    origin: m.transform_point3(inside),
                    dir: square_to_uniform_sphere(glam::Vec2::new(r(3), r(4))),
                };
                let hit = scene.intersect(&ray, f32::INFINITY).expect("a wall all around");
                let si = scene.interaction(&ray, &hit);
                let inward = if si.ng.dot(ray.dir) < 0.0 { si.ng } else { -si.ng };
                let mut w = square_to_uniform_sphere(glam::Vec2::new(r(5), r(6)));
                if w.dot(inward) < 0.0 {
                    w = -w;
                }
                let bounce = Ray { origin: offset_origin(si.p, si.p_error, inward, w), dir: w };
                if scene.intersect(&bounce, f32::INFINITY).is_none() {
                    escapes += 1;
                }
            }
            assert_eq!(escapes, 0, "scale {scale}");
        }
    }

    #[test]
    fn degenerate_triangles_never_hit_and_never_give_nan() {
        let p = vec![Vec3::ZERO, Vec3::X, 2.0 * Vec3::X, Vec3::Y];
        let mesh = Mesh::new(p, Some(vec![Vec3::Z; 4]), None, vec![[0, 1, 2], [1, 1, 3]]).unwrap();
        let scene = scene_of(&mesh, Mat4::IDENTITY);
        for i in 0..1000u64 {
            let r = |d| unit_float(hash_key(6, i, 0, d));
            let origin = Vec3::new(2.0 * r(0), 2.0 * r(1) - 1.0, 2.0 * r(2) - 1.0);
            let dir = square_to_uniform_sphere(glam::Vec2::new(r(3), r(4)));
            assert!(scene.intersect(&Ray { origin, dir }, f32::INFINITY).is_none());
        }
    }
}
