use std::path::Path;

use bevy_ecs::entity::Entity;
use bevy_ecs::prelude::IntoScheduleConfigs;
use bevy_ecs::schedule::{Schedule, ScheduleLabel, SingleThreadedExecutor};
use bevy_ecs::system::{Res, ScheduleSystem};
use bevy_ecs::world::World;

use super::{FramePlan, FrameReport, FrameSet, PassDecision, PassId, PassInfo, SceneFeatures, Seed, SimulationClock};
use crate::backend::{Backend, BackendKind};
use crate::components::{Camera, CameraFilm, Name};
use crate::image::Film;
use crate::scene::{SceneError, SceneSettings, ValidScene, load_scene_file, spawn};

/// A feature's wiring: `build` adds its passes and resources and nothing else.
pub trait Plugin {
    fn build(&self, engine: &mut Engine);
}

#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
struct FrameSchedule;

/// The World plus the per-frame Schedule whose stages are `FrameSet`.
///
/// ```text
/// let mut engine = candela_systems::engine_for_scene_file("scenes/cornell_box.ron".as_ref())?;
/// engine.run_frames(3);
/// let film = engine.frame(engine.cameras()[0]).unwrap();
/// ```
pub struct Engine {
    world: World,
    schedule: Schedule,
}

impl std::fmt::Debug for Engine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Engine").field("entities", &self.world.entities().len()).finish_non_exhaustive()
    }
}

impl Drop for Engine {
    /// Releases the passes' GPU objects under the device's lock: dropping a wgpu object is a
    /// GL call, which must not meet another thread's frame on the same device.
    fn drop(&mut self) {
        let gpu = self.world.get_resource::<Backend>().and_then(|b| b.gpu().cloned());
        let _exclusive = gpu.as_ref().map(|g| g.exclusive());
        drop(std::mem::replace(&mut self.schedule, Schedule::new(FrameSchedule)));
        drop(std::mem::take(&mut self.world));
    }
}

impl Default for Engine {
    fn default() -> Self {
        Engine::new()
    }
}

impl Engine {
    /// An empty world and a schedule with the eight stages chained in order. Systems run on one
    /// thread in a fixed order (passes parallelise inside, on the CPU backend's pool), so frames
    /// are reproducible.
    pub fn new() -> Engine {
        let mut world = World::new();
        world.init_resource::<SceneFeatures>();
        world.init_resource::<FramePlan>();
        world.init_resource::<FrameReport>();
        world.init_resource::<SimulationClock>();
        world.init_resource::<SceneSettings>();
        world.init_resource::<Seed>();
        world.init_resource::<crate::assets::Assets<crate::mesh::Mesh>>();
        world.init_resource::<crate::assets::Assets<crate::material::Material>>();
        world.init_resource::<crate::assets::Assets<crate::texture::Texture>>();
        world.init_resource::<crate::texture::gpu::GpuTextures>();
        world.init_resource::<crate::mesh::gpu::GpuMeshes>();
        world.init_resource::<crate::material::gpu::GpuMaterials>();
        world.insert_resource(Backend::cpu(0).expect("the default rayon pool builds"));
        let mut schedule = Schedule::new(FrameSchedule);
        schedule.set_executor(SingleThreadedExecutor::new());
        use FrameSet::*;
        schedule.configure_sets((Simulate, Propagate, Prepare, Cull, Shadow, Draw, Post, Output).chain());
        schedule.add_systems(crate::mesh::gpu::compact_vertex_pool.in_set(Prepare));
        Engine { world, schedule }
    }

    pub fn add_plugin(&mut self, plugin: impl Plugin) -> &mut Engine {
        plugin.build(self);
        self
    }

    /// Registers a pass: its systems go into its stage and run only when the plan says so.
    /// Registers a pass with its CPU implementation: its systems go into its stage and run only
    /// when the plan says so. A GPU twin is added with `add_pass_on`.
    pub fn add_pass<M>(&mut self, info: PassInfo, systems: impl IntoScheduleConfigs<ScheduleSystem, M>) -> &mut Engine {
        debug_assert!(info.backends.contains(&BackendKind::Cpu), "{}: every pass has a CPU implementation", info.id);
        self.add_pass_on(info.id, BackendKind::Cpu, systems);
        self.declare_pass(info)
    }

    /// Adds a declared pass's implementation on `backend`: it runs when the plan puts the pass
    /// there.
    pub fn add_pass_on<M>(
        &mut self,
        id: PassId,
        backend: BackendKind,
        systems: impl IntoScheduleConfigs<ScheduleSystem, M>,
    ) -> &mut Engine {
        let runs_here = move |plan: Res<FramePlan>| plan.backend(id) == Some(backend);
        self.schedule.add_systems(systems.in_set(id.stage()).run_if(runs_here));
        self
    }

    /// Puts a pass in the plan without systems: for a stage this build decides about but cannot
    /// yet run, so the plan and the report say so instead of staying silent. Its `needed` must
    /// always return `Err(reason)`.
    pub fn declare_pass(&mut self, info: PassInfo) -> &mut Engine {
        let mut plan = self.world.resource_mut::<FramePlan>();
        plan.passes.push((info, PassDecision::Skipped("not decided yet".into())));
        plan.passes.sort_by_key(|(i, _)| i.id);
        self
    }

