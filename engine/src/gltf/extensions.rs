//! The glTF extensions Candela reads. A file that *requires* any other is refused (`file`);
//! one that merely *uses* another is imported without it, and the import report names it.

/// Read: punctual lights, emissive strength, per-texture uv transforms, quantized (integer and
/// normalized-integer) vertex attributes, unlit materials, and transmission with its index and
/// volume (as Candela's dielectric: `material::transmissive` says what it leaves out, and the
/// import report names it).
pub const SUPPORTED: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_texture_transform",
    "KHR_mesh_quantization",
    "KHR_materials_unlit",
    "KHR_materials_transmission",
    "KHR_materials_ior",
    "KHR_materials_volume",
];
