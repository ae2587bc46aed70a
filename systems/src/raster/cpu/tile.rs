//! Rasterizing one screen tile: coverage per sample with the fill rule, reversed-Z depth test
//! per sample, shading once per pixel and triangle (MSAA), then the box-filter resolve. A tile's
//! samples live in a small buffer that stays in cache, as on a tiled GPU.

use candela_engine::assets::Assets;
use candela_engine::material::{Material, ShadingFrequency, SurfaceUv};
use candela_engine::math::{bumped_normal, mapped_normal, plane_gradient};
use candela_engine::texture::Texture;
use glam::{Vec3, Vec4};

use super::assemble::{Chunk, Tri};
use super::shade::{SurfacePoint, triangle_curvature};
use super::vertex::VertexOut;
use super::{TILE, View};
use crate::raster::Lighting;
use crate::rasterize::edge::{Edges, SUBPIXEL};

/// Per-thread sample storage, reused across tiles.
#[derive(Debug, Default)]
pub struct TileScratch {
    color: Vec<Vec3>,
    depth: Vec<f32>,
    /// Per pixel: the motion of the nearest surface shaded there, and its depth.
    motion: Vec<(glam::Vec2, f32)>,
}

#[derive(Debug, Default, Clone, Copy)]
pub struct TileStats {
    /// Pixels shaded (one per pixel and triangle with a visible sample).
    pub fragments: u64,
    /// Samples that passed the depth test.
    pub samples: u64,
}

pub struct TileContext<'a> {
    pub view: &'a View,
    pub chunks: &'a [Chunk],
    pub vertices: &'a [VertexOut],
    pub materials: &'a [Material],
    pub textures: &'a Assets<Texture>,
    pub lighting: &'a Lighting,
    /// Per sample, its offset from the pixel centre in fixed-point units.
    pub sample_offsets: Vec<[i64; 2]>,
}

