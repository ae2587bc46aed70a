//! A material's textures: each colour parameter (the base colour — `Diffuse` albedo,
//! `BlinnPhong` kd, `Pbr` base colour, a `Conductor`'s or `Dielectric`'s tint —, `BlinnPhong`
//! ks, and emission) and each scalar one
//! (roughness, metallic, shininess) is a constant or a texture times that constant (glTF's
//! factor × texture; a scalar reads one channel of its texture, as glTF packs roughness in G and
//! metallic in B). A renderer resolves them at a shading point into a constant material
//! (`Material::at`), so every BSDF stays texture-free and each renderer looks textures up the
//! one way `texture::sample` defines.

use std::borrow::Cow;

use glam::{Vec2, Vec3, Vec4};

use super::{Material, Surface};
use crate::assets::Assets;
use crate::texture::{Texture, TextureFilter, TextureRef, UvSet};

/// Which parameter a texture feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TextureSlot {
    /// `Diffuse` albedo, `BlinnPhong` diffuse, `Pbr` base colour, a `Conductor`'s or
    /// `Dielectric`'s tint (RGB).
    Base,
    /// `BlinnPhong` specular (RGB).
    Specular,
    /// Emitted radiance (RGB).
    Emission,
    /// Perceptual roughness r: `Pbr`'s own; a `Conductor`'s or `Dielectric`'s α = r², so the
    /// texel t scales α by t² (one channel).
    Roughness,
    /// `Pbr` metallic (one channel).
    Metallic,
    /// `BlinnPhong` shininess (one channel).
    Shininess,
    /// A tangent-space normal map (RGB, linear: (2·texel − 1) scaled in x and y by the
    /// material's `normal_scale`, as glTF's `normalTexture`); not a parameter but the shading
    /// normal (`Material::normal_at`, then `math::mapped_normal`).
    Normal,
    /// An ambient-occlusion map (one channel): occlusion = 1 + strength·(texel − 1), as glTF's
    /// `occlusionTexture`, on the rasterizer's ambient term (`Material::occlusion`).
    Occlusion,
    /// A bump map's height (one channel, times the material's `bump_scale` in world units):
    /// like the normal map, not a parameter but the shading normal (`Material::height_gradient`,
    /// then `math::bumped_normal`). A material has a normal map or a bump map, not both.
    Height,
}

impl TextureSlot {
    pub const ALL: [TextureSlot; 9] = [
        TextureSlot::Base,
        TextureSlot::Specular,
        TextureSlot::Emission,
        TextureSlot::Roughness,
        TextureSlot::Metallic,
        TextureSlot::Shininess,
        TextureSlot::Normal,
        TextureSlot::Occlusion,
        TextureSlot::Height,
    ];

    /// Whether the slot reads one channel (else RGB).
    pub fn is_scalar(self) -> bool {
        matches!(
            self,
            TextureSlot::Roughness
                | TextureSlot::Metallic
                | TextureSlot::Shininess
                | TextureSlot::Occlusion
                | TextureSlot::Height
        )
    }

    /// Whether a solid texture may feed the slot: a parameter read at a surface point. Not the
    /// normal or bump map (their slopes are along the surface, and a solid's run through space),
    /// nor emission (a light sample knows no object-space point).
    pub fn takes_solid(self) -> bool {
        !matches!(self, TextureSlot::Normal | TextureSlot::Height | TextureSlot::Emission)
    }

    /// Whether the slot holds data (linear images), not colour (sRGB ones).
    pub fn is_data(self) -> bool {
        self.is_scalar() || self == TextureSlot::Normal
    }
}

/// The textures of a material's slots (`None`: the constant alone), in `TextureSlot::ALL`'s
/// order (the GPU record's too).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialTextures {
    slots: [Option<TextureRef>; 9],
    /// The normal map's x and y scale (glTF's `normalTexture.scale`).
    pub normal_scale: f32,
    /// The bump map's displacement per unit of height, in world units.
    pub bump_scale: f32,
    /// How much the occlusion map occludes (glTF's `occlusionTexture.strength`).
    pub occlusion_strength: f32,
}

