//! Shadow lookups: how much of a light a surface point sees, from the light's shadow maps —
//! hard, PCF or PCSS, for spot maps, cube maps and cascades alike.
//!
//! Every depth comparison is made along the exact ray of the texel it reads: the receiver's
//! depth there is where that ray meets the receiver's plane (its geometric normal through the
//! point), and the caster's depth was stored the same way (by the shadow pass). A flat receiver therefore
//! matches its own shadow-map depth to rounding at any incidence — receiver-plane depth bias,
//! done exactly — and filter taps far from the centre do not drift into acne. Taps of a cube map
//! that leave the face they started on are placed on the receiver plane and looked up in the
//! face they fall in, so filtering crosses cube edges without seams.

use glam::{Vec2, Vec3};

use super::map::DepthMap;
use super::view::{ShadowProjection, ShadowView};
use crate::components::{ShadowBias, ShadowFilter};

/// tan θ is capped here for the slope bias: beyond ~84° the receiver is nearly edge-on to the
/// light and receives almost nothing (cos θ < 0.1) anyway.
const MAX_SLOPE: f32 = 10.0;

/// A light's shadow maps and how to filter them.
#[derive(Clone, Debug)]
pub struct LightShadow {
    pub layout: MapLayout,
    pub filter: ShadowFilter,
    pub bias: ShadowBias,
    /// PCSS: the light's diameter in metres (positional lights) or tan of half its angular
    /// diameter (directional).
    pub light_size: f32,
    /// Unit-disk tap offsets (Vogel's golden-angle spiral).
    pattern: Vec<Vec2>,
}

#[derive(Clone, Debug)]
pub enum MapLayout {
    /// One perspective map (spot light); `None` when no caster is in it.
    Spot { position: Vec3, map: Option<DepthMap> },
    /// Six perspective faces around a point (+X, −X, +Y, −Y, +Z, −Z); `None` faces see no
    /// caster.
    Cube { position: Vec3, faces: Box<[Option<DepthMap>; 6]> },
    /// Orthographic cascades of a directional light for one camera: cascade i covers view
    /// depths `splits[i]…splits[i + 1]` along `forward` from `eye`.
    Cascades { direction: Vec3, eye: Vec3, forward: Vec3, splits: Vec<f32>, maps: Vec<Option<DepthMap>>, blend: f32 },
}

/// Unit direction index of a cube face for direction `d` (major axis; ties to the lower axis).
pub fn cube_face(d: Vec3) -> usize {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        if d.x >= 0.0 { 0 } else { 1 }
    } else if a.y >= a.z {
        if d.y >= 0.0 { 2 } else { 3 }
    } else if d.z >= 0.0 {
        4
    } else {
        5
    }
}

/// A receiver plane in one map's view space: n·q = c.
#[derive(Clone, Copy)]
struct Plane {
    n: Vec3,
    c: f32,
}

impl Plane {
    fn in_view(view: &ShadowView, p: Vec3, n: Vec3) -> Plane {
        let n = view.view_from_world.transform_vector3(n);
        Plane { n, c: n.dot(view.view_from_world.transform_point3(p)) }
    }
}

/// One lookup's fixed inputs: the receiver point (normal offset applied), its normal facing the
/// light, the home map and the bias in metres of depth.
struct Lookup<'a> {
    p: Vec3,
    n: Vec3,
    home: &'a DepthMap,
    home_plane: Plane,
    center: Vec2,
    /// The receiver's depth in the home map, a texel's width there (metres) and in map units.
    depth: f32,
    texel: f32,
    texel_ndc: f32,
    bias: f32,
}

impl LightShadow {
    pub fn new(layout: MapLayout, filter: ShadowFilter, bias: ShadowBias, light_size: f32) -> LightShadow {
        let taps = match filter {
            ShadowFilter::Hard => 1,
            ShadowFilter::Pcf { taps, .. } | ShadowFilter::Pcss { taps, .. } => taps.max(1) as usize,
        };
        LightShadow { layout, filter, bias, light_size, pattern: vogel_disk(taps) }
    }

