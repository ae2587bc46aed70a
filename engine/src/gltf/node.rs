//! One glTF scene's node hierarchy: each node's placement (TRS, or a matrix decomposed into TRS
//! — one with shear is an error naming the node), parent, mesh, camera and light, walked from
//! the scene's roots with every node reached once (a loop, or a node with two parents, is an
//! error naming the node).
//!
//! **Cameras.** Perspective: `yfov` is the vertical field of view; the image is
//! `DEFAULT_WIDTH` wide and `aspectRatio` decides its height (4:3 without one). A run's
//! `--width`/`--height` then win over `aspectRatio`, keeping `yfov` (as glTF's own note on
//! viewports says). An infinite `zfar` becomes 10⁶·`znear` (reversed-Z depth keeps its precision
//! there). Orthographic: `ymag` is the half-height; `xmag`/`ymag` decides the image's aspect.
//!
//! **Lights** (`KHR_lights_punctual`). The convention chosen: glTF's photometric numbers are
//! taken as radiometric ones, 1 cd ↦ 1 W·sr⁻¹ and 1 lx ↦ 1 W·m⁻² per channel of `color` ×
//! `intensity` — not 1/683 W per lumen — because files are authored against viewers that display
//! these numbers directly (a 10 lx sun in such a viewer is a bright day; at 1/683 it would be
//! black). So a point light of I cd at distance d gives I/d² W·m⁻² (`tests/src/gltf.rs`). Spot
//! cones use Candela's smoothstep falloff between the inner and outer angles (glTF's is a
//! squared linear ramp in cosine; both are 1 inside and 0 outside). Every imported light casts
//! shadows with the default settings (glTF has no shadow flag). `range` windows the light as
//! the extension recommends (`light::range_window`).

use std::path::Path;

use glam::{DMat4, Quat, Vec3};
use gltf::camera::Projection as GltfProjection;
use gltf::khr_lights_punctual::Kind;

use super::error::{GltfError, element};
use super::report::GltfReport;
use crate::components::{
    AntiAliasing, Camera, DirectionalLight, Fov, Keyframes, PointLight, Projection, ShadowSettings, SpotLight, Tonemap,
    Transform,
};
use crate::scene::{MAX_RESOLUTION, ValidLight};

/// Image width of an imported camera, in pixels.
pub const DEFAULT_WIDTH: u32 = 800;

/// A node of the imported scene.
#[derive(Clone, Debug)]
pub struct GltfNode {
    /// The node's name, or "node i".
    pub name: String,
    /// The node's index in the file.
    pub index: usize,
    /// Index into `GltfImport::nodes` (parents come before their children).
    pub parent: Option<usize>,
    pub transform: Transform,
    /// The glTF mesh drawn here (an index into the file's meshes).
    pub mesh: Option<usize>,
    pub camera: Option<Camera>,
    pub light: Option<(ValidLight, Option<ShadowSettings>)>,
    /// The node's animation, if one moves it.
    pub keyframes: Option<Keyframes>,
}

/// The nodes of scene `wanted` (by name; else the file's default scene, else its first, else
/// every node without a parent), parents first.
pub(super) fn scene_nodes(
    path: &Path,
    document: &gltf::Document,
    wanted: Option<&str>,
    report: &mut GltfReport,
) -> Result<Vec<GltfNode>, GltfError> {
    let roots: Vec<gltf::Node> = match wanted {
        Some(name) => {
            let scene = document.scenes().find(|s| s.name() == Some(name)).ok_or_else(|| {
                let names: Vec<String> =
                    document.scenes().map(|s| format!("'{}'", s.name().unwrap_or("unnamed"))).collect();
                GltfError::new(
                    path,
                    "scenes",
                    format!("no scene is named '{name}' (the file has {})", names.join(", ")),
                )
            })?;
            scene.nodes().collect()
        }
        None => match document.default_scene().or_else(|| document.scenes().next()) {
            Some(scene) => scene.nodes().collect(),
            None => {
                let mut child = vec![false; document.nodes().len()];
                document.nodes().flat_map(|n| n.children()).for_each(|c| child[c.index()] = true);
                document.nodes().filter(|n| !child[n.index()]).collect()
            }
        },
    };
    let mut reached = vec![false; document.nodes().len()];
    let mut nodes = Vec::new();
    // Depth first with an explicit stack: a deep chain cannot overflow the call stack.
    let mut stack: Vec<(gltf::Node, Option<usize>)> = roots.into_iter().rev().map(|n| (n, None)).collect();
    while let Some((node, parent)) = stack.pop() {
        let what = element("node", node.index(), node.name());
        if std::mem::replace(&mut reached[node.index()], true) {
            return Err(GltfError::new(
                path,
                what,
                "is reached twice: the hierarchy has a loop or a node with two parents",
            ));
        }
        let here = nodes.len();
        nodes.push(self::node(path, &node, parent, report)?);
        stack.extend(node.children().collect::<Vec<_>>().into_iter().rev().map(|c| (c, Some(here))));
    }
    Ok(nodes)
}

