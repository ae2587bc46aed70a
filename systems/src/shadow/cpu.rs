//! The CPU shadow-map renderer: casters' triangles clipped and rasterized with the raster pass's
//! fill rule, both faces, keeping the nearest depth per texel.
//!
//! Coverage comes from the shared fixed-point edge functions (`rasterize::edge`), so a closed caster
//! leaves no texel uncovered along shared edges. Depth does not come from interpolating snapped
//! vertices: each covered texel stores where its own ray (`ShadowView::ray`) meets the caster
//! triangle's plane, computed from the unsnapped world-space vertices. Lookups compare against
//! the receiver's plane along the same ray, so a flat surface compared with itself matches to
//! rounding, at any angle.

use candela_engine::shadow::{DepthMap, ShadowView};
use glam::{Mat4, Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::{Caster, CasterCutout};
use crate::rasterize::chunk::triangle_chunks;
use crate::rasterize::clip::{MAX_CLIPPED, clip_triangle, outcode};
use crate::rasterize::edge::{Edges, SUBPIXEL, signed_area, to_fixed};
use candela_engine::math::dual_basis;

/// Rows per band; bands are filled in parallel.
const BAND: usize = 32;

/// A triangle ready for coverage: positively oriented fixed-point texel coordinates, its
/// inclusive texel bounds, its plane in view space (n, c) with n·q = c, and where its caster
/// has a cut-out, what the alpha test reads (`Chunk::cuts`' index, else `NO_CUT`).
#[derive(Clone, Copy, Debug)]
struct DepthTri {
    fixed: [[i64; 2]; 3],
    bbox: [i32; 4],
    normal: Vec3,
    offset: f32,
    cut: u32,
}

const NO_CUT: u32 = u32::MAX;

/// A cut-out caster's triangle as the alpha test reads it: a view-space corner q₀ and the dual
/// basis of its edges (a point's barycentrics are gᵢ·(q − q₀)), the corners' uvs and colours.
#[derive(Clone, Copy, Debug)]
struct CutTri<'a> {
    q0: Vec3,
    basis: [Vec3; 2],
    uvs: [Vec4; 3],
    colors: [Vec4; 3],
    cutout: CasterCutout<'a>,
}

impl CutTri<'_> {
    /// Whether the cut-out removes the triangle at view-space point `q` on it.
    fn is_cut(&self, q: Vec3) -> bool {
        let (b1, b2) = (self.basis[0].dot(q - self.q0), self.basis[1].dot(q - self.q0));
        let b0 = 1.0 - b1 - b2;
        let uv = self.uvs[0] * b0 + self.uvs[1] * b1 + self.uvs[2] * b2;
        let color = self.colors[0] * b0 + self.colors[1] * b1 + self.colors[2] * b2;
        self.cutout.material.is_cut(self.cutout.textures, uv, color)
    }
}

#[derive(Default)]
struct Chunk<'a> {
    tris: Vec<DepthTri>,
    cuts: Vec<CutTri<'a>>,
    /// Per band, indices into `tris`.
    bins: Vec<Vec<u32>>,
}

pub fn render_depth(view: ShadowView, casters: &[Caster]) -> DepthMap {
    let res = view.resolution as usize;
    let bands = res.div_ceil(BAND);
    let clip_from_world = view.clip_from_world();
    let jobs = triangle_chunks(casters.iter().map(|c| c.mesh.triangles().len()));
    let chunks: Vec<Chunk> = jobs
        .into_par_iter()
        .map(|job| assemble(&view, &clip_from_world, &casters[job.mesh], job.start, job.end, bands))
        .collect();
    let mut depth = vec![f32::INFINITY; res * res];
    depth.par_chunks_mut(BAND * res).enumerate().for_each(|(band, rows)| {
        let y0 = (band * BAND) as i32;
        let y1 = y0 + (rows.len() / res) as i32 - 1;
        for chunk in &chunks {
            for &t in &chunk.bins[band] {
                let tri = &chunk.tris[t as usize];
                fill(&view, tri, chunk.cuts.get(tri.cut as usize), y0, y1, rows);
            }
        }
    });
    let nearest = depth.par_iter().copied().reduce(|| f32::INFINITY, f32::min);
    let triangles = chunks.iter().map(|c| c.tris.len() as u64).sum();
    DepthMap::in_host_memory(view, depth, nearest, triangles)
}

