//! ECS → plain data for the tracer: per-mesh BVHs (built once per mesh asset and cached),
//! instances with their transforms and a top-level BVH over them (rebuilt when the scene
//! changed), materials, and lights. Past this file nothing knows about the World.

use std::collections::HashMap;
use std::sync::Arc;

use candela_engine::assets::Assets;
use candela_engine::components::{DirectionalLight, GlobalTransform, Mesh3d, MeshMaterial, PointLight, SpotLight};
use candela_engine::light::PunctualLight;
use candela_engine::material::Material;
use candela_engine::math::Aabb;
use candela_engine::mesh::{AnalyticSphere, Mesh};
use glam::{Mat3, Mat4, Vec2, Vec3};

use super::bvh::{Bvh, BvhBuild};
use super::intersect::{Ray, RayShear, gamma, intersect_sphere, intersect_triangle, sphere_point, transform_error};
use super::lights::{Light, LightSet};

/// A mesh in its own frame with its BVH, or an exact sphere.
#[derive(Debug)]
pub struct TraceMesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub triangles: Vec<[u32; 3]>,
    pub bvh: Bvh,
    pub sphere: Option<AnalyticSphere>,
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
        TraceMesh {
            positions: mesh.positions().to_vec(),
            normals: mesh.normals().to_vec(),
            uvs: mesh.uvs().to_vec(),
            triangles: mesh.triangles().to_vec(),
            bvh,
            sphere,
        }
    }

    fn triangle(&self, prim: u32) -> [Vec3; 3] {
        self.triangles[prim as usize].map(|i| self.positions[i as usize])
    }

    fn local_bounds(&self) -> Aabb {
        match self.sphere {
            Some(s) => Aabb { min: s.center - s.radius, max: s.center + s.radius },
            None => self.bvh.bounds(),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Instance {
    pub world_from_object: Mat4,
    pub object_from_world: Mat4,
    pub normal_matrix: Mat3,
    pub mesh: Arc<TraceMesh>,
    pub material: u32,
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
    pub uv: Vec2,
    pub material: u32,
    pub instance: u32,
    pub prim: u32,
}

#[derive(Debug, Default)]
pub struct TraceScene {
    pub instances: Vec<Instance>,
    pub tlas: Bvh,
    pub materials: Vec<Material>,
    pub lights: LightSet,
    pub bounds: Aabb,
}

/// Per-asset BLAS cache: meshes are immutable once loaded, so each is built once.
#[derive(bevy_ecs::resource::Resource, Debug, Default)]
pub struct BlasCache {
    pub meshes: HashMap<(usize, BvhBuild), Arc<TraceMesh>>,
    pub built_last_frame: usize,
}

#[derive(Debug)]
pub struct SceneInputs<'a> {
    pub drawables: Vec<(&'a Mesh3d, &'a MeshMaterial, &'a GlobalTransform)>,
    pub points: Vec<(&'a PointLight, &'a GlobalTransform)>,
    pub spots: Vec<(&'a SpotLight, &'a GlobalTransform)>,
    pub dirs: Vec<(&'a DirectionalLight, &'a GlobalTransform)>,
    pub meshes: &'a Assets<Mesh>,
    pub materials: &'a Assets<Material>,
    pub environment: Option<Vec3>,
}

impl TraceScene {
    pub fn extract(inputs: &SceneInputs, cache: &mut BlasCache, method: BvhBuild) -> TraceScene {
        cache.built_last_frame = 0;
        let mut instances = Vec::with_capacity(inputs.drawables.len());
        for (mesh, material, global) in &inputs.drawables {
            let key = (mesh.0.index(), method);
            let trace_mesh = match cache.meshes.get(&key) {
                Some(m) => m.clone(),
                None => {
                    cache.built_last_frame += 1;
                    let built = Arc::new(TraceMesh::new(inputs.meshes.get(mesh.0), method));
                    cache.meshes.insert(key, built.clone());
                    built
                }
            };
            let m = global.matrix();
            instances.push(Instance {
                world_from_object: m,
                object_from_world: m.inverse(),
                normal_matrix: Mat3::from_mat4(m).inverse().transpose(),
                mesh: trace_mesh,
                material: material.0.index() as u32,
            });
        }
        let world_bounds: Vec<Aabb> =
            instances.iter().map(|i| i.mesh.local_bounds().transformed(&i.world_from_object)).collect();
        let bounds = world_bounds.iter().fold(Aabb::EMPTY, |a, b| a.union(*b));
        let tlas = Bvh::build(&world_bounds, BvhBuild::Sah);
        let materials: Vec<Material> = inputs.materials.iter().map(|(_, m)| *m).collect();

        let mut lights = Vec::new();
        let mut emitters = HashMap::new();
        for (index, inst) in instances.iter().enumerate() {
            let material = &materials[inst.material as usize];
            if !material.is_emissive() {
                continue;
            }
            if let Some(sphere) = inst.mesh.sphere {
                // Cone sampling needs a true sphere: uniform scale only. A stretched emissive
                // sphere is still hit by BSDF rays (with pdf_light = 0, so MIS gives them full weight).
                let m = inst.world_from_object;
                let scales =
                    Vec3::new(m.x_axis.truncate().length(), m.y_axis.truncate().length(), m.z_axis.truncate().length());
                if (scales.max_element() - scales.min_element()).abs() <= 1e-5 * scales.max_element() {
                    emitters.insert((index as u32, 0), lights.len() as u32);
                    lights.push(Light::Sphere {
                        center: m.transform_point3(sphere.center),
                        radius: sphere.radius * scales.x,
                        radiance: material.emission,
                    });
                }
                continue;
            }
            for prim in 0..inst.mesh.triangles.len() as u32 {
                let p = inst.mesh.triangle(prim).map(|v| inst.world_from_object.transform_point3(v));
                let cross = (p[1] - p[0]).cross(p[2] - p[0]);
                let area = 0.5 * cross.length();
                if area <= 0.0 {
                    continue;
                }
                emitters.insert((index as u32, prim), lights.len() as u32);
                lights.push(Light::Triangle {
                    p,
                    normal: cross.normalize(),
                    area,
                    radiance: material.emission,
                    two_sided: material.two_sided,
                });
            }
        }
        for (l, g) in &inputs.points {
            lights.push(Light::Punctual(PunctualLight::Point { position: g.translation(), intensity: l.intensity }));
        }
        for (l, g) in &inputs.spots {
            lights.push(Light::Punctual(PunctualLight::Spot {
                position: g.translation(),
                direction: g.forward(),
                intensity: l.intensity,
                cos_inner: l.inner_angle.cos(),
                cos_outer: l.outer_angle.cos(),
            }));
        }
        for (l, g) in &inputs.dirs {
            lights
                .push(Light::Punctual(PunctualLight::Directional { direction: g.forward(), irradiance: l.irradiance }));
        }
        if let Some(radiance) = inputs.environment {
            lights.push(Light::Environment { radiance });
        }
        let lights = LightSet::new(lights, emitters, bounds);
        TraceScene { instances, tlas, materials, lights, bounds }
    }

    /// The closest hit along the ray with t in (0, t_max).
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        self.tlas.traverse(ray.origin, ray.dir, t_max, |leaf, t_max| {
            let mut t_max = t_max;
            for &i in leaf {
                if let Some(h) = self.intersect_instance(i, ray, t_max) {
                    t_max = h.t;
                    best = Some(h);
                }
            }
            t_max
        });
        best
    }

    /// Whether anything blocks the ray before t_max (any hit; stops at the first).
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        let mut blocked = false;
        self.tlas.traverse(ray.origin, ray.dir, t_max, |leaf, t| {
            if leaf.iter().any(|&i| self.intersect_instance(i, ray, t).is_some()) {
                blocked = true;
                return -1.0; // Every remaining box test fails: traversal ends.
            }
            t
        });
        blocked
    }

    fn intersect_instance(&self, index: u32, ray: &Ray, t_max: f32) -> Option<Hit> {
        let inst = &self.instances[index as usize];
        let local = Ray {
            origin: inst.object_from_world.transform_point3(ray.origin),
            dir: inst.object_from_world.transform_vector3(ray.dir),
        };
        if let Some(s) = inst.mesh.sphere {
            return intersect_sphere(&local, s.center, s.radius, 0.0, t_max).map(|t| Hit {
                t,
                instance: index,
                prim: 0,
                b: [0.0; 3],
            });
        }
        let shear = RayShear::new(local.dir);
        let mut best = None;
        let mesh = &inst.mesh;
        mesh.bvh.traverse(local.origin, local.dir, t_max, |leaf, t_max| {
            let mut t_max = t_max;
            for &prim in leaf {
                if let Some(h) = intersect_triangle(&local, &shear, mesh.triangle(prim), t_max) {
                    t_max = h.t;
                    best = Some(Hit { t: h.t, instance: index, prim, b: h.b });
                }
            }
            t_max
        });
        best
    }

    /// The surface at a hit, with world-space error bounds for spawning rays.
    pub fn interaction(&self, ray: &Ray, hit: &Hit) -> Interaction {
        let inst = &self.instances[hit.instance as usize];
        let m = &inst.world_from_object;
        let (p_obj, err_obj, n_obj, ns_obj, uv) = match inst.mesh.sphere {
            Some(s) => {
                let local = Ray {
                    origin: inst.object_from_world.transform_point3(ray.origin),
                    dir: inst.object_from_world.transform_vector3(ray.dir),
                };
                let (p, err) = sphere_point(&local, hit.t, s.center, s.radius);
                let n = (p - s.center) / s.radius;
                let uv = Vec2::new(
                    0.5 + n.z.atan2(n.x) / std::f32::consts::TAU,
                    n.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI,
                );
                (p, err, n, n, uv)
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
                let uv = b[0] * mesh.uvs[tri[0] as usize]
                    + b[1] * mesh.uvs[tri[1] as usize]
                    + b[2] * mesh.uvs[tri[2] as usize];
                (point, err, n, ns, uv)
            }
        };
        let p = m.transform_point3(p_obj);
        let p_error = transform_error(m, p_obj, err_obj);
        let ng = (inst.normal_matrix * n_obj).normalize_or_zero();
        let ns = (inst.normal_matrix * ns_obj).try_normalize().unwrap_or(ng);
        // Shading normals point to the geometric normal's side.
        let ns = if ns.dot(ng) < 0.0 { -ns } else { ns };
        Interaction { p, p_error, ng, ns, uv, material: inst.material, instance: hit.instance, prim: hit.prim }
    }
}
