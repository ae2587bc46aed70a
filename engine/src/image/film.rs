use glam::Vec3;

/// A linear-radiance image, row 0 at the top, pixel (x, y) at index y·width + x.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Film {
    width: u32,
    height: u32,
    pixels: Vec<Vec3>,
}

impl Film {
    pub fn new(width: u32, height: u32) -> Film {
        Film { width, height, pixels: vec![Vec3::ZERO; width as usize * height as usize] }
    }

    pub fn width(&self) -> u32 {
        self.width
    }
    pub fn height(&self) -> u32 {
        self.height
    }
    pub fn pixels(&self) -> &[Vec3] {
        &self.pixels
    }
    pub fn pixels_mut(&mut self) -> &mut [Vec3] {
        &mut self.pixels
    }

    pub fn get(&self, x: u32, y: u32) -> Vec3 {
        debug_assert!(x < self.width && y < self.height);
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// Mean radiance over a pixel rectangle [x0, x1) × [y0, y1).
    pub fn mean_over(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> Vec3 {
        let mut sum = Vec3::ZERO;
        for y in y0..y1 {
            for x in x0..x1 {
                sum += self.get(x, y);
            }
        }
        sum / ((x1 - x0) * (y1 - y0)).max(1) as f32
    }

    pub fn mean(&self) -> Vec3 {
        self.mean_over(0, 0, self.width, self.height)
    }

    pub fn all_finite(&self) -> bool {
        self.pixels.iter().all(|p| p.is_finite())
    }
}
