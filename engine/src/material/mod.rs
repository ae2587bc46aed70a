//! Materials: a surface model (its BRDF) plus optional emission. The raster pass shades with the
//! same `eval` the path tracer will use, so the two answer to one definition.
//!
//! All directions are world-space unit vectors pointing away from the surface: `n` the shading
//! normal, `wo` towards the viewer, `wi` towards the light.

mod blinn_phong;
mod diffuse;

use glam::Vec3;

pub use blinn_phong::BlinnPhong;
pub use diffuse::Diffuse;

/// A surface's scattering model. A closed set (`enum` + `match`), extended by later passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// Reflects nothing: a pure emitter.
    Black,
    Diffuse(Diffuse),
    BlinnPhong(BlinnPhong),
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
}

impl Material {
    pub fn is_emissive(&self) -> bool {
        self.emission.max_element() > 0.0
    }
}

impl Surface {
    /// BRDF value f(wo, wi) (sr⁻¹); zero when either direction is below the surface.
    pub fn eval(&self, n: Vec3, wo: Vec3, wi: Vec3) -> Vec3 {
        if n.dot(wi) <= 0.0 || n.dot(wo) <= 0.0 {
            return Vec3::ZERO;
        }
        match self {
            Surface::Black => Vec3::ZERO,
            Surface::Diffuse(d) => d.eval(),
            Surface::BlinnPhong(b) => b.eval(n, wo, wi),
        }
    }

    /// The colour that multiplies ambient radiance (the notes' k_a): the diffuse albedo.
    pub fn ambient_albedo(&self) -> Vec3 {
        match self {
            Surface::Black => Vec3::ZERO,
            Surface::Diffuse(d) => d.albedo,
            Surface::BlinnPhong(b) => b.diffuse,
        }
    }

    /// The Lambertian part of the BRDF (albedo/π), which area lights integrate exactly.
    pub fn diffuse_brdf(&self) -> Vec3 {
        self.ambient_albedo() / std::f32::consts::PI
    }

    /// The BRDF without its Lambertian part, for lights integrated by a representative direction.
    pub fn glossy_eval(&self, n: Vec3, wo: Vec3, wi: Vec3) -> Vec3 {
        match self {
            Surface::BlinnPhong(b) if n.dot(wi) > 0.0 && n.dot(wo) > 0.0 => b.specular_lobe(n, wo, wi),
            _ => Vec3::ZERO,
        }
    }
}
