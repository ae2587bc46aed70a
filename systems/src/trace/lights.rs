//! Light sampling for next-event estimation. One alias table over every light, weighted by
//! power (pbrt's `PowerLightSampler`), then per light: emissive triangles uniformly on area
//! (converted to solid angle), emissive spheres by the cone they subtend, delta lights
//! directly, a constant environment uniformly over the sphere, an environment map by its
//! luminance (`light::environment`).

use std::collections::HashMap;
use std::f32::consts::PI;

use candela_engine::image::luminance;
use candela_engine::light::{EmissiveTriangle, PlacedEnvironment, PunctualLight};
use candela_engine::math::{Aabb, ShadingFrame};
use candela_engine::sampling::AliasTable;
use candela_engine::sampling::warp::{UNIFORM_SPHERE_PDF, square_to_triangle, square_to_uniform_sphere};
use glam::{Vec2, Vec3, Vec4};

use super::intersect::{Ray, intersect_sphere};

#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// The shared emitter description (raster lights with the same one), with its area cached.
    /// With textured emission, `emitter.radiance` is the triangle's mean (what selection weighs
    /// it by) and a sample's radiance is read from `texture` at the sampled point.
    Triangle {
        emitter: EmissiveTriangle,
        area: f32,
        texture: Option<EmissionTexture>,
    },
    Sphere {
        center: Vec3,
        radius: f32,
        radiance: Vec3,
    },
    Punctual(PunctualLight),
    Environment {
        radiance: Vec3,
    },
    EnvironmentMap(PlacedEnvironment),
}

/// Where a textured emitter's radiance comes from: its material (the scene's index) and the uv
/// sets of its corners (`mesh::uv_pair`, in the emitter's vertex order).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmissionTexture {
    pub material: u32,
    pub uvs: [Vec4; 3],
}

/// Light arriving at a reference point from one sampled light point or direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Unit direction from the reference point towards the light.
    pub wi: Vec3,
    /// Distance to the light point (∞ for directional and environment light).
    pub distance: f32,
    /// Radiance along wi (for delta lights: irradiance at the point, W·m⁻²).
    pub radiance: Vec3,
    /// Solid-angle density including the light's selection probability (delta: the selection
    /// probability alone).
    pub pdf: f32,
    pub delta: bool,
    /// On a textured emitter, its material and the uv sets at the sampled point: the radiance
    /// is that material's `emission_at` there (`TraceScene::light_radiance`), not `radiance`.
    pub emission: Option<(u32, Vec4)>,
}

impl Light {
    /// A point or direction on this light as seen from `p`, by the unit-square sample `u`
    /// (its WGSL twin, `sample_light`, takes the light's record: neither reads a table; an
    /// environment map's twin, which reads the map's, is in `light_table.wgsl`).
    pub fn sample(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        let sample = match *self {
            Light::EnvironmentMap(ref map) => environment_sample(map, map.sample(u)?),
            Light::Triangle {
                emitter: EmissiveTriangle { vertices: v, normal, radiance, two_sided },
                area,
                texture,
            } => {
                let b = square_to_triangle(u);
                let q = (1.0 - b.x - b.y) * v[0] + b.x * v[1] + b.y * v[2];
                let d = q - p;
                let dist2 = d.length_squared();
                let distance = dist2.sqrt();
                let wi = d / distance;
                let cos_light = -wi.dot(normal);
                if distance == 0.0 || (!two_sided && cos_light <= 0.0) || cos_light == 0.0 {
                    return None;
                }
                let emission =
                    texture.map(|t| (t.material, (1.0 - b.x - b.y) * t.uvs[0] + b.x * t.uvs[1] + b.y * t.uvs[2]));
                LightSample { wi, distance, radiance, pdf: dist2 / (cos_light.abs() * area), delta: false, emission }
            }
            Light::Sphere { center, radius, radiance } => {
                // From inside the sphere there is no cone to sample: such points are lit by
                // BSDF sampling alone (the emitter's pdf_emitter is 0 there too, so MIS agrees).
                let (wi, pdf) = sample_sphere_cone(p, center, radius, u)?;
                let ray = Ray { origin: p, dir: wi };
                let distance =
                    intersect_sphere(&ray, center, radius, 0.0, f32::INFINITY).unwrap_or((center - p).length());
                LightSample { wi, distance, radiance, pdf, delta: false, emission: None }
            }
            Light::Punctual(light) => {
                let incident = light.incident(p)?;
                LightSample {
                    wi: incident.wi,
                    distance: incident.distance,
                    radiance: incident.irradiance,
                    pdf: 1.0,
                    delta: true,
                    emission: None,
                }
            }
            Light::Environment { radiance } => {
                let wi = square_to_uniform_sphere(u);
                LightSample {
                    wi,
                    distance: f32::INFINITY,
                    radiance,
                    pdf: UNIFORM_SPHERE_PDF,
                    delta: false,
                    emission: None,
                }
            }
        };
        sample.pdf.is_finite().then_some(sample)
    }

