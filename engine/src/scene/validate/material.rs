//! Materials: albedos in [0, 1], positive roughness and indices of refraction, emission only
//! where a scene may emit; any colour or scalar parameter a constant or a texture times it.

use std::path::PathBuf;

use glam::{Vec2, Vec3};

use super::At;
use crate::material::microfacet::Ggx;
use crate::material::{
    BlinnPhong, Conductor, Cutout, Dielectric, Diffuse, Material, Pbr, ShadingFrequency, Surface, TextureSlot,
};
use crate::scene::SceneError;
use crate::scene::desc::*;
use crate::texture::solid::MAX_OCTAVES;
use crate::texture::{Channel, ColorSpace, Sampler, SolidTexture, UvSet, UvTransform};

/// A texture file as loaded: one asset per (file, colour space).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct TextureFile {
    pub path: PathBuf,
    pub color_space: ColorSpace,
}

/// What a checked texture reference reads: a file still to load, or a solid texture.
#[derive(Clone, Debug, PartialEq)]
pub enum ValidSource {
    File(TextureFile),
    Solid(SolidTexture),
}

/// A checked texture reference, before its file is loaded.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidTexture {
    pub source: ValidSource,
    pub uv_set: UvSet,
    pub transform: UvTransform,
    pub sampler: Sampler,
    pub channel: Channel,
    /// The field it came from, for load errors.
    pub field: &'static str,
}

/// A checked material and the textures its slots read.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidMaterial {
    pub material: Material,
    pub textures: Vec<(TextureSlot, ValidTexture)>,
}

type Textures = Vec<(TextureSlot, ValidTexture)>;