impl Default for MaterialTextures {
    fn default() -> MaterialTextures {
        MaterialTextures { slots: [None; 9], normal_scale: 1.0, bump_scale: 1.0, occlusion_strength: 1.0 }
    }
}

impl MaterialTextures {
    pub fn get(&self, slot: TextureSlot) -> Option<&TextureRef> {
        self.slots[slot as usize].as_ref()
    }

    pub fn get_mut(&mut self, slot: TextureSlot) -> Option<&mut TextureRef> {
        self.slots[slot as usize].as_mut()
    }

    pub fn set(&mut self, slot: TextureSlot, texture: TextureRef) {
        self.slots[slot as usize] = Some(texture);
    }

    /// Every slot in `TextureSlot::ALL`'s order.
    pub fn slots(&self) -> &[Option<TextureRef>; 9] {
        &self.slots
    }

    /// The textures present.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut TextureRef> {
        self.slots.iter_mut().flatten()
    }

    /// Makes every texture read through `filter`.
    pub fn set_filter(&mut self, filter: TextureFilter) {
        for t in self.iter_mut() {
            t.sampler.filter = filter;
        }
    }

    pub fn is_empty(&self) -> bool {
        self.slots.iter().all(Option::is_none)
    }
}

/// Makes every texture of every material read through `filter` (what the sweep's
/// `texture_filter` knob and its point-lookup reference do); returns how many materials have
/// textures.
pub fn set_texture_filter(materials: &mut Assets<Material>, filter: TextureFilter) -> usize {
    change_textured(materials, |t| t.set_filter(filter))
}

/// Applies `change` to the textures of every textured material (only those count as changed);
/// returns how many there were.
fn change_textured(materials: &mut Assets<Material>, change: impl Fn(&mut MaterialTextures)) -> usize {
    let textured: Vec<_> = materials.iter().filter(|(_, m)| m.is_textured()).map(|(h, _)| h).collect();
    for &h in &textured {
        change(&mut materials.get_mut(h).textures);
    }
    textured.len()
}

/// Takes every texture off every material, leaving their constants (the benchmarks' untextured
/// baseline of a textured scene); returns how many materials had textures.
pub fn strip_textures(materials: &mut Assets<Material>) -> usize {
    change_textured(materials, |t| *t = MaterialTextures::default())
}

/// Where on a surface a material is resolved: the mesh's two uv sets (`mesh::uv_pair`: set 0
/// in xy, set 1 in zw), their derivatives per pixel step (zero for a point lookup), the vertex
/// colour there (white for a mesh without colours), and the object-space point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceUv {
    pub uv: Vec4,
    pub duv_dx: Vec4,
    pub duv_dy: Vec4,
    pub color: Vec4,
    /// The point in its mesh's own frame (object space), where solid textures are read.
    pub object: Vec3,
}

impl Default for SurfaceUv {
    fn default() -> SurfaceUv {
        SurfaceUv { uv: Vec4::ZERO, duv_dx: Vec4::ZERO, duv_dy: Vec4::ZERO, color: Vec4::ONE, object: Vec3::ZERO }
    }
}

impl SurfaceUv {
    /// A point lookup at uv set 0 `uv` (set 1 the same).
    pub fn point(uv: Vec2) -> SurfaceUv {
        SurfaceUv { uv: Vec4::new(uv.x, uv.y, uv.x, uv.y), ..SurfaceUv::default() }
    }
}

impl Material {
    pub fn is_textured(&self) -> bool {
        !self.textures.is_empty()
    }

    /// The normal map's tangent-space direction at `at` (unit; `None` without a map): the
    /// filtered texel's (2·rgb − 1) with x and y times `normal_scale`, as glTF decodes it.
    pub fn normal_at(&self, textures: &Assets<Texture>, at: &SurfaceUv) -> Option<Vec3> {
        let t = self.textures.get(TextureSlot::Normal)?;
        let s = self.textures.normal_scale;
        let m = (t.lookup(textures, at).truncate() * 2.0 - Vec3::ONE) * Vec3::new(s, s, 1.0);
        Some(m.try_normalize().unwrap_or(Vec3::Z))
    }

