//! Alpha cut-outs (glTF's `alphaMode: MASK`): a surface is there where its alpha — the
//! cut-out's factor times the base texture's alpha times the vertex colour's — is at least the
//! cutoff, and absent elsewhere, for every ray and every pass: the camera's view, the shadow
//! maps' depth passes, and the tracers' camera, bounce and shadow rays (an any-hit test during
//! BVH traversal).
//!
//! **Blended alpha** (glTF's `BLEND`, `Cutout::blend`) is the same alpha read the same way, used
//! three ways: the rasterizers composite the surface over what lies behind it (`over`, drawn
//! back to front after the opaque surfaces, `raster`); the tracers keep it with probability
//! alpha — a hit is cut where alpha ≤ u, u uniform per ray and primitive (`blend_threshold`),
//! so a pixel's mean converges to the blend and shadow rays see partial occluders; the shadow
//! maps' depth passes cut it at `cutoff` (0.5), as a mask (a depth map holds no fraction).
//!
//! **One lookup rule.** Alpha is read by a point lookup of the base texture: its filter at a
//! zero footprint, which is `Nearest` for a nearest-filtered texture and bilinear at the base
//! level for every other filter (`texture::sample` reduces to those at a zero footprint). Rays
//! have no footprint where BVH traversal tests them, and one rule keeps the rasterizer's cut
//! where the tracer's is: the raster tests it once per pixel, at the point it shades (MSAA
//! samples share the pixel's verdict, as a fragment shader's `discard` does).

use glam::{Vec3, Vec4};

use super::{Material, SurfaceUv, TextureSlot};
use crate::assets::Assets;
use crate::sampling::{hash_key, unit_float};
use crate::texture::Texture;

/// A material's cut-out: alpha = `alpha` × base texel alpha × vertex alpha, cut below `cutoff`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cutout {
    /// glTF's `alphaCutoff` (default 0.5).
    pub cutoff: f32,
    /// The base colour factor's alpha (glTF's `baseColorFactor[3]`).
    pub alpha: f32,
    /// Blended (glTF's `BLEND`), not masked: see the module doc.
    pub blend: bool,
}

/// The uniform threshold in [0, 1) against which a tracer tests a blended surface's alpha
/// where a ray meets primitive `prim` (the sphere's is 0): a hash of the ray's bits in the
/// instance's frame and the primitive, so it is the same on any thread count, independent
/// between samples, bounces and shadow rays (their rays differ), and between the layers one ray
/// crosses. WGSL twin `blend_threshold` in sampling/rng.wgsl (it needs only the hash).
pub fn blend_threshold(origin: Vec3, dir: Vec3, prim: u32) -> f32 {
    let bits = |v: f32| v.to_bits() as u64;
    let seed = bits(origin.x) | bits(origin.y) << 32;
    let sample = bits(dir.x) | bits(dir.y) << 32;
    let dimension = (dir.z.to_bits() ^ prim.wrapping_mul(0x9E37_79B1)) as u64;
    unit_float(hash_key(seed, bits(origin.z), sample, dimension))
}

impl Material {
    /// The alpha at a point with uv sets `uv` (`mesh::uv_pair`) and vertex colour `color`, by
    /// the point-lookup rule (1 without a cut-out). WGSL twin `alpha_at` in texture.wgsl.
    pub fn alpha_at(&self, textures: &Assets<Texture>, uv: Vec4, color: Vec4) -> f32 {
        let Some(cutout) = self.cutout else { return 1.0 };
        let texel = self
            .textures
            .get(TextureSlot::Base)
            .map_or(1.0, |t| t.lookup(textures, &SurfaceUv { uv, ..SurfaceUv::default() }).w);
        cutout.alpha * texel * color.w
    }

    /// Whether the surface is absent at that point: its alpha below the cutoff. What the
    /// shadow maps test, blended surfaces included, and the rasterizers for masked ones.
    pub fn is_cut(&self, textures: &Assets<Texture>, uv: Vec4, color: Vec4) -> bool {
        self.cutout.is_some_and(|c| self.alpha_at(textures, uv, color) < c.cutoff)
    }

    /// Whether a ray whose threshold there is `u` (`blend_threshold`) misses the surface: a
    /// masked one where `is_cut`, a blended one where its alpha ≤ u (so it is kept with
    /// probability alpha). What the tracers test. WGSL twin `is_cut_by`.
    pub fn is_cut_by(&self, textures: &Assets<Texture>, uv: Vec4, color: Vec4, u: f32) -> bool {
        self.cutout.is_some_and(|c| {
            let alpha = self.alpha_at(textures, uv, color);
            if c.blend { alpha <= u } else { alpha < c.cutoff }
        })
    }

