//! Clamped pixel access and bilinear sampling shared by the post-process filters.

/// A row-major image of `T` (luma or colour) viewed for sampling.
pub struct Image<'a, T> {
    pub data: &'a [T],
    pub width: usize,
    pub height: usize,
}

impl<T: Copy + std::ops::Mul<f32, Output = T> + std::ops::Add<Output = T>> Image<'_, T> {
    /// The pixel at (x, y), coordinates clamped to the image (edge pixels repeat).
    pub fn at(&self, x: i64, y: i64) -> T {
        let x = x.clamp(0, self.width as i64 - 1) as usize;
        let y = y.clamp(0, self.height as i64 - 1) as usize;
        self.data[y * self.width + x]
    }

    /// Bilinear sample at continuous pixel coordinates (pixel centres at +0.5), clamped.
    pub fn sample(&self, p: glam::Vec2) -> T {
        let q = p - 0.5;
        let (x0, y0) = (q.x.floor(), q.y.floor());
        let (fx, fy) = (q.x - x0, q.y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = self.at(x0, y0) * (1.0 - fx) + self.at(x0 + 1, y0) * fx;
        let bottom = self.at(x0, y0 + 1) * (1.0 - fx) + self.at(x0 + 1, y0 + 1) * fx;
        top * (1.0 - fy) + bottom * fy
    }
}
