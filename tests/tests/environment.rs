//! Environment maps on the CPU tracer (`candela_tests::environment`).

use candela_tests::On;

#[test]
fn a_white_map_returns_the_albedo() {
    candela_tests::environment::a_white_map_returns_the_albedo(&On::Cpu);
}

#[test]
fn a_two_hemisphere_map_gives_the_closed_form_irradiance() {
    candela_tests::environment::a_two_hemisphere_map_gives_the_closed_form_irradiance(&On::Cpu);
}

#[test]
fn an_asymmetric_map_shows_its_orientation() {
    candela_tests::environment::an_asymmetric_map_shows_its_orientation(&On::Cpu);
}

#[test]
fn importance_sampling_a_sun_beats_uniform_sampling() {
    candela_tests::environment::importance_sampling_a_sun_beats_uniform_sampling(&On::Cpu);
}

#[test]
fn whitted_lights_by_a_compensated_map_without_bias() {
    candela_tests::environment::whitted_lights_by_a_compensated_map_without_bias(&On::Cpu);
}

#[test]
fn a_two_hemisphere_cube_map_gives_the_closed_form_irradiance() {
    candela_tests::environment::a_two_hemisphere_cube_map_gives_the_closed_form_irradiance(&On::Cpu);
}

#[test]
fn a_cube_map_shows_its_orientation() {
    candela_tests::environment::a_cube_map_shows_its_orientation(&On::Cpu);
}
