// The depth pass for casters with an alpha cut-out (`material::cutout`), after `depth.wgsl`,
// the texture filters and the pool's declarations: the same depth where the surface is, none
// where it is cut. The alpha test reads the uv and colour at the texel centre, where the CPU
// (`shadow/cpu.rs`) reads them: the point its depth is taken at.

@group(3) @binding(0) var<storage, read> materials: array<Material>;
// The vertex pool's uvs: per vertex both sets, then the colour (`mesh::gpu`).
@group(3) @binding(1) var<storage, read> pool_uvs: array<vec4<f32>>;

struct CutoutOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) plane: vec4<f32>,
    @location(1) uv: vec4<f32>,
    @location(2) color: vec4<f32>,
}

@vertex
fn vs_cutout(@builtin(vertex_index) vertex: u32) -> CutoutOut {
    let v = caster_vertex(vertex);
    let i = indices[vertex];
    return CutoutOut(v.clip, v.plane, pool_uvs[2u * i], pool_uvs[2u * i + 1u]);
}

@fragment
fn fs_cutout(in: CutoutOut) {
    if is_cut(materials[caster.material.x], in.uv, in.color) {
        discard;
    }
    store_depth(in.clip, in.plane);
}
