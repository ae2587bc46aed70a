//! A glTF file's parts: the JSON document (a `.gltf` file, or a GLB's JSON chunk once the GLB
//! container is checked against the file) validated by `gltf-json`, and each buffer's bytes (the
//! GLB's BIN chunk, a file beside the document, or a `data:` URI), checked against the length
//! the JSON declares. Nothing is read past what the file holds, and nothing is allocated by a
//! length the file states before that length is checked against the bytes present.
//!
//! The GLB container is checked here rather than by `gltf::binary`, which subtracts the header
//! size from the declared length unchecked (an overflow panic on a short length).

use std::path::Path;

use base64::Engine as _;
use gltf::json::validation::{Error as JsonError, Validate};

use super::error::{GltfError, element};
use super::extensions::SUPPORTED;

/// A read, validated glTF document and its buffers.
pub(super) struct GltfFile {
    pub document: gltf::Document,
    /// Buffer i's bytes (at least its declared `byteLength`).
    pub buffers: Vec<Vec<u8>>,
}

const GLB_MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// Reads the file at `path`.
pub(super) fn read(path: &Path) -> Result<GltfFile, GltfError> {
    let bytes = std::fs::read(path).map_err(|e| GltfError::new(path, "file", format!("cannot read it: {e}")))?;
    parse(path, &bytes)
}

/// The file's `bytes` (external buffers and images are found beside `path`).
pub(super) fn parse(path: &Path, bytes: &[u8]) -> Result<GltfFile, GltfError> {
    let (json, bin) = if bytes.starts_with(GLB_MAGIC) { split_glb(path, bytes)? } else { (bytes, None) };
    let root: gltf::json::Root = gltf::json::deserialize::from_slice(json).map_err(|e| {
        let part = if bytes.starts_with(GLB_MAGIC) { "GLB JSON chunk, " } else { "" };
        GltfError::new(path, format!("{part}JSON line {}, column {}", e.line(), e.column()), e.to_string())
    })?;
    validate(path, &root)?;
    let document = gltf::Document::from_json_without_validation(root);
    let buffers = document.buffers().map(|b| buffer(path, &b, bin)).collect::<Result<_, _>>()?;
    Ok(GltfFile { document, buffers })
}

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    bytes.get(at..at.checked_add(4)?).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// The JSON and BIN chunks of a GLB: the 12-byte header (magic, version 2, total length equal
/// to the file's), then chunks of (length, type, data) inside the file; the first is JSON, a
/// BIN chunk may follow, other chunk types are skipped (as the GLB specification asks).
fn split_glb<'a>(path: &Path, bytes: &'a [u8]) -> Result<(&'a [u8], Option<&'a [u8]>), GltfError> {
    let header = |message: String| GltfError::new(path, "GLB header", message);
    let version = u32_at(bytes, 4)
        .ok_or_else(|| header(format!("the file is {} bytes, shorter than the header", bytes.len())))?;
    if version != 2 {
        return Err(header(format!("version {version}; only glTF 2 is read")));
    }
    let length = u32_at(bytes, 8)
        .ok_or_else(|| header(format!("the file is {} bytes, shorter than the header", bytes.len())))?;
    if length as usize != bytes.len() {
        return Err(header(format!("declares {length} bytes but the file has {}", bytes.len())));
    }
    let mut chunks = Vec::new();
    let mut at = 12usize;
    while at < bytes.len() {
        let index = chunks.len();
        let chunk = |message: String| GltfError::new(path, format!("GLB chunk {index}"), message);
        let (Some(size), Some(kind)) = (u32_at(bytes, at), u32_at(bytes, at + 4)) else {
            return Err(chunk(format!(
                "its 8-byte header at byte {at} runs past the file's end ({} bytes)",
                bytes.len()
            )));
        };
        let start = at + 8;
        let end = start.checked_add(size as usize).filter(|&end| end <= bytes.len()).ok_or_else(|| {
            chunk(format!("declares {size} bytes from byte {start}, past the file's end ({} bytes)", bytes.len()))
        })?;
        chunks.push((kind, &bytes[start..end]));
        at = end;
    }
    match chunks.as_slice() {
        [(CHUNK_JSON, json), rest @ ..] => {
            let bin = rest.iter().find(|(kind, _)| *kind == CHUNK_BIN).map(|(_, data)| *data);
            Ok((json, bin))
        }
        _ => Err(GltfError::new(path, "GLB chunk 0", "the first chunk must be the JSON chunk")),
    }
}