impl At<'_> {
    /// A colour parameter: its constant (a texture's factor) and, for a texture, the reference.
    fn color(
        &self,
        field: &'static str,
        desc: &ColorDesc,
        slot: TextureSlot,
        textures: &mut Textures,
    ) -> Result<Vec3, SceneError> {
        let t = match desc {
            ColorDesc::Constant(c) => return self.non_negative_rgb(field, *c),
            ColorDesc::Texture(t) => t,
        };
        if t.channel.is_some() {
            return Err(self.err(field, "`channel` is for scalar parameters (roughness, metallic, shininess)"));
        }
        self.texture(field, t, slot, textures)?;
        match t.factor {
            Some(f) => self.non_negative_rgb(field, f),
            None => Ok(Vec3::ONE),
        }
    }

    /// A conductor's or dielectric's tint: white unless given, and then a colour parameter in
    /// the base-colour slot.
    fn tint(&self, desc: &Option<ColorDesc>, textures: &mut Textures) -> Result<Vec3, SceneError> {
        desc.as_ref().map_or(Ok(Vec3::ONE), |d| self.color("tint", d, TextureSlot::Base, textures))
    }

    /// A scalar parameter: its constant (a texture's factor, one number), checked by `check`,
    /// and for a texture the reference (linear: a data texture).
    fn scalar(
        &self,
        field: &'static str,
        desc: &ScalarDesc,
        slot: TextureSlot,
        textures: &mut Textures,
        check: impl Fn(&str, f32) -> Result<f32, SceneError>,
    ) -> Result<f32, SceneError> {
        let t = match desc {
            ScalarDesc::Constant(c) => return check(field, *c),
            ScalarDesc::Texture(t) => t,
        };
        self.texture(field, t, slot, textures)?;
        self.single_factor(field, t, "a scalar texture's factor", check)
    }

    /// A normal map: adds it, and returns its scale (the factor, one number; default 1).
    fn normal_map(&self, desc: &Option<TextureDesc>, textures: &mut Textures) -> Result<f32, SceneError> {
        let Some(t) = desc else { return Ok(1.0) };
        if t.channel.is_some() {
            return Err(self.err("normal", "`channel` is for scalar parameters; a normal map reads RGB"));
        }
        self.texture("normal", t, TextureSlot::Normal, textures)?;
        self.single_factor("normal", t, "a normal map's factor (its scale)", |f, v| self.finite(f, v))
    }

    /// A bump map: adds it, and returns its scale (the factor, one number in world units;
    /// default 1). A material has a normal map or a bump map: both would be two shading
    /// normals.
    fn bump_map(
        &self,
        desc: &Option<TextureDesc>,
        normal: &Option<TextureDesc>,
        textures: &mut Textures,
    ) -> Result<f32, SceneError> {
        let Some(t) = desc else { return Ok(1.0) };
        if normal.is_some() {
            return Err(self.err("bump", "a material takes a normal map or a bump map, not both"));
        }
        self.texture("bump", t, TextureSlot::Height, textures)?;
        self.single_factor("bump", t, "a bump map's factor (its scale)", |f, v| self.finite(f, v))
    }

    /// A cut-out's cutoff and alpha factor, each in [0, 1].
    fn cutout(&self, desc: &Option<CutoutDesc>) -> Result<Option<Cutout>, SceneError> {
        let Some(d) = desc else { return Ok(None) };
        let cutoff = self.unit("cutout.cutoff", d.cutoff.unwrap_or(0.5))?;
        let alpha = self.unit("cutout.alpha", d.alpha.unwrap_or(1.0))?;
        Ok(Some(Cutout { cutoff, alpha, blend: false }))
    }

    /// An occlusion map: adds it, and returns its strength (the factor, one number in [0, 1];
    /// default 1).
    fn occlusion_map(&self, desc: &Option<TextureDesc>, textures: &mut Textures) -> Result<f32, SceneError> {
        let Some(t) = desc else { return Ok(1.0) };
        self.texture("occlusion", t, TextureSlot::Occlusion, textures)?;
        self.single_factor("occlusion", t, "an occlusion map's factor (its strength)", |f, v| self.unit(f, v))
    }

    /// A texture's factor that must be one number (`what` names it in the error), checked by
    /// `check`; 1 when it is not given.
    fn single_factor(
        &self,
        field: &'static str,
        t: &TextureDesc,
        what: &str,
        check: impl Fn(&str, f32) -> Result<f32, SceneError>,
    ) -> Result<f32, SceneError> {
        match t.factor {
            None => Ok(1.0),
            Some(Rgb([f, g, b])) if f == g && g == b => check(field, f),
            Some(f) => Err(self.err(field, format!("{what} is one number, got {:?}", f.0))),
        }
    }

    /// Checks a texture reference and adds it for `slot`.
    fn texture(
        &self,
        field: &'static str,
        t: &TextureDesc,
        slot: TextureSlot,
        textures: &mut Textures,
    ) -> Result<(), SceneError> {
        let file = match (&t.file, &t.solid) {
            (Some(_), Some(_)) => return Err(self.err(field, "give a texture `file` or `solid`, not both")),
            (None, Some(solid)) => return self.solid(field, t, solid, slot, textures),
            (Some(file), None) if !file.is_empty() => file,
            _ => return Err(self.err(field, "a texture needs a `file` (an image) or `solid` (a procedural texture)")),
        };
        // Whether the entities' meshes have set 1 is checked when they are loaded (`spawn`).
        let uv_set = match t.uv_set.unwrap_or(0) {
            0 => UvSet::Uv0,
            1 => UvSet::Uv1,
            n => return Err(self.err(field, format!("uv_set is {n}; meshes have uv sets 0 and 1"))),
        };
        let max_anisotropy = match t.max_anisotropy {
            Some(a) if !(a.is_finite() && a >= 1.0) => {
                return Err(self.err(field, format!("max_anisotropy is {a}; it must be at least 1")));
            }
            a => a.unwrap_or(crate::texture::DEFAULT_MAX_ANISOTROPY),
        };
        let transform = match &t.transform {
            None => UvTransform::IDENTITY,
            Some(d) => {
                let pair = |name: &str, v: Option<Floats<2>>, default: f32| -> Result<Vec2, SceneError> {
                    let v = v.map_or([default; 2], |f| f.0.map(|x| x as f32));
                    if v.iter().any(|x| !x.is_finite()) {
                        return Err(self.err(field, format!("transform {name} {v:?} is not finite")));
                    }
                    Ok(Vec2::from_array(v))
                };
                let rotation = self.finite(field, d.rotation.unwrap_or(0.0))?.to_radians();
                UvTransform { offset: pair("offset", d.offset, 0.0)?, rotation, scale: pair("scale", d.scale, 1.0)? }
            }
        };
        // Colour slots hold sRGB-encoded 8-bit images, scalar ones data (float images are
        // linear regardless).
        let color_space = if slot.is_data() { ColorSpace::Linear } else { ColorSpace::Srgb };
        let dir = self.path.parent().unwrap_or(std::path::Path::new("."));
        let source = ValidSource::File(TextureFile { path: dir.join(file), color_space });
        let sampler =
            Sampler { filter: t.filter.unwrap_or_default(), wrap: t.wrap.unwrap_or_default(), max_anisotropy };
        let channel = t.channel.unwrap_or_default();
        textures.push((slot, ValidTexture { source, uv_set, transform, sampler, channel, field }));
        Ok(())
    }
}

