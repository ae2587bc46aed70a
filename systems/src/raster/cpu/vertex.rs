//! The vertex stage: model → world → clip space, world-space normals, and per-vertex lighting
//! for Gouraud materials.

use candela_engine::assets::Assets;
use candela_engine::material::{Material, ShadingFrequency, SurfaceUv};
use candela_engine::texture::Texture;
use glam::{Mat3, Vec3, Vec4};
use rayon::prelude::*;

use super::{Draw, View};
use crate::raster::Lighting;
use crate::raster::cpu::shade::SurfacePoint;
use crate::rasterize::clip::ClipVertex;

/// A transformed vertex: everything the later stages interpolate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VertexOut {
    pub clip: Vec4,
    pub world: Vec3,
    /// The same point last frame (motion vectors).
    pub prev_world: Vec3,
    pub normal: Vec3,
    /// The world-space tangent and bitangent sign (`mesh::tangents`; zero unless the material
    /// has a normal map).
    pub tangent: Vec4,
    /// Both uv sets (`mesh::uv_pair`).
    pub uv: Vec4,
    /// The vertex colour (white without).
    pub tint: Vec4,
    /// The position in the mesh's own frame (solid textures).
    pub object: Vec3,
    /// Lit colour (Gouraud materials only; zero otherwise).
    pub color: Vec3,
}

impl ClipVertex for VertexOut {
    fn clip(&self) -> Vec4 {
        self.clip
    }

    /// Clip-space attributes are affine in the original triangle, so lerping them before the
    /// divide is exact.
    fn lerp(&self, o: &Self, t: f32) -> Self {
        VertexOut {
            clip: self.clip.lerp(o.clip, t),
            world: self.world.lerp(o.world, t),
            prev_world: self.prev_world.lerp(o.prev_world, t),
            normal: self.normal.lerp(o.normal, t),
            tangent: self.tangent.lerp(o.tangent, t),
            uv: self.uv.lerp(o.uv, t),
            tint: self.tint.lerp(o.tint, t),
            object: self.object.lerp(o.object, t),
            color: self.color.lerp(o.color, t),
        }
    }
}

const VERTEX_BATCH: usize = 4096;

/// A tangent placed by `m`: it runs along the surface, so it transforms as positions' differences
/// do; a mirroring placement turns the bitangent the normal and tangent give around, which the
/// sign (times `handedness`, the sign of m's determinant) turns back.
pub fn world_tangent(m: &glam::Mat4, tangent: Vec4, handedness: f32) -> Vec4 {
    m.transform_vector3(tangent.truncate()).normalize_or_zero().extend(tangent.w * handedness)
}

/// Transforms every draw's vertices into one array; `offsets[d]` is draw d's first vertex.
pub fn transform_vertices(
    view: &View,
    draws: &[Draw],
    materials: &[Material],
    textures: &Assets<Texture>,
    lighting: &Lighting,
) -> (Vec<VertexOut>, Vec<u32>) {
    let mut offsets = Vec::with_capacity(draws.len());
    let mut total = 0usize;
    for d in draws {
        offsets.push(u32::try_from(total).expect("fewer than 2^31 vertices per frame"));
        total += d.mesh.positions().len();
    }
    let mut out = vec![VertexOut::default(); total];
    let mut slices = Vec::with_capacity(draws.len());
    let mut rest = out.as_mut_slice();
    for d in draws {
        let (head, tail) = rest.split_at_mut(d.mesh.positions().len());
        slices.push((d, head));
        rest = tail;
    }
    slices.into_par_iter().for_each(|(draw, slice)| {
        let m = draw.world_from_local;
        let prev = draw.prev_world_from_local;
        // Normals transform by the inverse transpose so they stay perpendicular under
        // non-uniform scale.
        let normal_matrix = Mat3::from_mat4(m).inverse().transpose();
        let material = &materials[draw.material as usize];
        let gouraud = material.shading == ShadingFrequency::Gouraud;
        let mesh = draw.mesh;
        // Tangents only for per-pixel normal mapping (flat and Gouraud shading light with the
        // face's and the vertices' own normals).
        let tangents =
            (material.has_normal_map() && material.shading == ShadingFrequency::Phong).then(|| mesh.tangents());
        let handedness = if m.determinant() < 0.0 { -1.0 } else { 1.0 };
        slice.par_chunks_mut(VERTEX_BATCH).enumerate().for_each(|(batch, chunk)| {
            let first = batch * VERTEX_BATCH;
            for (k, v) in chunk.iter_mut().enumerate() {
                let i = first + k;
                let local = mesh.positions()[i];
                let world = m.transform_point3(local);
                let prev_world = if view.motion.is_some() { prev.transform_point3(local) } else { world };
                let normal = (normal_matrix * mesh.normals()[i]).normalize_or_zero();
                // Per-vertex lighting knows no face: the vertex normal stands in for the plane.
                // Textures are read where lighting is computed, at the vertex (a point lookup).
                let color = if gouraud {
                    // A lone vertex has no curvature to refract by: a dielectric refracts as a thin slab.
                    let at = SurfacePoint::flat(world, normal);
                    let point =
                        SurfaceUv { uv: mesh.uv_pair(i), color: mesh.color(i), object: local, ..SurfaceUv::default() };
                    let here = material.at(textures, &point);
                    lighting.radiance(&here, at, view.eye)
                } else {
                    Vec3::ZERO
                };
                *v = VertexOut {
                    clip: view.clip_from_world * world.extend(1.0),
                    world,
                    prev_world,
                    normal,
                    tangent: tangents.map_or(Vec4::ZERO, |t| world_tangent(&m, t[i], handedness)),
                    uv: mesh.uv_pair(i),
                    tint: mesh.color(i),
                    object: local,
                    color,
                };
            }
        });
    });
    (out, offsets)
}
