//! The traced scene flattened for the GPU (`traverse.wgsl`, `light_sampling.wgsl`): every
//! mesh's binary BVH (the tree as built, before the CPU collapses it to 8-wide nodes, which are
//! no GPU format) and then the top level over the instances, in one node array — the meshes'
//! part first, so a scene whose instances moved (a camera move: the scene is in render space)
//! rewrites only the top level's nodes after them; the leaves' triangles (positions only, what
//! the walk reads) in leaf order; instances, each with where its mesh's triangles start in the
//! engine's vertex pool, from which a hit reads its normals and uvs; the light table with its
//! alias bins; and the lookups (top-level leaf order, emitter light indices). Records are
//! written value by value (`GpuBytes`), their sizes checked against naga's layout in a test.

use std::collections::HashMap;
use std::sync::Arc;

use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::light::gpu::{NO_SHADOW, write_emissive_triangle, write_punctual};
use candela_engine::mesh::gpu::MeshSlice;
use candela_engine::texture::gpu::TextureLayout;
use glam::{Vec3, Vec4};

use super::super::bvh::{Bvh, MAX_DEPTH, PADDING};
use super::super::lights::Light;
use super::super::scene::{TraceMesh, TraceScene};

pub const GPU_NODE_SIZE: usize = 32;
pub const GPU_LEAF_TRIANGLE_SIZE: usize = 48;
pub const GPU_INSTANCE_SIZE: usize = 256;
pub const GPU_LIGHT_SIZE: usize = 160;
/// `NONE` in the shaders.
pub const NONE: u32 = u32::MAX;

/// The scene's buffers' contents, ready to upload.
#[derive(Debug, Default)]
pub struct GpuScene {
    /// The meshes' nodes (`geometry_nodes` of them), then the top level's.
    pub nodes: GpuBytes,
    pub geometry_nodes: u32,
    /// The meshes in the order their nodes and leaf triangles are laid out (by address): the
    /// geometry is the same as another flattening's when this list is.
    pub meshes: Vec<usize>,
    pub triangles: GpuBytes,
    pub instances: GpuBytes,
    pub lookup: GpuBytes,
    pub lights: GpuBytes,
    /// The environment map's table (`EnvironmentMap::gpu_table`); four zero words without one.
    pub environment_table: GpuBytes,
    pub tlas_root: u32,
    pub instance_count: u32,
    pub light_count: u32,
    pub environment: u32,
}

impl GpuScene {
    /// Flattens `scene`, whose meshes lie in the vertex pool at `slices` (by the mesh's
    /// address; spheres need none); an error names what the GPU walk could not hold (a tree
    /// deeper than its stack, which the builder's cap rules out). An environment map's image is
    /// read from the texture pool laid out as `textures`.
    pub fn new(
        scene: &TraceScene,
        slices: &HashMap<usize, MeshSlice>,
        textures: &TextureLayout,
    ) -> Result<GpuScene, String> {
        let mut out = GpuScene { environment: NONE, ..GpuScene::default() };
        let (mut node_count, mut slot_count) = (0u32, 0u32);
        let mut roots: HashMap<*const TraceMesh, u32> = HashMap::new();
        let mut lookup: Vec<u32> = Vec::new();

        // The top level's leaves index `lookup`, which starts with its order.
        lookup.extend(scene.tlas.order.iter().map(|&i| if i == PADDING { NONE } else { i }));
        // Each emitting instance's triangles' light indices, NONE where not drawn.
        let mut emitters: HashMap<u32, Vec<(u32, u32)>> = HashMap::new();
        for ((instance, prim), light) in scene.lights.emitter_lights() {
            emitters.entry(instance).or_default().push((prim, light));
        }
        for (index, inst) in scene.instances.iter().enumerate() {
            let mesh = &inst.mesh;
            let root = if mesh.sphere.is_some() || mesh.bvh.nodes.is_empty() {
                NONE
            } else {
                match roots.get(&Arc::as_ptr(mesh)) {
                    Some(&root) => root,
                    None => {
                        check_depth(&mesh.bvh, "a mesh")?;
                        let root = node_count;
                        node_count += write_nodes(&mut out.nodes, &mesh.bvh, node_count, slot_count);
                        slot_count += write_leaf_triangles(&mut out.triangles, mesh);
                        roots.insert(Arc::as_ptr(mesh), root);
                        out.meshes.push(Arc::as_ptr(mesh) as usize);
                        root
                    }
                }
            };
            let emitter_base = match emitters.get(&(index as u32)) {
                Some(list) => {
                    let base = lookup.len();
                    let prims = if mesh.sphere.is_some() { 1 } else { mesh.triangles.len() };
                    lookup.resize(base + prims, NONE);
                    for &(prim, light) in list {
                        lookup[base + prim as usize] = light;
                    }
                    base as u32
                }
                None => NONE,
            };
            let o = &mut out.instances;
            o.mat4(&inst.world_from_object).mat4(&inst.object_from_world);
            for column in inst.normal_matrix.to_cols_array_2d() {
                o.f32s(&column).f32s(&[0.0]);
            }
            let sphere = mesh.sphere.map_or([0.0; 4], |s| [s.center.x, s.center.y, s.center.z, s.radius]);
            o.u32s(&[root, inst.material, emitter_base, mesh.sphere.is_some() as u32]);
            o.f32s(&sphere);
            o.f32s(&xyz0(inst.world_bounds.min)).f32s(&xyz0(inst.world_bounds.max));
            let first_triangle = slices.get(&(Arc::as_ptr(mesh) as usize)).map_or(0, |s| s.first_triangle);
            o.u32s(&[first_triangle, inst.casts_shadows as u32, 0, 0]);
        }
        out.geometry_nodes = node_count;
        if !scene.tlas.nodes.is_empty() {
            check_depth(&scene.tlas, "the top level")?;
            out.tlas_root = node_count;
            write_nodes(&mut out.nodes, &scene.tlas, node_count, 0);
        }
        out.instance_count = scene.instances.len() as u32;
        out.lookup.u32s(&lookup);
        if let Some(table) = scene.lights.table() {
            for (i, light) in scene.lights.lights.iter().enumerate() {
                write_light(&mut out.lights, light, table.bin(i));
            }
            out.light_count = scene.lights.lights.len() as u32;
        }
        out.environment = scene.lights.environment_index().unwrap_or(NONE);
        out.environment_table = match out.environment {
            NONE => GpuBytes::new(),
            index => match &scene.lights.lights[index as usize] {
                Light::EnvironmentMap(placed) => {
                    let texture = placed.texture.ok_or("an environment map that is not a texture asset")?;
                    placed.map.gpu_table(placed.world_from_map, textures.of(texture).0)
                }
                _ => GpuBytes::new(),
            },
        };
        if out.environment_table.is_empty() {
            out.environment_table.u32s(&[0; 4]);
        }
        Ok(out)
    }

