//! Image-based lighting on the wgpu rasterizer (`image_based.wgsl`): the CPU's raster furnaces
//! (`candela_tests::image_based`) on every adapter. The raster parity test holds the two
//! environment scenes to the CPU's frames — the sky's sun with its shadow maps among them (the
//! CPU's sun-shadow test traces 256 spp, minutes on a software adapter).

use candela_tests::gpu::on_every_adapter;
use candela_tests::{On, image_based};

#[test]
fn white_furnaces_give_one_in_the_wgpu_rasterizer() {
    on_every_adapter("image-based furnaces", |gpu| image_based::white_furnaces_give_one(&On::Wgpu(gpu)));
}
