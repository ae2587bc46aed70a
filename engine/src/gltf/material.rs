//! glTF materials as Candela's: metallic-roughness onto `Pbr` with every texture (base colour
//! and emissive as sRGB colour, metallic-roughness — roughness in G, metallic in B —, normal with
//! its scale and occlusion with its strength as linear data), each reference with its own uv
//! set and `KHR_texture_transform`; `KHR_materials_emissive_strength`; double-sided; alpha MASK
//! as a cut-out; `KHR_materials_unlit` as an emitter of its base colour that reflects nothing
//! (an unlit surface shows its colour whatever the light, which is what emission is);
//! `KHR_materials_transmission` with `ior` and `volume` as a dielectric (`transmissive` says
//! how).
//!
//! **Samplers.** A Candela texture reference has one filter for magnification and
//! minification alike: glTF's `minFilter` decides it (minification is where filters differ):
//! `NEAREST` → Nearest, `LINEAR` → Bilinear, any mipmapped filter → Trilinear (Candela has no
//! nearest-level selection; trilinear is the mipmapped filter it has); without a `minFilter`, a
//! `magFilter` of `NEAREST` → Nearest (pixel art), else Trilinear (glTF leaves the choice to the
//! renderer). Wraps map one to one: `REPEAT`, `CLAMP_TO_EDGE` → Clamp, `MIRRORED_REPEAT`.
//!
//! Alpha BLEND is blended: composited back to front by the rasterizers, kept with probability
//! alpha by the tracers, cut at ½ by the shadow maps (`material::cutout`).

use std::collections::HashMap;

use glam::{Vec2, Vec3};
use gltf::material::AlphaMode;
use gltf::texture::{MagFilter, MinFilter, WrappingMode};

use super::accessor::Buffers;
use super::error::{GltfError, element};
use super::file::uri_bytes;
use super::report::GltfReport;
use crate::material::microfacet::Ggx;
use crate::material::{Cutout, Dielectric, Material, Pbr, ShadingFrequency, Surface, TextureSlot};
use crate::texture::{
    Channel, ColorSpace, Sampler, Texture, TextureFilter, UvSet, UvTransform, Wrap, WrapMode, texture_from_image,
};

/// A decoded image in one colour space.
#[derive(Debug)]
pub struct GltfTexture {
    /// "image 2 'name' (sRGB)": where it came from.
    pub name: String,
    pub texture: Texture,
}

/// How a material slot reads one of the import's textures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureUse {
    /// Index into `GltfImport::textures`.
    pub texture: usize,
    pub uv_set: UvSet,
    pub transform: UvTransform,
    pub sampler: Sampler,
    pub channel: Channel,
}

/// A material, its textures not yet in an asset store.
#[derive(Clone, Debug)]
pub struct GltfMaterial {
    pub name: String,
    pub material: Material,
    pub textures: Vec<(TextureSlot, TextureUse)>,
    /// False for alpha BLEND, drawn blended or not: its primitives cast no shadows
    /// (`gltf::spawn`).
    pub casts_shadows: bool,
}

impl GltfMaterial {
    /// Whether any texture reads uv set 1.
    pub fn reads_uv1(&self) -> bool {
        self.textures.iter().any(|(_, t)| t.uv_set == UvSet::Uv1)
    }
}

/// glTF's default material (for primitives without one): white, fully metallic and rough.
pub(super) fn default_material() -> GltfMaterial {
    let surface = Surface::Pbr(Pbr { base_color: Vec3::ONE, metallic: 1.0, roughness: 1.0 });
    GltfMaterial {
        name: "the default material".into(),
        material: Material::reflective(surface, false, ShadingFrequency::Phong),
        textures: Vec::new(),
        casts_shadows: true,
    }
}

/// Decodes each image once per colour space it is read in.
pub(super) struct Images<'a> {
    pub buffers: &'a Buffers<'a>,
    decoded: HashMap<(usize, ColorSpace), usize>,
    pub textures: Vec<GltfTexture>,
}