    /// Whether the shading normal comes from a normal map.
    pub fn has_normal_map(&self) -> bool {
        self.textures.get(TextureSlot::Normal).is_some()
    }

    /// The bump map's displacement gradient at `at` in its uv set's coordinates (world units
    /// per unit of u and of v; `None` without a map), with that set: the height's forward
    /// differences one texel of the base level apart along u and along v (the notes'
    /// h(u + 1, v) − h(u, v), per unit uv), read through the same filter and footprint, times
    /// `bump_scale`. A texel is 1/(width·|sᵤ|) of mesh u under a uv transform scaling u by
    /// sᵤ (its rotation keeps lengths). WGSL twin: `material_at`'s height slot.
    pub fn height_gradient(&self, textures: &Assets<Texture>, at: &SurfaceUv) -> Option<(UvSet, Vec2)> {
        let t = self.textures.get(TextureSlot::Height)?;
        let linear = t.transform.linear();
        // Validation gives bump maps images only: a solid's slope is along the surface, not uv.
        let image = textures.get(t.image()?);
        let steps = texel_steps([image.width(), image.height()], linear.x_axis.length(), linear.y_axis.length());
        let height = |shift: Vec2| {
            t.lookup(textures, &SurfaceUv { uv: at.uv + t.uv_set.shift(shift), ..*at })[t.channel as usize]
        };
        let h = height(Vec2::ZERO);
        let du = if steps.x > 0.0 { (height(Vec2::new(steps.x, 0.0)) - h) / steps.x } else { 0.0 };
        let dv = if steps.y > 0.0 { (height(Vec2::new(0.0, steps.y)) - h) / steps.y } else { 0.0 };
        Some((t.uv_set, Vec2::new(du, dv) * self.textures.bump_scale))
    }

    /// The emitted radiance at a point with uv sets `uv` (`mesh::uv_pair`): the emission times
    /// its texture's point lookup. What light sampling reads at a sampled point, which has no
    /// footprint (pbrt-v4's `DiffuseAreaLight` reads its image by point lookups too); a hit
    /// resolves emission with the other colours in `at`, filtered by the hit's footprint.
    pub fn emission_at(&self, textures: &Assets<Texture>, uv: Vec4) -> Vec3 {
        match self.textures.get(TextureSlot::Emission) {
            // A light point knows no object-space point: a solid here (validation refuses one)
            // leaves the constant, as `light::mean_emission` does.
            Some(t) if t.image().is_some() => {
                self.emission * t.lookup(textures, &SurfaceUv { uv, ..SurfaceUv::default() }).truncate()
            }
            _ => self.emission,
        }
    }

