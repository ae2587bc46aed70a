//! A lookup's footprint: the uv at a pixel's (or ray's) centre and how uv changes per pixel step
//! in x and in y. Rasterizers get the derivatives from each triangle's analytic uv gradients;
//! tracers from ray differentials. Derivatives of zero make a point lookup.

use glam::Vec2;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Footprint {
    pub uv: Vec2,
    pub duv_dx: Vec2,
    pub duv_dy: Vec2,
}

impl Footprint {
    pub fn point(uv: Vec2) -> Footprint {
        Footprint { uv, duv_dx: Vec2::ZERO, duv_dy: Vec2::ZERO }
    }

    /// The footprint's two derivatives in texels of an image `size` texels wide and high.
    pub fn in_texels(&self, size: Vec2) -> (Vec2, Vec2) {
        (self.duv_dx * size, self.duv_dy * size)
    }

    /// The isotropic mip level of this footprint on an image of `size` (level-0 texels):
    /// λ = log₂ ρ with ρ the longer derivative's length in texels — the OpenGL specification's
    /// scale factor (§8.14.1, "ρ = max of the two lengths"), which pbrt-v4's trilinear lookup
    /// doubles; we keep the specification's so a footprint of one texel reads level 0 and of
    /// 2^k texels level k. Not clamped: callers clamp to the pyramid.
    pub fn isotropic_level(&self, size: Vec2) -> f32 {
        let (dx, dy) = self.in_texels(size);
        dx.length().max(dy.length()).max(f32::MIN_POSITIVE).log2()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_is_log2_of_the_longer_axis_in_texels() {
        let f = Footprint { uv: Vec2::ZERO, duv_dx: Vec2::new(4.0 / 256.0, 0.0), duv_dy: Vec2::new(0.0, 1.0 / 256.0) };
        assert!((f.isotropic_level(Vec2::splat(256.0)) - 2.0).abs() < 1e-6);
        // Magnification reads below level 0, which callers clamp.
        assert!(Footprint::point(Vec2::ZERO).isotropic_level(Vec2::splat(256.0)) < -100.0);
    }
}
