//! Textures as the GPU reads them: every texture of a scene in one storage buffer of u32 words,
//! the *texture pool*, filtered by `texture.wgsl` — the WGSL twin of `filter.rs` and `ewa.rs`
//! — in our own code rather than by hardware samplers, so compute shaders (which have no
//! implicit derivatives) and GL (which has no binding arrays) read textures the same way.
//!
//! Pool layout (words):
//!
//! | words | what |
//! |---|---|
//! | 0‥256 | the sRGB decoding table (`ColorSpace::decode8_table`, f32 bits): the GPU decodes a code with the very numbers Rust does |
//! | per texture, per level | a level record: first texel word, width, height, flags (bit 0 float texels, bit 1 sRGB) |
//! | then | the texels: 8-bit RGBA one word each (r in the low byte), float RGBA four words each |
//!
//! A texture reference on the GPU (`TextureRef` in `bsdf.wgsl`, 48 bytes) names its texture
//! by the word of its level-0 record and its level count, with its filter, wraps, anisotropy
//! and uv transform.
//!
//! One storage binding holds at most `max_storage_buffer_binding_size` bytes (128 MiB on
//! Mesa's adapters and WebGPU's defaults: one 4096² texture with its mips is 85 MiB), so the
//! pool is split into `TEXTURE_POOL_PARTS` bindings of 2^`part_shift` words each; word i is
//! word i mod 2^shift of part i >> shift (`texture_word` in `texture.wgsl`). A pool over all
//! parts is refused with the figures.

use bevy_ecs::resource::Resource;

use super::color_space::ColorSpace;
use super::filter::TextureFilter;
use super::image::{Texels, Texture};
use super::reference::{TextureRef, TextureSource, UvSet};
use super::solid::SolidKind;
use super::wrap::WrapMode;
use crate::assets::{Assets, Handle};
use crate::backend::{GpuContext, GpuError};
use crate::gpu_bytes::GpuBytes;

/// The WGSL twin of the filters; it reads the pool's parts `texture_pool0` … `texture_pool3`,
/// which the including shader declares (`pool_declarations`: binding numbers are the
/// shader's).
pub const TEXTURE_WGSL: &str = include_str!("texture.wgsl");

/// Storage bindings the pool is split across (GL's 16 storage buffers per stage leave the
/// raster's vertex stage room for four).
pub const TEXTURE_POOL_PARTS: usize = 4;
/// The largest part: 2^30 words (4 GiB), past which a binding's byte size leaves u32.
const MAX_PART_SHIFT: u32 = 30;

/// The WGSL declarations of the pool's parts in `group` at `bindings`.
pub fn pool_declarations(group: u32, bindings: [u32; TEXTURE_POOL_PARTS]) -> String {
    bindings
        .iter()
        .enumerate()
        .map(|(part, b)| format!("@group({group}) @binding({b}) var<storage, read> texture_pool{part}: array<u32>;\n"))
        .collect()
}

/// log2 of the words of one pool part on `gpu`: the most a binding there holds.
pub fn part_shift(gpu: &GpuContext) -> u32 {
    let limits = gpu.device.limits();
    let words = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size) / 4;
    words.max(1).ilog2().min(MAX_PART_SHIFT)
}

/// The pool on a device: its parts (unused ones bind the first, never read) and the part size.
#[derive(Debug)]
pub struct TexturePool {
    pub parts: [wgpu::Buffer; TEXTURE_POOL_PARTS],
    pub part_shift: u32,
    /// Whether it takes more than one part (`TEXTURE_POOL_SPLIT`: shaders for an unsplit pool
    /// read part 0 directly).
    pub split: bool,
}