    /// The unit-disk tap offsets of PCF and of each PCSS step.
    pub fn pattern(&self) -> &[Vec2] {
        &self.pattern
    }

    /// The map a lookup at `p` starts from (`None` where no map covers it): for tests and
    /// tools that measure in its texels.
    pub fn home_map(&self, p: Vec3) -> Option<&DepthMap> {
        match &self.layout {
            MapLayout::Spot { map, .. } => map.as_ref(),
            MapLayout::Cube { position, faces } => faces[cube_face(p - *position)].as_ref(),
            MapLayout::Cascades { eye, forward, splits, maps, .. } => {
                let z = (p - *eye).dot(*forward);
                (0..maps.len()).find(|&i| z < splits[i + 1]).and_then(|i| maps[i].as_ref())
            }
        }
    }

    /// Fraction of the light that reaches world point `p` with geometric normal `ng`: 1 lit,
    /// 0 in shadow.
    pub fn visibility(&self, p: Vec3, ng: Vec3) -> f32 {
        match &self.layout {
            MapLayout::Spot { position, map } => match map {
                Some(map) => self.filtered(map, p, ng, *position - p, None),
                None => 1.0,
            },
            MapLayout::Cube { position, faces } => match &faces[cube_face(p - *position)] {
                Some(map) => self.filtered(map, p, ng, *position - p, Some((*position, faces))),
                // No caster in this face: taps could still reach a neighbour's caster, but
                // only within a filter radius of the edge; the face was culled because no
                // caster's bounds reach into it at all.
                None => 1.0,
            },
            MapLayout::Cascades { direction, eye, forward, splits, maps, blend } => {
                let z = (p - *eye).dot(*forward);
                let count = maps.len();
                let Some(i) = (0..count).find(|&i| z < splits[i + 1]) else { return 1.0 };
                let one = |i: usize| match &maps[i] {
                    Some(map) => self.filtered(map, p, ng, -*direction, None),
                    None => 1.0,
                };
                let v = one(i);
                let (lo, hi) = (splits[i], splits[i + 1]);
                let start = hi - blend * (hi - lo);
                if *blend > 0.0 && z > start {
                    // Fade into the next cascade (or, past the last, into unshadowed light).
                    let f = (z - start) / (hi - start);
                    let next = if i + 1 < count { one(i + 1) } else { 1.0 };
                    v + (next - v) * f
                } else {
                    v
                }
            }
        }
    }