impl At<'_> {
    /// Checks a solid texture reference and adds it for `slot`: a parameter a surface point
    /// reads (`TextureSlot::takes_solid`), without an image's uv fields.
    fn solid(
        &self,
        field: &'static str,
        t: &TextureDesc,
        d: &SolidDesc,
        slot: TextureSlot,
        textures: &mut Textures,
    ) -> Result<(), SceneError> {
        if !slot.takes_solid() {
            let why = "a solid texture feeds parameters, not a normal, bump or emission map (their slopes and light samples need uv)";
            return Err(self.err(field, why));
        }
        if t.uv_set.is_some()
            || t.transform.is_some()
            || t.filter.is_some()
            || t.wrap.is_some()
            || t.max_anisotropy.is_some()
        {
            let why = "a solid texture reads the object-space point: `uv_set`, `transform`, `filter`, `wrap` and `max_anisotropy` are an image's";
            return Err(self.err(field, why));
        }
        let frequency = self.positive(&format!("{field}.solid.frequency"), d.frequency.unwrap_or(1.0))?;
        let octaves = d.octaves.unwrap_or(4);
        if !(1..=MAX_OCTAVES).contains(&octaves) {
            return Err(self.err(field, format!("solid octaves is {octaves}; it must be 1…{MAX_OCTAVES}")));
        }
        let low = self.finite(field, d.low.unwrap_or(0.0))?;
        let high = self.finite(field, d.high.unwrap_or(1.0))?;
        let solid = SolidTexture { kind: d.kind, frequency, octaves, low, high };
        let channel = t.channel.unwrap_or_default();
        let sampler = Sampler::default();
        let source = ValidSource::Solid(solid);
        textures.push((
            slot,
            ValidTexture { source, uv_set: UvSet::Uv0, transform: UvTransform::IDENTITY, sampler, channel, field },
        ));
        Ok(())
    }
}

fn iso(alpha: f32) -> Ggx {
    Ggx { alpha_x: alpha, alpha_y: alpha }
}

pub(super) fn material(at: &At, m: &MaterialDesc) -> Result<ValidMaterial, SceneError> {
    let mut textures = Vec::new();
    // The material's texture slots stay empty until `spawn` loads the files and has handles.
    let material = material_of(at, m, true, &mut textures)?;
    Ok(ValidMaterial { material, textures })
}

