//! The RON scene format as serde types. `scenes/README.md` documents it with a full example;
//! every default is stated on its field. Parsing enables RON's `implicit_some`, so optional
//! fields are written without `Some(…)`.

use std::collections::BTreeMap;
use std::fmt;

use serde::Deserialize;
use serde::de::{self, Deserializer, SeqAccess, Visitor};

use crate::backend::BackendChoice;
use crate::components::Tonemap;
use crate::material::ShadingFrequency;
use crate::texture::{Channel, SolidKind, TextureFilter, Wrap};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Scene")]
pub struct SceneDesc {
    /// Scene-wide settings; all have defaults.
    #[serde(default)]
    pub settings: SettingsDesc,
    /// Materials by name, referenced by entities' `material` field.
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialDesc>,
    pub entities: Vec<EntityDesc>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default, rename = "Settings")]
pub struct SettingsDesc {
    /// Seconds of simulated time per frame. Default 1/60.
    pub time_step: f32,
    /// Ambient radiance (the notes' I_a), W·sr⁻¹·m⁻². Default 0: off, as a traced reference
    /// has no such term.
    pub ambient: Rgb,
    /// Where the passes run: `Cpu`, `Wgpu` or `Auto` (a hardware GPU if one is found, else the
    /// CPU). `--backend` overrides it. Default `Cpu`.
    pub backend: BackendChoice,
}