    /// Filtered visibility starting from `home`; `to_light` points from p towards the light.
    /// `cube` gives the other faces, for taps that leave the home face.
    fn filtered(
        &self,
        home: &DepthMap,
        p: Vec3,
        ng: Vec3,
        to_light: Vec3,
        cube: Option<(Vec3, &[Option<DepthMap>; 6])>,
    ) -> f32 {
        let l = to_light.normalize_or_zero();
        let n = if ng.dot(l) < 0.0 { -ng } else { ng };
        // cos θ floored at 1e-4 so tan θ stays finite (it is capped at MAX_SLOPE anyway).
        let cos = n.dot(l).max(1e-4);
        let tan = ((1.0 - cos * cos).max(0.0).sqrt() / cos).min(MAX_SLOPE);
        let view = &home.view;
        let Some((mut center, mut depth)) = view.project(view.view_from_world.transform_point3(p)) else { return 1.0 };
        let texel = view.texel_world(depth);
        let mut p = p;
        if self.bias.normal > 0.0 {
            p += n * (self.bias.normal * texel);
            let Some(moved) = view.project(view.view_from_world.transform_point3(p)) else { return 1.0 };
            (center, depth) = moved;
        }
        let lookup = Lookup {
            p,
            n,
            home,
            home_plane: Plane::in_view(view, p, n),
            center,
            depth,
            texel,
            texel_ndc: view.texel_ndc(),
            bias: texel * (self.bias.constant + self.bias.slope * tan),
        };
        let texel_ndc = view.texel_ndc();
        match self.filter {
            ShadowFilter::Hard => self.pcf(&lookup, cube, 0.0),
            ShadowFilter::Pcf { radius, .. } => self.pcf(&lookup, cube, radius * texel_ndc),
            ShadowFilter::Pcss { .. } => {
                // Kernels are capped at 1/8 of the map: a fixed tap count spread wider would band,
                // and such penumbrae exceed what one shadow map of the scene resolves anyway.
                let max_texels = view.resolution as f32 / 8.0;
                let perspective = matches!(view.projection, ShadowProjection::Perspective { .. });
                // Blockers can sit anywhere between the map's nearest caster and the receiver;
                // the search covers where such a blocker still hides part of the light.
                let nearest = home.nearest().max(view.near());
                let search_m = if perspective {
                    0.5 * self.light_size * (depth - nearest).max(0.0) / nearest
                } else {
                    (depth - nearest).max(0.0) * self.light_size
                };
                let search = (search_m / texel).clamp(1.0, max_texels);
                let Some(separation) = self.blocker_separation(&lookup, cube, search * texel_ndc, perspective) else {
                    return 1.0;
                };
                // Penumbra half-width at the receiver, by similar triangles: L·(d_r − d_b)/d_b
                // for a light of diameter L, (d_r − d_b)·tan(α/2) for a directional light.
                let radius_m =
                    if perspective { 0.5 * self.light_size * separation } else { separation * self.light_size };
                // At least half a texel, so a contact shadow is filtered like a hard one.
                let radius = (radius_m / texel).clamp(0.5, max_texels);
                self.pcf(&lookup, cube, radius * texel_ndc)
            }
        }
    }

    fn pcf(&self, lookup: &Lookup, cube: Option<(Vec3, &[Option<DepthMap>; 6])>, radius_ndc: f32) -> f32 {
        let pattern: &[Vec2] = if radius_ndc == 0.0 { &[Vec2::ZERO] } else { &self.pattern };
        let (mut lit, mut counted) = (0, 0);
        for &o in pattern {
            match self.tap(lookup, cube, lookup.center + o * radius_ndc) {
                Tap::OffMap => (lit, counted) = (lit + 1, counted + 1),
                Tap::NoReceiver => {}
                Tap::Depths { stored, receiver } => {
                    counted += 1;
                    if stored >= receiver - lookup.bias {
                        lit += 1;
                    }
                }
            }
        }
        if counted == 0 { 1.0 } else { lit as f32 / counted as f32 }
    }

    /// The blockers' mean of (d_r − d_b)/d_b (perspective) or d_r − d_b (orthographic) over the
    /// search disk; `None` if nothing blocks.
    fn blocker_separation(
        &self,
        lookup: &Lookup,
        cube: Option<(Vec3, &[Option<DepthMap>; 6])>,
        radius_ndc: f32,
        perspective: bool,
    ) -> Option<f32> {
        let (mut sum, mut count) = (0.0, 0);
        for &o in &self.pattern {
            if let Tap::Depths { stored, receiver } = self.tap(lookup, cube, lookup.center + o * radius_ndc)
                && stored < receiver - lookup.bias
            {
                sum += if perspective { (receiver - stored) / stored } else { receiver - stored };
                count += 1;
            }
        }
        (count > 0).then(|| sum / count as f32)
    }

    /// The comparison at the texel containing home-map point `xy`.
    fn tap(&self, lookup: &Lookup, cube: Option<(Vec3, &[Option<DepthMap>; 6])>, xy: Vec2) -> Tap {
        let home = &lookup.home.view;
        if let Some((i, j)) = home.texel(xy) {
            let centre = home.texel_center(i, j);
            return match lookup.receiver_depth(home, centre, lookup.home_plane) {
                Some(receiver) => Tap::Depths { stored: lookup.home.at(i, j), receiver },
                None => Tap::NoReceiver,
            };
        }
        // Off the home map: only cube maps continue in a neighbouring face.
        let Some((position, faces)) = cube else { return Tap::OffMap };
        let Some(t) = lookup.receiver_depth(home, xy, lookup.home_plane) else { return Tap::NoReceiver };
        let (o, d) = home.ray(xy);
        let world = home.world_from_view.transform_point3(o + t * d);
        let Some(map) = faces[cube_face(world - position)].as_ref() else { return Tap::OffMap };
        let view = &map.view;
        let Some((fxy, fdepth)) = view.project(view.view_from_world.transform_point3(world)) else {
            return Tap::NoReceiver;
        };
        let (i, j) = view.texel_clamped(fxy);
        let plane = Plane::in_view(view, lookup.p, lookup.n);
        let receiver = view.depth_on_plane(view.texel_center(i, j), plane.n, plane.c).unwrap_or(fdepth);
        Tap::Depths { stored: map.at(i, j), receiver }
    }
}