impl TileContext<'_> {
    /// Renders tile (tx, ty) and returns its resolved pixels, row-major over the tile's extent.
    pub fn render(
        &self,
        tile_index: usize,
        origin: [i32; 2],
        size: [i32; 2],
        scratch: &mut TileScratch,
    ) -> (Vec<Vec3>, Option<Vec<glam::Vec2>>, TileStats) {
        let samples = self.sample_offsets.len();
        let n = TILE * TILE * samples;
        scratch.color.clear();
        scratch.color.resize(n, Vec3::ZERO);
        if let Some(image_based) = &self.lighting.image_based {
            // What no surface covers shows the environment map, per sample.
            let world_from_clip = self.view.clip_from_world.inverse();
            for y in 0..size[1] as usize {
                for x in 0..size[0] as usize {
                    let centre =
                        glam::Vec2::new((origin[0] as usize + x) as f32, (origin[1] as usize + y) as f32) + 0.5;
                    let base = (y * TILE + x) * samples;
                    for (s, o) in self.sample_offsets.iter().enumerate() {
                        let at = centre + glam::Vec2::new(o[0] as f32, o[1] as f32) / SUBPIXEL as f32;
                        scratch.color[base + s] = image_based.background(self.view.ray_direction(&world_from_clip, at));
                    }
                }
            }
        }
        scratch.depth.clear();
        scratch.depth.resize(n, 0.0); // Reversed Z: 0 is the far plane.
        scratch.motion.clear();
        if self.view.motion.is_some() {
            scratch.motion.resize(TILE * TILE, (glam::Vec2::ZERO, 0.0));
        }
        let mut stats = TileStats::default();
        // The sample count is a compile-time constant inside `draw`, so its per-sample loops
        // unroll and the single-sample case carries no multisample bookkeeping.
        let draw = match samples {
            1 => Self::draw::<1>,
            2 => Self::draw::<2>,
            4 => Self::draw::<4>,
            8 => Self::draw::<8>,
            _ => Self::draw::<16>,
        };
        for chunk in self.chunks {
            for &t in &chunk.bins[tile_index] {
                draw(self, chunk, &chunk.tris[t as usize], origin, size, scratch, &mut stats);
            }
        }
        let mut pixels = Vec::with_capacity((size[0] * size[1]) as usize);
        let inv = 1.0 / samples as f32;
        for y in 0..size[1] as usize {
            for x in 0..size[0] as usize {
                let base = (y * TILE + x) * samples;
                let sum: Vec3 = scratch.color[base..base + samples].iter().copied().sum();
                pixels.push(sum * inv);
            }
        }
        let motion = self.view.motion.map(|_| {
            (0..size[1] as usize)
                .flat_map(|y| (0..size[0] as usize).map(move |x| (y, x)))
                .map(|(y, x)| scratch.motion[y * TILE + x].0)
                .collect()
        });
        (pixels, motion, stats)
    }

    fn draw<const SAMPLES: usize>(
        &self,
        chunk: &Chunk,
        tri: &Tri,
        origin: [i32; 2],
        size: [i32; 2],
        scratch: &mut TileScratch,
        stats: &mut TileStats,
    ) {
        debug_assert_eq!(SAMPLES, self.sample_offsets.len());
        let v = [0, 1, 2].map(|i| [tri.x[i] as i64, tri.y[i] as i64]);
        let Some(edges) = Edges::new(v) else { return };
        let x0 = tri.bbox[0].max(origin[0]);
        let y0 = tri.bbox[1].max(origin[1]);
        let x1 = tri.bbox[2].min(origin[0] + size[0] - 1);
        let y1 = tri.bbox[3].min(origin[1] + size[1] - 1);
        if x0 > x1 || y0 > y1 {
            return;
        }
        // Per sample, the edge values' offsets from the pixel centre's.
        let sample_delta: [[i64; 3]; SAMPLES] = std::array::from_fn(|s| {
            let o = self.sample_offsets[s];
            [0, 1, 2].map(|i| edges.dx[i] * o[0] + edges.dy[i] * o[1])
        });
        let inv_area = 1.0 / edges.area as f32;
        let dz1 = (tri.z[1] - tri.z[0]) * inv_area;
        let dz2 = (tri.z[2] - tri.z[0]) * inv_area;
        let material = &self.materials[tri.material as usize];
        // A blended surface is composited, not cut (`material::cutout`): it tests depth without
        // writing it, and lays its colour over each visible sample's by its alpha.
        let blends = material.blends();
        let cutout = material.has_cutout() && !blends;
        let half = SUBPIXEL / 2;
        let step = edges.dx.map(|dx| dx * SUBPIXEL);
        let mut row = edges.biased_at(x0 as i64 * SUBPIXEL + half, y0 as i64 * SUBPIXEL + half);
        for py in y0..=y1 {
            let mut centre = row;
            let line = (py - origin[1]) as usize * TILE;
            for px in x0..=x1 {
                let base = (line + (px - origin[0]) as usize) * SAMPLES;
                let mut visible = 0u32;
                let mut shade_at = None;
                // The alpha test, before any depth is written: once per pixel, at its centre when
                // the triangle covers it, else at its first covered sample (`material::cutout`).
                let cut = cutout && {
                    let inside = |e: &[i64; 3]| e.iter().all(|&x| x >= 0);
                    let covered = sample_delta.iter().map(|d| [0, 1, 2].map(|i| centre[i] + d[i])).find(inside);
                    covered.is_some_and(|first| {
                        let at = if inside(&centre) { centre } else { first };
                        self.is_cut(chunk, tri, material, at, &edges)
                    })
                };
                for (s, delta) in sample_delta.iter().enumerate().filter(|_| !cut) {
                    let e = [centre[0] + delta[0], centre[1] + delta[1], centre[2] + delta[2]];
                    if e[0] < 0 || e[1] < 0 || e[2] < 0 {
                        continue;
                    }
                    let (e1, e2) = ((e[1] - edges.bias[1]) as f32, (e[2] - edges.bias[2]) as f32);
                    let z = tri.z[0] + dz1 * e1 + dz2 * e2;
                    if z > scratch.depth[base + s] {
                        if !blends {
                            scratch.depth[base + s] = z;
                        }
                        visible |= 1 << s;
                        shade_at.get_or_insert(e);
                    }
                }
                if let Some(first_visible) = shade_at {
                    // Shade at the pixel centre when the triangle covers it, else at its first
                    // visible sample, so attributes are never extrapolated outside the triangle.
                    let at = if centre.iter().all(|&e| e >= 0) { centre } else { first_visible };
                    let color = self.shade(chunk, tri, material, at, &edges);
                    let alpha = if blends { self.alpha(chunk, tri, material, at, &edges) } else { 1.0 };
                    if let Some(motion) = self.view.motion.as_ref().filter(|_| !blends) {
                        // The nearest surface shaded in the pixel owns its motion vector.
                        let (e1, e2) = ((at[1] - edges.bias[1]) as f32, (at[2] - edges.bias[2]) as f32);
                        let z = tri.z[0] + dz1 * e1 + dz2 * e2;
                        let slot = &mut scratch.motion[line + (px - origin[0]) as usize];
                        if z >= slot.1 {
                            let (world, prev_world) = self.interpolate_positions(chunk, tri, at, &edges);
                            *slot = (motion.motion(self.view, world, prev_world), z);
                        }
                    }
                    for (s, slot) in scratch.color[base..base + SAMPLES].iter_mut().enumerate() {
                        if visible & (1 << s) != 0 {
                            *slot = if blends { color * alpha + *slot * (1.0 - alpha) } else { color };
                        }
                    }
                    stats.fragments += 1;
                    stats.samples += visible.count_ones() as u64;
                }
                for (c, s) in centre.iter_mut().zip(step) {
                    *c += s;
                }
            }
            for (r, dy) in row.iter_mut().zip(edges.dy) {
                *r += dy * SUBPIXEL;
            }
        }
    }

    /// This frame's and last frame's world position at biased edge values `e`.
    fn interpolate_positions(&self, chunk: &Chunk, tri: &Tri, e: [i64; 3], edges: &Edges) -> (Vec3, Vec3) {
        let b = perspective_barycentrics(tri, e, edges);
        let vs = tri.v.map(|i| chunk.vertex(self.vertices, i));
        (
            vs[0].world * b[0] + vs[1].world * b[1] + vs[2].world * b[2],
            vs[0].prev_world * b[0] + vs[1].prev_world * b[1] + vs[2].prev_world * b[2],
        )
    }

    /// Whether `material`'s cut-out removes the triangle at biased edge values `e`.
    fn is_cut(&self, chunk: &Chunk, tri: &Tri, material: &Material, e: [i64; 3], edges: &Edges) -> bool {
        let (uv, tint) = self.uv_and_tint(chunk, tri, e, edges);
        material.is_cut(self.textures, uv, tint)
    }

    /// `material`'s alpha at biased edge values `e` (for blending).
    fn alpha(&self, chunk: &Chunk, tri: &Tri, material: &Material, e: [i64; 3], edges: &Edges) -> f32 {
        let (uv, tint) = self.uv_and_tint(chunk, tri, e, edges);
        material.alpha_at(self.textures, uv, tint)
    }

    fn uv_and_tint(&self, chunk: &Chunk, tri: &Tri, e: [i64; 3], edges: &Edges) -> (Vec4, Vec4) {
        let b = perspective_barycentrics(tri, e, edges);
        let vs = tri.v.map(|i| chunk.vertex(self.vertices, i));
        let uv = vs[0].uv * b[0] + vs[1].uv * b[1] + vs[2].uv * b[2];
        let tint = vs[0].tint * b[0] + vs[1].tint * b[1] + vs[2].tint * b[2];
        (uv, tint)
    }

    /// Perspective-correct interpolation at biased edge values `e`, then lighting.
    fn shade(&self, chunk: &Chunk, tri: &Tri, material: &Material, e: [i64; 3], edges: &Edges) -> Vec3 {
        if material.shading == ShadingFrequency::Flat {
            return tri.flat;
        }
        let b = perspective_barycentrics(tri, e, edges);
        let vs = tri.v.map(|i| chunk.vertex(self.vertices, i));
        if material.shading == ShadingFrequency::Gouraud {
            return vs[0].color * b[0] + vs[1].color * b[1] + vs[2].color * b[2];
        }
        let p = vs[0].world * b[0] + vs[1].world * b[1] + vs[2].world * b[2];
        // Clipped vertices lie on the original triangle, so any three give its plane.
        let geometric_normal = (vs[1].world - vs[0].world).cross(vs[2].world - vs[0].world).normalize_or_zero();
        // Vertex normals that cancel where they are interpolated (or a vertex with none usable)
        // leave the plane's normal to shade with, as the tracer does.
        let interpolated = vs[0].normal * b[0] + vs[1].normal * b[1] + vs[2].normal * b[2];
        let mut n = interpolated.try_normalize().unwrap_or(geometric_normal);
        if tri.back_facing {
            n = -n;
        }
        // One colour at every corner (white, for a mesh without colours) is that colour exactly:
        // weights that sum to 1 within a few ULP would move it, and clipping moves the weights.
        let tint = if vs[0].tint == vs[1].tint && vs[1].tint == vs[2].tint {
            vs[0].tint
        } else {
            vs[0].tint * b[0] + vs[1].tint * b[1] + vs[2].tint * b[2]
        };
        // The footprint is only worth its arithmetic for a textured material.
        let here = if material.is_textured() {
            let object = vs[0].object * b[0] + vs[1].object * b[1] + vs[2].object * b[2];
            let at = SurfaceUv { color: tint, object, ..surface_uv(tri, &vs.map(|v| v.uv), e, edges) };
            // The geometric normal on the shading normal's side, whose horizon maps keep to.
            let side = if geometric_normal.dot(n) < 0.0 { -geometric_normal } else { geometric_normal };
            if let Some(mapped) = material.normal_at(self.textures, &at) {
                let tangent = vs[0].tangent * b[0] + vs[1].tangent * b[1] + vs[2].tangent * b[2];
                n = mapped_normal(n, tangent, side, mapped);
            }
            if let Some((set, g)) = material.height_gradient(self.textures, &at) {
                // The height's change along the triangle's edges (clipped corners lie on it).
                let along = |i: usize| g.dot(set.of(vs[i].uv - vs[0].uv));
                let gradient = plane_gradient(vs[1].world - vs[0].world, vs[2].world - vs[0].world, along(1), along(2));
                n = bumped_normal(n, side, gradient);
            }
            material.at(self.textures, &at)
        } else {
            material.at(self.textures, &SurfaceUv { color: tint, ..SurfaceUv::default() })
        };
        let curvature = triangle_curvature(vs.map(|v| v.world), vs.map(|v| v.normal));
        // The position's derivatives, for a sun's glint in the image-based light's mirror rung.
        let dp = if self.lighting.image_based.is_some() {
            let (_, dx, dy) = perspective_derivatives(tri, &vs.map(|v| v.world.extend(0.0)), e, edges);
            (dx.truncate(), dy.truncate())
        } else {
            (Vec3::ZERO, Vec3::ZERO)
        };
        let at = SurfacePoint { position: p, normal: n, geometric_normal, curvature, dp };
        self.lighting.radiance(&here, at, self.view.eye)
    }
}

