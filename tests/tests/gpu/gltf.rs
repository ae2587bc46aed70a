//! glTF import on the wgpu backend (`candela_tests::gltf` says how): every sample model renders
//! raster and traced with finite, non-black pixels; BoxTextured shows its texels at known uvs and
//! rasters as it traces; a glTF point light gives I/d²; the directional shadow scene lights and
//! shadows its ground.

use candela_tests::On;
use candela_tests::gpu::on_every_adapter;

#[test]
fn every_sample_model_renders_raster_and_traced() {
    on_every_adapter("glTF sample models", |gpu| {
        candela_tests::gltf::every_sample_model_renders_raster_and_traced(&On::Wgpu(gpu));
    });
}

#[test]
fn box_textured_shows_the_texels_at_known_uvs() {
    on_every_adapter("BoxTextured texels", |gpu| {
        candela_tests::gltf::box_textured_shows_the_texels_at_known_uvs(&On::Wgpu(gpu));
    });
}

#[test]
fn a_point_light_of_i_candela_gives_i_over_d_squared() {
    on_every_adapter("glTF point light", |gpu| {
        candela_tests::gltf::a_point_light_of_i_candela_gives_i_over_d_squared(&On::Wgpu(gpu));
    });
}

#[test]
fn box_textured_rasters_as_it_traces() {
    on_every_adapter("BoxTextured raster against traced", |gpu| {
        candela_tests::gltf::box_textured_rasters_as_it_traces(&On::Wgpu(gpu));
    });
}

#[test]
fn the_shadow_scenes_light_and_shadow_their_ground() {
    on_every_adapter("shadows-directional", |gpu| {
        candela_tests::gltf::the_shadow_scenes_light_and_shadow_their_ground(&On::Wgpu(gpu));
    });
}

#[test]
fn blended_surfaces_composite_over_what_is_behind() {
    on_every_adapter("glTF blending", |gpu| {
        candela_tests::gltf::blended_surfaces_composite_over_what_is_behind(&On::Wgpu(gpu));
    });
}