    /// Bytes of the meshes' part: their nodes and leaf triangles.
    pub fn geometry_bytes(&self) -> usize {
        self.geometry_nodes as usize * GPU_NODE_SIZE + self.triangles.len()
    }

    /// Bytes to upload in all.
    pub fn bytes(&self) -> usize {
        [&self.nodes, &self.triangles, &self.instances, &self.lookup, &self.lights, &self.environment_table]
            .iter()
            .map(|b| b.len())
            .sum()
    }
}

fn check_depth(bvh: &Bvh, what: &str) -> Result<(), String> {
    let depth = bvh.depth();
    if depth > MAX_DEPTH {
        return Err(format!("{what}'s BVH is {depth} levels deep, past the GPU walk's stack of {MAX_DEPTH}"));
    }
    Ok(())
}

fn xyz0(v: Vec3) -> [f32; 4] {
    [v.x, v.y, v.z, 0.0]
}

/// Appends `bvh`'s nodes with interior offsets moved by `node_base` and leaf offsets by
/// `slot_base`; returns how many.
fn write_nodes(out: &mut GpuBytes, bvh: &Bvh, node_base: u32, slot_base: u32) -> u32 {
    for n in &bvh.nodes {
        let offset = if n.count > 0 { n.offset + slot_base } else { n.offset + node_base };
        out.f32s(&n.min.to_array()).u32s(&[offset]);
        out.f32s(&n.max.to_array()).u32s(&[n.count as u32 | (n.axis as u32) << 16]);
    }
    bvh.nodes.len() as u32
}

/// Appends one `LeafTriangle` per entry of the mesh's leaf order (padding as zeros, which no
/// leaf's count reaches); returns how many.
fn write_leaf_triangles(out: &mut GpuBytes, mesh: &TraceMesh) -> u32 {
    for &t in &mesh.bvh.order {
        if t == PADDING {
            out.f32s(&[0.0; 12]);
            continue;
        }
        let tri = mesh.triangles[t as usize];
        for (k, &v) in tri.iter().enumerate() {
            // v0.w carries the triangle's index in its mesh, as bits.
            out.f32s(&mesh.positions[v as usize].to_array()).u32s(&[if k == 0 { t } else { 0 }]);
        }
    }
    mesh.bvh.order.len() as u32
}

/// Appends one `TraceLight` with its alias bin (keep probability, alias, pmf): a header, the
/// bin, then five slots holding the raster's own record for triangles and punctual lights
/// (`write_emissive_triangle`, `write_punctual`), so both passes read lights one way, then a
/// textured emitter's corner uvs.
pub fn write_light(out: &mut GpuBytes, light: &Light, (keep, alias, pmf): (f32, u32, f32)) {
    let (kind, area, texture) = match light {
        Light::Triangle { area, texture, .. } => (0, *area, *texture),
        Light::Sphere { .. } => (1, 0.0, None),
        Light::Punctual(_) => (2, 0.0, None),
        Light::Environment { .. } => (3, 0.0, None),
        Light::EnvironmentMap(_) => (4, 0.0, None),
    };
    out.u32s(&[kind, texture.map_or(NONE, |t| t.material), alias, 0]);
    out.f32s(&[keep, pmf, area, 0.0]);
    let start = out.len();
    match light {
        Light::Triangle { emitter, .. } => write_emissive_triangle(out, emitter),
        Light::Sphere { center, radius, radiance } => {
            out.f32s(&[center.x, center.y, center.z, *radius]).f32s(&[0.0; 8]).f32s(&xyz0(*radiance));
        }
        Light::Punctual(p) => write_punctual(out, p, NO_SHADOW, false),
        Light::Environment { radiance } => {
            out.f32s(&[0.0; 12]).f32s(&xyz0(*radiance));
        }
        Light::EnvironmentMap(placed) => {
            out.f32s(&[0.0; 12]).f32s(&xyz0(placed.map.mean_radiance()));
        }
    }
    debug_assert!(out.len() <= start + 80, "a light's slots overflow their 80 bytes");
    out.0.resize(start + 80, 0);
    for uv in texture.map_or([Vec4::ZERO; 3], |t| t.uvs) {
        out.f32s(&uv.to_array());
    }
}
