//! The engine's vertex pool (`GpuMeshes`) on every adapter: each mesh is one slice of shared
//! buffers whose contents are the mesh's (read back and compared word for word), through the
//! pool's growth (copied on the device), a changed mesh (written anew, its old slice left
//! unused) and the compaction that reclaims it (slices move; the layout count says so).

use candela_engine::assets::Assets;
use candela_engine::backend::GpuContext;
use candela_engine::mesh::gpu::{GpuMeshes, MeshSlice, MeshUploads, VertexPool};
use candela_engine::mesh::{Mesh, cube, quad, sphere};
use candela_tests::gpu::on_every_adapter;
use glam::Vec3;

/// Whether `pool` holds `mesh` at `slice`: its positions, normal frames (normal, tangent), both uv sets and the colour (a vec4 a
/// vertex, `uv_pair`) at the slice's vertices, and its triangles as pool vertices (each index moved by the first vertex).
fn holds(gpu: &GpuContext, pool: &VertexPool, slice: MeshSlice, mesh: &Mesh) -> Result<(), String> {
    let words = |buffer| gpu.copy_and_read(buffer).expect("the pool reads back");
    let (positions, normals, uvs, indices) =
        (words(&pool.positions), words(&pool.normals), words(&pool.uvs), words(&pool.indices));
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<u32>>();
    let v = slice.first_vertex as usize;
    let n = mesh.positions().len();
    let expected_positions: Vec<u32> = mesh.positions().iter().flat_map(|p| bits(&p.to_array())).collect();
    let expected_normals: Vec<u32> = mesh
        .normals()
        .iter()
        .zip(mesh.tangents())
        .flat_map(|(n, t)| bits(&n.extend(0.0).to_array()).into_iter().chain(bits(&t.to_array())))
        .collect();
    let expected_uvs: Vec<u32> = (0..n)
        .flat_map(|i| bits(&mesh.uv_pair(i).to_array()).into_iter().chain(bits(&mesh.color(i).to_array())))
        .collect();
    let t = slice.first_triangle as usize;
    let expected_indices: Vec<u32> =
        mesh.triangles().iter().flat_map(|tri| tri.map(|i| i + slice.first_vertex)).collect();
    for (what, got, expected) in [
        ("positions", &positions[3 * v..3 * (v + n)], &expected_positions),
        ("normal frames", &normals[8 * v..8 * (v + n)], &expected_normals),
        ("uvs and colours", &uvs[8 * v..8 * (v + n)], &expected_uvs),
        ("indices", &indices[3 * t..3 * t + expected_indices.len()], &expected_indices),
    ] {
        if got != &expected[..] {
            return Err(format!("{what} differ at {slice:?}"));
        }
    }
    Ok(())
}

#[test]
fn the_vertex_pool_keeps_every_mesh_through_growth_change_and_compaction() {
    on_every_adapter("vertex pool", |gpu| {
        let mut assets = Assets::<Mesh>::default();
        let small = [assets.add(quad()), assets.add(cube())];
        // 129² vertices: past the smallest pool (4096), so adding it grows the pool.
        let big = assets.add(sphere(Vec3::ZERO, 1.0, 128));
        let mut pool = GpuMeshes::default();
        let mut uploads = MeshUploads::default();
        let get = |pool: &mut GpuMeshes, assets: &Assets<Mesh>, h, uploads: &mut MeshUploads| {
            pool.get(gpu, assets, h, uploads).unwrap()
        };
        let first: Vec<MeshSlice> = small.iter().map(|&h| get(&mut pool, &assets, h, &mut uploads)).collect();
        let before = pool.pool_on(gpu, &mut MeshUploads::default()).unwrap();
        let grown = get(&mut pool, &assets, big, &mut uploads);
        let after = pool.pool_on(gpu, &mut MeshUploads::default()).unwrap();
        assert!(!std::sync::Arc::ptr_eq(&before, &after), "the sphere grows the pool");
        // The small meshes kept their slices (copied on the device) and their contents.
        for (h, s) in small.iter().zip(&first) {
            assert_eq!(get(&mut pool, &assets, *h, &mut uploads), *s, "a slice moved as the pool grew");
            holds(gpu, &after, *s, assets.get(*h)).unwrap();
        }
        holds(gpu, &after, grown, assets.get(big)).unwrap();
        // Asking again uploads nothing.
        let uploaded = uploads.bytes;
        get(&mut pool, &assets, big, &mut uploads);
        assert_eq!(uploads.bytes, uploaded, "a stored mesh is not stored again");

        // The sphere changes: written anew after the others, its old slice left unused. Less
        // unused than live is kept; after a second change, more is, and compaction reclaims it.
        let layout = pool.layout();
        *assets.get_mut(big) = sphere(Vec3::ONE, 2.0, 128);
        let changed = get(&mut pool, &assets, big, &mut uploads);
        assert!(changed.first_vertex >= grown.first_vertex + grown.vertices, "{changed:?} after {grown:?}");
        holds(gpu, &pool.pool_on(gpu, &mut MeshUploads::default()).unwrap(), changed, assets.get(big)).unwrap();
        let (used, dead) = pool.occupancy();
        assert_eq!(dead, (grown.vertices, grown.triangles), "the old slice is unused ({used:?} in use)");
        pool.compact(gpu, &assets, &mut uploads).unwrap();
        assert_eq!(pool.layout(), layout, "less unused than live: nothing moves");
        *assets.get_mut(big) = sphere(Vec3::NEG_ONE, 0.5, 128);
        get(&mut pool, &assets, big, &mut uploads);
        assert_eq!(pool.occupancy().1, (2 * grown.vertices, 2 * grown.triangles));

        pool.compact(gpu, &assets, &mut uploads).unwrap();
        assert_eq!(pool.layout(), layout + 1, "compaction moves slices, and says so");
        let (used, dead) = pool.occupancy();
        assert_eq!(dead, (0, 0));
        let live: u32 = [small[0], small[1], big].iter().map(|&h| assets.get(h).positions().len() as u32).sum();
        assert_eq!(used.0, live, "only the live meshes remain");
        let compacted = pool.pool_on(gpu, &mut MeshUploads::default()).unwrap();
        for h in [small[0], small[1], big] {
            let slice = get(&mut pool, &assets, h, &mut uploads);
            holds(gpu, &compacted, slice, assets.get(h)).unwrap();
        }
        // Nothing more to reclaim: a second compaction leaves the layout as it is.
        pool.compact(gpu, &assets, &mut uploads).unwrap();
        assert_eq!(pool.layout(), layout + 1);
    });
}