impl TexturePool {
    /// `words` uploaded to `gpu` in parts of 2^`part_shift(gpu)` words (the shift the passes'
    /// pipelines are made with); refused with the figures when they need more parts than there
    /// are.
    pub fn new(gpu: &GpuContext, words: &GpuBytes) -> Result<TexturePool, GpuError> {
        let shift = part_shift(gpu);
        let part_bytes = 4usize << shift;
        let needed = words.len().div_ceil(part_bytes).max(1);
        if needed > TEXTURE_POOL_PARTS {
            let mib = |bytes: usize| bytes as f64 / (1u64 << 20) as f64;
            return Err(GpuError::Unsupported {
                adapter: gpu.summary.to_string(),
                what: format!(
                    "hold a texture pool of {:.2} MiB: {TEXTURE_POOL_PARTS} bindings of {:.2} MiB hold {:.2} MiB",
                    mib(words.len()),
                    mib(part_bytes),
                    mib(TEXTURE_POOL_PARTS * part_bytes)
                ),
            });
        }
        // (Copyable, so tests can read the parts back.)
        let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
        let mut uploaded: Vec<wgpu::Buffer> =
            words.0.chunks(part_bytes).map(|part| gpu.buffer_with("texture pool", usage, part)).collect();
        if uploaded.is_empty() {
            uploaded.push(gpu.buffer_with("texture pool", usage, &[0; 4]));
        }
        let parts = std::array::from_fn(|i| uploaded.get(i).unwrap_or(&uploaded[0]).clone());
        Ok(TexturePool { parts, part_shift: shift, split: uploaded.len() > 1 })
    }
}

/// Bytes of one `TextureRef` record.
pub const GPU_TEXTURE_REF_SIZE: usize = 48;
/// `TEXTURE_NONE`: a colour slot with no texture.
pub const NO_TEXTURE: u32 = u32::MAX;
/// A `TextureRef` record's info.x for a solid texture (`TEXTURE_SOLID`): no image in the pool.
pub const SOLID_TEXTURE: u32 = u32::MAX - 1;
/// Words before the first level record (the sRGB table).
const HEADER_WORDS: usize = 256;

/// Where each texture's level records start in the pool, and how many levels it has, by
/// handle index.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TextureLayout(pub Vec<(u32, u32)>);

impl TextureLayout {
    pub fn of(&self, handle: Handle<Texture>) -> (u32, u32) {
        self.0[handle.index()]
    }
}

/// Where `pool_bytes` puts each texture's level records.
pub fn texture_layout(textures: &Assets<Texture>) -> TextureLayout {
    let mut word = HEADER_WORDS as u32;
    TextureLayout(
        textures
            .iter()
            .map(|(_, t)| {
                let levels = t.levels().len() as u32;
                word += 4 * levels;
                (word - 4 * levels, levels)
            })
            .collect(),
    )
}

/// The pool's words for `textures` (all of them, in handle order) and its layout.
pub fn pool_bytes(textures: &Assets<Texture>) -> (GpuBytes, TextureLayout) {
    let mut out = GpuBytes::new();
    out.f32s(&ColorSpace::Srgb.decode8_table());
    let layout = texture_layout(textures);
    let records: usize = textures.iter().map(|(_, t)| 4 * t.levels().len()).sum();
    let mut texel_word = (HEADER_WORDS + records) as u32;
    for (_, t) in textures.iter() {
        for level in t.levels() {
            let (float, words) = match &level.texels {
                Texels::Rgba8(v) => (0, v.len() as u32),
                Texels::RgbaF32(v) => (1, 4 * v.len() as u32),
            };
            let srgb = (t.color_space() == ColorSpace::Srgb) as u32;
            out.u32s(&[texel_word, level.width, level.height, float | srgb << 1]);
            texel_word += words;
        }
    }
    for (_, t) in textures.iter() {
        for level in t.levels() {
            match &level.texels {
                Texels::Rgba8(v) => {
                    for texel in v {
                        out.u32s(&[u32::from_le_bytes(*texel)]);
                    }
                }
                Texels::RgbaF32(v) => {
                    for texel in v {
                        out.f32s(&texel.to_array());
                    }
                }
            }
        }
    }
    debug_assert_eq!(out.len() / 4, texel_word as usize);
    (out, layout)
}

fn filter_code(filter: TextureFilter) -> u32 {
    match filter {
        TextureFilter::Nearest => 0,
        TextureFilter::Bilinear => 1,
        TextureFilter::Trilinear => 2,
        TextureFilter::Anisotropic => 3,
        TextureFilter::Ewa => 4,
    }
}

/// The bit of a `TextureRef` record's info.w that selects uv set 1 (`TEXTURE_UV_SET_BIT`);
/// the wrap codes take bits 0–7 below it, the channel bits 9–10 above it
/// (`TEXTURE_CHANNEL_SHIFT`).
const UV_SET_BIT: u32 = 1 << 8;
const CHANNEL_SHIFT: u32 = 9;

