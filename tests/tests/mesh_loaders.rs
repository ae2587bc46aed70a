//! Mesh loaders: every valid variant of PLY and OBJ accepted with the same geometry, every
//! malformed file a clear error naming the file (and what is wrong), never a panic, a hang or an
//! allocation sized by an untrusted header.

use std::path::PathBuf;

use candela_engine::mesh::{MeshLoadError, load_mesh_file};
use candela_tests::temp_dir;
use glam::Vec3;

fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let path = temp_dir("mesh").join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// The unit square in z = 0 as one quad face, and as the triangles a fan makes of it.
const SQUARE: [[f32; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
const FAN: [[u32; 3]; 2] = [[0, 1, 2], [0, 2, 3]];

/// A PLY file of the square with `format`, the vertex coordinates as `scalar` (float, double,
/// …), the face list count as `count` and indices as `index`, plus an extra property on the
/// vertices and an extra element after the faces, which must be ignored.
fn ply(format: &str, scalar: &str, count: &str, index: &str) -> Vec<u8> {
    let mut out = format!(
        "ply\nformat {format} 1.0\ncomment made by the test\nelement vertex 4\nproperty {scalar} x\nproperty {scalar} y\n\
         property {scalar} z\nproperty uchar quality\nelement face 1\nproperty list {count} {index} vertex_indices\n\
         property int flags\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    )
    .into_bytes();
    let big = format.contains("big");
    let put = |out: &mut Vec<u8>, kind: &str, v: f64| {
        macro_rules! bytes {
            ($t:ty) => {{
                let x = v as $t;
                out.extend_from_slice(&if big { x.to_be_bytes().to_vec() } else { x.to_le_bytes().to_vec() });
            }};
        }
        match kind {
            "char" | "int8" => bytes!(i8),
            "uchar" | "uint8" => bytes!(u8),
            "short" | "int16" => bytes!(i16),
            "ushort" | "uint16" => bytes!(u16),
            "int" | "int32" => bytes!(i32),
            "uint" | "uint32" => bytes!(u32),
            "float" | "float32" => bytes!(f32),
            "double" | "float64" => bytes!(f64),
            other => panic!("{other}"),
        }
    };
    if format == "ascii" {
        for p in SQUARE {
            out.extend_from_slice(format!("{} {} {} 7\n", p[0], p[1], p[2]).as_bytes());
        }
        out.extend_from_slice(b"4 0 1 2 3 0\n0 1\n");
    } else {
        for p in SQUARE {
            for c in p {
                put(&mut out, scalar, c as f64);
            }
            put(&mut out, "uchar", 7.0);
        }
        put(&mut out, count, 4.0);
        for i in 0..4 {
            put(&mut out, index, i as f64);
        }
        put(&mut out, "int", 0.0);
        put(&mut out, "int", 0.0);
        put(&mut out, "int", 1.0);
    }
    out
}

#[test]
fn every_ply_encoding_and_property_type_gives_the_same_square() {
    let mut loaded = 0;
    for format in ["ascii", "binary_little_endian", "binary_big_endian"] {
        for scalar in ["float", "double", "float32", "int", "short", "uchar"] {
            for (count, index) in
                [("uchar", "int"), ("uchar", "uint"), ("ushort", "ushort"), ("int", "int"), ("uint8", "uint32")]
            {
                let path = write("square.ply", &ply(format, scalar, count, index));
                let mesh = load_mesh_file(&path).unwrap_or_else(|e| panic!("{format} {scalar} {count} {index}: {e}"));
                assert_eq!(mesh.triangles(), &FAN, "{format} {scalar} {count} {index}");
                let positions: Vec<[f32; 3]> = mesh.positions().iter().map(|p| p.to_array()).collect();
                assert_eq!(positions, SQUARE, "{format} {scalar}");
                assert_eq!(mesh.normals()[0], Vec3::Z);
                loaded += 1;
            }
        }
    }
    assert_eq!(loaded, 90);
}

#[test]
fn obj_polygons_negative_indices_groups_and_mixed_face_forms_load() {
    let text = "# a square and a triangle\no first\ng group\ns 1\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
                vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n\
                f 1/1/1 2/2/1 3/3/1 4/4/1\no second\ns off\nv 2 0 0\nv 3 0 0\nv 2 1 0\n\
                f -3 -2 -1\nf 5//1 6//1 7//1\nf 5/1 6/2 7/3\n";
    let mesh = load_mesh_file(&write("mixed.obj", text.as_bytes())).unwrap();
    // The quad fans into two triangles, the second object's triangle appears three times.
    assert_eq!(mesh.triangles().len(), 5);
    let area: f32 = mesh
        .triangles()
        .iter()
        .map(|t| {
            let p = t.map(|i| mesh.positions()[i as usize]);
            0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length()
        })
        .sum();
    assert!((area - (1.0 + 3.0 * 0.5)).abs() < 1e-6, "{area}");
}

/// Malformed files: each is an error that names the file, and none panics or allocates what its
/// header claims.
#[test]
fn malformed_meshes_are_errors_naming_the_file() {
    let square = ply("binary_little_endian", "float", "uchar", "int");
    let header_end = square.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("empty.ply", Vec::new()),
        ("not_ply.ply", b"hello\n".to_vec()),
        ("bad_format.ply", b"ply\nformat ascii 9.0\nend_header\n".to_vec()),
        ("truncated_binary.ply", square[..header_end + 20].to_vec()),
        ("truncated_ascii.ply", b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n".to_vec()),
        (
            "huge_count.ply",
            b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0".to_vec(),
        ),
        (
            "huge_list.ply",
            [&square[..header_end], &[0u8; 48][..], &[255u8][..], &[0u8; 8][..]].concat(),
        ),
        (
            "index_out_of_range.ply",
            b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n".to_vec(),
        ),
        (
            "non_finite.ply",
            b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n".to_vec(),
        ),
        ("no_faces.ply", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n".to_vec()),
        ("empty.obj", Vec::new()),
        ("out_of_range.obj", b"v 0 0 0\nv 1 0 0\nf 1 2 9\n".to_vec()),
        ("non_finite.obj", b"v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n".to_vec()),
        ("garbage.obj", b"v 0 0 zero\nf 1 2 3\n".to_vec()),
    ];
    for (name, bytes) in cases {
        let path = write(name, &bytes);
        let started = std::time::Instant::now();
        let result = std::panic::catch_unwind(|| load_mesh_file(&path));
        let error = match result {
            Ok(Err(e)) => e,
            Ok(Ok(mesh)) => panic!("{name}: loaded {} triangles from a malformed file", mesh.triangles().len()),
            Err(_) => panic!("{name}: the loader panicked"),
        };
        let message = error.to_string();
        assert!(message.contains(name), "{name}: the error does not name the file: {message}");
        assert!(started.elapsed().as_secs_f32() < 5.0, "{name}: took {:?}", started.elapsed());
        let _: &MeshLoadError = &error;
    }
}

/// The Stanford meshes of `../shared/assets/meshes/` (real scanner output, binary PLY) load
/// with the counts and bounds their manifest (`meshes.json`, written when they were prepared)
/// gives, zero-area triangles included: kept, counted, never drawn. Skips where the shared
/// assets are absent (a user's clone), unless CI requires them.
#[test]
fn the_shared_meshes_load_with_their_manifests_counts_and_bounds() {
    let Some(dir) = candela_tests::shared_asset("shared meshes", "meshes") else { return };
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("meshes.json")).expect("meshes.json")).expect("json");
    let meshes = manifest.as_object().expect("an object of meshes");
    assert!(meshes.len() >= 5, "bunny, teapot and three dragons");
    for (name, expected) in meshes {
        let mesh = load_mesh_file(&dir.join(format!("{name}.ply"))).unwrap_or_else(|e| panic!("{e}"));
        let count = |key: &str| expected[key].as_u64().unwrap_or_else(|| panic!("{name}: {key}"));
        let corner = |key: &str| {
            let v: Vec<f32> = expected[key].as_array().expect(key).iter().map(|x| x.as_f64().unwrap() as f32).collect();
            Vec3::new(v[0], v[1], v[2])
        };
        assert_eq!(mesh.positions().len() as u64, count("vertices"), "{name}: vertices");
        assert_eq!(mesh.triangles().len() as u64, count("triangles"), "{name}: triangles");
        assert_eq!(mesh.repairs().zero_area_triangles, count("degenerate_zero_area"), "{name}: zero-area triangles");
        // The manifest's bounds are the file's f32 coordinates printed in full: equal exactly.
        let bounds = mesh.aabb();
        assert_eq!((bounds.min, bounds.max), (corner("bbox_min"), corner("bbox_max")), "{name}: bounds");
    }
}