    /// Loads, validates and spawns a RON scene, or a glTF file (`.gltf`, `.glb`) with a camera
    /// and lights where it has none (`gltf::spawn_gltf_file`). On error the world is unchanged.
    pub fn load_scene_file(&mut self, path: &Path) -> Result<Vec<Entity>, SceneError> {
        if crate::gltf::is_gltf_path(path) {
            let entities = crate::gltf::spawn_gltf_file(&mut self.world, path)?;
            self.refresh_plan();
            return Ok(entities);
        }
        let scene = load_scene_file(path)?;
        self.spawn_scene(&scene)
    }

    pub fn spawn_scene(&mut self, scene: &ValidScene) -> Result<Vec<Entity>, SceneError> {
        let entities = spawn(&mut self.world, scene)?;
        self.refresh_plan();
        Ok(entities)
    }

    /// Uses a pool of `threads` threads (0: one per core) for every parallel pass, on the same
    /// backend as before.
    pub fn set_threads(&mut self, threads: usize) -> Result<(), rayon::ThreadPoolBuildError> {
        let backend = match self.world.resource::<Backend>().gpu() {
            Some(gpu) => Backend::wgpu(threads, gpu.clone())?,
            None => Backend::cpu(threads)?,
        };
        self.world.insert_resource(backend);
        Ok(())
    }

    /// Runs the passes on `backend` from the next frame.
    pub fn set_backend(&mut self, backend: Backend) {
        self.world.insert_resource(backend);
    }

    pub fn backend(&self) -> &Backend {
        self.world.resource::<Backend>()
    }

    /// A lost GPU device moves the run to the CPU (same thread pool): said once on stderr and
    /// recorded in this frame's report.
    fn fall_back_if_device_lost(&mut self) -> Option<String> {
        let backend = self.world.resource::<Backend>();
        let why = backend.gpu()?.lost()?;
        let note = format!("the GPU device was lost ({why}); the run continues on the CPU");
        eprintln!("candela: {note}");
        let cpu = Backend::Cpu(backend.cpu_pool().clone());
        self.world.insert_resource(cpu);
        Some(note)
    }

    /// Re-detects the scene's features and re-decides the plan.
    pub fn refresh_plan(&mut self) -> &FramePlan {
        let features = SceneFeatures::detect(&mut self.world);
        self.world.insert_resource(features);
        self.world.resource_scope(|world, mut plan: bevy_ecs::world::Mut<FramePlan>| plan.refresh(world));
        self.world.resource::<FramePlan>()
    }

    pub fn plan(&self) -> &FramePlan {
        self.world.resource::<FramePlan>()
    }

    /// Runs one frame through every stage and returns its report.
    pub fn run_frame(&mut self) -> FrameReport {
        let fallback = self.fall_back_if_device_lost();
        // Every GPU call of the frame happens under the device's lock (on GL: another engine on
        // the same device waits for this frame instead of tripping wgpu's 6 s lock timeout).
        let gpu = self.world.resource::<Backend>().gpu().cloned();
        let _exclusive = gpu.as_ref().map(|g| g.exclusive());
        self.refresh_plan();
        let index = self.world.resource::<SimulationClock>().frame;
        *self.world.resource_mut::<FrameReport>() = FrameReport { index, fallback, ..FrameReport::default() };
        self.schedule.run(&mut self.world);
        self.world.resource_scope(|world, mut report: bevy_ecs::world::Mut<FrameReport>| {
            let plan = world.resource::<FramePlan>();
            for (info, decision) in &plan.passes {
                match decision {
                    PassDecision::Skipped(reason) => report.skipped(info.id, reason),
                    // Passes record their own work; the plan adds where they ran.
                    PassDecision::Runs(backend) => {
                        if let Some(record) = report.passes.iter_mut().find(|r| r.name == info.id) {
                            record.backend = Some(*backend);
                        }
                    }
                }
            }
            report.passes.sort_by_key(|r| r.name);
        });
        self.world.resource_mut::<SimulationClock>().frame += 1;
        self.world.resource::<FrameReport>().clone()
    }

    pub fn run_frames(&mut self, n: usize) -> Vec<FrameReport> {
        (0..n).map(|_| self.run_frame()).collect()
    }

    /// Camera entities in spawn order.
    pub fn cameras(&mut self) -> Vec<Entity> {
        let mut cameras: Vec<Entity> =
            self.world.query::<(Entity, &Camera)>().iter(&self.world).map(|(e, _)| e).collect();
        // Spawn order (a scene's file order): bevy's `Ord` for `Entity` compares bit patterns
        // that store the index inverted, so it is the index itself that orders them.
        cameras.sort_by_key(|e| e.index_u32());
        cameras
    }

    pub fn entity_by_name(&mut self, name: &str) -> Option<Entity> {
        self.world.query::<(Entity, &Name)>().iter(&self.world).find(|(_, n)| n.as_str() == name).map(|(e, _)| e)
    }

    /// The latest film of a camera.
    pub fn frame(&self, camera: Entity) -> Option<&Film> {
        self.world.get::<CameraFilm>(camera).map(|f| &f.0)
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }
}
