//! How a light's shadow maps are made and filtered. Lengths of the bias and filter radius are in
//! shadow-map texels, measured at the receiver, so one setting suits every map resolution and
//! scene scale.
//!
//! | field        | default               | meaning                                              |
//! |--------------|-----------------------|------------------------------------------------------|
//! | `resolution` | 1024                  | texels per side of each map (cube face, cascade)     |
//! | `filter`     | `Pcf(taps: 16, radius: 1.5)` | `Hard`, `Pcf(taps, radius)`, `Pcss(light_size, taps)` |
//! | `bias`       | `(constant: 0.02, slope: 0.1, normal: 0.0)` | see `ShadowBias`             |
//! | `cascades`   | `(count: 4, split_lambda: 0.75, blend: 0.1)` | directional lights only       |
//!
//! ```ron
//! light: Point(intensity: 10.0, shadows: true,
//!              shadow: (resolution: 2048, filter: Pcss(light_size: 0.1))),
//! ```

use bevy_ecs::component::Component;

/// Shadow-map settings of a light with shadows on. A light with `shadows: true` and no
/// `ShadowSettings` uses the defaults.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct ShadowSettings {
    /// Texels per side of each map: 256…8192.
    pub resolution: u32,
    pub filter: ShadowFilter,
    pub bias: ShadowBias,
    /// Directional lights only.
    pub cascades: CascadeSettings,
}

impl ShadowSettings {
    /// The texels per side a map may have: below 256 shadows are mush, above 8192 a cube map
    /// holds 1.6 GB.
    pub const RESOLUTIONS: std::ops::RangeInclusive<u32> = 256..=8192;
}

impl Default for ShadowSettings {
    fn default() -> Self {
        ShadowSettings {
            resolution: 1024,
            filter: ShadowFilter::DEFAULT_PCF,
            bias: ShadowBias::default(),
            cascades: CascadeSettings::default(),
        }
    }
}

/// How the shadow map is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShadowFilter {
    /// One depth comparison: hard edges, aliased at the map's resolution.
    Hard,
    /// Percentage-closer filtering: the fraction of `taps` comparisons (a Vogel disk, the
    /// golden-angle spiral that spaces points like a Poisson disk) within `radius` texels that
    /// are lit. Fixed-width soft edges.
    Pcf { taps: u32, radius: f32 },
    /// Percentage-closer soft shadows (Fernando 2005): a blocker search, a penumbra width from
    /// the receiver and average blocker depths, then PCF of that width — penumbrae widen away
    /// from contact. `light_size` is the light's diameter in the frame the light is placed in
    /// (its parent's; metres at scale 1; point and spot lights; area lights default to the
    /// diameter of the disk of their area) or, for directional
    /// lights, its angular diameter in degrees (the sun: 0.53).
    Pcss { light_size: Option<f32>, taps: u32 },
}

impl ShadowFilter {
    /// Taps of PCF and of each PCSS step unless a scene says otherwise.
    pub const DEFAULT_TAPS: u32 = 16;
    /// PCF's radius in texels unless a scene says otherwise.
    pub const DEFAULT_PCF_RADIUS: f32 = 1.5;
    /// The default filter.
    pub const DEFAULT_PCF: ShadowFilter =
        ShadowFilter::Pcf { taps: ShadowFilter::DEFAULT_TAPS, radius: ShadowFilter::DEFAULT_PCF_RADIUS };
    /// PCSS with the light's size taken from the light itself (area lights' default).
    pub const DEFAULT_PCSS: ShadowFilter = ShadowFilter::Pcss { light_size: None, taps: ShadowFilter::DEFAULT_TAPS };

    /// Depth comparisons per lookup (PCSS: blocker search plus filter).
    pub fn taps(&self) -> u32 {
        match *self {
            ShadowFilter::Hard => 1,
            ShadowFilter::Pcf { taps, .. } => taps,
            ShadowFilter::Pcss { taps, .. } => 2 * taps,
        }
    }
}

/// Depth bias, in texels of the map at the receiver (a texel's world-space width there).
///
/// Every comparison is made along the exact ray of the texel it reads, against the receiver's
/// own plane (receiver-plane depth), so a flat receiver is never compared with a depth taken
/// somewhere else on it: the classic acne needs no slope bias to hide. What remains is rounding
/// and curvature, which `constant` and `slope` cover; `normal` pushes the lookup point off the
/// surface, as engines do for curved receivers.
///
/// Measured (`tests/tests/shadow.rs`, a plane at 80° incidence under four cascades): with no
/// bias 78% of the plane is in false shadow (the two planes agree only to rounding); constant
/// 0.005 or slope 0.01 alone remove all of it. The defaults keep 4× that margin (constant 0.02)
/// plus slope 0.1 for receivers whose lookup plane is not their facet's (Gouraud vertices use
/// the vertex normal). On the other side, the shadow of a box resting on a plane starts within
/// 0.05 texels of the contact line with these defaults (the test allows 1 texel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowBias {
    /// Texels of depth subtracted from every receiver depth.
    pub constant: f32,
    /// Texels × tan θ (θ the angle between the surface normal and the light, tan capped at 10).
    pub slope: f32,
    /// Texels along the geometric normal the lookup point moves towards the light's side.
    pub normal: f32,
}

impl Default for ShadowBias {
    fn default() -> Self {
        ShadowBias { constant: 0.02, slope: 0.1, normal: 0.0 }
    }
}

/// Cascaded shadow maps of a directional light, per camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeSettings {
    /// 1…4 cascades.
    pub count: u32,
    /// The practical split scheme (Zhang et al. 2006): split i of n lies at
    /// λ·near·(far/near)^(i/n) + (1 − λ)·(near + (far − near)·i/n). 0 uniform, 1 logarithmic.
    pub split_lambda: f32,
    /// How far from the camera shadows reach, in the frame the light is placed in (metres at
    /// scale 1); default: the farthest point of the scene's meshes, within the camera's far
    /// plane.
    pub max_distance: Option<f32>,
    /// Fraction of each cascade's depth range over which it fades into the next: 0…0.5.
    pub blend: f32,
}

impl Default for CascadeSettings {
    fn default() -> Self {
        CascadeSettings { count: 4, split_lambda: 0.75, max_distance: None, blend: 0.1 }
    }
}

/// Makes an emissive mesh an area light with shadows in the raster pass. Emissive meshes light
/// the raster frame without it too, unshadowed.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct AreaLight {
    pub shadows: bool,
}