    /// Solid-angle density with which `sample` picks the point `q` (normal `n`) of this
    /// emitter from `p` (0 for lights no ray can hit).
    pub fn pdf_point(&self, p: Vec3, q: Vec3, n: Vec3) -> f32 {
        match *self {
            Light::Triangle { area, .. } => {
                let d = q - p;
                let cos = d.normalize_or_zero().dot(n).abs();
                if cos == 0.0 { 0.0 } else { d.length_squared() / (cos * area) }
            }
            Light::Sphere { center, radius, .. } => cone_pdf(p, center, radius).unwrap_or(0.0),
            _ => 0.0,
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct LightSet {
    pub lights: Vec<Light>,
    table: Option<AliasTable>,
    /// (instance, primitive) → light index, so a BSDF ray that hits an emitter finds its pdf.
    emitters: HashMap<(u32, u32), u32>,
    environment: Option<u32>,
}

impl LightSet {
    pub fn new(lights: Vec<Light>, emitters: HashMap<(u32, u32), u32>, scene: Aabb) -> LightSet {
        let radius = if scene.is_empty() { 1.0 } else { 0.5 * scene.diagonal().max(1e-3) };
        let power: Vec<f64> = lights
            .iter()
            .map(|l| {
                (match *l {
                    Light::Triangle { emitter, area, .. } => {
                        luminance(emitter.radiance) * area * PI * if emitter.two_sided { 2.0 } else { 1.0 }
                    }
                    Light::Sphere { radius, radiance, .. } => luminance(radiance) * 4.0 * PI * PI * radius * radius,
                    Light::Punctual(PunctualLight::Point { intensity, .. }) => 4.0 * PI * luminance(intensity),
                    Light::Punctual(PunctualLight::Spot { intensity, cos_inner, cos_outer, .. }) => {
                        2.0 * PI * (1.0 - 0.5 * (cos_inner + cos_outer)) * luminance(intensity)
                    }
                    Light::Punctual(PunctualLight::Directional { irradiance, .. }) => {
                        luminance(irradiance) * PI * radius * radius
                    }
                    Light::Environment { radiance } => luminance(radiance) * 4.0 * PI * PI * radius * radius,
                    Light::EnvironmentMap(ref map) => {
                        luminance(map.map.mean_radiance()) * 4.0 * PI * PI * radius * radius
                    }
                }) as f64
            })
            .collect();
        let environment = lights
            .iter()
            .position(|l| matches!(l, Light::Environment { .. } | Light::EnvironmentMap(_)))
            .map(|i| i as u32);
        LightSet { table: AliasTable::new(&power), lights, emitters, environment }
    }

    pub fn is_empty(&self) -> bool {
        self.table.is_none()
    }

    /// The power-weighted alias table over `lights` (`None` without lights).
    pub fn table(&self) -> Option<&AliasTable> {
        self.table.as_ref()
    }

    /// Every emitter primitive that light sampling draws: ((instance, primitive), light index).
    pub fn emitter_lights(&self) -> impl Iterator<Item = ((u32, u32), u32)> + '_ {
        self.emitters.iter().map(|(&key, &light)| (key, light))
    }

    /// The index of the environment light, if there is one.
    pub fn environment_index(&self) -> Option<u32> {
        self.environment
    }

    /// Le arriving from the direction `d` (normalised here), if there is an environment.
    pub fn environment_radiance(&self, d: Vec3) -> Option<Vec3> {
        self.environment.map(|i| match &self.lights[i as usize] {
            Light::Environment { radiance } => *radiance,
            Light::EnvironmentMap(map) => map.radiance(d.normalize()),
            _ => unreachable!("environment index points at the environment"),
        })
    }

    /// Draws a light and a point or direction on it, as seen from `p`.
    pub fn sample(&self, p: Vec3, u_light: f32, u: Vec2) -> Option<LightSample> {
        let table = self.table.as_ref()?;
        let (index, pmf) = table.sample(u_light);
        self.sample_light(index, p, u).map(|s| LightSample { pdf: s.pdf * pmf, ..s })
    }

    /// A point or direction on light `index` as seen from `p`; the pdf excludes selection.
    pub fn sample_light(&self, index: usize, p: Vec3, u: Vec2) -> Option<LightSample> {
        self.lights[index].sample(p, u)
    }

    /// `sample_light` for an estimator that samples lights alone, without MIS (Whitted): an
    /// environment map drawn by luminance even under `Compensated` sampling.
    pub fn sample_light_without_mis(&self, index: usize, p: Vec3, u: Vec2) -> Option<LightSample> {
        match &self.lights[index] {
            Light::EnvironmentMap(map) => Some(environment_sample(map, map.sample_without_mis(u)?)),
            light => light.sample(p, u),
        }
    }

    /// Solid-angle density with which `sample` would pick the emitter point `q` (normal `n`)
    /// of (instance, prim) from `p`; 0 if that emitter is not sampled.
    pub fn pdf_emitter(&self, instance: u32, prim: u32, p: Vec3, q: Vec3, n: Vec3) -> f32 {
        let (Some(table), Some(&index)) = (self.table.as_ref(), self.emitters.get(&(instance, prim))) else {
            return 0.0;
        };
        table.pmf(index as usize) * self.lights[index as usize].pdf_point(p, q, n)
    }

    /// Density of sampling direction `wi` (normalised here) from the environment (0 without one).
    pub fn pdf_environment(&self, wi: Vec3) -> f32 {
        match (self.table.as_ref(), self.environment) {
            (Some(t), Some(i)) => {
                t.pmf(i as usize)
                    * match &self.lights[i as usize] {
                        Light::EnvironmentMap(map) => map.pdf(wi.normalize()),
                        _ => UNIFORM_SPHERE_PDF,
                    }
            }
            _ => 0.0,
        }
    }
}

/// The light from the direction `wi` drawn from `map` with density `pdf`.
fn environment_sample(map: &PlacedEnvironment, (wi, pdf): (Vec3, f32)) -> LightSample {
    LightSample { wi, distance: f32::INFINITY, radiance: map.radiance(wi), pdf, delta: false, emission: None }
}

/// cos θ_max of the cone a sphere subtends from p, or None from inside — and from the sphere's
/// own surface: a point on it, rounded a hair outside, would sample the "cone" of the inward
/// hemisphere, whose first hit is the point itself (t ≈ 0), and the shadow ray towards that
/// hit crosses the surface and counts as occluded: direct light inside an emitting shell came
/// out 8% low once the shell was off the render origin (`inside_an_emitting_diffuse_sphere_…`).
/// Such points are lit by BSDF sampling alone, with `pdf_emitter` agreeing (0), so MIS stays
/// unbiased. The band: sin² ≥ 1 − 10⁻⁵, i.e. within 5·10⁻⁶ of the radius — ten times the
/// rounding of a reprojected hit point (γ5 ≈ 3·10⁻⁷) and far inside any visible distance.
/// 1 − cos is computed as sin²/(1 + cos) so tiny, distant spheres keep their solid angle.
fn cone(p: Vec3, center: Vec3, radius: f32) -> Option<(f32, f32)> {
    let d2 = (center - p).length_squared();
    let sin2 = radius * radius / d2;
    if sin2 >= 1.0 - 1e-5 {
        return None;
    }
    let cos_max = (1.0 - sin2).sqrt();
    Some((cos_max, sin2 / (1.0 + cos_max)))
}

fn cone_pdf(p: Vec3, center: Vec3, radius: f32) -> Option<f32> {
    cone(p, center, radius).map(|(_, one_minus_cos)| 1.0 / (2.0 * PI * one_minus_cos))
}

fn sample_sphere_cone(p: Vec3, center: Vec3, radius: f32, u: Vec2) -> Option<(Vec3, f32)> {
    let (_, one_minus_cos) = cone(p, center, radius)?;
    let axis = (center - p).normalize();
    let frame = ShadingFrame::from_normal(axis);
    // Sample 1 − cos uniformly in [0, 1 − cos_max] directly, for the same precision reason.
    let z = 1.0 - u.x * one_minus_cos;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    let local = Vec3::new(r * phi.cos(), r * phi.sin(), z);
    Some((frame.to_world(local), 1.0 / (2.0 * PI * one_minus_cos)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use candela_engine::sampling::chi2::{Chi2Config, sidak, sphere_test};

    #[test]
    fn points_on_a_sphere_light_draw_no_light_samples_from_it() {
        let (center, radius) = (Vec3::new(-0.1, 0.2, -0.3), 2.0);
        for i in 0..10_000u64 {
            let u = |d| candela_engine::sampling::unit_float(candela_engine::sampling::hash_key(5, i, 0, d));
            let n = square_to_uniform_sphere(Vec2::new(u(0), u(1)));
            // A hit point as `sphere_point` makes it: reprojected, then rounded.
            let p = center + n * radius;
            assert!(cone(p, center, radius).is_none(), "{p}: the surface samples its own cone");
        }
        // Just off the surface the cone is there, and wide.
        let outside = center + Vec3::X * radius * 1.001;
        assert!(cone(outside, center, radius).is_some_and(|(cos_max, _)| cos_max < 0.05));
    }

    /// The triangle light's and the sphere light's samplers against densities derived here, not
    /// the light set's own `pdf_emitter`: uniform on the triangle's area is, in solid angle,
    /// t² / (A |cos θ_l|) where the direction meets the triangle (A by the cross product, t the
    /// distance, θ_l against the triangle's plane); uniform in the cone the sphere subtends is
    /// 1 / (2π (1 − cos θ_max)) inside it, cos θ_max = √(1 − r²/d²). Their integrals are the
    /// checks' own: the χ² expects n × ∫ pdf, which is n only when the density is normalised —
    /// the triangle's, over its solid angle Ω (Van Oosterom–Strackee), and the cone's, over 2π(1 −
    /// cos θ_max). The negative controls at the same α: the density of a triangle 1% larger
    /// about its centroid, and the density uniform in the triangle's solid angle, are rejected.
    #[test]
    fn area_and_sphere_light_sampling_pass_chi2_against_independent_densities() {
        let p = Vec3::new(0.1, -0.2, 0.05);
        let v = [Vec3::new(-0.5, 1.0, -0.4), Vec3::new(0.6, 1.2, -0.3), Vec3::new(0.0, 0.9, 0.7)];
        let emitter = EmissiveTriangle::new(v, Vec3::ONE, true).unwrap();
        let tri = Light::Triangle { area: emitter.area(), emitter, texture: None };
        let (center, radius) = (Vec3::new(0.3, 0.8, -1.5), 0.4f32);
        let sphere = Light::Sphere { center, radius, radiance: Vec3::ONE };
        // Uniform-area density of the triangle `t` in solid angle at p (0 off it): the ray's
        // hit by the barycentric solve, written out.
        let area_density = |t: [Vec3; 3]| {
            // What depends on the triangle alone, once (the χ² integrates the density millions
            // of times).
            let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
            let n = e1.cross(e2);
            let area = 0.5 * n.length();
            let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
            let det = d11 * d22 - d12 * d12;
            move |w: Vec3| -> f32 {
                let denom = w.dot(n);
                if denom.abs() < 1e-12 {
                    return 0.0;
                }
                let dist = (t[0] - p).dot(n) / denom;
                let q = p + dist * w - t[0];
                let (q1, q2) = (q.dot(e1), q.dot(e2));
                let (b1, b2) = ((d22 * q1 - d12 * q2) / det, (d11 * q2 - d12 * q1) / det);
                if dist <= 0.0 || b1 < 0.0 || b2 < 0.0 || b1 + b2 > 1.0 {
                    return 0.0;
                }
                let cos_l = (denom / n.length()).abs();
                dist * dist / (area * cos_l)
            }
        };
        let cone_density = |w: Vec3| -> f32 {
            let axis = center - p;
            let cos_max = (1.0 - radius * radius / axis.length_squared()).sqrt();
            if w.dot(axis.normalize()) >= cos_max { 1.0 / (2.0 * PI * (1.0 - cos_max)) } else { 0.0 }
        };
        // The triangle's solid angle (Van Oosterom & Strackee 1983), for the normalisation check.
        let [a, b, c] = v.map(|x| x - p);
        let (la, lb, lc) = (a.length(), b.length(), c.length());
        let omega = 2.0 * a.dot(b.cross(c)).abs().atan2(la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
        let centroid = (v[0] + v[1] + v[2]) / 3.0;
        let larger = v.map(|x| centroid + (x - centroid) * 1.01);
        let config = Chi2Config::default();
        let alpha = sidak(0.01, 2);
        let set_of = |light: Light| {
            let mut emitters = HashMap::new();
            emitters.insert((0, 0), 0);
            LightSet::new(vec![light], emitters, Aabb { min: Vec3::splat(-2.0), max: Vec3::splat(2.0) })
        };
        let (tri_set, sphere_set) = (set_of(tri), set_of(sphere));
        let tri_samples = |u1, u| tri_set.sample(p, u1, u).map(|s| s.wi);
        let r = sphere_test(&config, tri_samples, area_density(v));
        assert!(r.passes(alpha), "triangle: {r:?}");
        let normalised = (r.expected_valid / config.samples as f64 - 1.0).abs();
        assert!(normalised < 1e-3, "∫ t²/(A cos) dω over Ω = {omega} sr is 1: off by {normalised}");
        let r = sphere_test(&config, |u1, u| sphere_set.sample(p, u1, u).map(|s| s.wi), cone_density);
        assert!(r.passes(alpha), "sphere: {r:?}");
        assert!((r.expected_valid / config.samples as f64 - 1.0).abs() < 1e-3, "the cone's density is normalised");
        let control = sphere_test(&config, tri_samples, area_density(larger));
        assert!(!control.passes(alpha), "the density of a 1% larger triangle passed: {control:?}");
        // Uniform in the triangle's solid angle, 1/Ω on it: normalised only if Ω is right, and
        // not what area sampling gives (a second control: near and oblique, they differ).
        let on_triangle = area_density(v);
        let uniform = |w: Vec3| if on_triangle(w) > 0.0 { 1.0 / omega } else { 0.0 };
        let r = sphere_test(&config, tri_samples, uniform);
        assert!((r.expected_valid / config.samples as f64 - 1.0).abs() < 1e-3, "Ω = {omega}: {r:?}");
        assert!(!r.passes(alpha), "area samples passed as uniform in solid angle: {r:?}");
    }
}
