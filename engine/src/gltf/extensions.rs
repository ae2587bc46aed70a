//! The glTF extensions Candela reads. A file that *requires* any other is refused (`file`);
//! one that merely *uses* another is imported without it, and the import report names it.

/// Read in full: punctual lights, emissive strength, per-texture uv transforms, quantized
/// (integer and normalized-integer) vertex attributes, and unlit materials.
pub const SUPPORTED: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_texture_transform",
    "KHR_mesh_quantization",
    "KHR_materials_unlit",
];
