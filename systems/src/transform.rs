//! The `propagate` pass: local transforms composed down the hierarchy into `GlobalTransform`
//! (f64), the frame's `RenderOrigin` placed on the first camera, each mesh's local bounds
//! carried into world space (f64), then the lights extracted in render space (`crate::lights`).

use bevy_ecs::prelude::*;
use candela_engine::assets::Assets;
use candela_engine::components::{
    Camera, ChildOf, Children, GlobalTransform, Mesh3d, Name, RenderOrigin, Transform, WorldAabb, entity_label,
};
use candela_engine::frame::{FrameReport, NumericalWarning, PassId, PassInfo, PassTimer, SceneFeatures};
use candela_engine::light::SceneLights;
use candela_engine::math::flattens;
use candela_engine::mesh::{Mesh, MeshRepairs};
use candela_engine::{Engine, Plugin};
use glam::DAffine3;

use crate::lights::extract_lights;

#[derive(Debug, Clone, Copy, Default)]
pub struct TransformPlugin;

impl Plugin for TransformPlugin {
    fn build(&self, engine: &mut Engine) {
        engine.world_mut().init_resource::<SceneLights>();
        engine.world_mut().init_resource::<RenderOrigin>();
        engine.add_pass(
            PassInfo::cpu(PassId::Propagate, propagate_needed),
            (propagate_transforms, place_render_origin, update_world_aabbs, extract_lights).chain(),
        );
    }
}

fn propagate_needed(world: &World) -> Result<(), String> {
    if world.resource::<SceneFeatures>().placed == 0 { Err("no entity has a transform".into()) } else { Ok(()) }
}

/// Depth-first from every root; an explicit stack, so deep hierarchies cannot overflow. Reports
/// how many transforms changed.
pub fn propagate_transforms(
    roots: Query<Entity, (With<Transform>, Without<ChildOf>)>,
    children: Query<&Children>,
    locals: Query<&Transform>,
    mut globals: Query<&mut GlobalTransform>,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    let mut stack: Vec<(Entity, DAffine3)> = roots.iter().map(|e| (e, DAffine3::IDENTITY)).collect();
    let mut updated = 0;
    while let Some((entity, parent)) = stack.pop() {
        let Ok(local) = locals.get(entity) else {
            continue;
        };
        let world = parent * local.to_affine();
        // Written only when it changed, so `Changed<GlobalTransform>` means moved.
        if let Ok(mut global) = globals.get_mut(entity)
            && global.set_if_neq(GlobalTransform(world))
        {
            updated += 1;
        }
        if let Ok(kids) = children.get(entity) {
            stack.extend(kids.iter().map(|child| (child, world)));
        }
    }
    report.ran(PassId::Propagate, timer.ms(), &[("transforms_changed", updated)]);
}

/// Render space is centred on the first camera (lowest entity: scene order, the same every
/// run); a scene without cameras keeps the world's origin. Written only when it moved, so
/// `is_changed` means every render-space position moved.
pub fn place_render_origin(cameras: Query<(Entity, &GlobalTransform), With<Camera>>, mut origin: ResMut<RenderOrigin>) {
    let first = cameras.iter().min_by_key(|(entity, _)| *entity);
    origin.set_if_neq(RenderOrigin(first.map_or(glam::DVec3::ZERO, |(_, g)| g.translation())));
}

/// The numerical warnings the propagate pass would report, found before any frame runs
/// (`candela info`): it runs the pass's placement systems once, so the warnings are the pass's
/// own, not a second reckoning of them.
pub fn placement_warnings(world: &mut World) -> Result<Vec<NumericalWarning>, String> {
    use bevy_ecs::system::RunSystemOnce;
    let before = world.resource::<FrameReport>().warnings.len();
    world.run_system_once(propagate_transforms).map_err(|e| e.to_string())?;
    world.run_system_once(place_render_origin).map_err(|e| e.to_string())?;
    world.run_system_once(update_world_aabbs).map_err(|e| e.to_string())?;
    Ok(world.resource_mut::<FrameReport>().warnings.split_off(before))
}

/// The numerical warning for entities a zero scale flattens.
pub const FLATTENED: &str = "entities flattened by a zero scale (never drawn)";

/// Also names, in the report, every mesh entity whose placement flattens it (a zero scale):
/// no pass draws those, and a user should hear why one is missing.
pub fn update_world_aabbs(
    meshes: Res<Assets<Mesh>>,
    mut bounded: Query<(Entity, &Mesh3d, &GlobalTransform, &mut WorldAabb, Option<&Name>)>,
    origin: Res<RenderOrigin>,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    let (mut count, mut flattened) = (0, Vec::new());
    let mut repairs = MeshRepairs::default();
    for (entity, mesh, global, mut aabb, name) in &mut bounded {
        let mesh = meshes.get(mesh.0);
        count += aabb.set_if_neq(WorldAabb::of(&mesh.aabb(), &global.0)) as u64;
        repairs.zero_area_triangles += mesh.repairs().zero_area_triangles;
        repairs.normals_replaced += mesh.repairs().normals_replaced;
        if flattens(&origin.relative(global)) {
            flattened.push(entity_label("entity", name, entity));
        }
    }
    report.ran(
        PassId::Propagate,
        timer.ms(),
        &[("world_aabbs_changed", count), ("flattened_entities", flattened.len() as u64)],
    );
    for (what, n) in repairs.warnings() {
        report.warn(PassId::Propagate, what, n);
    }
    report.warn(PassId::Propagate, FLATTENED, flattened.len() as u64);
    flattened.sort();
    for what in flattened {
        report.skip_part(PassId::Propagate, &what, "a zero scale flattens it: no pass draws it");
    }
}
