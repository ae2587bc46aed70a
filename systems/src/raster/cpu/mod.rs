//! The CPU rasterizer: vertex stage → assembly (clip, project, cull, bin) → tiles in parallel
//! (coverage, depth, MSAA, shading, resolve) → film.

mod assemble;
pub mod shade;
mod tile;
mod vertex;

/// Bytes of one transformed vertex (the memory estimate's per-vertex figure).
pub const VERTEX_BYTES: usize = std::mem::size_of::<vertex::VertexOut>();

use candela_engine::assets::Assets;
use candela_engine::image::Film;
use candela_engine::material::Material;
use candela_engine::texture::Texture;
use glam::Vec2;
use rayon::prelude::*;

use self::assemble::Assembly;
use self::tile::{TileContext, TileScratch};
use super::{Draw, Lighting, View};
use crate::rasterize::edge::SUBPIXEL;
use crate::rasterize::msaa::sample_offsets;

/// Tile side in pixels: 64×64 pixels × 16 samples × 16 bytes = 1 MiB at most, cache-resident.
pub const TILE: usize = 64;

/// A drawn view: the film, per-pixel motion if asked for (pixels, row-major), the work done.
#[derive(Debug)]
pub struct RasterOutput {
    pub film: Film,
    pub motion: Option<Vec<Vec2>>,
    pub stats: RasterStats,
}

/// Work done drawing one view.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RasterStats {
    pub triangles_submitted: u64,
    pub triangles_rasterized: u64,
    pub triangles_clipped: u64,
    pub triangles_backface_culled: u64,
    pub fragments: u64,
    pub samples: u64,
}

/// The screen divided into TILE×TILE tiles.
#[derive(Clone, Copy, Debug)]
pub struct TileGrid {
    pub tiles_x: usize,
    pub tiles_y: usize,
}

impl TileGrid {
    fn new(width: u32, height: u32) -> TileGrid {
        TileGrid { tiles_x: (width as usize).div_ceil(TILE), tiles_y: (height as usize).div_ceil(TILE) }
    }
    pub fn count(&self) -> usize {
        self.tiles_x * self.tiles_y
    }
    pub fn index(&self, tx: usize, ty: usize) -> usize {
        ty * self.tiles_x + tx
    }
    /// Tiles overlapped by an inclusive pixel box (already clamped to the screen).
    pub fn tile_range(&self, bbox: [i32; 4]) -> ([usize; 2], [usize; 2]) {
        ([bbox[0] as usize / TILE, bbox[1] as usize / TILE], [bbox[2] as usize / TILE, bbox[3] as usize / TILE])
    }
}

/// Draws `draws` into a new film. Runs on the current rayon pool (install the backend's first).
pub fn rasterize(
    view: &View,
    draws: &[Draw],
    materials: &[Material],
    textures: &Assets<Texture>,
    lighting: &Lighting,
) -> RasterOutput {
    let grid = TileGrid::new(view.width, view.height);
    let (vertices, offsets) = vertex::transform_vertices(view, draws, materials, textures, lighting);
    // 1/16-pixel sample offsets in the 1/256 fixed-point grid.
    let sample_offsets: Vec<[i64; 2]> =
        sample_offsets(view.msaa).iter().map(|&(x, y)| [x as i64 * SUBPIXEL / 16, y as i64 * SUBPIXEL / 16]).collect();
    let span = |axis: usize| {
        let values = sample_offsets.iter().map(|o| o[axis]);
        (values.clone().min().unwrap_or(0), values.max().unwrap_or(0))
    };
    let ((x_lo, x_hi), (y_lo, y_hi)) = (span(0), span(1));
    let sample_span = [[x_lo, y_lo], [x_hi, y_hi]];
    let chunks = Assembly {
        view,
        draws,
        vertices: &vertices,
        offsets: &offsets,
        materials,
        textures,
        lighting,
        grid: &grid,
        sample_span,
    }
    .run();
    let context =
        TileContext { view, chunks: &chunks, vertices: &vertices, materials, textures, lighting, sample_offsets };
    let tiles: Vec<_> = (0..grid.count())
        .into_par_iter()
        .map_init(TileScratch::default, |scratch, t| {
            let (tx, ty) = (t % grid.tiles_x, t / grid.tiles_x);
            let origin = [(tx * TILE) as i32, (ty * TILE) as i32];
            let size =
                [(view.width as i32 - origin[0]).min(TILE as i32), (view.height as i32 - origin[1]).min(TILE as i32)];
            let (pixels, motion, stats) = context.render(t, origin, size, scratch);
            (origin, size, pixels, motion, stats)
        })
        .collect();

    let mut film = Film::new(view.width, view.height);
    let mut stats = RasterStats {
        triangles_submitted: draws.iter().map(|d| d.mesh.triangles().len() as u64).sum(),
        triangles_rasterized: chunks.iter().map(|c| c.tris.len() as u64).sum(),
        triangles_clipped: chunks.iter().map(|c| c.clipped).sum(),
        triangles_backface_culled: chunks.iter().map(|c| c.backface_culled).sum(),
        ..RasterStats::default()
    };
    let width = view.width as usize;
    let mut motion = view.motion.map(|_| vec![Vec2::ZERO; width * view.height as usize]);
    let out = film.pixels_mut();
    for (origin, size, pixels, tile_motion, tile_stats) in tiles {
        for y in 0..size[1] as usize {
            let row = (origin[1] as usize + y) * width + origin[0] as usize;
            let span = y * size[0] as usize..(y + 1) * size[0] as usize;
            out[row..row + size[0] as usize].copy_from_slice(&pixels[span.clone()]);
            if let (Some(all), Some(tile)) = (motion.as_mut(), tile_motion.as_ref()) {
                all[row..row + size[0] as usize].copy_from_slice(&tile[span]);
            }
        }
        stats.fragments += tile_stats.fragments;
        stats.samples += tile_stats.samples;
    }
    RasterOutput { film, motion, stats }
}