    /// The constant material this one is at `at`: each textured colour multiplied by its
    /// filtered texel (RGB; alpha is a later cut-out's), each textured scalar by its texel's
    /// channel (roughness as the slot says). Untextured materials come back borrowed, uncopied:
    /// renderers call this per hit and per pixel.
    pub fn at(&self, textures: &Assets<Texture>, at: &SurfaceUv) -> Cow<'_, Material> {
        let white = at.color.truncate() == Vec3::ONE;
        if !self.is_textured() && white {
            return Cow::Borrowed(self);
        }
        let mut out = *self;
        // The normal map is not a parameter: renderers read it from this material (`normal_at`).
        out.textures = MaterialTextures::default();
        for (slot, t) in TextureSlot::ALL.into_iter().zip(&self.textures.slots) {
            if let Some(t) = t {
                out.apply(slot, t.lookup(textures, at), t, self.textures.occlusion_strength);
            }
        }
        // After the textures, as the GPU's `material_at` then `tinted`.
        Cow::Owned(if white { out } else { out.tinted(at.color) })
    }

    /// This material under a vertex colour: the base colour (a conductor's or dielectric's
    /// tint) times its RGB (glTF's `COLOR_0`; alpha is a later cut-out's). WGSL twin `tinted` in
    /// bsdf.wgsl.
    pub fn tinted(mut self, color: Vec4) -> Material {
        let c = color.truncate();
        match &mut self.surface {
            Surface::Diffuse(d) => d.albedo *= c,
            Surface::BlinnPhong(b) => b.diffuse *= c,
            Surface::Pbr(p) => p.base_color *= c,
            Surface::Conductor(m) => m.tint *= c,
            Surface::Dielectric(d) => d.tint *= c,
            Surface::Black => {}
        }
        self
    }

    /// Multiplies the parameter `slot` feeds by `texel` (its RGB, or `reference`'s channel).
    fn apply(&mut self, slot: TextureSlot, texel: Vec4, reference: &TextureRef, occlusion_strength: f32) {
        let c = texel.truncate();
        let x = texel[reference.channel as usize];
        match (slot, &mut self.surface) {
            (TextureSlot::Emission, _) => self.emission *= c,
            (TextureSlot::Occlusion, _) => self.occlusion = 1.0 + occlusion_strength * (x - 1.0),
            (TextureSlot::Base, Surface::Diffuse(d)) => d.albedo *= c,
            (TextureSlot::Base, Surface::BlinnPhong(b)) => b.diffuse *= c,
            (TextureSlot::Base, Surface::Pbr(p)) => p.base_color *= c,
            (TextureSlot::Base, Surface::Conductor(m)) => m.tint *= c,
            (TextureSlot::Base, Surface::Dielectric(d)) => d.tint *= c,
            (TextureSlot::Specular, Surface::BlinnPhong(b)) => b.specular *= c,
            (TextureSlot::Shininess, Surface::BlinnPhong(b)) => b.shininess *= x,
            (TextureSlot::Roughness, Surface::Pbr(p)) => p.roughness *= x,
            (TextureSlot::Metallic, Surface::Pbr(p)) => p.metallic *= x,
            (TextureSlot::Roughness, Surface::Conductor(c)) => c.ggx = c.ggx.scaled(x * x),
            (TextureSlot::Roughness, Surface::Dielectric(d)) => d.ggx = d.ggx.scaled(x * x),
            // Validation gives a surface only the slots it has.
            _ => {}
        }
    }
}