fn assemble<'a>(
    view: &ShadowView,
    clip_from_world: &Mat4,
    caster: &Caster<'a>,
    start: usize,
    end: usize,
    bands: usize,
) -> Chunk<'a> {
    let mut chunk = Chunk { tris: Vec::new(), cuts: Vec::new(), bins: vec![Vec::new(); bands] };
    let view_from_local = Mat4::from(view.view_from_world) * caster.world_from_local;
    let clip_from_local = *clip_from_world * caster.world_from_local;
    let positions = caster.mesh.positions();
    let mut polygon = [Vec4::ZERO; MAX_CLIPPED];
    for tri in &caster.mesh.triangles()[start..end] {
        let local = tri.map(|i| positions[i as usize]);
        let q = local.map(|p| view_from_local.transform_point3(p));
        let normal = (q[1] - q[0]).cross(q[2] - q[0]);
        if normal == Vec3::ZERO || !normal.is_finite() {
            continue; // Degenerate: no plane, no shadow.
        }
        let normal = normal.normalize();
        let offset = normal.dot(q[0]);
        let cut = match (caster.cutout, dual_basis(q[1] - q[0], q[2] - q[0])) {
            (Some(cutout), Some(basis)) => {
                let mesh = caster.mesh;
                let uvs = tri.map(|i| mesh.uv_pair(i as usize));
                let colors = tri.map(|i| mesh.colors().map_or(Vec4::ONE, |c| c[i as usize]));
                chunk.cuts.push(CutTri { q0: q[0], basis, uvs, colors, cutout });
                chunk.cuts.len() as u32 - 1
            }
            _ => NO_CUT,
        };
        let clip = local.map(|p| clip_from_local * p.extend(1.0));
        let codes = clip.map(outcode);
        if codes[0] & codes[1] & codes[2] != 0 {
            continue;
        }
        let n = if codes[0] | codes[1] | codes[2] == 0 {
            polygon[..3].copy_from_slice(&clip);
            3
        } else {
            clip_triangle(clip, codes[0] | codes[1] | codes[2], &mut polygon)
        };
        for k in 1..n.saturating_sub(1) {
            emit(view, &mut chunk, [polygon[0], polygon[k], polygon[k + 1]], (normal, offset), cut);
        }
    }
    chunk
}

fn emit(view: &ShadowView, chunk: &mut Chunk, clip: [Vec4; 3], (normal, offset): (Vec3, f32), cut: u32) {
    let res = view.resolution as f32;
    let mut fixed = clip.map(|c| {
        let ndc = c.truncate().truncate() / c.w;
        [to_fixed((ndc.x + 1.0) * 0.5 * res) as i64, to_fixed((1.0 - ndc.y) * 0.5 * res) as i64]
    });
    let area = signed_area(fixed);
    if area == 0 {
        return;
    }
    if area < 0 {
        fixed.swap(1, 2); // Both faces cast: orient positively for the edge functions.
    }
    // Texels whose centre (i·256 + 128) can be inside.
    let half = SUBPIXEL / 2;
    let min = |a: usize| fixed.iter().map(|v| v[a]).min().unwrap_or(0);
    let max = |a: usize| fixed.iter().map(|v| v[a]).max().unwrap_or(0);
    let first = |m: i64| (-(-(m - half)).div_euclid(SUBPIXEL)) as i32;
    let last = |m: i64| (m - half).div_euclid(SUBPIXEL) as i32;
    let top = view.resolution as i32 - 1;
    let bbox = [first(min(0)).max(0), first(min(1)).max(0), last(max(0)).min(top), last(max(1)).min(top)];
    if bbox[0] > bbox[2] || bbox[1] > bbox[3] {
        return;
    }
    let index = chunk.tris.len() as u32;
    chunk.tris.push(DepthTri { fixed, bbox, normal, offset, cut });
    for band in bbox[1] as usize / BAND..=bbox[3] as usize / BAND {
        chunk.bins[band].push(index);
    }
}