impl Default for SettingsDesc {
    fn default() -> Self {
        SettingsDesc { time_step: 1.0 / 60.0, ambient: Rgb([0.0; 3]), backend: BackendChoice::Cpu }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Entity")]
pub struct EntityDesc {
    /// Unique, non-empty; how errors, parents and `candela info` refer to the entity.
    pub name: String,
    /// Name of the parent entity; the transform is then relative to it. Default: none.
    #[serde(default)]
    pub parent: Option<String>,
    /// Default: identity.
    #[serde(default)]
    pub transform: TransformDesc,
    #[serde(default)]
    pub camera: Option<CameraDesc>,
    #[serde(default)]
    pub light: Option<LightDesc>,
    #[serde(default)]
    pub mesh: Option<MeshDesc>,
    /// Name of a material in `materials`; required with `mesh`.
    #[serde(default)]
    pub material: Option<String>,
    /// A glTF file's scene spawned under this entity (moved, animated and lit with it): its
    /// nodes become child entities named "entity/node".
    #[serde(default)]
    pub gltf: Option<GltfDesc>,
    /// Constant spin about a local axis. Default: none.
    #[serde(default)]
    pub spin: Option<SpinDesc>,
    /// Default true; false adds `NotShadowCaster`.
    #[serde(default = "yes")]
    pub casts_shadows: bool,
    /// Default true; false adds `NoFrustumCulling`.
    #[serde(default = "yes")]
    pub frustum_culling: bool,
}

fn yes() -> bool {
    true
}

/// `Gltf(file: "truck.glb", scene: "Scene")`: a `.gltf` or `.glb` relative to the scene file,
/// and the name of the glTF scene to spawn (default: the file's default scene).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Gltf")]
pub struct GltfDesc {
    pub file: String,
    #[serde(default)]
    pub scene: Option<String>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, rename = "Transform")]
pub enum TransformDesc {
    #[default]
    Identity,
    /// Scale, then rotate, then translate.
    Trs {
        #[serde(default)]
        translation: Option<V3>,
        #[serde(default)]
        rotation: Option<RotationDesc>,
        /// A number (uniform) or (x, y, z). Default 1. Must be positive.
        #[serde(default)]
        scale: Option<Rgb>,
    },
    /// A 4×4 matrix written row by row, e.g. Mitsuba's `to_world`. Must be translate·rotate·scale.
    Matrix(Vec<Floats<4>>),
    /// A camera-style placement: −Z points from `eye` to `target`. `up` defaults to (0, 1, 0).
    LookAt {
        eye: V3,
        target: V3,
        #[serde(default)]
        up: Option<V3>,
    },
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Rotation")]
pub enum RotationDesc {
    /// Degrees about X, then Y, then Z (fixed axes): R = Rz·Ry·Rx.
    Euler(V3),
    AxisAngle {
        axis: V3,
        degrees: f32,
    },
    /// (x, y, z, w), normalised on load.
    Quaternion(Floats<4>),
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Camera")]
pub struct CameraDesc {
    pub projection: ProjectionDesc,
    pub width: u32,
    pub height: u32,
    /// Stops of exposure for PNG output. Default 0.
    #[serde(default)]
    pub exposure: f32,
    /// Default `Aces`.
    #[serde(default)]
    pub tonemap: Tonemap,
    /// Raster samples per pixel: 1, 2, 4, 8 or 16. Default 1.
    #[serde(default = "one")]
    pub msaa: u32,
    /// Post-process anti-aliasing: `None` (default), `Fxaa`, or `Taa(blend: 0.1)`.
    #[serde(default)]
    pub aa: AaDesc,
    /// A path-traced reference of this view, rendered every frame. Default: none.
    #[serde(default)]
    pub reference: Option<ReferenceDesc>,
}

#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields, rename = "Aa")]
pub enum AaDesc {
    #[default]
    None,
    Fxaa,
    /// `blend`: the new frame's weight in (0, 1]; default 0.1.
    Taa {
        #[serde(default)]
        blend: Option<f32>,
    },
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Reference")]
pub struct ReferenceDesc {
    /// Samples per pixel per frame (≥ 1). Default 64.
    #[serde(default = "default_spp")]
    pub spp: u32,
    /// −1 (default) unbounded, 1 emitters only, 2 direct lighting, …
    #[serde(default = "minus_one")]
    pub max_depth: i32,
    /// `Path` (default) | `Whitted` | `Direct`.
    #[serde(default)]
    pub integrator: crate::components::Integrator,
}

fn default_spp() -> u32 {
    64
}

fn minus_one() -> i32 {
    -1
}

fn one() -> u32 {
    1
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Projection")]
pub enum ProjectionDesc {
    /// `fov` in degrees, in (0, 180); near > 0; far > near.
    Perspective { fov: FovDesc, near: f32, far: f32 },
    /// Full height of the view box in metres; the width follows the aspect ratio.
    Orthographic { height: f32, near: f32, far: f32 },
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename = "Fov")]
pub enum FovDesc {
    Vertical(f32),
    Horizontal(f32),
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Light")]
pub enum LightDesc {
    /// Radiant intensity, W·sr⁻¹.
    Point {
        intensity: Rgb,
        #[serde(default)]
        shadows: bool,
        /// Shadow-map settings (only with `shadows: true`). Default: see `ShadowDesc`.
        #[serde(default)]
        shadow: Option<ShadowDesc>,
        /// Metres past which the light reaches nothing, windowed smoothly (glTF's `range`).
        /// Default: none.
        #[serde(default)]
        range: Option<f32>,
    },
    /// Radiant intensity on the axis (local −Z); cone half-angles in degrees, inner ≤ outer < 90.
    Spot {
        intensity: Rgb,
        inner_angle: f32,
        outer_angle: f32,
        #[serde(default)]
        shadows: bool,
        #[serde(default)]
        shadow: Option<ShadowDesc>,
        /// As `Point`'s.
        #[serde(default)]
        range: Option<f32>,
    },
    /// Irradiance, W·m⁻², shining along local −Z.
    Directional {
        irradiance: Rgb,
        #[serde(default)]
        shadows: bool,
        #[serde(default)]
        shadow: Option<ShadowDesc>,
    },
    /// Light from every direction: a constant `radiance` (W·sr⁻¹·m⁻²; the transform is
    /// ignored), an equirectangular `map` (.exr or .hdr, linear radiance, +y up; relative to
    /// the scene file) or a `cube` map's six faces (`light::cube_map`'s convention; read into
    /// an equirectangular map at load), scaled by `intensity` (default 1), turned by the entity's rotation and
    /// then by `rotation` degrees about its +y (default 0); its directions drawn by `sampling`
    /// (`Luminance` by default, `Uniform`, or `Compensated`: `light::environment`); prepared
    /// for the rasterizers by `image_based` (`light::image_based::ImageBasedSettings`).
    Environment {
        #[serde(default)]
        radiance: Option<Rgb>,
        #[serde(default)]
        map: Option<String>,
        #[serde(default)]
        cube: Option<CubeFacesDesc>,
        #[serde(default)]
        intensity: Option<f32>,
        #[serde(default)]
        rotation: Option<f32>,
        #[serde(default)]
        sampling: Option<crate::light::EnvironmentSampling>,
        #[serde(default)]
        image_based: Option<crate::light::image_based::ImageBasedSettings>,
    },
    /// The entity's emissive mesh as an area light with raster shadows (from a cube map at its
    /// centroid, filtered with PCSS of the light's size by default).
    Area {
        #[serde(default)]
        shadows: bool,
        #[serde(default)]
        shadow: Option<ShadowDesc>,
    },
}

/// A cube map's faces, image files relative to the scene, each named by the axis it faces
/// (`light::cube_map::CUBE_FACES`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Cube")]
pub struct CubeFacesDesc {
    pub px: String,
    pub nx: String,
    pub py: String,
    pub ny: String,
    pub pz: String,
    pub nz: String,
}

impl CubeFacesDesc {
    /// The files in `CUBE_FACES`' order.
    pub fn files(&self) -> [&str; 6] {
        [&self.px, &self.nx, &self.py, &self.ny, &self.pz, &self.nz]
    }
}

/// Shadow-map settings; every field has a default (`components::ShadowSettings`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default, rename = "Shadow")]
pub struct ShadowDesc {
    /// Texels per side of each map (cube face, cascade): 256…8192. Default 1024.
    pub resolution: Option<u32>,
    /// Default `Pcf(taps: 16, radius: 1.5)`; area lights `Pcss()`.
    pub filter: Option<ShadowFilterDesc>,
    pub bias: Option<ShadowBiasDesc>,
    /// Directional lights: 1…4 cascades. Default 4.
    pub cascades: Option<u32>,
    /// Directional lights: practical split scheme λ in [0, 1]. Default 0.75.
    pub split_lambda: Option<f32>,
    /// Directional lights: how far from the camera shadows reach, in the frame the light is
    /// placed in (its parent's; metres at scale 1). Default: to the farthest mesh.
    pub max_distance: Option<f32>,
    /// Directional lights: fraction of a cascade blended into the next, [0, 0.5]. Default 0.1.
    pub blend: Option<f32>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Filter")]
pub enum ShadowFilterDesc {
    Hard,
    /// `taps` 1…64 (default 16), `radius` in texels (default 1.5).
    Pcf {
        #[serde(default)]
        taps: Option<u32>,
        #[serde(default)]
        radius: Option<f32>,
    },
    /// `light_size`: diameter in the frame the light is placed in (its parent's; metres at scale
    /// 1; degrees for directional lights); required except on
    /// area lights. `taps` per step, 1…64 (default 16).
    Pcss {
        #[serde(default)]
        light_size: Option<f32>,
        #[serde(default)]
        taps: Option<u32>,
    },
}

/// In texels at the receiver; defaults `constant: 0.02, slope: 0.1, normal: 0`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default, rename = "Bias")]
pub struct ShadowBiasDesc {
    pub constant: Option<f32>,
    pub slope: Option<f32>,
    pub normal: Option<f32>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Mesh")]
pub enum MeshDesc {
    /// [−1, 1]² in z = 0, normal +z.
    Quad,
    /// [−1, 1]³.
    Cube,
    /// A sphere: traced exactly; rasterized as a tessellation with `subdivisions` 0…8
    /// (default 4: 64×32 facets). `center` defaults to the origin of the entity's frame.
    Sphere {
        radius: f32,
        #[serde(default)]
        center: Option<V3>,
        #[serde(default = "four")]
        subdivisions: u32,
    },
    /// A geodesic sphere about the entity's origin: the icosahedron split `levels` times
    /// (0…9; 20·4^levels triangles, shared vertices). Stays triangles in the tracer: a dense
    /// generated mesh.
    Icosphere { radius: f32, levels: u32 },
    /// A `.ply` or `.obj` file, relative to the scene file.
    File(String),
}

fn four() -> u32 {
    4
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Material")]
pub enum MaterialDesc {
    Diffuse {
        albedo: ColorDesc,
        /// A tangent-space normal map (linear), `factor` its x and y scale (glTF's
        /// `normalTexture.scale`, default 1).
        #[serde(default)]
        normal: Option<TextureDesc>,
        /// A bump map: a height texture (linear; `channel`, R by default; `factor` the
        /// displacement of height 1 in world units, default 1). Not with `normal`.
        #[serde(default)]
        bump: Option<TextureDesc>,
        /// An ambient-occlusion map for the rasterizer's ambient term (linear; `channel`, R by
        /// default; `factor` its strength, glTF's `occlusionTexture.strength`, default 1).
        #[serde(default)]
        occlusion: Option<TextureDesc>,
        /// An alpha cut-out (glTF's MASK): the surface is absent where its alpha is below the
        /// cutoff.
        #[serde(default)]
        cutout: Option<CutoutDesc>,
        #[serde(default)]
        two_sided: bool,
        #[serde(default)]
        shading: ShadingFrequency,
    },
    BlinnPhong {
        diffuse: ColorDesc,
        specular: ColorDesc,
        shininess: ScalarDesc,
        /// A tangent-space normal map (linear), `factor` its x and y scale (glTF's
        /// `normalTexture.scale`, default 1).
        #[serde(default)]
        normal: Option<TextureDesc>,
        /// A bump map: a height texture (linear; `channel`, R by default; `factor` the
        /// displacement of height 1 in world units, default 1). Not with `normal`.
        #[serde(default)]
        bump: Option<TextureDesc>,
        /// An ambient-occlusion map for the rasterizer's ambient term (linear; `channel`, R by
        /// default; `factor` its strength, glTF's `occlusionTexture.strength`, default 1).
        #[serde(default)]
        occlusion: Option<TextureDesc>,
        /// An alpha cut-out (glTF's MASK): the surface is absent where its alpha is below the
        /// cutoff.
        #[serde(default)]
        cutout: Option<CutoutDesc>,
        #[serde(default)]
        two_sided: bool,
        #[serde(default)]
        shading: ShadingFrequency,
    },
    /// A metal: complex IOR η + ik per channel; GGX roughness as `alpha` (α as is), `roughness`
    /// (glTF perceptual, α = r²) or `alpha_x` and `alpha_y` (anisotropic). Default: a mirror.
    Conductor {
        eta: Rgb,
        k: Rgb,
        #[serde(default)]
        alpha: Option<f32>,
        #[serde(default)]
        roughness: Option<ScalarDesc>,
        #[serde(default)]
        alpha_x: Option<f32>,
        #[serde(default)]
        alpha_y: Option<f32>,
        /// Multiplies the reflection (Mitsuba's `specular_reflectance`; default 1): a constant or
        /// a texture (the base-colour slot, where vertex colours also multiply in).
        #[serde(default)]
        tint: Option<ColorDesc>,
        /// A tangent-space normal map (linear), `factor` its x and y scale (glTF's
        /// `normalTexture.scale`, default 1).
        #[serde(default)]
        normal: Option<TextureDesc>,
        /// A bump map: a height texture (linear; `channel`, R by default; `factor` the
        /// displacement of height 1 in world units, default 1). Not with `normal`.
        #[serde(default)]
        bump: Option<TextureDesc>,
        /// An ambient-occlusion map for the rasterizer's ambient term (linear; `channel`, R by
        /// default; `factor` its strength, glTF's `occlusionTexture.strength`, default 1).
        #[serde(default)]
        occlusion: Option<TextureDesc>,
        #[serde(default)]
        two_sided: bool,
    },
    /// Glass-like: `ior` = η_inside/η_outside (the normal points outside); smooth unless `alpha`
    /// or `roughness` is given. Always two-sided (light enters and leaves).
    Dielectric {
        ior: f32,
        #[serde(default)]
        alpha: Option<f32>,
        #[serde(default)]
        roughness: Option<ScalarDesc>,
        /// Multiplies the transmission (Mitsuba's `specular_transmittance`; default 1), at each
        /// crossing: a constant or a texture (the base-colour slot, as the conductor's tint).
        #[serde(default)]
        tint: Option<ColorDesc>,
        /// A tangent-space normal map (linear), `factor` its x and y scale (glTF's
        /// `normalTexture.scale`, default 1).
        #[serde(default)]
        normal: Option<TextureDesc>,
        /// A bump map: a height texture (linear; `channel`, R by default; `factor` the
        /// displacement of height 1 in world units, default 1). Not with `normal`.
        #[serde(default)]
        bump: Option<TextureDesc>,
        /// An ambient-occlusion map for the rasterizer's ambient term (linear; `channel`, R by
        /// default; `factor` its strength, glTF's `occlusionTexture.strength`, default 1).
        #[serde(default)]
        occlusion: Option<TextureDesc>,
    },
    /// glTF metallic-roughness.
    Pbr {
        base_color: ColorDesc,
        metallic: ScalarDesc,
        roughness: ScalarDesc,
        /// A tangent-space normal map (linear), `factor` its x and y scale (glTF's
        /// `normalTexture.scale`, default 1).
        #[serde(default)]
        normal: Option<TextureDesc>,
        /// A bump map: a height texture (linear; `channel`, R by default; `factor` the
        /// displacement of height 1 in world units, default 1). Not with `normal`.
        #[serde(default)]
        bump: Option<TextureDesc>,
        /// An ambient-occlusion map for the rasterizer's ambient term (linear; `channel`, R by
        /// default; `factor` its strength, glTF's `occlusionTexture.strength`, default 1).
        #[serde(default)]
        occlusion: Option<TextureDesc>,
        /// An alpha cut-out (glTF's MASK): the surface is absent where its alpha is below the
        /// cutoff.
        #[serde(default)]
        cutout: Option<CutoutDesc>,
        #[serde(default)]
        two_sided: bool,
        #[serde(default)]
        shading: ShadingFrequency,
    },
    /// Emits `radiance` (W·sr⁻¹·m⁻²) from its front side (both with `two_sided`), and reflects
    /// like `surface` (default: nothing).
    Emissive {
        radiance: ColorDesc,
        #[serde(default)]
        surface: Option<Box<MaterialDesc>>,
        #[serde(default)]
        two_sided: bool,
    },
}

/// A colour parameter: a constant `(r, g, b)` (or one number), or a texture,
/// `Texture(file: "checker.png", …)`, whose linear texels multiply `factor`.
#[derive(Debug, Clone, PartialEq)]
pub enum ColorDesc {
    Constant(Rgb),
    Texture(TextureDesc),
}

/// A scalar parameter: a number, or a texture, `Texture(file: "mr.png", channel: G, …)`, whose
/// linear texels' `channel` (default R) multiplies `factor` (one number).
#[derive(Debug, Clone, PartialEq)]
pub enum ScalarDesc {
    Constant(f32),
    Texture(TextureDesc),
}

/// A texture reference. Only `file` is required.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "Texture")]
pub struct TextureDesc {
    /// An image (PNG, JPEG, HDR, EXR), relative to the scene file; or give `solid`.
    #[serde(default)]
    pub file: Option<String>,
    /// A procedural solid texture instead of an image (`texture::solid`).
    #[serde(default)]
    pub solid: Option<SolidDesc>,
    /// Multiplies the texels. Default 1.
    #[serde(default)]
    pub factor: Option<Rgb>,
    /// Default `Trilinear`; a sweep's `texture_filter` knob overrides it.
    #[serde(default)]
    pub filter: Option<TextureFilter>,
    /// Per axis, `(u: Repeat, v: Clamp)`; default `Repeat` both.
    #[serde(default)]
    pub wrap: Option<Wrap>,
    /// `Anisotropic` probes and `Ewa`'s axis ratio at most. Default 16.
    #[serde(default)]
    pub max_anisotropy: Option<f32>,
    /// The mesh uv set read: 0 (default) or 1.
    #[serde(default)]
    pub uv_set: Option<u32>,
    /// The channel a scalar parameter reads: `R` (default), `G`, `B` or `A`.
    #[serde(default)]
    pub channel: Option<Channel>,
    /// uv' = offset + R(rotation) (scale ⊙ uv), as glTF's `KHR_texture_transform`.
    #[serde(default)]
    pub transform: Option<UvTransformDesc>,
}

/// A solid texture: `kind` Checker or Noise, `frequency` cells (lattice steps) per object-space
/// unit (default 1), fBm `octaves` for noise (1…8, default 4), and the range its value spans
/// (`low`, `high`: default 0 and 1).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "Solid")]
pub struct SolidDesc {
    pub kind: SolidKind,
    #[serde(default)]
    pub frequency: Option<f32>,
    #[serde(default)]
    pub octaves: Option<u32>,
    #[serde(default)]
    pub low: Option<f32>,
    #[serde(default)]
    pub high: Option<f32>,
}

/// An alpha cut-out: alpha = `alpha` × the base colour texture's alpha × the vertex colour's,
/// the surface cut where it is below `cutoff`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "Cutout")]
pub struct CutoutDesc {
    /// In [0, 1]; default 0.5 (glTF's `alphaCutoff`).
    #[serde(default)]
    pub cutoff: Option<f32>,
    /// In [0, 1]; default 1 (glTF's `baseColorFactor` alpha).
    #[serde(default)]
    pub alpha: Option<f32>,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename = "UvTransform")]
pub struct UvTransformDesc {
    #[serde(default)]
    pub offset: Option<Floats<2>>,
    /// Degrees, turning +u towards +v.
    #[serde(default)]
    pub rotation: Option<f32>,
    #[serde(default)]
    pub scale: Option<Floats<2>>,
}

impl<'de> Deserialize<'de> for ColorDesc {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct ColorVisitor;
        impl<'de> Visitor<'de> for ColorVisitor {
            type Value = ColorDesc;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a colour: a number, (r, g, b), or Texture(file: …)")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<ColorDesc, E> {
                Ok(ColorDesc::Constant(Rgb([v as f32; 3])))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<ColorDesc, E> {
                self.visit_f64(v as f64)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<ColorDesc, E> {
                self.visit_f64(v as f64)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<ColorDesc, A::Error> {
                let v = FloatsVisitor::<3> { allow_scalar: true }.visit_seq(seq)?;
                Ok(ColorDesc::Constant(Rgb(v.map(|c| c as f32))))
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<ColorDesc, A::Error> {
                TextureDesc::deserialize(de::value::MapAccessDeserializer::new(map)).map(ColorDesc::Texture)
            }
        }
        d.deserialize_any(ColorVisitor)
    }
}

impl<'de> Deserialize<'de> for ScalarDesc {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct ScalarVisitor;
        impl<'de> Visitor<'de> for ScalarVisitor {
            type Value = ScalarDesc;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or Texture(file: …)")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<ScalarDesc, E> {
                Ok(ScalarDesc::Constant(v as f32))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<ScalarDesc, E> {
                self.visit_f64(v as f64)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<ScalarDesc, E> {
                self.visit_f64(v as f64)
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<ScalarDesc, A::Error> {
                TextureDesc::deserialize(de::value::MapAccessDeserializer::new(map)).map(ScalarDesc::Texture)
            }
        }
        d.deserialize_any(ScalarVisitor)
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename = "Spin")]
pub struct SpinDesc {
    /// Local axis; normalised on load.
    pub axis: V3,
    pub degrees_per_second: f32,
}

/// A 3-vector written `(x, y, z)` or `[x, y, z]`, read as f64 (positions keep sub-millimetre
/// detail 10⁷ m from the origin; directions are cast to f32 when validated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct V3(pub [f64; 3]);

/// A colour (or a scale) written `(r, g, b)`, `[r, g, b]`, or one number for all three.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rgb(pub [f32; 3]);

/// N numbers written `(a, b, …)` or `[a, b, …]` (RON reads fixed arrays only as tuples), as f64.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floats<const N: usize>(pub [f64; N]);

struct FloatsVisitor<const N: usize> {
    /// Whether one number may stand for all N.
    allow_scalar: bool,
}

impl<'de, const N: usize> Visitor<'de> for FloatsVisitor<N> {
    type Value = [f64; N];

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        if self.allow_scalar {
            write!(f, "a number or {N} numbers in parentheses")
        } else {
            write!(f, "{N} numbers in parentheses")
        }
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
        if self.allow_scalar { Ok([v; N]) } else { Err(E::invalid_type(de::Unexpected::Float(v), &self)) }
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
        self.visit_f64(v as f64)
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
        self.visit_f64(v as f64)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut out = [0.0; N];
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<f64>()?.is_some() {
            return Err(de::Error::invalid_length(N + 1, &self));
        }
        Ok(out)
    }
}

impl<'de, const N: usize> Deserialize<'de> for Floats<N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(FloatsVisitor::<N> { allow_scalar: false }).map(Floats)
    }
}

impl<'de> Deserialize<'de> for V3 {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(FloatsVisitor::<3> { allow_scalar: false }).map(V3)
    }
}

impl<'de> Deserialize<'de> for Rgb {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        // Colours and scales need no more than f32.
        d.deserialize_any(FloatsVisitor::<3> { allow_scalar: true }).map(|v| Rgb(v.map(|c| c as f32)))
    }
}