/// The mesh-uv steps one texel apart along u and v of a `size` texture whose transform scales
/// u and v by `scale_u`, `scale_v` (0 where a scale is 0: no step, no slope).
fn texel_steps([width, height]: [u32; 2], scale_u: f32, scale_v: f32) -> Vec2 {
    let step = |texels: u32, scale: f32| if scale > 0.0 { 1.0 / (texels as f32 * scale) } else { 0.0 };
    Vec2::new(step(width, scale_u), step(height, scale_v))
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::material::microfacet::Ggx;
    use crate::material::{BlinnPhong, Conductor, Dielectric, Diffuse, Pbr, ShadingFrequency};
    use crate::texture::ColorSpace;

    /// Each slot multiplies exactly its colour: base into Diffuse albedo, BlinnPhong diffuse and
    /// Pbr base colour; specular into BlinnPhong's; metals and glass have no base colour. The
    /// resolved material is constant (no textures left).
    #[test]
    fn slots_multiply_their_own_colours() {
        let mut textures = Assets::default();
        // One linear texel (0.2, 0.4, 0.6): a point lookup reads it anywhere.
        let texture = textures.add(Texture::from_rgba8(1, 1, vec![[51, 102, 153, 255]], ColorSpace::Linear).unwrap());
        let texel = Vec3::new(0.2, 0.4, 0.6);
        let reference = TextureRef::new(texture);
        let with = |surface, base: bool, specular: bool| {
            let mut m = Material::reflective(surface, false, ShadingFrequency::Phong);
            if base {
                m.textures.set(TextureSlot::Base, reference);
            }
            if specular {
                m.textures.set(TextureSlot::Specular, reference);
            }
            m.at(&textures, &SurfaceUv::default()).into_owned()
        };
        let close = |a: Vec3, b: Vec3| a.abs_diff_eq(b, 1e-6);
        let Surface::Diffuse(d) = with(Surface::Diffuse(Diffuse { albedo: Vec3::splat(0.5) }), true, false).surface
        else {
            unreachable!()
        };
        assert!(close(d.albedo, 0.5 * texel), "{}", d.albedo);
        let plastic = BlinnPhong { diffuse: Vec3::ONE, specular: Vec3::splat(0.5), shininess: 20.0 };
        let resolved = with(Surface::BlinnPhong(plastic), true, true);
        let Surface::BlinnPhong(b) = resolved.surface else { unreachable!() };
        assert!(close(b.diffuse, texel) && close(b.specular, 0.5 * texel) && b.shininess == 20.0);
        assert!(!resolved.is_textured());
        let Surface::Pbr(p) =
            with(Surface::Pbr(Pbr { base_color: Vec3::ONE, metallic: 0.3, roughness: 0.7 }), true, false).surface
        else {
            unreachable!()
        };
        assert!(close(p.base_color, texel) && p.metallic == 0.3 && p.roughness == 0.7);
        let ggx = Ggx { alpha_x: 0.1, alpha_y: 0.1 };
        let gold = Conductor { eta: Vec3::ONE, k: Vec3::ONE, ggx, tint: Vec3::splat(0.5) };
        let Surface::Conductor(c) = with(Surface::Conductor(gold), true, false).surface else { unreachable!() };
        assert!(close(c.tint, 0.5 * texel) && c.eta == gold.eta && c.ggx == ggx);
        let glass = Dielectric { ior: 1.5, ggx, tint: Vec3::ONE };
        let Surface::Dielectric(d) = with(Surface::Dielectric(glass), true, false).surface else { unreachable!() };
        assert!(close(d.tint, texel) && d.ior == 1.5 && d.ggx == ggx);
        // A specular map has nothing to tint on a metal.
        assert_eq!(with(Surface::Conductor(gold), false, true).surface, Surface::Conductor(gold));
    }

    /// A bilinear height ramp h = 16u − ½ (texel i holds i, its centre at (i + ½)/16) read
    /// through a transform halving u: the gradient is 16·½ = 8 per unit mesh u, times the
    /// scale, and nothing along v; without a bump map there is none.
    #[test]
    fn a_height_ramp_gives_its_slope() {
        let mut textures = Assets::default();
        let ramp = (0..16).map(|i| Vec4::new(i as f32, 0.0, 0.0, 1.0)).collect();
        let ramp = textures.add(Texture::from_rgba_f32(16, 1, ramp).unwrap());
        let mut m =
            Material::reflective(Surface::Diffuse(Diffuse { albedo: Vec3::ONE }), false, ShadingFrequency::Phong);
        assert_eq!(m.height_gradient(&textures, &SurfaceUv::default()), None);
        let mut reference = TextureRef::new(ramp);
        reference.sampler.filter = crate::texture::TextureFilter::Bilinear;
        reference.sampler.wrap = crate::texture::Wrap::both(crate::texture::WrapMode::Clamp);
        reference.transform = crate::texture::UvTransform { scale: Vec2::new(0.5, 1.0), ..Default::default() };
        m.textures.set(TextureSlot::Height, reference);
        m.textures.bump_scale = 0.1;
        for u in [0.2, 0.5, 0.9] {
            let (set, g) = m.height_gradient(&textures, &SurfaceUv::point(Vec2::new(u, 0.5))).unwrap();
            // 1e-5: the one-texel difference of two bilinear lookups of values up to 15 (a few
            // ULP of 15, divided by the step 1/8).
            assert!(set == UvSet::Uv0 && g.abs_diff_eq(Vec2::new(0.8, 0.0), 1e-5), "u = {u}: {g}");
        }
    }
}
