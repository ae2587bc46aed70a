//! Cube maps: six square faces of linear radiance, read at load into the equirectangular map
//! every renderer uses (`light::environment`), so one parametrization carries one importance
//! distribution, one prefiltered ladder and one WGSL path for both kinds of file (pbrt-v4 keeps
//! one parametrization for its image lights the same way, its equal-area square).
//!
//! The faces' convention: each face, seen from the cube's centre looking along its axis, is an
//! unmirrored picture — its right and up are `FACE_FRAMES`' (the side faces upright, +y up; the
//! top face's upper edge toward +z, so its lower edge meets the −z face's upper edge, as in the
//! unfolded cross with −z in front; the bottom face's upper edge toward −z). That is the view
//! of the equirectangular map cut at the faces. The graphics APIs' cube-map table (OpenGL's
//! +x face has its s axis along −z) is the mirror image of it in a right-handed world: a set
//! made for those APIs shows mirrored here.
//!
//! `radiance` filters the faces bilinearly *across* their edges: a footprint tap past a face's
//! edge is the nearest texel of the face its direction reaches (hardware's seamless cube
//! filtering, but at a corner, where three faces meet, the one face the tap's direction lands
//! on rather than the average of three), so no seam shows. The equirectangular image samples
//! that filter at its texels' centres, `EQUIRECTANGULAR_WIDTH_PER_FACE` of them across per
//! face texel (the resampling's error is measured in the tests).

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::environment::texel_direction;
use crate::texture::{Texture, TextureError};

/// The faces' names, in the order `CubeMap::new` takes them (the axis each faces: +x, −x, +y,
/// −y, +z, −z).
pub const CUBE_FACES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];

/// Each face's (axis, right, up), seen from the cube's centre (module doc).
pub const FACE_FRAMES: [(Vec3, Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::Z, Vec3::Y),
    (Vec3::NEG_X, Vec3::NEG_Z, Vec3::Y),
    (Vec3::Y, Vec3::X, Vec3::Z),
    (Vec3::NEG_Y, Vec3::X, Vec3::NEG_Z),
    (Vec3::Z, Vec3::NEG_X, Vec3::Y),
    (Vec3::NEG_Z, Vec3::X, Vec3::Y),
];

