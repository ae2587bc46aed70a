//! Bytes for GPU buffers, written value by value in little-endian order (what every wgpu
//! backend reads): the safe way to fill `#[repr(C)]`-free records whose layout is checked
//! against naga's (see each record's `gpu_layout` test).
//!
//! WGSL may assume that no value is infinite or NaN, so `f32s` refuses them in debug builds;
//! hosts clean their data before it gets here (loaders reject non-finite input).

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GpuBytes(pub Vec<u8>);

impl GpuBytes {
    pub fn new() -> GpuBytes {
        GpuBytes(Vec::new())
    }

    pub fn with_capacity(bytes: usize) -> GpuBytes {
        GpuBytes(Vec::with_capacity(bytes))
    }

    pub fn f32s(&mut self, values: &[f32]) -> &mut GpuBytes {
        for v in values {
            debug_assert!(v.is_finite(), "a non-finite value would reach the GPU: {v}");
            self.0.extend_from_slice(&v.to_le_bytes());
        }
        self
    }

    pub fn u32s(&mut self, values: &[u32]) -> &mut GpuBytes {
        for v in values {
            self.0.extend_from_slice(&v.to_le_bytes());
        }
        self
    }

    /// A column-major 4×4 matrix (WGSL's `mat4x4<f32>`).
    pub fn mat4(&mut self, m: &glam::Mat4) -> &mut GpuBytes {
        self.f32s(&m.to_cols_array())
    }

    /// Zero bytes up to a multiple of `align`.
    pub fn pad_to(&mut self, align: usize) -> &mut GpuBytes {
        let n = self.0.len().next_multiple_of(align);
        self.0.resize(n, 0);
        self
    }

    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}