impl<'a> Images<'a> {
    pub fn new(buffers: &'a Buffers<'a>) -> Images<'a> {
        Images { buffers, decoded: HashMap::new(), textures: Vec::new() }
    }

    /// Texture `texture`'s image as a texture in `space`, decoded on first use.
    fn image(&mut self, texture: &gltf::Texture, space: ColorSpace) -> Result<usize, GltfError> {
        let image = texture.source();
        if let Some(&i) = self.decoded.get(&(image.index(), space)) {
            return Ok(i);
        }
        let path = self.buffers.path;
        let what = element("image", image.index(), image.name());
        let bytes = match image.source() {
            gltf::image::Source::View { view, .. } => self.buffers.view(&view)?.to_vec(),
            gltf::image::Source::Uri { uri, .. } => uri_bytes(path, &what, uri)?,
        };
        let decoded = image::load_from_memory(&bytes)
            .map_err(|e| GltfError::new(path, &what, format!("cannot decode it: {e}")))?;
        let texture = texture_from_image(decoded, space).map_err(|e| GltfError::new(path, &what, e.to_string()))?;
        let space_name = if space == ColorSpace::Srgb { "sRGB" } else { "linear" };
        self.textures.push(GltfTexture { name: format!("{what} ({space_name})"), texture });
        self.decoded.insert((image.index(), space), self.textures.len() - 1);
        Ok(self.textures.len() - 1)
    }

    /// A texture reference of material `owner`: its image in `space`, its sampler, uv set and
    /// transform.
    fn reference(
        &mut self,
        owner: &str,
        field: &str,
        r: Reference,
        space: ColorSpace,
        channel: Channel,
    ) -> Result<TextureUse, GltfError> {
        let path = self.buffers.path;
        let set = r.mapping.tex_coord.unwrap_or(r.tex_coord);
        let uv_set = match set {
            0 => UvSet::Uv0,
            1 => UvSet::Uv1,
            k => {
                return Err(GltfError::new(
                    path,
                    owner,
                    format!("{field} reads TEXCOORD_{k}; Candela reads uv sets 0 and 1"),
                ));
            }
        };
        let t = r.mapping.transform;
        if !(t.offset.is_finite() && t.rotation.is_finite() && t.scale.is_finite()) {
            return Err(GltfError::new(path, owner, format!("{field}'s KHR_texture_transform is not finite")));
        }
        let texture = self.image(&r.texture, space)?;
        Ok(TextureUse { texture, uv_set, transform: t, sampler: sampler(&r.texture.sampler()), channel })
    }
}

/// A texture reference as glTF writes it: the texture, its `texCoord`, and its
/// `KHR_texture_transform`.
struct Reference<'a> {
    texture: gltf::Texture<'a>,
    tex_coord: u32,
    mapping: UvMapping,
}

/// A `KHR_texture_transform`: the transform, and the uv set it may switch to.
#[derive(Clone, Copy, Default)]
struct UvMapping {
    transform: UvTransform,
    tex_coord: Option<u32>,
}