/// The uv at biased edge values `e` and its exact derivatives per pixel step, from the
/// triangle's analytic gradients: with aᵢ = Eᵢ·(1/wᵢ), q = Σ aᵢ and P = Σ aᵢ uvᵢ, uv = P/q, and
/// since each Eᵢ is affine in screen space (∂Eᵢ/∂x = dxᵢ per subpixel step),
/// ∂uv/∂x = (∂P/∂x − uv ∂q/∂x)/q; the same in y. The triangle's area cancels.
fn surface_uv(tri: &Tri, uvs: &[Vec4; 3], e: [i64; 3], edges: &Edges) -> SurfaceUv {
    let (uv, duv_dx, duv_dy) = perspective_derivatives(tri, uvs, e, edges);
    SurfaceUv { uv, duv_dx, duv_dy, ..SurfaceUv::default() }
}

/// A vertex attribute interpolated with perspective at biased edge values `e`, and its exact
/// derivatives per pixel step along x and y (`surface_uv`'s derivation, for any attribute).
fn perspective_derivatives(tri: &Tri, values: &[Vec4; 3], e: [i64; 3], edges: &Edges) -> (Vec4, Vec4, Vec4) {
    let a: [f32; 3] = std::array::from_fn(|i| (e[i] - edges.bias[i]) as f32 * tri.inv_w[i]);
    let q = a[0] + a[1] + a[2];
    let value = (values[0] * a[0] + values[1] * a[1] + values[2] * a[2]) / q;
    let derivative = |per_step: [i64; 3]| {
        let da: [f32; 3] = std::array::from_fn(|i| (per_step[i] * SUBPIXEL) as f32 * tri.inv_w[i]);
        let dq = da[0] + da[1] + da[2];
        let dp = values[0] * da[0] + values[1] * da[1] + values[2] * da[2];
        (dp - value * dq) / q
    };
    (value, derivative(edges.dx), derivative(edges.dy))
}

/// Screen-space barycentrics λᵢ = Eᵢ/area are affine in screen space; attributes are affine in
/// 1/w-weighted form: a = Σ λᵢ aᵢ/wᵢ / Σ λᵢ/wᵢ. Returns those weights at biased edge values `e`.
fn perspective_barycentrics(tri: &Tri, e: [i64; 3], edges: &Edges) -> [f32; 3] {
    let mut b = [0.0f32; 3];
    let mut sum = 0.0;
    for i in 0..3 {
        b[i] = (e[i] - edges.bias[i]) as f32 * tri.inv_w[i];
        sum += b[i];
    }
    b.map(|x| x / sum)
}