fn wrap_code(mode: WrapMode) -> u32 {
    match mode {
        WrapMode::Repeat => 0,
        WrapMode::Clamp => 1,
        WrapMode::MirroredRepeat => 2,
    }
}

/// Appends a `TextureRef` record for `reference` (or an empty slot for `None`).
pub fn write_texture_ref(out: &mut GpuBytes, reference: Option<&TextureRef>, layout: &TextureLayout) {
    let Some(r) = reference else {
        out.u32s(&[NO_TEXTURE, 0, 0, 0]).f32s(&[0.0; 8]);
        return;
    };
    let channel = (r.channel as u32) << CHANNEL_SHIFT;
    let image = match r.source {
        TextureSource::Image(image) => image,
        TextureSource::Solid(solid) => {
            // info: the solid tag, its kind, its octaves, the channel; offset: frequency and
            // range (`solid_value` in texture.wgsl).
            let kind = match solid.kind {
                SolidKind::Checker => 0,
                SolidKind::Noise => 1,
            };
            out.u32s(&[SOLID_TEXTURE, kind, solid.octaves, channel]);
            out.f32s(&[solid.frequency, solid.low, solid.high, 0.0]).f32s(&[0.0; 4]);
            return;
        }
    };
    let (first, levels) = layout.of(image);
    let s = &r.sampler;
    let uv_set = match r.uv_set {
        UvSet::Uv0 => 0,
        UvSet::Uv1 => UV_SET_BIT,
    };
    let wrap = wrap_code(s.wrap.u) | wrap_code(s.wrap.v) << 4;
    out.u32s(&[first, levels, filter_code(s.filter), wrap | uv_set | channel]);
    let t = &r.transform;
    out.f32s(&[t.offset.x, t.offset.y, s.max_anisotropy, 0.0]);
    out.f32s(&t.linear().to_cols_array());
}

/// The texture pool on one device, kept current with the scene's `Assets<Texture>`: uploaded
/// when a texture is added or changed (its change tick), shared by every pass that reads
/// textures (raster and trace), never per pass.
#[derive(Resource, Debug, Default)]
pub struct GpuTextures {
    current: Option<Uploaded>,
}

#[derive(Debug)]
struct Uploaded {
    gpu: std::sync::Arc<GpuContext>,
    /// `Assets::change_tick` and length when uploaded.
    version: (u64, usize),
    pool: TexturePool,
    layout: TextureLayout,
}

impl GpuTextures {
    /// Makes the pool current on `gpu`; returns the bytes uploaded (0 when it already was).
    pub fn sync(&mut self, gpu: &std::sync::Arc<GpuContext>, textures: &Assets<Texture>) -> Result<u64, GpuError> {
        let version = (textures.change_tick(), textures.len());
        if self.current.as_ref().is_some_and(|u| std::sync::Arc::ptr_eq(&u.gpu, gpu) && u.version == version) {
            return Ok(0);
        }
        let (bytes, layout) = pool_bytes(textures);
        let pool = TexturePool::new(gpu, &bytes)?;
        self.current = Some(Uploaded { gpu: gpu.clone(), version, pool, layout });
        Ok(bytes.len() as u64)
    }

