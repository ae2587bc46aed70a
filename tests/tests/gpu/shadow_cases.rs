//! The shadow maps' failure-mode tests (`candela_tests::shadow_cases`) with the maps rendered
//! by the wgpu shadow pass, on every adapter: what the CPU's maps are tested for, the GPU's
//! hold too.

use candela_systems::shadow::gpu::GpuShadows;
use candela_tests::On;
use candela_tests::gpu::on_every_adapter;
use candela_tests::shadow_cases;

#[test]
fn gpu_shadow_maps_have_no_acne_at_grazing_incidence() {
    on_every_adapter("acne", |gpu| {
        shadow_cases::a_plane_at_80_degrees_incidence_has_no_acne_in_any_cascade(&On::Wgpu(gpu));
    });
}

#[test]
fn gpu_shadows_start_at_the_contact_line() {
    on_every_adapter("contact line", |gpu| {
        shadow_cases::a_box_on_a_plane_casts_a_shadow_from_its_contact_line(&On::Wgpu(gpu));
    });
}

#[test]
fn gpu_cascades_cover_the_view_frustum() {
    on_every_adapter("cascade coverage", |gpu| {
        shadow_cases::cascades_cover_the_view_frustum_up_to_the_shadow_distance(&On::Wgpu(gpu));
    });
}

#[test]
fn gpu_cube_maps_have_no_cracks_along_cube_edges() {
    on_every_adapter("cube seams", |gpu| {
        let mut shadows = GpuShadows::new(gpu.clone()).expect("the shadow pipeline");
        shadow_cases::point_light_cube_maps_have_no_cracks_along_cube_edges(&mut |view, casters| {
            shadows.render_depth(view, casters).expect("a GPU depth map")
        });
    });
}
