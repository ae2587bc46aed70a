//! The `cull` pass: each camera's visible set, by testing world AABBs against the six planes of
//! its view frustum. `NoFrustumCulling` entities are always visible.

use bevy_ecs::prelude::*;
use candela_engine::components::{
    Camera, GlobalTransform, Mesh3d, NoFrustumCulling, RenderOrigin, VisibleEntities, WorldAabb,
};
use candela_engine::frame::{FrameReport, PassId, PassInfo, PassTimer, SceneFeatures};
use candela_engine::math::Frustum;
use candela_engine::{Engine, Plugin};

#[derive(Debug, Clone, Copy, Default)]
pub struct CullPlugin;

impl Plugin for CullPlugin {
    fn build(&self, engine: &mut Engine) {
        engine.add_pass(PassInfo::cpu(PassId::Cull, cull_needed), cull_cameras);
    }
}

fn cull_needed(world: &World) -> Result<(), String> {
    let f = world.resource::<SceneFeatures>();
    match (f.cameras, f.meshes) {
        (0, _) => Err("the scene has no camera".into()),
        (_, 0) => Err("the scene has no meshes".into()),
        _ => Ok(()),
    }
}

pub fn cull_cameras(
    mut cameras: Query<(&Camera, &GlobalTransform, &mut VisibleEntities)>,
    meshes: Query<(Entity, &WorldAabb, Has<NoFrustumCulling>), With<Mesh3d>>,
    origin: Res<RenderOrigin>,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    let (mut visible_total, mut culled_total) = (0, 0);
    for (camera, global, mut visible) in &mut cameras {
        // Culled in render space: the planes and boxes are f32 relative to the camera.
        let frustum = Frustum::from_clip_from_world(&camera.clip_from_world(&origin.relative(global)));
        visible.entities.clear();
        visible.culled = 0;
        for (entity, aabb, always) in &meshes {
            if always || frustum.intersects_aabb(&origin.aabb(aabb)) {
                visible.entities.push(entity);
            } else {
                visible.culled += 1;
            }
        }
        // Spawn order, so drawing order (and depth ties) never depend on storage layout.
        visible.entities.sort();
        visible_total += visible.entities.len() as u64;
        culled_total += visible.culled as u64;
    }
    report.ran(PassId::Cull, timer.ms(), &[("visible", visible_total), ("culled", culled_total)]);
}
