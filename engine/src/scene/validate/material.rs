//! Materials: albedos in [0, 1], positive roughness and indices of refraction, emission only
//! where a scene may emit.

use super::At;
use crate::material::microfacet::Ggx;
use crate::material::{BlinnPhong, Conductor, Dielectric, Diffuse, Material, Pbr, ShadingFrequency, Surface};
use crate::scene::SceneError;
use crate::scene::desc::*;

fn iso(alpha: f32) -> Ggx {
    Ggx { alpha_x: alpha, alpha_y: alpha }
}

pub(super) fn material(at: &At, m: &MaterialDesc, allow_emission: bool) -> Result<Material, SceneError> {
    Ok(match m {
        MaterialDesc::Diffuse { albedo, two_sided, shading } => Material::reflective(
            Surface::Diffuse(Diffuse { albedo: at.non_negative_rgb("albedo", *albedo)? }),
            *two_sided,
            *shading,
        ),
        MaterialDesc::BlinnPhong { diffuse, specular, shininess, two_sided, shading } => Material::reflective(
            Surface::BlinnPhong(BlinnPhong {
                diffuse: at.non_negative_rgb("diffuse", *diffuse)?,
                specular: at.non_negative_rgb("specular", *specular)?,
                shininess: at.positive("shininess", *shininess)?,
            }),
            *two_sided,
            *shading,
        ),
        MaterialDesc::Conductor { eta, k, alpha, roughness, alpha_x, alpha_y, two_sided } => {
            let ggx = match (alpha, roughness, alpha_x, alpha_y) {
                (None, None, None, None) => Ggx { alpha_x: 0.0, alpha_y: 0.0 },
                (Some(a), None, None, None) => iso(at.unit("alpha", *a)?),
                (None, Some(r), None, None) => iso(at.unit("roughness", *r)?.powi(2)),
                (None, None, Some(x), Some(y)) => {
                    Ggx { alpha_x: at.unit("alpha_x", *x)?, alpha_y: at.unit("alpha_y", *y)? }
                }
                _ => return Err(at.err("alpha", "give one of `alpha`, `roughness`, or both `alpha_x` and `alpha_y`")),
            };
            Material::reflective(
                Surface::Conductor(Conductor {
                    eta: at.non_negative_rgb("eta", *eta)?,
                    k: at.non_negative_rgb("k", *k)?,
                    ggx,
                }),
                *two_sided,
                ShadingFrequency::Phong,
            )
        }
        MaterialDesc::Dielectric { ior, alpha, roughness } => {
            let ggx = match (alpha, roughness) {
                (None, None) => iso(0.0),
                (Some(a), None) => iso(at.unit("alpha", *a)?),
                (None, Some(r)) => iso(at.unit("roughness", *r)?.powi(2)),
                _ => return Err(at.err("alpha", "give `alpha` or `roughness`, not both")),
            };
            Material::reflective(
                Surface::Dielectric(Dielectric { ior: at.positive("ior", *ior)?, ggx }),
                true,
                ShadingFrequency::Phong,
            )
        }
        MaterialDesc::Pbr { base_color, metallic, roughness, two_sided, shading } => Material::reflective(
            Surface::Pbr(Pbr {
                base_color: at.non_negative_rgb("base_color", *base_color)?,
                metallic: at.unit("metallic", *metallic)?,
                roughness: at.unit("roughness", *roughness)?,
            }),
            *two_sided,
            *shading,
        ),
        MaterialDesc::Emissive { radiance, surface, two_sided } => {
            if !allow_emission {
                return Err(at.err("surface", "an Emissive material cannot be the surface of another"));
            }
            let base = match surface {
                Some(s) => material(at, s, false)?,
                None => Material::reflective(Surface::Black, false, ShadingFrequency::default()),
            };
            Material {
                emission: at.non_negative_rgb("radiance", *radiance)?,
                two_sided: *two_sided || base.two_sided,
                ..base
            }
        }
    })
}