    /// The pool and its layout (after `sync`).
    pub fn current(&self) -> Option<(&TexturePool, &TextureLayout)> {
        self.current.as_ref().map(|u| (&u.pool, &u.layout))
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec4;

    use super::*;

    /// The codes and constants Rust writes and filters with are those `texture.wgsl` reads
    /// (read by naga from the assembled module).
    #[test]
    fn the_codes_and_constants_are_the_wgsl_ones() {
        use crate::texture::WrapMode;
        let pool = pool_declarations(0, [0, 1, 2, 3]);
        let wgsl = crate::wgsl::constants(&crate::wgsl::TEXTURE, &pool);
        assert_eq!(wgsl["TEXTURE_NONE"], NO_TEXTURE as f64);
        assert_eq!(wgsl["TEXTURE_SOLID"], SOLID_TEXTURE as f64);
        assert_eq!(wgsl["SOLID_MAX_OCTAVES"], crate::texture::solid::MAX_OCTAVES as f64);
        for (filter, name) in
            TextureFilter::ALL.into_iter().zip(["NEAREST", "BILINEAR", "TRILINEAR", "ANISOTROPIC", "EWA"])
        {
            assert_eq!(wgsl[&format!("FILTER_{name}")], filter_code(filter) as f64, "{filter}");
        }
        assert_eq!(wgsl["WRAP_REPEAT"], wrap_code(WrapMode::Repeat) as f64);
        assert_eq!(wgsl["WRAP_CLAMP"], wrap_code(WrapMode::Clamp) as f64);
        assert_eq!(wgsl["TEXTURE_UV_SET_BIT"], UV_SET_BIT as f64);
        assert_eq!(wgsl["TEXTURE_CHANNEL_SHIFT"], CHANNEL_SHIFT as f64);
        use crate::material::TextureSlot;
        let names = ["BASE", "SPECULAR", "EMISSION", "ROUGHNESS", "METALLIC", "SHININESS", "NORMAL", "OCCLUSION"];
        for (slot, name) in TextureSlot::ALL.into_iter().zip(names) {
            assert_eq!(wgsl[&format!("SLOT_{name}")], slot as usize as f64, "{slot:?}");
        }
        assert_eq!(wgsl["SLOTS"], TextureSlot::ALL.len() as f64);
        assert_eq!(wgsl["TEXTURE_WRAP_BITS"], (UV_SET_BIT - 1) as f64);
        // texture.wgsl takes every other mode for mirrored repeat.
        assert!(![wgsl["WRAP_REPEAT"], wgsl["WRAP_CLAMP"]].contains(&(wrap_code(WrapMode::MirroredRepeat) as f64)));
        use crate::texture::ewa::{ALPHA, AXIS_SCALE, DISC};
        for (name, rust) in [("EWA_ALPHA", ALPHA), ("EWA_AXIS_SCALE", AXIS_SCALE), ("EWA_DISC", DISC)] {
            assert_eq!(wgsl[name], rust as f64, "{name}");
        }
        assert_eq!(wgsl["TEXEL_INDEX_LIMIT"], crate::texture::filter::TEXEL_INDEX_LIMIT as f64);
        assert_eq!(wgsl["TEXTURE_MIN_POSITIVE"], f32::MIN_POSITIVE as f64);
    }

    /// Reads texel (x, y) of `level` back from the pool's words as `texture.wgsl` does.
    fn pool_texel(words: &[u32], first: u32, level: u32, x: u32, y: u32) -> Vec4 {
        let r = &words[(first + 4 * level) as usize..][..4];
        let i = (y * r[1] + x) as usize;
        if r[3] & 1 != 0 {
            let w = r[0] as usize + 4 * i;
            return Vec4::from_array(std::array::from_fn(|k| f32::from_bits(words[w + k])));
        }
        let code = words[r[0] as usize + i].to_le_bytes();
        let decode = |c: u8| if r[3] & 2 != 0 { f32::from_bits(words[c as usize]) } else { c as f32 / 255.0 };
        Vec4::new(decode(code[0]), decode(code[1]), decode(code[2]), code[3] as f32 / 255.0)
    }

    #[test]
    fn the_pool_holds_every_level_of_every_texture() {
        let mut textures = Assets::default();
        let codes = (0..5 * 3).map(|i| [i as u8 * 17, 255 - i as u8, 3, i as u8]).collect();
        textures.add(Texture::from_rgba8(5, 3, codes, ColorSpace::Srgb).unwrap());
        let floats = (0..4).map(|i| Vec4::new(i as f32, 0.5, 2.0, 1.0)).collect();
        textures.add(Texture::from_rgba_f32(2, 2, floats).unwrap());
        let linear = vec![[10, 20, 30, 40]; 4];
        textures.add(Texture::from_rgba8(4, 1, linear, ColorSpace::Linear).unwrap());
        let (bytes, layout) = pool_bytes(&textures);
        let words: Vec<u32> = bytes.0.chunks_exact(4).map(|b| u32::from_le_bytes(b.try_into().unwrap())).collect();
        for (h, t) in textures.iter() {
            let (first, levels) = layout.of(h);
            assert_eq!(levels as usize, t.levels().len());
            for (l, level) in t.levels().iter().enumerate() {
                for y in 0..level.height {
                    for x in 0..level.width {
                        assert_eq!(
                            pool_texel(&words, first, l as u32, x, y),
                            t.texel(l, x, y),
                            "{h:?} level {l} ({x}, {y})"
                        );
                    }
                }
            }
        }
    }
}