/// Covers rows y0…y1 (inclusive) of `rows`, which starts at row y0, except where `cut` (the
/// triangle's cut-out, if any) removes it: the alpha test at the point each texel stores.
fn fill(view: &ShadowView, tri: &DepthTri, cut: Option<&CutTri>, y0: i32, y1: i32, rows: &mut [f32]) {
    let Some(edges) = Edges::new(tri.fixed) else { return };
    let res = view.resolution as usize;
    let (ya, yb) = (tri.bbox[1].max(y0), tri.bbox[3].min(y1));
    let half = SUBPIXEL / 2;
    for j in ya..=yb {
        let mut e = edges.biased_at(tri.bbox[0] as i64 * SUBPIXEL + half, j as i64 * SUBPIXEL + half);
        let row = (j - y0) as usize * res;
        for i in tri.bbox[0]..=tri.bbox[2] {
            if e[0] >= 0 && e[1] >= 0 && e[2] >= 0 {
                let xy: Vec2 = view.texel_center(i as u32, j as u32);
                if let Some(t) = view.depth_on_plane(xy, tri.normal, tri.offset) {
                    let kept = cut.is_none_or(|c| {
                        let (o, d) = view.ray(xy);
                        !c.is_cut(o + d * t)
                    });
                    if kept {
                        let slot = &mut rows[row + i as usize];
                        *slot = slot.min(t);
                    }
                }
            }
            for (v, dx) in e.iter_mut().zip(edges.dx) {
                *v += dx * SUBPIXEL;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candela_engine::mesh;
    use candela_engine::shadow::ShadowProjection;

    #[test]
    fn a_plane_seen_at_a_grazing_angle_stores_its_exact_depth() {
        // A unit quad tilted 80° away from the light: every covered texel's depth is the
        // plane met along the texel's ray.
        let view = ShadowView::looking(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::NEG_Z,
            Vec3::Y,
            ShadowProjection::Orthographic { half_size: 1.5, near: 0.1, far: 20.0 },
            256,
        );
        let quad = mesh::quad();
        let tilt = Mat4::from_rotation_x(80f32.to_radians());
        let map = render_depth(view, &[Caster { mesh: &quad, mesh_id: 0, world_from_local: tilt, cutout: None }]);
        let n = view.view_from_world.transform_vector3(tilt.transform_vector3(Vec3::Z)).normalize();
        let c = n.dot(view.view_from_world.transform_point3(Vec3::ZERO));
        let mut covered = 0;
        for j in 0..256 {
            for i in 0..256 {
                let d = map.at(i, j);
                if d.is_finite() {
                    covered += 1;
                    let exact = view.depth_on_plane(view.texel_center(i, j), n, c).unwrap();
                    // The plane is formed from the vertices here and from the normal there:
                    // equal to rounding (a few ulps).
                    assert!((d - exact).abs() <= 4e-6 * exact, "{d} vs {exact}");
                }
            }
        }
        // The quad spans 2 × 2cos80° = 0.35 of a 3 m wide map: about 2/3 · 256 × 0.35/3 · 256.
        let expected = (2.0 / 3.0 * 256.0) * (2.0 * 80f32.to_radians().cos() / 3.0 * 256.0);
        assert!((covered as f32 - expected).abs() / expected < 0.05, "{covered} vs {expected}");
    }

    #[test]
    fn a_closed_caster_leaves_no_uncovered_texel_inside_its_silhouette() {
        // A cube seen corner-on: its silhouette is a hexagon; every texel whose centre is inside
        // the sphere inscribed in it is covered (shared edges cover exactly once, gaps never).
        let view = ShadowView::looking(
            Vec3::new(4.0, 4.0, 4.0),
            -Vec3::ONE.normalize(),
            Vec3::Y,
            ShadowProjection::Perspective { tan_half_fov: 0.4, near: 0.1, far: 20.0 },
            300,
        );
        let cube = mesh::cube();
        let map =
            render_depth(view, &[Caster { mesh: &cube, mesh_id: 0, world_from_local: Mat4::IDENTITY, cutout: None }]);
        let (centre, _) = view.project(view.view_from_world.transform_point3(Vec3::ZERO)).unwrap();
        let inscribed = 1.0 / (48f32.sqrt() * 0.4); // Radius 1 at distance √48, in map units.
        for j in 0..300 {
            for i in 0..300 {
                if view.texel_center(i, j).distance(centre) < inscribed * 0.95 {
                    assert!(map.at(i, j).is_finite(), "hole at texel ({i}, {j})");
                }
            }
        }
    }
}