    /// Whether the material blends (the rasterizers composite it instead of cutting it).
    pub fn blends(&self) -> bool {
        self.cutout.is_some_and(|c| c.blend)
    }

    /// Whether any point can be cut: renderers skip the alpha test for other materials.
    pub fn has_cutout(&self) -> bool {
        self.cutout.is_some()
    }
}

#[cfg(test)]
mod tests {
    use glam::{Vec2, Vec3};

    use super::*;
    use crate::material::{Diffuse, ShadingFrequency, Surface};
    use crate::texture::{ColorSpace, TextureFilter, TextureRef};

    /// A 2×1 texture, alpha 0 on the left texel and 255 on the right, read nearest: cut on the
    /// left, kept on the right; the factor and the vertex alpha multiply in; no cut-out, no cut.
    #[test]
    fn alpha_multiplies_and_cuts_below_the_cutoff() {
        let mut textures = Assets::default();
        let texture = textures
            .add(Texture::from_rgba8(2, 1, vec![[255, 255, 255, 0], [255, 255, 255, 255]], ColorSpace::Srgb).unwrap());
        let mut m =
            Material::reflective(Surface::Diffuse(Diffuse { albedo: Vec3::ONE }), false, ShadingFrequency::Phong);
        let (left, right) = (Vec2::new(0.25, 0.5), Vec2::new(0.75, 0.5));
        let at = |p: Vec2| Vec4::new(p.x, p.y, p.x, p.y);
        assert!(!m.is_cut(&textures, at(left), Vec4::ONE) && m.alpha_at(&textures, at(left), Vec4::ONE) == 1.0);
        let mut reference = TextureRef::new(texture);
        reference.sampler.filter = TextureFilter::Nearest;
        m.textures.set(TextureSlot::Base, reference);
        m.cutout = Some(Cutout { cutoff: 0.5, alpha: 0.8, blend: false });
        assert!(m.is_cut(&textures, at(left), Vec4::ONE));
        assert!(!m.is_cut(&textures, at(right), Vec4::ONE));
        assert_eq!(m.alpha_at(&textures, at(right), Vec4::new(1.0, 1.0, 1.0, 0.5)), 0.4);
        assert!(m.is_cut(&textures, at(right), Vec4::new(1.0, 1.0, 1.0, 0.5)));
    }

    /// A blended surface of alpha a is kept by a fraction a of the thresholds (the thresholds
    /// of 10⁵ random rays: within 0.005 of a, 3.3σ of the binomial at a = ½), and a masked one
    /// by all or none; a threshold biased towards 0 (u²) keeps it too often, by the negative
    /// control's 1/3 − 1/4 at a = ½.
    #[test]
    fn a_blended_surface_is_kept_with_probability_alpha() {
        let textures = Assets::default();
        let n = 100_000;
        let rays: Vec<(Vec3, Vec3, u32)> = (0..n as u64)
            .map(|i| {
                let r = |d| unit_float(hash_key(17, i, 0, d)) * 2.0 - 1.0;
                (Vec3::new(r(0), r(1), r(2)), Vec3::new(r(3), r(4), r(5)).normalize(), i as u32 % 7)
            })
            .collect();
        let kept = |blend: bool, alpha: f32, threshold: &dyn Fn(f32) -> f32| {
            let mut m =
                Material::reflective(Surface::Diffuse(Diffuse { albedo: Vec3::ONE }), false, ShadingFrequency::Phong);
            m.cutout = Some(Cutout { cutoff: 0.5, alpha, blend });
            let cut = |(o, d, p): &(Vec3, Vec3, u32)| {
                m.is_cut_by(&textures, Vec4::ZERO, Vec4::ONE, threshold(blend_threshold(*o, *d, *p)))
            };
            rays.iter().filter(|r| !cut(r)).count() as f32 / n as f32
        };
        for alpha in [0.0, 0.25, 0.5, 0.9, 1.0] {
            let fraction = kept(true, alpha, &|u| u);
            // Derived: the binomial's σ is √(α(1 − α)/n) ≤ 0.0016 at n = 10⁵; 0.005 is 3.2σ.
            assert!((fraction - alpha).abs() <= 0.005, "alpha {alpha}: kept {fraction}");
            if alpha == 0.5 {
                // u² ≤ ½ ⇔ u ≤ 0.707: kept by 0.707 of the rays, 0.207 from α; 0.1 is half that
                // (derived), 60σ of the binomial.
                assert!((kept(true, alpha, &|u| u * u) - alpha).abs() > 0.1, "the biased threshold is not told apart");
            }
            assert_eq!(kept(false, alpha, &|u| u), if alpha >= 0.5 { 1.0 } else { 0.0 }, "a mask at alpha {alpha}");
        }
    }
}
