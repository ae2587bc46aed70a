//! glTF 2.0 import (`.gltf` with its buffers and images, `data:` URIs, and `.glb`): a file's
//! scene read, checked and decoded into plain data — meshes, materials, textures, nodes —
//! before anything touches a world, then spawned as entities (`spawn`). A scene file places one
//! under an entity (`gltf: (file, scene)`); `candela render FILE.glb` renders one directly
//! (`standalone`, with a framing camera and a default rig where the file has none).
//!
//! Where each glTF concept lands is said in the submodules: `file` (the container and its
//! checks), `accessor` (vertex data), `primitive` (meshes), `material` (materials, textures,
//! samplers), `node` (hierarchy, cameras, lights and their units), `animation` (keyframes),
//! `extensions` (what is read).

mod accessor;
mod animation;
mod error;
mod extensions;
mod file;
mod material;
mod node;
mod primitive;
mod report;
mod spawn;
mod standalone;

use std::path::{Path, PathBuf};

pub use error::GltfError;
pub use extensions::SUPPORTED as SUPPORTED_EXTENSIONS;
pub use material::{GltfMaterial, GltfTexture, TextureUse};
pub use node::{DEFAULT_WIDTH, GltfNode};
pub use report::GltfReport;
pub use spawn::{GltfReports, spawn_gltf};
pub use standalone::{DEFAULT_RIG, is_gltf_path, spawn_gltf_file};

use self::accessor::Buffers;
use self::error::element;
use crate::mesh::Mesh;

/// A glTF scene, decoded.
#[derive(Debug)]
pub struct GltfImport {
    pub path: PathBuf,
    /// Per glTF mesh drawn by the scene (by file index; `None` for meshes it does not draw): its
    /// triangle primitives, each a mesh and an index into `materials`.
    pub meshes: Vec<Option<Vec<(Mesh, usize)>>>,
    /// The file's materials in file order, then glTF's default material if a primitive needs it.
    pub materials: Vec<GltfMaterial>,
    pub textures: Vec<GltfTexture>,
    /// The scene's nodes, parents before children.
    pub nodes: Vec<GltfNode>,
    pub report: GltfReport,
}

/// Reads scene `scene` (by name; `None`: the file's default scene) of the glTF file at `path`.
pub fn import_gltf(path: &Path, scene: Option<&str>) -> Result<GltfImport, GltfError> {
    import(path, file::read(path)?, scene)
}

/// `import_gltf` of a file's `bytes` already in memory (the fuzz target's entry); external
/// buffers and images are looked for beside `path`.
pub fn import_gltf_bytes(path: &Path, bytes: &[u8], scene: Option<&str>) -> Result<GltfImport, GltfError> {
    import(path, file::parse(path, bytes)?, scene)
}

fn import(path: &Path, file: file::GltfFile, scene: Option<&str>) -> Result<GltfImport, GltfError> {
    let document = &file.document;
    let mut report = GltfReport { path: path.to_owned(), ..GltfReport::default() };
    let required: Vec<&str> = document.extensions_required().collect();
    for used in document.extensions_used() {
        if !extensions::SUPPORTED.contains(&used) && !required.contains(&used) {
            report.skip(format!("extension {used}: used but not read (the file is drawn without it)"));
        }
    }
    let buffers = Buffers { path, buffers: &file.buffers };
    let nodes = node::scene_nodes(path, document, scene, &mut report)?;

    let mut images = material::Images::new(&buffers);
    let mut materials = document
        .materials()
        .map(|m| material::material(&mut images, &m, &mut report))
        .collect::<Result<Vec<_>, _>>()?;
    let mut default_material = None;
    let mut meshes: Vec<Option<Vec<(Mesh, usize)>>> = (0..document.meshes().len()).map(|_| None).collect();
    for index in nodes.iter().filter_map(|n| n.mesh) {
        if meshes[index].is_some() {
            continue;
        }
        let mesh = document.meshes().nth(index).expect("validated index");
        let mut primitives = Vec::new();
        for p in mesh.primitives() {
            let what = format!("{} primitive {}", element("mesh", mesh.index(), mesh.name()), p.index());
            if !primitive::draws_triangles(p.mode()) {
                report.skip(format!("{what}: mode {:?} skipped (points and lines are not drawn)", p.mode()));
                continue;
            }
            let m = primitive::primitive(&buffers, &mesh, &p, &mut report)?;
            let material = match p.material().index() {
                Some(i) => i,
                None => *default_material.get_or_insert_with(|| {
                    materials.push(material::default_material());
                    materials.len() - 1
                }),
            };
            if materials[material].reads_uv1() && m.uvs1().is_none() {
                return Err(GltfError::new(
                    path,
                    &materials[material].name,
                    format!("reads uv set 1 (TEXCOORD_1), which {what} lacks"),
                ));
            }
            primitives.push((m, material));
        }
        meshes[index] = Some(primitives);
    }
    let textures = images.textures;
    report.nodes = nodes.len();
    report.meshes = meshes.iter().flatten().count();
    report.primitives = meshes.iter().flatten().map(Vec::len).sum();
    report.materials = materials.len();
    report.textures = textures.len();
    report.cameras = nodes.iter().filter(|n| n.camera.is_some()).count();
    report.lights = nodes.iter().filter(|n| n.light.is_some()).count();
    report.animations = document.animations().len();
    let mut nodes = nodes;
    for (node, keys) in animation::keyframes(&buffers, document, &nodes, &mut report)? {
        nodes[node].keyframes = Some(keys);
    }
    Ok(GltfImport { path: path.to_owned(), meshes, materials, textures, nodes, report })
}