/// The equirectangular image's width over the face's: 2π across it against the faces' four
/// quarter turns of `size` texels each, so its texels are 1.57/size rad apart at the horizon
/// against a face's 1/size (at its edges) to 2/size (at its centre), and finer toward the poles.
/// On a map of independent random texels, the hardest case, the resampled Le is 0.32 of the
/// texels' spread (root mean square) from the faces' own filter at 4, 0.18 at 6, 0.12 at 8; on
/// a smooth map 10⁻⁴ of the range (measured in the tests). 6 holds 18 size² texels against the
/// faces' 6 size².
pub const EQUIRECTANGULAR_WIDTH_PER_FACE: u32 = 6;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CubeMapError {
    #[error("face {face}: {width}×{height} texels is not square")]
    NotSquare { face: &'static str, width: u32, height: u32 },
    #[error("face {face}: {size}² texels, not face px's {first}²")]
    SizesDiffer { face: &'static str, size: u32, first: u32 },
    #[error("{0}")]
    Texture(#[from] TextureError),
}

#[derive(Clone, Debug)]
pub struct CubeMap {
    size: u32,
    faces: Vec<Texture>,
}

impl CubeMap {
    /// `faces` in `CUBE_FACES`' order: square, all of one size.
    pub fn new(faces: [Texture; 6]) -> Result<CubeMap, CubeMapError> {
        let size = faces[0].width();
        for (face, texture) in CUBE_FACES.iter().zip(&faces) {
            let (width, height) = (texture.width(), texture.height());
            if width != height {
                return Err(CubeMapError::NotSquare { face, width, height });
            }
            if width != size {
                return Err(CubeMapError::SizesDiffer { face, size: width, first: size });
            }
        }
        Ok(CubeMap { size, faces: faces.into() })
    }

    /// Texels per face side.
    pub fn size(&self) -> u32 {
        self.size
    }

    /// The radiance toward the direction `d` (any length > 0), filtered bilinearly across the
    /// faces' edges (module doc).
    pub fn radiance(&self, d: Vec3) -> Vec4 {
        let (face, ab) = face_of(d);
        let n = self.size as f32;
        // Texel coordinates: x rightward from the face's left edge, y downward from its top.
        let p = Vec2::new((ab.x + 1.0) * 0.5 * n, (1.0 - ab.y) * 0.5 * n) - 0.5;
        let base = p.floor();
        let f = p - base;
        let (x, y) = (base.x as i64, base.y as i64);
        let t = |dx: i64, dy: i64| self.texel_toward(face, x + dx, y + dy);
        let top = t(0, 0) * (1.0 - f.x) + t(1, 0) * f.x;
        let bottom = t(0, 1) * (1.0 - f.x) + t(1, 1) * f.x;
        top * (1.0 - f.y) + bottom * f.y
    }

    /// Texel (x, y) of `face`, or, one past its edge, the texel whose face holds that texel's
    /// centre's direction.
    fn texel_toward(&self, face: usize, x: i64, y: i64) -> Vec4 {
        let n = self.size as i64;
        if (0..n).contains(&x) && (0..n).contains(&y) {
            return self.faces[face].texel(0, x as u32, y as u32);
        }
        let size = self.size as f32;
        let ab = Vec2::new(2.0 * (x as f32 + 0.5) / size - 1.0, 1.0 - 2.0 * (y as f32 + 0.5) / size);
        let (other, ab) = face_of(face_direction(face, ab));
        let texel = |c: f32| (((c + 1.0) * 0.5 * size) as i64).clamp(0, n - 1) as u32;
        self.faces[other].texel(0, texel(ab.x), texel(-ab.y))
    }

    /// The equirectangular image of this map: `EQUIRECTANGULAR_WIDTH_PER_FACE` × size texels
    /// across, half that down, each the filtered radiance toward its centre.
    pub fn to_equirectangular(&self) -> Result<Texture, CubeMapError> {
        self.resampled(EQUIRECTANGULAR_WIDTH_PER_FACE)
    }

    /// The equirectangular image `per_face` × size texels across.
    fn resampled(&self, per_face: u32) -> Result<Texture, CubeMapError> {
        let width = per_face * self.size;
        let height = width / 2;
        let texels: Vec<Vec4> = (0..width * height)
            .into_par_iter()
            .map(|i| self.radiance(texel_direction(width, height, i % width, i / width).0).truncate().extend(1.0))
            .collect();
        Ok(Texture::from_rgba_f32(width, height, texels)?)
    }
}

/// The face `d` (length > 0) points into and its coordinates there: a along the face's right,
/// b along its up, both in [−1, 1] (the face's square on the plane one unit along its axis).
pub fn face_of(d: Vec3) -> (usize, Vec2) {
    let a = d.abs();
    let face = if a.x >= a.y && a.x >= a.z {
        if d.x >= 0.0 { 0 } else { 1 }
    } else if a.y >= a.z {
        if d.y >= 0.0 { 2 } else { 3 }
    } else if d.z >= 0.0 {
        4
    } else {
        5
    };
    let (axis, right, up) = FACE_FRAMES[face];
    let along = d.dot(axis);
    (face, Vec2::new(d.dot(right), d.dot(up)) / along)
}

/// The direction (not normalized) through the point `ab` of `face`'s square.
pub fn face_direction(face: usize, ab: Vec2) -> Vec3 {
    let (axis, right, up) = FACE_FRAMES[face];
    axis + right * ab.x + up * ab.y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::environment::{MAP_WRAP, direction_to_uv};
    use crate::texture::{WrapMode, bilinear};

    /// A cube whose texels are `f` of their centres' directions.
    fn cube(size: u32, f: impl Fn(Vec3) -> Vec3) -> CubeMap {
        let faces = std::array::from_fn(|face| {
            let texels = (0..size * size)
                .map(|i| {
                    let (x, y) = ((i % size) as f32 + 0.5, (i / size) as f32 + 0.5);
                    let ab = Vec2::new(2.0 * x / size as f32 - 1.0, 1.0 - 2.0 * y / size as f32);
                    f(face_direction(face, ab).normalize()).extend(1.0)
                })
                .collect();
            Texture::from_rgba_f32(size, size, texels).unwrap()
        });
        CubeMap::new(faces).unwrap()
    }

    /// A hash of a direction's texel: a map of independent random texels, the resampling's
    /// hardest case.
    fn random_texels(d: Vec3) -> Vec3 {
        let q = (d * 1e4).round();
        let h = (q.x as i32 as u32).wrapping_mul(0x9e37_79b9)
            ^ (q.y as i32 as u32).wrapping_mul(0x85eb_ca6b)
            ^ (q.z as i32 as u32).wrapping_mul(0xc2b2_ae35);
        let h = h ^ (h >> 15);
        Vec3::splat((h.wrapping_mul(0x2c1b_3c6d) >> 8) as f32 / (1u32 << 24) as f32)
    }

    /// The faces' frames are right-handed in the same sense (right × up = −axis: a picture seen
    /// from inside), and `face_of` inverts `face_direction` over each face's square.
    #[test]
    fn faces_and_directions_invert_each_other() {
        for (face, (axis, right, up)) in FACE_FRAMES.iter().enumerate() {
            assert_eq!(right.cross(*up), -*axis, "face {}", CUBE_FACES[face]);
            for ab in [Vec2::new(0.3, -0.7), Vec2::new(-0.99, 0.99), Vec2::ZERO] {
                let (back_face, back) = face_of(face_direction(face, ab) * 2.5);
                assert_eq!(back_face, face);
                assert!((back - ab).abs().max_element() < 1e-6, "face {face}: {back} against {ab}");
            }
        }
    }

    /// The written-out convention: the +x face's top-left texel looks toward (1, 1, −1), the
    /// top face's top-left toward (−1, 1, 1), the −z face's bottom-right toward (1, −1, −1) — the
    /// module doc's pictures, which a swapped or mirrored frame would each break.
    #[test]
    fn the_faces_corners_look_where_the_doc_says() {
        let corner = |face: usize, ab: Vec2| face_direction(face, ab);
        assert_eq!(corner(0, Vec2::new(-1.0, 1.0)), Vec3::new(1.0, 1.0, -1.0));
        assert_eq!(corner(2, Vec2::new(-1.0, 1.0)), Vec3::new(-1.0, 1.0, 1.0));
        assert_eq!(corner(5, Vec2::new(1.0, -1.0)), Vec3::new(1.0, -1.0, -1.0));
    }

    /// No seam: along arcs that cross each of the twelve edges, the filtered radiance of a
    /// smooth map (a linear function of the direction, sampled at the texels) changes between
    /// steps of 1/50 texel by no more than its slope allows — measured 4.4·10⁻⁴ of the range,
    /// bound 10⁻³; the negative control, each face's bilinear filter clamped at its own edges,
    /// jumps at every edge by the slope across the texel between the two edge texels (measured
    /// ≥ 4.3·10⁻³; it must exceed 2·10⁻³).
    #[test]
    fn radiance_is_continuous_across_the_edges() {
        let f = |d: Vec3| Vec3::splat(0.5 + 0.3 * d.x + 0.15 * d.y - 0.05 * d.z);
        let map = cube(16, f);
        let clamped = |d: Vec3| {
            let (face, ab) = face_of(d);
            let uv = Vec2::new((ab.x + 1.0) * 0.5, (1.0 - ab.y) * 0.5);
            let wrap = crate::texture::Wrap { u: WrapMode::Clamp, v: WrapMode::Clamp };
            bilinear(&map.faces[face], 0, wrap, uv).x
        };
        let (mut seamless_jump, mut clamped_jump) = (0f32, f32::INFINITY);
        for (face, (axis, right, up)) in FACE_FRAMES.iter().enumerate() {
            for (edge_dir, along) in [(*right, *up), (-*right, *up), (*up, *right), (-*up, *right)] {
                // An arc from the face's inside to its neighbour's, through the edge at 0.3 along it.
                let mut previous: Option<(f32, f32)> = None;
                let mut largest = (0f32, 0f32);
                for step in -40..=40 {
                    let t = 1.0 + step as f32 / (50.0 * 8.0);
                    let d = *axis + edge_dir * t + along * 0.3;
                    let now = (map.radiance(d).x, clamped(d));
                    if let Some(p) = previous {
                        largest = (largest.0.max((now.0 - p.0).abs()), largest.1.max((now.1 - p.1).abs()));
                    }
                    previous = Some(now);
                }
                seamless_jump = seamless_jump.max(largest.0);
                clamped_jump = clamped_jump.min(largest.1);
                assert!(largest.0 < 1e-3, "face {}: a jump of {} at an edge", CUBE_FACES[face], largest.0);
            }
        }
        println!("largest step across an edge: seamless {seamless_jump}, clamped at least {clamped_jump}");
        assert!(clamped_jump > 2e-3, "the clamped control shows no seam: {clamped_jump}");
    }

    /// How far the equirectangular image's bilinear filter is from the faces' own, at 20 000
    /// directions spread over the sphere (a Fibonacci lattice): worst and root mean square.
    fn resampling_error(map: &CubeMap, per_face: u32) -> (f32, f32) {
        let image = map.resampled(per_face).unwrap();
        let (mut worst, mut squares, n) = (0f32, 0f64, 20_000);
        for i in 0..n {
            let z = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
            let phi = i as f32 * 2.399_963;
            let d = Vec3::new((1.0 - z * z).sqrt() * phi.cos(), z, (1.0 - z * z).sqrt() * phi.sin());
            let error = (bilinear(&image, 0, MAP_WRAP, direction_to_uv(d)).x - map.radiance(d).x).abs();
            worst = worst.max(error);
            squares += (error * error) as f64;
        }
        (worst, (squares / n as f64).sqrt() as f32)
    }

    /// The equirectangular image is the faces' filter sampled finer. On a smooth map (a linear
    /// function of the direction) it is within 3·10⁻³ of the faces' radiance at 32² (measured
    /// 1.9·10⁻³: the two bilinear filters' curvature errors, largest near the faces' corners).
    /// On random texels, the hardest case, the root-mean-square distance over the texels' own
    /// spread falls as the image widens — the figures in `EQUIRECTANGULAR_WIDTH_PER_FACE`'s
    /// comment; each width must do better than the one below it.
    #[test]
    fn the_equirectangular_image_resamples_the_faces() {
        let smooth = cube(32, |d| Vec3::splat(0.5 + 0.3 * d.x + 0.15 * d.y - 0.05 * d.z));
        let image = smooth.to_equirectangular().unwrap();
        assert_eq!((image.width(), image.height()), (6 * 32, 3 * 32));
        let (smooth_worst, smooth_rms) = resampling_error(&smooth, EQUIRECTANGULAR_WIDTH_PER_FACE);
        println!("smooth map: worst {smooth_worst}, rms {smooth_rms}");
        assert!(smooth_worst < 3e-3, "smooth map: {smooth_worst}");
        // Random texels uniform on [0, 1): a spread (standard deviation) of 1/√12.
        let random = cube(32, random_texels);
        let spread = 1.0 / 12f32.sqrt();
        let errors: Vec<f32> = [4, 6, 8].iter().map(|&k| resampling_error(&random, k).1 / spread).collect();
        println!("random texels, rms over the spread at 4, 6, 8 per face: {errors:?}");
        assert!(errors[0] > errors[1] && errors[1] > errors[2], "{errors:?}");
    }

    #[test]
    fn faces_must_be_square_and_alike() {
        let face = |w: u32, h: u32| Texture::from_rgba_f32(w, h, vec![Vec4::ONE; (w * h) as usize]).unwrap();
        let mut faces = std::array::from_fn(|_| face(8, 8));
        faces[3] = face(8, 4);
        assert_eq!(CubeMap::new(faces.clone()).unwrap_err().to_string(), "face ny: 8×4 texels is not square");
        faces[3] = face(4, 4);
        assert_eq!(CubeMap::new(faces).unwrap_err().to_string(), "face ny: 4² texels, not face px's 8²");
    }
}