fn node(path: &Path, n: &gltf::Node, parent: Option<usize>, report: &mut GltfReport) -> Result<GltfNode, GltfError> {
    let what = element("node", n.index(), n.name());
    let err = |message: String| GltfError::new(path, &what, message);
    let transform = match n.transform() {
        gltf::scene::Transform::Matrix { matrix } => {
            let m = DMat4::from_cols_array_2d(&matrix.map(|c| c.map(f64::from)));
            Transform::try_from_matrix(m).map_err(|e| err(format!("its matrix is not a placement: {e}")))?
        }
        gltf::scene::Transform::Decomposed { translation, rotation, scale } => {
            let q = Quat::from_array(rotation);
            let (t, s) = (Vec3::from_array(translation), Vec3::from_array(scale));
            if !(t.is_finite() && s.is_finite() && q.is_finite()) || q.length() < 1e-6 {
                return Err(err(format!(
                    "its TRS is not finite or its rotation is zero: {translation:?} {rotation:?} {scale:?}"
                )));
            }
            // A unit quaternion as written keeps its bits (renormalising moves the last one);
            // others are normalised (glTF asks for unit rotations; exporters round).
            let rotation = if (q.length_squared() - 1.0).abs() <= 1e-6 { q } else { q.normalize() };
            Transform { translation: t.as_dvec3(), rotation, scale: s }
        }
    };
    if n.skin().is_some() {
        report.skip(format!("{what}: skin ignored (drawn in its bind pose)"));
    }
    if n.weights().is_some() {
        report.skip(format!("{what}: morph weights ignored"));
    }
    let camera = n.camera().map(|c| camera(path, &c)).transpose()?;
    let light = n.light().map(|l| light(path, &l)).transpose()?;
    let name = n.name().map_or_else(|| format!("node {}", n.index()), str::to_owned);
    Ok(GltfNode {
        name,
        index: n.index(),
        parent,
        transform,
        mesh: n.mesh().map(|m| m.index()),
        camera,
        light,
        keyframes: None,
    })
}

/// An image `DEFAULT_WIDTH` wide with `aspect` (width over height).
fn size(aspect: f32) -> (u32, u32) {
    let height = (DEFAULT_WIDTH as f32 / aspect).round().clamp(1.0, MAX_RESOLUTION as f32) as u32;
    (DEFAULT_WIDTH, height)
}

fn camera(path: &Path, c: &gltf::Camera) -> Result<Camera, GltfError> {
    let what = element("camera", c.index(), c.name());
    let err = |message: String| GltfError::new(path, &what, message);
    let near_far = |near: f32, far: Option<f32>| {
        if !(near.is_finite() && near > 0.0) {
            return Err(err(format!("znear is {near}; it must be finite and > 0")));
        }
        let far = far.unwrap_or(1e6 * near);
        if !(far.is_finite() && far > near) {
            return Err(err(format!("zfar is {far}; it must be finite and > znear ({near})")));
        }
        Ok((near, far))
    };
    let (projection, (width, height)) = match c.projection() {
        GltfProjection::Perspective(p) => {
            let yfov = p.yfov();
            if !(yfov > 0.0 && yfov < std::f32::consts::PI) {
                return Err(err(format!("yfov is {yfov} rad; it must be in (0, π)")));
            }
            let aspect = p.aspect_ratio().unwrap_or(4.0 / 3.0);
            if !(aspect.is_finite() && aspect > 0.0) {
                return Err(err(format!("aspectRatio is {aspect}; it must be finite and > 0")));
            }
            let (near, far) = near_far(p.znear(), p.zfar())?;
            (Projection::Perspective { fov: Fov::Vertical(yfov), near, far }, size(aspect))
        }
        GltfProjection::Orthographic(o) => {
            let (x, y) = (o.xmag(), o.ymag());
            if !(x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0) {
                return Err(err(format!("xmag and ymag are {x} and {y}; both must be finite and > 0")));
            }
            // glTF allows znear = 0 for an orthographic camera; Candela's depth range needs a gap.
            let near = if o.znear() == 0.0 { 1e-6 * o.zfar() } else { o.znear() };
            let (near, far) = near_far(near, Some(o.zfar()))?;
            (Projection::Orthographic { height: 2.0 * y, near, far }, size(x / y))
        }
    };
    Ok(Camera {
        projection,
        width,
        height,
        exposure: 0.0,
        tonemap: Tonemap::default(),
        msaa: 1,
        aa: AntiAliasing::None,
    })
}

fn light(path: &Path, l: &gltf::khr_lights_punctual::Light) -> Result<(ValidLight, Option<ShadowSettings>), GltfError> {
    let what = element("light", l.index(), l.name());
    let err = |message: String| GltfError::new(path, &what, message);
    let (color, intensity) = (Vec3::from_array(l.color()), l.intensity());
    if !(color.is_finite() && color.min_element() >= 0.0 && intensity.is_finite() && intensity >= 0.0) {
        return Err(err(format!("color {color} and intensity {intensity} must be finite and ≥ 0")));
    }
    let range = match l.range() {
        None => f32::INFINITY,
        Some(r) if r.is_finite() && r > 0.0 => r,
        Some(r) => return Err(err(format!("range is {r}; it must be finite and > 0"))),
    };
    let radiometric = color * intensity;
    let light = match l.kind() {
        Kind::Point => ValidLight::Point(PointLight { intensity: radiometric, shadows: true, range }),
        Kind::Directional => ValidLight::Directional(DirectionalLight { irradiance: radiometric, shadows: true }),
        Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            let quarter = std::f32::consts::FRAC_PI_2;
            if !(outer_cone_angle > 0.0
                && outer_cone_angle < quarter
                && (0.0..=outer_cone_angle).contains(&inner_cone_angle))
            {
                return Err(err(format!(
                    "cone angles {inner_cone_angle} and {outer_cone_angle} rad must satisfy 0 ≤ inner ≤ outer < π/2"
                )));
            }
            ValidLight::Spot(SpotLight {
                intensity: radiometric,
                inner_angle: inner_cone_angle,
                outer_angle: outer_cone_angle,
                shadows: true,
                range,
            })
        }
    };
    Ok((light, Some(ShadowSettings::default())))
}
