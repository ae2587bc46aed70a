//! Primitive assembly: clip, project to fixed-point screen coordinates, orient and cull, and bin
//! into screen tiles. Work is split into fixed-size chunks of triangles (never by thread count),
//! and chunk outputs keep submission order, so the frame is identical on any number of threads.

use candela_engine::assets::Assets;
use candela_engine::material::{Material, ShadingFrequency, SurfaceUv};
use candela_engine::math::{mirrors, placed_winding};
use candela_engine::texture::Texture;
use glam::{Vec3, Vec4};
use rayon::prelude::*;

use super::vertex::VertexOut;
use super::{Draw, TileGrid, View};
use crate::raster::Lighting;
use crate::raster::cpu::shade::SurfacePoint;
use crate::rasterize::chunk::triangle_chunks;
use crate::rasterize::clip::{MAX_CLIPPED, clip_triangle, outcode};
use crate::rasterize::edge::{SUBPIXEL, signed_area, to_fixed};

/// Marks a vertex index that points into the chunk's own `extra` vertices (made by clipping).
pub const EXTRA_VERTEX: u32 = 1 << 31;

/// A screen-space triangle, positively oriented (see `edge`), ready to rasterize.
#[derive(Clone, Copy, Debug)]
pub struct Tri {
    /// Fixed-point screen coordinates (8 subpixel bits), y down.
    pub x: [i32; 3],
    pub y: [i32; 3],
    /// Reversed depth z/w.
    pub z: [f32; 3],
    pub inv_w: [f32; 3],
    /// Vertex indices (into the frame's vertices, or the chunk's `extra` with `EXTRA_VERTEX`).
    pub v: [u32; 3],
    pub material: u32,
    /// Colour of flat-shaded triangles.
    pub flat: Vec3,
    /// A two-sided triangle seen from behind: shading flips its normals.
    pub back_facing: bool,
    /// Pixel bounds, inclusive.
    pub bbox: [i32; 4],
}

#[derive(Debug, Default)]
pub struct Chunk {
    pub tris: Vec<Tri>,
    pub extra: Vec<VertexOut>,
    /// Per tile, the indices into `tris` that overlap it, in submission order.
    pub bins: Vec<Vec<u32>>,
    pub clipped: u64,
    pub backface_culled: u64,
}

impl Chunk {
    pub fn vertex<'a>(&'a self, frame_vertices: &'a [VertexOut], index: u32) -> &'a VertexOut {
        if index & EXTRA_VERTEX != 0 {
            &self.extra[(index & !EXTRA_VERTEX) as usize]
        } else {
            &frame_vertices[index as usize]
        }
    }
}

/// The unclipped triangle's world positions, uvs, colours and object-space positions (flat
/// shading reads its centroid).
struct Original {
    world: [Vec3; 3],
    uv: [Vec4; 3],
    tint: [Vec4; 3],
    object: [Vec3; 3],
}

pub struct Assembly<'a> {
    pub view: &'a View,
    pub draws: &'a [Draw<'a>],
    pub vertices: &'a [VertexOut],
    pub offsets: &'a [u32],
    pub materials: &'a [Material],
    pub textures: &'a Assets<Texture>,
    pub lighting: &'a Lighting,
    pub grid: &'a TileGrid,
    /// Smallest and largest sample offset from the pixel centre, per axis, in fixed-point units.
    pub sample_span: [[i64; 2]; 2],
}

