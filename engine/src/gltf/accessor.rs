//! Accessors read by hand against their buffer views and buffers, every range checked before a
//! byte is read or a vector sized: an accessor past its view, a view past its buffer, a stride
//! shorter than an element, a count of zero, and a sparse index past the accessor are errors
//! naming the accessor (and view). Components are float or integer, normalized integers mapped
//! as glTF defines (`KHR_mesh_quantization` allows them for positions, normals, tangents and
//! uvs; colours and uvs use them in core glTF). An accessor without a buffer view is zeros, then
//! its sparse values.
//!
//! `gltf`'s own reader is not used: on such files it subtracts and multiplies unchecked (an
//! overflow panic on a zero count), asserts on short strides, and returns nothing for an
//! accessor without a view where glTF asks for zeros.

use std::path::Path;

use gltf::accessor::{DataType, Dimensions};

use super::error::{GltfError, element};

/// The most elements an accessor without a buffer view may declare (its zeros have no bytes in
/// the file to bound them): 2²⁴, far above any sample model's largest (DamagedHelmet's 14 556
/// vertices) and 64 MiB of f32 as a VEC4.
const MAX_VIEWLESS_ELEMENTS: usize = 1 << 24;

/// A document's buffers, for reading its accessors.
pub(super) struct Buffers<'a> {
    pub path: &'a Path,
    pub buffers: &'a [Vec<u8>],
}

/// One component as f32: floats as stored, integers as their value, normalized integers as
/// glTF maps them (unsigned c/(2ⁿ − 1), signed max(c/(2ⁿ⁻¹ − 1), −1)).
fn float(bytes: &[u8], t: DataType, normalized: bool) -> f32 {
    let b2 = || [bytes[0], bytes[1]];
    let b4 = || [bytes[0], bytes[1], bytes[2], bytes[3]];
    match (t, normalized) {
        (DataType::F32, _) => f32::from_le_bytes(b4()),
        (DataType::I8, false) => bytes[0] as i8 as f32,
        (DataType::I8, true) => (bytes[0] as i8 as f32 / 127.0).max(-1.0),
        (DataType::U8, false) => bytes[0] as f32,
        (DataType::U8, true) => bytes[0] as f32 / 255.0,
        (DataType::I16, false) => i16::from_le_bytes(b2()) as f32,
        (DataType::I16, true) => (i16::from_le_bytes(b2()) as f32 / 32767.0).max(-1.0),
        (DataType::U16, false) => u16::from_le_bytes(b2()) as f32,
        (DataType::U16, true) => u16::from_le_bytes(b2()) as f32 / 65535.0,
        (DataType::U32, _) => u32::from_le_bytes(b4()) as f32,
    }
}

/// One unsigned integer component (an index).
fn unsigned(bytes: &[u8], t: DataType) -> u32 {
    match t {
        DataType::U8 => bytes[0] as u32,
        DataType::U16 => u16::from_le_bytes([bytes[0], bytes[1]]) as u32,
        _ => u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]),
    }
}