/// One filter tap's outcome.
enum Tap {
    /// Beyond every map: nothing is known to block (outside a spot's cone no light comes
    /// anyway).
    OffMap,
    /// The receiver's plane, extended to this texel's ray, is out of reach (behind the light or
    /// steeper than `MAX_SLOPE`): there is no neighbouring receiver point to ask about, so the
    /// tap does not count.
    NoReceiver,
    Depths {
        stored: f32,
        receiver: f32,
    },
}

impl Lookup<'_> {
    /// Where the ray of map point `xy` meets the receiver's plane, if that is no steeper from
    /// the lookup point than `MAX_SLOPE` — a receiver seen nearly edge-on from the light would
    /// otherwise extrapolate its plane far away, into other surfaces' texels.
    fn receiver_depth(&self, view: &ShadowView, xy: Vec2, plane: Plane) -> Option<f32> {
        let t = view.depth_on_plane(xy, plane.n, plane.c)?;
        let lateral = (xy - self.center).length() / self.texel_ndc * self.texel;
        ((t - self.depth).abs() <= MAX_SLOPE * lateral + self.bias).then_some(t)
    }
}

impl MapLayout {
    /// The maps that were rendered (those that saw a caster).
    pub fn maps(&self) -> impl Iterator<Item = &DepthMap> {
        let maps: &[Option<DepthMap>] = match self {
            MapLayout::Spot { map, .. } => std::slice::from_ref(map),
            MapLayout::Cube { faces, .. } => &faces[..],
            MapLayout::Cascades { maps, .. } => maps,
        };
        maps.iter().flatten()
    }
}

/// n points spread evenly over the unit disk: radius √((k + ½)/n), angle k·137.5°.
fn vogel_disk(n: usize) -> Vec<Vec2> {
    if n == 1 {
        return vec![Vec2::ZERO];
    }
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    (0..n)
        .map(|k| {
            let r = ((k as f32 + 0.5) / n as f32).sqrt();
            let (s, c) = (k as f32 * golden).sin_cos();
            Vec2::new(c, s) * r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vogel_disk_has_the_uniform_disk_moments() {
        let p = vogel_disk(64);
        let mean: Vec2 = p.iter().copied().sum::<Vec2>() / 64.0;
        let r2: f32 = p.iter().map(|v| v.length_squared()).sum::<f32>() / 64.0;
        assert!(mean.length() < 0.02, "{mean}");
        assert!((r2 - 0.5).abs() < 1e-3, "E[r²] of the unit disk is 1/2, got {r2}");
        assert!(p.iter().all(|v| v.length() <= 1.0));
    }

    #[test]
    fn cube_faces_follow_the_major_axis() {
        assert_eq!(cube_face(Vec3::new(2.0, 1.0, -1.0)), 0);
        assert_eq!(cube_face(Vec3::new(-2.0, 1.0, -1.0)), 1);
        assert_eq!(cube_face(Vec3::new(0.1, 1.0, -0.5)), 2);
        assert_eq!(cube_face(Vec3::new(0.1, -1.0, -0.5)), 3);
        assert_eq!(cube_face(Vec3::new(0.1, 0.2, 0.5)), 4);
        assert_eq!(cube_face(Vec3::new(0.1, 0.2, -0.5)), 5);
    }
}