impl Assembly<'_> {
    pub fn run(&self) -> Vec<Chunk> {
        let jobs = triangle_chunks(self.draws.iter().map(|d| d.mesh.triangles().len()));
        jobs.into_par_iter().map(|job| self.chunk(job.mesh, job.start, job.end)).collect()
    }

    fn chunk(&self, d: usize, start: usize, end: usize) -> Chunk {
        let draw = &self.draws[d];
        let base = self.offsets[d];
        let material = &self.materials[draw.material as usize];
        let mut chunk = Chunk {
            tris: Vec::with_capacity(end - start),
            bins: vec![Vec::new(); self.grid.count()],
            ..Chunk::default()
        };
        let mut polygon = [VertexOut::default(); MAX_CLIPPED];
        let mirrored = mirrors(&draw.world_from_local);
        for &tri in &draw.mesh.triangles()[start..end] {
            let idx = placed_winding(tri, mirrored).map(|i| base + i);
            let verts = idx.map(|i| &self.vertices[i as usize]);
            let codes = verts.map(|v| outcode(v.clip));
            if codes[0] & codes[1] & codes[2] != 0 {
                continue; // Wholly outside one plane.
            }
            let world = verts.map(|v| v.world);
            let original = Original {
                world,
                uv: verts.map(|v| v.uv),
                tint: verts.map(|v| v.tint),
                object: verts.map(|v| v.object),
            };
            if codes[0] | codes[1] | codes[2] == 0 {
                self.emit(&mut chunk, draw.material, material, verts.map(|v| v.clip), idx, &original);
                continue;
            }
            chunk.clipped += 1;
            let n = clip_triangle(verts.map(|v| *v), codes[0] | codes[1] | codes[2], &mut polygon);
            if n == 0 {
                continue;
            }
            let first_extra = chunk.extra.len() as u32;
            chunk.extra.extend_from_slice(&polygon[..n]);
            for k in 1..n - 1 {
                let local = [0, k, k + 1].map(|j| EXTRA_VERTEX | (first_extra + j as u32));
                self.emit(
                    &mut chunk,
                    draw.material,
                    material,
                    [polygon[0].clip, polygon[k].clip, polygon[k + 1].clip],
                    local,
                    &original,
                );
            }
        }
        chunk
    }

    fn emit(
        &self,
        chunk: &mut Chunk,
        material_index: u32,
        material: &Material,
        clip: [Vec4; 3],
        mut idx: [u32; 3],
        original: &Original,
    ) {
        let (w, h) = (self.view.width as f32, self.view.height as f32);
        let mut inv_w = [0.0; 3];
        let mut z = [0.0; 3];
        let mut fixed = [[0i64; 2]; 3];
        for i in 0..3 {
            let c = clip[i];
            inv_w[i] = 1.0 / c.w;
            let ndc = c.truncate() * inv_w[i];
            z[i] = ndc.z;
            fixed[i] = [to_fixed((ndc.x + 1.0) * 0.5 * w) as i64, to_fixed((1.0 - ndc.y) * 0.5 * h) as i64];
        }
        let area = signed_area(fixed);
        if area == 0 {
            return;
        }
        // Counter-clockwise in NDC (y up) is front-facing and has negative area in y-down screen
        // space; it is swapped to the positive orientation the edge functions expect.
        let front = area < 0;
        if !front && !material.two_sided {
            chunk.backface_culled += 1;
            return;
        }
        if front {
            fixed.swap(1, 2);
            inv_w.swap(1, 2);
            z.swap(1, 2);
            idx.swap(1, 2);
        }
        // The pixels with a sample inside the triangle's bounds: pixel p's samples sit at
        // p·256 + 128 + offset, so p ranges over ⌈(min − 128 − max_offset)/256⌉ …
        // ⌊(max − 128 − min_offset)/256⌋. Most triangles of a dense mesh cover no sample at all
        // and stop here, before binning.
        let [lo, hi] = self.sample_span;
        let first = |min: i64, axis: usize| -((-(min - SUBPIXEL / 2 - hi[axis])).div_euclid(SUBPIXEL)) as i32;
        let last = |max: i64, axis: usize| (max - SUBPIXEL / 2 - lo[axis]).div_euclid(SUBPIXEL) as i32;
        let min = |axis: usize| fixed.iter().map(|v| v[axis]).min().unwrap_or(0);
        let max = |axis: usize| fixed.iter().map(|v| v[axis]).max().unwrap_or(0);
        let bbox = [
            first(min(0), 0).max(0),
            first(min(1), 1).max(0),
            last(max(0), 0).min(self.view.width as i32 - 1),
            last(max(1), 1).min(self.view.height as i32 - 1),
        ];
        if bbox[0] > bbox[2] || bbox[1] > bbox[3] {
            return;
        }
        let flat = if material.shading == ShadingFrequency::Flat {
            let p = &original.world;
            let normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
            let centroid = (p[0] + p[1] + p[2]) / 3.0;
            let normal = if front { normal } else { -normal };
            let at = SurfacePoint::flat(centroid, normal);
            // One colour per triangle: textures are read once too, at the centroid (a point
            // lookup), where the lighting is.
            let uv = (original.uv[0] + original.uv[1] + original.uv[2]) / 3.0;
            let color = (original.tint[0] + original.tint[1] + original.tint[2]) / 3.0;
            let object = (original.object[0] + original.object[1] + original.object[2]) / 3.0;
            let here = material.at(self.textures, &SurfaceUv { uv, color, object, ..SurfaceUv::default() });
            self.lighting.radiance(&here, at, self.view.eye)
        } else {
            Vec3::ZERO
        };
        let tri_index = chunk.tris.len() as u32;
        chunk.tris.push(Tri {
            x: fixed.map(|v| v[0] as i32),
            y: fixed.map(|v| v[1] as i32),
            z,
            inv_w,
            v: idx,
            material: material_index,
            flat,
            back_facing: !front,
            bbox,
        });
        let (t0, t1) = self.grid.tile_range(bbox);
        for ty in t0[1]..=t1[1] {
            for tx in t0[0]..=t1[0] {
                chunk.bins[self.grid.index(tx, ty)].push(tri_index);
            }
        }
    }
}