/// `gltf-json`'s validation (indices in range, enumerations known, required fields present),
/// with required extensions judged against Candela's own list (`extensions::SUPPORTED`),
/// which differs from the crate's.
fn validate(path: &Path, root: &gltf::json::Root) -> Result<(), GltfError> {
    check_what_validation_trusts(path, root)?;
    let mut errors: Vec<(String, JsonError)> = Vec::new();
    root.validate(root, gltf::json::Path::new, &mut |at, error| errors.push((at().to_string(), error)));
    errors.retain(|(at, error)| !(at.starts_with("extensionsRequired") && *error == JsonError::Unsupported));
    if let Some((at, error)) = errors.first() {
        let what = match error {
            JsonError::IndexOutOfBounds => "refers to an index past the end of its array",
            JsonError::Invalid => "has a value the glTF 2.0 schema does not allow",
            JsonError::Missing => "is required and missing",
            JsonError::Oversize => "is larger than this machine can address",
            JsonError::Unsupported => "is not supported",
        };
        let more = if errors.len() > 1 { format!(" ({} more problems)", errors.len() - 1) } else { String::new() };
        return Err(GltfError::new(path, at.clone(), format!("{what}{more}")));
    }
    // What `gltf`'s accessors unwrap and the schema validation leaves unchecked.
    for (i, c) in root.cameras.iter().enumerate() {
        let ty = match &c.type_ {
            gltf::json::validation::Checked::Valid(t) => Some(*t),
            gltf::json::validation::Checked::Invalid => None,
        };
        let complete = match ty {
            Some(gltf::json::camera::Type::Perspective) => c.perspective.is_some(),
            Some(gltf::json::camera::Type::Orthographic) => c.orthographic.is_some(),
            None => true,
        };
        if !complete {
            let what = element("camera", i, c.name.as_deref());
            return Err(GltfError::new(path, what, format!("its type is {ty:?} but it has no such object")));
        }
    }
    for (i, image) in root.images.iter().enumerate() {
        let what = element("image", i, image.name.as_deref());
        match (&image.uri, &image.buffer_view, &image.mime_type) {
            (Some(_), None, _) | (None, Some(_), Some(_)) => {}
            (None, Some(_), None) => return Err(GltfError::new(path, what, "has a bufferView but no mimeType")),
            _ => return Err(GltfError::new(path, what, "needs exactly one of uri and bufferView")),
        }
    }
    for (i, name) in root.extensions_required.iter().enumerate() {
        if !SUPPORTED.contains(&name.as_str()) {
            return Err(GltfError::new(
                path,
                format!("extensionsRequired[{i}] '{name}'"),
                "the file requires an extension Candela does not support",
            ));
        }
    }
    Ok(())
}

/// What `gltf-json`'s validation reads unchecked or leaves out (found by the fuzz target: both
/// were panics): a primitive's attribute accessors, which its validation hook indexes before
/// checking, and animation channel targets, which it does not validate at all (an unknown
/// `path` or a node past the end would panic when read).
fn check_what_validation_trusts(path: &Path, root: &gltf::json::Root) -> Result<(), GltfError> {
    use gltf::json::validation::Checked;
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            for (semantic, accessor) in &primitive.attributes {
                if accessor.value() >= root.accessors.len() {
                    let name = match semantic {
                        Checked::Valid(s) => s.to_string(),
                        Checked::Invalid => "an unknown attribute".into(),
                    };
                    let at = format!("meshes[{m}].primitives[{p}].attributes.{name}");
                    return Err(GltfError::new(path, at, "refers to an accessor past the end of its array"));
                }
            }
        }
    }
    for (a, animation) in root.animations.iter().enumerate() {
        for (c, channel) in animation.channels.iter().enumerate() {
            let at = |field: &str| format!("animations[{a}].channels[{c}].target.{field}");
            if channel.target.node.value() >= root.nodes.len() {
                return Err(GltfError::new(path, at("node"), "refers to a node past the end of its array"));
            }
            if matches!(channel.target.path, Checked::Invalid) {
                return Err(GltfError::new(path, at("path"), "is not translation, rotation, scale or weights"));
            }
        }
    }
    Ok(())
}

