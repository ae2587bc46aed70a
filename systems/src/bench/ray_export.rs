//! `candela bench rays --export DIR`: the benchmark's mesh and its three ray sets as plain
//! little-endian binaries, so another ray tracer can be timed on exactly the same rays on the
//! same machine (`docs/embree/embree_rays.c` does this for Embree).
//!
//! - `mesh.bin`: u32 vertex count, u32 triangle count, then x y z (f32) per vertex and three u32
//!   vertex indices per triangle.
//! - `primary.bin`, `incoherent.bin`, `shadow.bin`: per ray seven f32: origin x y z, direction
//!   x y z, t_max (+∞ for the closest-hit sets; the shadow rays' light distance·(1 − 10⁻⁴)).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use candela_engine::mesh::Mesh;

use crate::error::Error;
use crate::trace::intersect::Ray;

/// Writes `mesh.bin` and one file per named ray set into `dir` (created if missing).
pub fn export_rays(dir: &Path, mesh: &Mesh, sets: &[(&str, &[(Ray, f32)])]) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(Error::io(dir))?;
    write_file(&dir.join("mesh.bin"), |out| {
        let (positions, triangles) = (mesh.positions(), mesh.triangles());
        out.write_all(&(positions.len() as u32).to_le_bytes())?;
        out.write_all(&(triangles.len() as u32).to_le_bytes())?;
        for p in positions {
            write_f32s(out, &p.to_array())?;
        }
        for t in triangles {
            for i in t {
                out.write_all(&i.to_le_bytes())?;
            }
        }
        Ok(())
    })?;
    for (name, rays) in sets {
        write_file(&dir.join(format!("{name}.bin")), |out| {
            for (ray, t_max) in *rays {
                write_f32s(out, &ray.origin.to_array())?;
                write_f32s(out, &ray.dir.to_array())?;
                write_f32s(out, &[*t_max])?;
            }
            Ok(())
        })?;
    }
    Ok(())
}

fn write_file(path: &Path, body: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>) -> Result<(), Error> {
    let mut out = BufWriter::new(File::create(path).map_err(Error::io(path))?);
    body(&mut out).and_then(|()| out.flush()).map_err(Error::io(path))
}

fn write_f32s(out: &mut impl Write, values: &[f32]) -> std::io::Result<()> {
    values.iter().try_for_each(|v| out.write_all(&v.to_le_bytes()))
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;

    fn f32s(bytes: &[u8]) -> Vec<f32> {
        bytes.chunks(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect()
    }

    #[test]
    fn the_export_reads_back_as_the_documented_layout() {
        let mesh =
            Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z], None, None, vec![[0, 1, 2], [0, 2, 3]]).unwrap();
        let ray = |o: f32| Ray { origin: Vec3::splat(o), dir: Vec3::new(0.0, 0.6, 0.8) };
        let closest = [(ray(1.0), f32::INFINITY), (ray(2.0), f32::INFINITY)];
        let shadow = [(ray(3.0), 0.5)];
        let dir = std::env::temp_dir().join(format!("candela-ray-export-{}", std::process::id()));
        export_rays(&dir, &mesh, &[("primary", &closest), ("shadow", &shadow)]).unwrap();

        let bytes = std::fs::read(dir.join("mesh.bin")).unwrap();
        assert_eq!(bytes.len(), 8 + 4 * 12 + 2 * 12);
        assert_eq!(u32::from_le_bytes(bytes[0..4].try_into().unwrap()), 4);
        assert_eq!(u32::from_le_bytes(bytes[4..8].try_into().unwrap()), 2);
        assert_eq!(f32s(&bytes[8 + 12..8 + 24]), [1.0, 0.0, 0.0]);
        let last: Vec<u32> =
            bytes[8 + 48 + 12..].chunks(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect();
        assert_eq!(last, [0, 2, 3]);

        let primary = f32s(&std::fs::read(dir.join("primary.bin")).unwrap());
        assert_eq!(primary.len(), 14);
        assert_eq!(primary[7..], [2.0, 2.0, 2.0, 0.0, 0.6, 0.8, f32::INFINITY]);
        assert_eq!(f32s(&std::fs::read(dir.join("shadow.bin")).unwrap()), [3.0, 3.0, 3.0, 0.0, 0.6, 0.8, 0.5]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
