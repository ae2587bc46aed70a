//! Generated equirectangular environment maps, written as OpenEXR, for the environment tests.
//! Each is built in image coordinates by the documented convention (`light::environment`: the
//! image's centre looks down −z, u = ¾ looks along +x, the top row is +y), not through the
//! engine's own direction mapping, so a test that reads one back checks that mapping.

use std::f32::consts::PI;
use std::path::Path;

use glam::Vec3;

/// An equirectangular image: `width × height` linear radiances, row 0 at the top (+y).
#[derive(Clone, Debug)]
pub struct Panorama {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<Vec3>,
}

impl Panorama {
    /// Each pixel from its image coordinates (u, v) ∈ [0, 1)², taken at its centre.
    pub fn from_uv(width: u32, height: u32, f: impl Fn(f32, f32) -> Vec3) -> Panorama {
        let pixels = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| f((x as f32 + 0.5) / width as f32, (y as f32 + 0.5) / height as f32))
            .collect();
        Panorama { width, height, pixels }
    }

    /// Each pixel from the unit direction at its centre, by the documented convention (written
    /// out here: θ = πv from +y, φ = 2π(u − ½) from −z towards +x).
    pub fn from_direction(width: u32, height: u32, f: impl Fn(Vec3) -> Vec3) -> Panorama {
        Panorama::from_uv(width, height, |u, v| {
            let (theta, phi) = (PI * v, 2.0 * PI * (u - 0.5));
            f(Vec3::new(theta.sin() * phi.sin(), theta.cos(), -theta.sin() * phi.cos()))
        })
    }

    /// As a linear float texture.
    pub fn texture(&self) -> candela_engine::texture::Texture {
        let texels = self.pixels.iter().map(|p| p.extend(1.0)).collect();
        candela_engine::texture::Texture::from_rgba_f32(self.width, self.height, texels).expect("finite texels")
    }

    /// Written as a 32-bit float RGB OpenEXR.
    pub fn write_exr(&self, path: &Path) {
        let data: Vec<f32> = self.pixels.iter().flat_map(|p| p.to_array()).collect();
        let image = image::Rgb32FImage::from_raw(self.width, self.height, data).expect("a pixel per texel");
        image.save(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

/// The same radiance everywhere.
pub fn constant(width: u32, height: u32, radiance: Vec3) -> Panorama {
    Panorama::from_uv(width, height, |_, _| radiance)
}

/// `upper` above the horizon (the top half of the image), `lower` below.
pub fn hemispheres(width: u32, height: u32, upper: Vec3, lower: Vec3) -> Panorama {
    Panorama::from_uv(width, height, |_, v| if v < 0.5 { upper } else { lower })
}

/// Six colours by the axis a direction is closest to, laid out by image regions alone: the top
/// quarter +y, the bottom quarter −y, and the band between cut into quarters of u — centred
/// on −z (u = ½), +x (¾), +z (0 and 1) and −x (¼). `colours` in the order +x, −x, +y, −y,
/// +z, −z.
pub fn axes(width: u32, height: u32, colours: [Vec3; 6]) -> Panorama {
    Panorama::from_uv(width, height, |u, v| {
        if v < 0.25 {
            colours[2]
        } else if v >= 0.75 {
            colours[3]
        } else {
            match ((u + 0.125) * 4.0) as u32 % 4 {
                0 => colours[4], // u ≈ 0: +z
                1 => colours[1], // u ≈ ¼: −x
                2 => colours[5], // u ≈ ½: −z
                _ => colours[0], // u ≈ ¾: +x
            }
        }
    })
}

/// A sky brightening from `sky` at the zenith to 2·`sky` at the horizon, a ground of `ground`
/// below it, and a sun of `sun` radiance: a disc of `sun_radius` radians around the unit
/// direction `sun_direction`.
pub fn sky_and_sun(
    width: u32,
    height: u32,
    (sky, ground): (Vec3, Vec3),
    (sun, sun_direction, sun_radius): (Vec3, Vec3, f32),
) -> Panorama {
    let cos_sun = sun_radius.cos();
    Panorama::from_direction(width, height, |d| {
        if d.dot(sun_direction) >= cos_sun {
            sun
        } else if d.y >= 0.0 {
            sky * (2.0 - d.y)
        } else {
            ground
        }
    })
}

/// A studio: dim walls of `ambient` and `lights` soft sources — (unit direction, angular
/// radius, radiance) — each a disc fading out over its outer third.
pub fn studio(width: u32, height: u32, ambient: Vec3, lights: &[(Vec3, f32, Vec3)]) -> Panorama {
    Panorama::from_direction(width, height, |d| {
        let mut radiance = ambient;
        for &(direction, radius, light) in lights {
            let angle = d.dot(direction).clamp(-1.0, 1.0).acos();
            let fade = ((radius - angle) / (radius / 3.0)).clamp(0.0, 1.0);
            radiance += light * fade;
        }
        radiance
    })
}

/// Each cube face's (axis, right, up) by the documented convention, written out here rather
/// than taken from the engine (`light::cube_map::FACE_FRAMES`), so the tests that build faces
/// with it check the engine's table: each face seen from the cube's centre, looking along its
/// axis, is unmirrored — +x has +z to its right, −x has −z, +z has −x, −z has +x, all four +y
/// up; +y has +x to its right and +z up, −y has +x to its right and −z up.
pub const CUBE_FACE_FRAMES: [(Vec3, Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::Z, Vec3::Y),
    (Vec3::NEG_X, Vec3::NEG_Z, Vec3::Y),
    (Vec3::Y, Vec3::X, Vec3::Z),
    (Vec3::NEG_Y, Vec3::X, Vec3::NEG_Z),
    (Vec3::Z, Vec3::NEG_X, Vec3::Y),
    (Vec3::NEG_Z, Vec3::X, Vec3::Y),
];

/// A cube map's six square faces, in the order +x, −x, +y, −y, +z, −z (`light::cube_map`).
#[derive(Clone, Debug)]
pub struct CubeFaces {
    pub faces: [Panorama; 6],
}

impl CubeFaces {
    /// Each face's pixel from the unit direction through its centre, by `CUBE_FACE_FRAMES`.
    pub fn from_direction(size: u32, f: impl Fn(Vec3) -> Vec3) -> CubeFaces {
        let faces = CUBE_FACE_FRAMES.map(|(axis, right, up)| {
            // u rightward from the left edge, v downward from the top: the face's point
            // (2u − 1, 1 − 2v) on the plane one unit along its axis.
            Panorama::from_uv(size, size, |u, v| f((axis + right * (2.0 * u - 1.0) + up * (1.0 - 2.0 * v)).normalize()))
        });
        CubeFaces { faces }
    }

    /// Written as `stem_px.exr` … `stem_nz.exr` in `dir`; the RON `cube: (…)` that names them.
    pub fn write_exr(&self, dir: &Path, stem: &str) -> String {
        let names = ["px", "nx", "py", "ny", "pz", "nz"];
        let mut ron = Vec::new();
        for (face, name) in self.faces.iter().zip(names) {
            let file = format!("{stem}_{name}.exr");
            face.write_exr(&dir.join(&file));
            ron.push(format!("{name}: \"{file}\""));
        }
        format!("cube: ({})", ron.join(", "))
    }
}