/// Buffer `b`'s bytes from wherever its source says.
fn buffer(path: &Path, b: &gltf::Buffer, bin: Option<&[u8]>) -> Result<Vec<u8>, GltfError> {
    let name = element("buffer", b.index(), b.name());
    let data = match b.source() {
        gltf::buffer::Source::Bin => bin
            .ok_or_else(|| GltfError::new(path, &name, "refers to the GLB's BIN chunk, but the file has none"))?
            .to_vec(),
        gltf::buffer::Source::Uri(uri) => uri_bytes(path, &name, uri)?,
    };
    if data.len() < b.length() {
        return Err(GltfError::new(
            path,
            &name,
            format!("declares {} bytes but its data has {}", b.length(), data.len()),
        ));
    }
    Ok(data)
}

/// The bytes a URI names: a base64 `data:` URI, or a file relative to the glTF file
/// (percent-encoded, as URIs are). Other schemes are not fetched.
pub(super) fn uri_bytes(path: &Path, name: &str, uri: &str) -> Result<Vec<u8>, GltfError> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (header, data) = rest
            .split_once(',')
            .ok_or_else(|| GltfError::new(path, name, "its data: URI has no ',' before the data"))?;
        if !header.ends_with(";base64") {
            return Err(GltfError::new(path, name, "its data: URI is not base64 (only base64 data URIs are read)"));
        }
        return base64::engine::general_purpose::STANDARD
            .decode(data)
            .map_err(|e| GltfError::new(path, name, format!("its data: URI's base64 is malformed: {e}")));
    }
    if uri.contains("://") {
        return Err(GltfError::new(path, name, format!("'{uri}' is not a relative file (nothing is fetched)")));
    }
    let relative =
        percent_decode(uri).ok_or_else(|| GltfError::new(path, name, format!("'{uri}' is not a valid URI")))?;
    let file = path.parent().unwrap_or(Path::new(".")).join(&relative);
    std::fs::read(&file).map_err(|e| GltfError::new(path, name, format!("cannot read {}: {e}", file.display())))
}

/// A URI path with its %XX escapes decoded (`None` for a malformed escape or non-UTF-8).
fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_escapes_decode_and_bad_ones_are_refused() {
        assert_eq!(percent_decode("my%20box.bin").as_deref(), Some("my box.bin"));
        assert_eq!(percent_decode("plain.bin").as_deref(), Some("plain.bin"));
        assert_eq!(percent_decode("bad%2"), None);
        assert_eq!(percent_decode("bad%zz.bin"), None);
    }

    #[test]
    fn glb_containers_are_checked_against_the_file() {
        let path = Path::new("t.glb");
        let json = br#"{"asset":{"version":"2.0"}}  "#;
        let glb = |length: u32, chunk: u32| {
            let mut b = b"glTF".to_vec();
            b.extend(2u32.to_le_bytes());
            b.extend(length.to_le_bytes());
            b.extend(chunk.to_le_bytes());
            b.extend(CHUNK_JSON.to_le_bytes());
            b.extend(json);
            b
        };
        let total = 12 + 8 + json.len() as u32;
        let good = glb(total, json.len() as u32);
        assert_eq!(split_glb(path, &good).unwrap(), (&json[..], None));
        let message = |bytes: &[u8]| split_glb(path, bytes).unwrap_err().to_string();
        assert!(message(&glb(total + 4, json.len() as u32)).contains("GLB header: declares"));
        assert!(message(&glb(total, json.len() as u32 + 1)).contains("GLB chunk 0: declares"));
        assert!(message(&good[..10]).contains("shorter than the header"));
        // A declared length below the header's own 12 bytes (what `gltf::binary` underflows on).
        assert!(message(&glb(4, json.len() as u32)).contains("declares 4 bytes"));
    }
}