fn material_of(
    at: &At,
    m: &MaterialDesc,
    allow_emission: bool,
    textures: &mut Textures,
) -> Result<Material, SceneError> {
    // A reflective surface with its normal, bump and occlusion maps, whose scales and strength
    // the material keeps, and its cut-out (the surfaces with a base colour have one).
    let mapped = |mut material: Material,
                  (normal, bump, occlusion, cutout): (
        &Option<TextureDesc>,
        &Option<TextureDesc>,
        &Option<TextureDesc>,
        &Option<CutoutDesc>,
    ),
                  textures: &mut Textures| {
        material.textures.normal_scale = at.normal_map(normal, textures)?;
        material.textures.bump_scale = at.bump_map(bump, normal, textures)?;
        material.textures.occlusion_strength = at.occlusion_map(occlusion, textures)?;
        material.cutout = at.cutout(cutout)?;
        Ok::<Material, SceneError>(material)
    };
    Ok(match m {
        MaterialDesc::Diffuse { albedo, normal, bump, occlusion, cutout, two_sided, shading } => mapped(
            Material::reflective(
                Surface::Diffuse(Diffuse { albedo: at.color("albedo", albedo, TextureSlot::Base, textures)? }),
                *two_sided,
                *shading,
            ),
            (normal, bump, occlusion, cutout),
            textures,
        )?,
        MaterialDesc::BlinnPhong {
            diffuse,
            specular,
            shininess,
            normal,
            bump,
            occlusion,
            cutout,
            two_sided,
            shading,
        } => mapped(
            Material::reflective(
                Surface::BlinnPhong(BlinnPhong {
                    diffuse: at.color("diffuse", diffuse, TextureSlot::Base, textures)?,
                    specular: at.color("specular", specular, TextureSlot::Specular, textures)?,
                    shininess: at
                        .scalar("shininess", shininess, TextureSlot::Shininess, textures, |f, v| at.positive(f, v))?,
                }),
                *two_sided,
                *shading,
            ),
            (normal, bump, occlusion, cutout),
            textures,
        )?,
        MaterialDesc::Conductor {
            eta,
            k,
            alpha,
            roughness,
            alpha_x,
            alpha_y,
            tint,
            normal,
            bump,
            occlusion,
            two_sided,
        } => {
            let ggx = match (alpha, roughness, alpha_x, alpha_y) {
                (None, None, None, None) => Ggx { alpha_x: 0.0, alpha_y: 0.0 },
                (Some(a), None, None, None) => iso(at.unit("alpha", *a)?),
                (None, Some(r), None, None) => {
                    iso(at.scalar("roughness", r, TextureSlot::Roughness, textures, |f, v| at.unit(f, v))?.powi(2))
                }
                (None, None, Some(x), Some(y)) => {
                    Ggx { alpha_x: at.unit("alpha_x", *x)?, alpha_y: at.unit("alpha_y", *y)? }
                }
                _ => return Err(at.err("alpha", "give one of `alpha`, `roughness`, or both `alpha_x` and `alpha_y`")),
            };
            let surface = Surface::Conductor(Conductor {
                eta: at.non_negative_rgb("eta", *eta)?,
                k: at.non_negative_rgb("k", *k)?,
                ggx,
                tint: at.tint(tint, textures)?,
            });
            mapped(
                Material::reflective(surface, *two_sided, ShadingFrequency::Phong),
                (normal, bump, occlusion, &None),
                textures,
            )?
        }
        MaterialDesc::Dielectric { ior, alpha, roughness, tint, normal, bump, occlusion } => {
            let ggx = match (alpha, roughness) {
                (None, None) => iso(0.0),
                (Some(a), None) => iso(at.unit("alpha", *a)?),
                (None, Some(r)) => {
                    iso(at.scalar("roughness", r, TextureSlot::Roughness, textures, |f, v| at.unit(f, v))?.powi(2))
                }
                _ => return Err(at.err("alpha", "give `alpha` or `roughness`, not both")),
            };
            let surface =
                Surface::Dielectric(Dielectric { ior: at.positive("ior", *ior)?, ggx, tint: at.tint(tint, textures)? });
            mapped(
                Material::reflective(surface, true, ShadingFrequency::Phong),
                (normal, bump, occlusion, &None),
                textures,
            )?
        }
        MaterialDesc::Pbr { base_color, metallic, roughness, normal, bump, occlusion, cutout, two_sided, shading } => {
            mapped(
                Material::reflective(
                    Surface::Pbr(Pbr {
                        base_color: at.color("base_color", base_color, TextureSlot::Base, textures)?,
                        metallic: at
                            .scalar("metallic", metallic, TextureSlot::Metallic, textures, |f, v| at.unit(f, v))?,
                        roughness: at
                            .scalar("roughness", roughness, TextureSlot::Roughness, textures, |f, v| at.unit(f, v))?,
                    }),
                    *two_sided,
                    *shading,
                ),
                (normal, bump, occlusion, cutout),
                textures,
            )?
        }
        MaterialDesc::Emissive { radiance, surface, two_sided } => {
            if !allow_emission {
                return Err(at.err("surface", "an Emissive material cannot be the surface of another"));
            }
            let base = match surface {
                Some(s) => material_of(at, s, false, textures)?,
                None => Material::reflective(Surface::Black, false, ShadingFrequency::default()),
            };
            if base.has_cutout() {
                // A light's sampled points would fall in its cuts.
                return Err(at.err("surface", "an Emissive material's surface cannot have a cut-out"));
            }
            Material {
                emission: at.color("radiance", radiance, TextureSlot::Emission, textures)?,
                two_sided: *two_sided || base.two_sided,
                ..base
            }
        }
    })
}