impl<'a> Reference<'a> {
    fn info(i: gltf::texture::Info<'a>) -> Reference<'a> {
        let mapping = i.texture_transform().map_or(UvMapping::default(), |t| UvMapping {
            transform: UvTransform {
                offset: Vec2::from_array(t.offset()),
                rotation: t.rotation(),
                scale: Vec2::from_array(t.scale()),
            },
            tex_coord: t.tex_coord(),
        });
        Reference { texture: i.texture(), tex_coord: i.tex_coord(), mapping }
    }

    /// A normal or occlusion texture, whose `KHR_texture_transform` `gltf` leaves as JSON (the
    /// extension applies to every texture reference; engines that read it on `Info` alone miss
    /// these two).
    fn untyped(texture: gltf::Texture<'a>, tex_coord: u32, extension: Option<&serde_json::Value>) -> Reference<'a> {
        let mapping = extension.map_or(UvMapping::default(), |v| {
            let pair = |key: &str, default: Vec2| {
                v.get(key)
                    .and_then(|p| Some(Vec2::new(p.get(0)?.as_f64()? as f32, p.get(1)?.as_f64()? as f32)))
                    .unwrap_or(default)
            };
            UvMapping {
                transform: UvTransform {
                    offset: pair("offset", Vec2::ZERO),
                    rotation: v.get("rotation").and_then(|r| r.as_f64()).unwrap_or(0.0) as f32,
                    scale: pair("scale", Vec2::ONE),
                },
                tex_coord: v.get("texCoord").and_then(|c| c.as_u64()).map(|c| c.min(u32::MAX as u64) as u32),
            }
        });
        Reference { texture, tex_coord, mapping }
    }
}

/// The mapping of the module doc.
fn sampler(s: &gltf::texture::Sampler) -> Sampler {
    let filter = match (s.min_filter(), s.mag_filter()) {
        (Some(MinFilter::Nearest), _) => TextureFilter::Nearest,
        (Some(MinFilter::Linear), _) => TextureFilter::Bilinear,
        (Some(_), _) => TextureFilter::Trilinear,
        (None, Some(MagFilter::Nearest)) => TextureFilter::Nearest,
        (None, _) => TextureFilter::Trilinear,
    };
    let wrap = |w: WrappingMode| match w {
        WrappingMode::Repeat => WrapMode::Repeat,
        WrappingMode::ClampToEdge => WrapMode::Clamp,
        WrappingMode::MirroredRepeat => WrapMode::MirroredRepeat,
    };
    Sampler { filter, wrap: Wrap { u: wrap(s.wrap_s()), v: wrap(s.wrap_t()) }, ..Sampler::default() }
}

/// `KHR_materials_transmission` on a non-metal, as a dielectric (`None` otherwise): the
/// interface of `KHR_materials_ior` (1.5 by default) with `KHR_materials_volume`'s thickness,
/// else — thin-walled, where glTF lets light through unbent — index-matched (η = 1: straight
/// through, and so without the reflection glTF keeps); GGX α = roughness²; the base colour
/// (its texture in the base slot, and vertex colours) tints the transmission. Candela's
/// dielectric transmits everything it does not reflect: a transmission factor below 1, a
/// transmission texture and the volume's attenuation are reported and drawn as full, clear
/// transmission.
fn transmissive(
    m: &gltf::Material,
    metallic: f32,
    roughness: f32,
    name: &str,
    report: &mut GltfReport,
) -> Result<Option<Material>, String> {
    let Some(t) = m.transmission() else { return Ok(None) };
    let factor = t.transmission_factor();
    if !(0.0..=1.0).contains(&factor) {
        return Err(format!("KHR_materials_transmission's transmissionFactor is {factor}; it must be in [0, 1]"));
    }
    if factor == 0.0 || metallic == 1.0 {
        return Ok(None);
    }
    if factor < 1.0 || t.transmission_texture().is_some() {
        report.skip(format!("{name}: transmission {factor} (or its texture) drawn as full transmission"));
    }
    let volume = m.volume().filter(|v| v.thickness_factor() > 0.0);
    if volume.as_ref().is_some_and(|v| v.attenuation_distance().is_finite()) {
        report.skip(format!("{name}: KHR_materials_volume attenuation ignored (no participating media)"));
    }
    let ior = match volume {
        Some(_) => m.ior().unwrap_or(1.5),
        None => {
            report.skip(format!("{name}: thin-walled transmission drawn as index-matched glass (no reflection)"));
            1.0
        }
    };
    if !(ior.is_finite() && ior >= 1.0) {
        return Err(format!("KHR_materials_ior is {ior}; it must be finite and ≥ 1"));
    }
    if m.alpha_mode() != AlphaMode::Opaque {
        report.skip(format!("{name}: alpha {:?} on a transmissive material drawn opaque", m.alpha_mode()));
    }
    let base = m.pbr_metallic_roughness().base_color_factor();
    let alpha = roughness * roughness;
    let surface = Surface::Dielectric(Dielectric {
        ior,
        ggx: Ggx { alpha_x: alpha, alpha_y: alpha },
        tint: Vec3::new(base[0], base[1], base[2]),
    });
    Ok(Some(Material::reflective(surface, true, ShadingFrequency::Phong)))
}

/// Material `m`.
pub(super) fn material(
    images: &mut Images,
    m: &gltf::Material,
    report: &mut GltfReport,
) -> Result<GltfMaterial, GltfError> {
    let path = images.buffers.path;
    let name = element("material", m.index().unwrap_or(0), m.name());
    let err = |message: String| GltfError::new(path, &name, message);
    let unit = |field: &str, v: f32| {
        if (0.0..=1.0).contains(&v) { Ok(v) } else { Err(err(format!("{field} is {v}; it must be in [0, 1]"))) }
    };
    let pbr = m.pbr_metallic_roughness();
    let base = pbr.base_color_factor();
    for (field, v) in [("baseColorFactor", &base[..]), ("emissiveFactor", &m.emissive_factor()[..])] {
        if let Some(v) = v.iter().find(|v| !(0.0..=1.0).contains(*v)) {
            return Err(err(format!("{field} has {v}; each component must be in [0, 1]")));
        }
    }
    let metallic = unit("metallicFactor", pbr.metallic_factor())?;
    let roughness = unit("roughnessFactor", pbr.roughness_factor())?;
    let strength = m.emissive_strength().unwrap_or(1.0);
    if !(strength.is_finite() && strength >= 0.0) {
        return Err(err(format!("KHR_materials_emissive_strength is {strength}; it must be finite and ≥ 0")));
    }
    let mut textures = Vec::new();
    let base_texture = pbr
        .base_color_texture()
        .map(|t| images.reference(&name, "baseColorTexture", Reference::info(t), ColorSpace::Srgb, Channel::R))
        .transpose()?;
    let mut material = if m.unlit() {
        let mut unlit = Material::reflective(Surface::Black, m.double_sided(), ShadingFrequency::Phong);
        unlit.emission = Vec3::new(base[0], base[1], base[2]);
        if let Some(t) = base_texture {
            textures.push((TextureSlot::Emission, t));
        }
        if m.alpha_mode() != AlphaMode::Opaque {
            report.skip(format!(
                "{name}: unlit with alpha {:?} drawn opaque (an emitter has no cut-out)",
                m.alpha_mode()
            ));
        }
        let casts_shadows = m.alpha_mode() != AlphaMode::Blend;
        return Ok(GltfMaterial { name, material: unlit, textures, casts_shadows });
    } else if let Some(glass) = transmissive(m, metallic, roughness, &name, report).map_err(err)? {
        glass
    } else {
        let surface = Surface::Pbr(Pbr { base_color: Vec3::new(base[0], base[1], base[2]), metallic, roughness });
        Material::reflective(surface, m.double_sided(), ShadingFrequency::Phong)
    };
    if let Some(t) = base_texture {
        textures.push((TextureSlot::Base, t));
    }
    if let Some(t) = pbr.metallic_roughness_texture() {
        let r = Reference::info(t);
        let roughness = images.reference(&name, "metallicRoughnessTexture", r, ColorSpace::Linear, Channel::G)?;
        textures.push((TextureSlot::Roughness, roughness));
        if matches!(material.surface, Surface::Pbr(_)) {
            textures.push((TextureSlot::Metallic, TextureUse { channel: Channel::B, ..roughness }));
        }
    }
    if let Some(t) = m.normal_texture() {
        let scale = t.scale();
        if !scale.is_finite() {
            return Err(err(format!("normalTexture.scale is {scale}")));
        }
        let r = Reference::untyped(t.texture(), t.tex_coord(), t.extension_value("KHR_texture_transform"));
        textures
            .push((TextureSlot::Normal, images.reference(&name, "normalTexture", r, ColorSpace::Linear, Channel::R)?));
        material.textures.normal_scale = scale;
    }
    if let Some(t) = m.occlusion_texture() {
        let strength = unit("occlusionTexture.strength", t.strength())?;
        let r = Reference::untyped(t.texture(), t.tex_coord(), t.extension_value("KHR_texture_transform"));
        textures.push((
            TextureSlot::Occlusion,
            images.reference(&name, "occlusionTexture", r, ColorSpace::Linear, Channel::R)?,
        ));
        material.textures.occlusion_strength = strength;
    }
    let emissive = m.emissive_factor();
    material.emission = Vec3::from_array(emissive) * strength;
    if let Some(t) = m.emissive_texture() {
        textures.push((
            TextureSlot::Emission,
            images.reference(&name, "emissiveTexture", Reference::info(t), ColorSpace::Srgb, Channel::R)?,
        ));
    }
    match m.alpha_mode() {
        AlphaMode::Opaque => {}
        // Reported by `transmissive`.
        _ if !matches!(material.surface, Surface::Pbr(_)) => {}
        AlphaMode::Mask if material.is_emissive() => {
            report.skip(format!(
                "{name}: alpha MASK on an emissive material drawn opaque (light samples would fall in its cuts)"
            ));
        }
        AlphaMode::Mask => {
            let cutoff = unit("alphaCutoff", m.alpha_cutoff().unwrap_or(0.5))?;
            material.cutout = Some(Cutout { cutoff, alpha: base[3], blend: false });
        }
        AlphaMode::Blend if material.is_emissive() => {
            report.skip(format!(
                "{name}: alpha BLEND on an emissive material drawn opaque (light samples would fall in its gaps)"
            ));
        }
        // Shadow maps cut a blended surface at ½ (`material::cutout`).
        AlphaMode::Blend => material.cutout = Some(Cutout { cutoff: 0.5, alpha: base[3], blend: true }),
    }
    Ok(GltfMaterial { name, material, textures, casts_shadows: m.alpha_mode() != AlphaMode::Blend })
}
