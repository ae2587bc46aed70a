//! Materials: a surface model (its BRDF) plus optional emission. The raster pass shades with the
//! same `eval` the path tracer will use, so the two answer to one definition.
//!
//! All directions are world-space unit vectors pointing away from the surface: `n` the shading
//! normal, `wo` towards the viewer, `wi` towards the light.

mod blinn_phong;
mod conductor;
mod cutout;
mod dielectric;
mod diffuse;
pub mod fresnel;
pub mod gpu;
pub mod microfacet;
mod pbr;
#[cfg(test)]
mod tests;
mod textures;

use glam::{Vec2, Vec3};

pub use blinn_phong::BlinnPhong;
pub use conductor::Conductor;
pub use cutout::{Cutout, blend_threshold};
pub use dielectric::Dielectric;
pub use diffuse::Diffuse;
pub use pbr::Pbr;
pub use textures::{MaterialTextures, SurfaceUv, TextureSlot, set_texture_filter, strip_textures};

use crate::math::ShadingFrame;

/// A sampled incident direction (BSDF-sampling) in the shading frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    pub wi: Vec3,
    /// f·|cos θi| / pdf (for delta lobes: the lobe's weight over its selection probability).
    pub weight: Vec3,
    /// Solid-angle density (for delta lobes: the discrete selection probability).
    pub pdf: f32,
    /// A perfectly specular lobe: no other technique can produce wi.
    pub delta: bool,
    /// Relative index of refraction of the crossing (1 for reflection), for Russian roulette.
    pub eta: f32,
}

/// A surface's scattering model. A closed set (`enum` + `match`), extended by later passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// Reflects nothing: a pure emitter.
    Black,
    Diffuse(Diffuse),
    BlinnPhong(BlinnPhong),
    Conductor(Conductor),
    Dielectric(Dielectric),
    Pbr(Pbr),
}

/// Which quantity is interpolated across a triangle before lighting.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ShadingFrequency {
    /// One lighting evaluation per triangle, with its geometric normal, at its centroid.
    Flat,
    /// Lighting per vertex, colours interpolated.
    Gouraud,
    /// Normals interpolated, lighting per pixel.
    #[default]
    Phong,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub surface: Surface,
    /// Emitted radiance, W·sr⁻¹·m⁻², linear RGB (zero for non-emitters).
    pub emission: Vec3,
    /// One-sided surfaces are back-face culled in raster and emit only from their front.
    pub two_sided: bool,
    pub shading: ShadingFrequency,
    /// Textures multiplying the colour parameters (none for a constant material).
    pub textures: MaterialTextures,
    /// The ambient occlusion an occlusion map gives at a shading point (1: none), resolved by
    /// `Material::at`. The rasterizer's ambient term alone reads it: the tracer computes
    /// occlusion itself, by tracing, and ignores the map.
    pub occlusion: f32,
    /// An alpha cut-out (`None`: opaque everywhere).
    pub cutout: Option<Cutout>,
}

impl Material {
    /// A non-emitting, untextured material.
    pub fn reflective(surface: Surface, two_sided: bool, shading: ShadingFrequency) -> Material {
        Material {
            surface,
            emission: Vec3::ZERO,
            two_sided,
            shading,
            textures: MaterialTextures::default(),
            occlusion: 1.0,
            cutout: None,
        }
    }

    pub fn is_emissive(&self) -> bool {
        self.emission.max_element() > 0.0
    }
}

impl Surface {
    /// BRDF value f(wo, wi) (sr⁻¹) for world-space directions around the normal n, reflection
    /// only: the raster pass's view of every model (transmission and delta lobes give zero).
    pub fn eval(&self, n: Vec3, wo: Vec3, wi: Vec3) -> Vec3 {
        if n.dot(wi) <= 0.0 || n.dot(wo) <= 0.0 {
            return Vec3::ZERO;
        }
        match self {
            Surface::Diffuse(d) => d.eval(),
            Surface::BlinnPhong(b) => b.eval(n, wo, wi),
            _ => {
                let frame = ShadingFrame::from_normal(n);
                self.eval_local(frame.to_local(wo), frame.to_local(wi))
            }
        }
    }

    /// f(wo, wi) in the shading frame (z = n), both sides (transmission included).
    pub fn eval_local(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        match self {
            Surface::Black => Vec3::ZERO,
            Surface::Diffuse(d) => d.eval_local(wo, wi),
            Surface::BlinnPhong(b) => b.eval_local(wo, wi),
            Surface::Conductor(c) => c.eval(wo, wi),
            Surface::Dielectric(d) => d.eval(wo, wi),
            Surface::Pbr(p) => p.eval(wo, wi),
        }
    }

    /// Solid-angle density with which `sample_local` returns wi (0 for delta lobes).
    pub fn pdf_local(&self, wo: Vec3, wi: Vec3) -> f32 {
        match self {
            Surface::Black => 0.0,
            Surface::Diffuse(d) => d.pdf(wo, wi),
            Surface::BlinnPhong(b) => b.pdf(wo, wi),
            Surface::Conductor(c) => c.pdf(wo, wi),
            Surface::Dielectric(d) => d.pdf(wo, wi),
            Surface::Pbr(p) => p.pdf(wo, wi),
        }
    }

    /// Draws wi given wo; `u1` picks a lobe, `u` places the direction.
    pub fn sample_local(&self, wo: Vec3, u1: f32, u: Vec2) -> Option<BsdfSample> {
        match self {
            Surface::Black => None,
            Surface::Diffuse(d) => d.sample(wo, u),
            Surface::BlinnPhong(b) => b.sample(wo, u1, u),
            Surface::Conductor(c) => c.sample(wo, u),
            Surface::Dielectric(d) => d.sample(wo, u1, u),
            Surface::Pbr(p) => p.sample(wo, u1, u),
        }
    }

    /// Whether every lobe is a delta (light sampling cannot help).
    pub fn is_delta(&self) -> bool {
        match self {
            Surface::Conductor(c) => c.ggx.is_smooth(),
            Surface::Dielectric(d) => d.is_specular(),
            _ => false,
        }
    }

    /// Whether light passes through (the tracer must not flip its frame for two-sidedness).
    pub fn transmits(&self) -> bool {
        matches!(self, Surface::Dielectric(_))
    }

    /// The colour that multiplies ambient radiance (the notes' k_a): the diffuse albedo.
    pub fn ambient_albedo(&self) -> Vec3 {
        match self {
            Surface::Black | Surface::Conductor(_) | Surface::Dielectric(_) => Vec3::ZERO,
            Surface::Diffuse(d) => d.albedo,
            Surface::BlinnPhong(b) => b.diffuse,
            Surface::Pbr(p) => p.diffuse_albedo(),
        }
    }

    /// The Lambertian part of the BRDF (albedo/π), which area lights integrate exactly.
    pub fn diffuse_brdf(&self) -> Vec3 {
        self.ambient_albedo() / std::f32::consts::PI
    }

    /// The BRDF without its Lambertian part, for lights integrated by a representative direction.
    pub fn glossy_eval(&self, n: Vec3, wo: Vec3, wi: Vec3) -> Vec3 {
        if n.dot(wi) <= 0.0 || n.dot(wo) <= 0.0 {
            return Vec3::ZERO;
        }
        match self {
            Surface::BlinnPhong(b) => b.specular_lobe(n, wo, wi),
            Surface::Conductor(_) => self.eval(n, wo, wi),
            Surface::Pbr(p) => {
                let frame = ShadingFrame::from_normal(n);
                p.specular_eval(frame.to_local(wo), frame.to_local(wi))
            }
            _ => Vec3::ZERO,
        }
    }
}
