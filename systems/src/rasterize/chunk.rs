//! Triangle chunking: the fixed-size jobs that assembly (clip, project, bin) runs in parallel.
//!
//! Jobs are cut by triangle count, never by thread count, and come out in submission order
//! (mesh by mesh, triangles in index order), so whatever runs them in parallel bins the same
//! triangles into the same chunks on any machine: frames are bit-identical on any thread count.

/// Triangles per assembly job: large enough that a job's setup is noise, small enough that a
/// single big mesh still spreads over every core.
pub const CHUNK: usize = 8192;

/// A run of one mesh's triangles, `start..end` of mesh `mesh`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriangleRange {
    pub mesh: usize,
    pub start: usize,
    pub end: usize,
}

/// The jobs for meshes with `triangle_counts[i]` triangles each, in submission order.
pub fn triangle_chunks(triangle_counts: impl IntoIterator<Item = usize>) -> Vec<TriangleRange> {
    triangle_counts
        .into_iter()
        .enumerate()
        .flat_map(|(mesh, n)| {
            (0..n).step_by(CHUNK).map(move |start| TriangleRange { mesh, start, end: (start + CHUNK).min(n) })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_cover_every_triangle_once_in_submission_order() {
        let chunks = triangle_chunks([CHUNK + 1, 0, 3]);
        assert_eq!(
            chunks,
            [
                TriangleRange { mesh: 0, start: 0, end: CHUNK },
                TriangleRange { mesh: 0, start: CHUNK, end: CHUNK + 1 },
                TriangleRange { mesh: 2, start: 0, end: 3 },
            ]
        );
    }
}