impl Buffers<'_> {
    fn err(&self, what: impl Into<String>, message: impl Into<String>) -> GltfError {
        GltfError::new(self.path, what, message)
    }

    /// A view's bytes, checked against its buffer.
    pub(super) fn view(&self, view: &gltf::buffer::View) -> Result<&[u8], GltfError> {
        let buffer = &self.buffers[view.buffer().index()];
        let end = view.offset().checked_add(view.length());
        match end {
            Some(end) if end <= buffer.len() => Ok(&buffer[view.offset()..end]),
            _ => Err(self.err(
                element("buffer view", view.index(), view.name()),
                format!(
                    "bytes {}..{} run past the end of buffer {} ({} bytes)",
                    view.offset(),
                    end.map_or("overflow".into(), |e| e.to_string()),
                    view.buffer().index(),
                    buffer.len()
                ),
            )),
        }
    }

    /// `count` elements of `element` bytes, `stride` apart from `offset` in `bytes`, checked to lie
    /// inside them; the byte range of each.
    fn strided<'b>(
        &self,
        what: &str,
        bytes: &'b [u8],
        offset: usize,
        stride: usize,
        element: usize,
        count: usize,
    ) -> Result<impl Iterator<Item = &'b [u8]> + 'b, GltfError> {
        if stride < element {
            return Err(self.err(what, format!("its byte stride {stride} is shorter than its {element}-byte elements")));
        }
        let end =
            count.checked_sub(1).and_then(|last| last.checked_mul(stride)?.checked_add(offset)?.checked_add(element));
        match end {
            Some(end) if end <= bytes.len() => Ok((0..count).map(move |i| &bytes[offset + i * stride..][..element])),
            _ => Err(self.err(
                what,
                format!(
                    "{count} elements of {element} bytes, {stride} apart from byte {offset}, run past the {} bytes of their buffer view",
                    bytes.len()
                ),
            )),
        }
    }

    /// Accessor `a` as `components` values per element, each decoded by `decode` from its bytes
    /// and the component type, with its sparse substitutions applied.
    fn read<T: Copy + Default>(
        &self,
        a: &gltf::Accessor,
        decode: impl Fn(&[u8], DataType) -> T,
    ) -> Result<(Vec<T>, usize), GltfError> {
        let what = element("accessor", a.index(), a.name());
        // Matrices are refused: no attribute Candela reads has them (and their columns are
        // padded, which the element size below does not follow).
        if matches!(a.dimensions(), Dimensions::Mat2 | Dimensions::Mat3 | Dimensions::Mat4) {
            return Err(self.err(&what, format!("is a {:?}: matrices are not vertex data", a.dimensions())));
        }
        let (n, t, size) = (a.dimensions().multiplicity(), a.data_type(), a.data_type().size());
        let count = a.count();
        if count == 0 {
            return Err(self.err(&what, "has count 0 (glTF requires at least 1)"));
        }
        let mut values = match a.view() {
            Some(view) => {
                let bytes = self.view(&view)?;
                let stride = view.stride().unwrap_or(n * size);
                // Checked against the view before anything is sized by the count (the fuzz
                // target found the allocation coming first).
                let elements = self.strided(&what, bytes, a.offset(), stride, n * size, count)?;
                let mut values = Vec::with_capacity(count * n);
                for e in elements {
                    values.extend(e.chunks_exact(size).map(|c| decode(c, t)));
                }
                values
            }
            None if count > MAX_VIEWLESS_ELEMENTS => {
                return Err(self.err(
                    &what,
                    format!("has no buffer view and declares {count} elements (at most {MAX_VIEWLESS_ELEMENTS} read as zeros)"),
                ));
            }
            None => vec![T::default(); count * n],
        };
        if let Some(sparse) = a.sparse() {
            let k = sparse.count();
            let indices = sparse.indices();
            let index_type = match indices.index_type() {
                gltf::accessor::sparse::IndexType::U8 => DataType::U8,
                gltf::accessor::sparse::IndexType::U16 => DataType::U16,
                gltf::accessor::sparse::IndexType::U32 => DataType::U32,
            };
            let sparse_what = format!("{what}, sparse indices");
            let index_bytes = self.view(&indices.view())?;
            let index_size = index_type.size();
            let targets: Vec<u32> = self
                .strided(&sparse_what, index_bytes, indices.offset(), index_size, index_size, k)?
                .map(|b| unsigned(b, index_type))
                .collect();
            let value_bytes = self.view(&sparse.values().view())?;
            let substitutes = self.strided(
                &format!("{what}, sparse values"),
                value_bytes,
                sparse.values().offset(),
                n * size,
                n * size,
                k,
            )?;
            for (&target, bytes) in targets.iter().zip(substitutes) {
                if target as usize >= count {
                    return Err(
                        self.err(&sparse_what, format!("index {target} is past the accessor's {count} elements"))
                    );
                }
                for (slot, c) in values[target as usize * n..][..n].iter_mut().zip(bytes.chunks_exact(size)) {
                    *slot = decode(c, t);
                }
            }
        }
        Ok((values, n))
    }

    /// A float attribute with `allowed` components per element, as f32 (normalized and plain
    /// integers converted).
    pub fn floats(
        &self,
        a: &gltf::Accessor,
        semantic: &str,
        allowed: &[usize],
    ) -> Result<(Vec<f32>, usize), GltfError> {
        let normalized = a.normalized();
        let (values, n) = self.read(a, |bytes, t| float(bytes, t, normalized))?;
        if !allowed.contains(&n) {
            return Err(self.err(
                element("accessor", a.index(), a.name()),
                format!("{semantic} has {n} components per element; it takes {allowed:?}"),
            ));
        }
        Ok((values, n))
    }

    /// An index accessor: unsigned scalars.
    pub fn indices(&self, a: &gltf::Accessor) -> Result<Vec<u32>, GltfError> {
        let what = element("accessor", a.index(), a.name());
        if !matches!(a.data_type(), DataType::U8 | DataType::U16 | DataType::U32)
            || a.dimensions() != Dimensions::Scalar
        {
            return Err(self
                .err(what, format!("indices must be unsigned scalars, not {:?} {:?}", a.dimensions(), a.data_type())));
        }
        Ok(self.read(a, unsigned)?.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalized_integers_map_as_gltf_defines() {
        assert_eq!(float(&[255], DataType::U8, true), 1.0);
        assert_eq!(float(&[128], DataType::I8, true), -1.0, "−128 clamps to −1");
        assert_eq!(float(&[0x81], DataType::I8, true), -1.0);
        assert_eq!(float(&0x7fffu16.to_le_bytes(), DataType::I16, true), 1.0);
        assert_eq!(float(&300u16.to_le_bytes(), DataType::U16, false), 300.0);
        assert_eq!(float(&1.5f32.to_le_bytes(), DataType::F32, false), 1.5);
    }
}
