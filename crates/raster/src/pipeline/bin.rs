//! Binning: each chunk's set-up triangles sorted into per-tile lists, in submission order.

use super::setup::{setup_triangles, setup_triangles_into, Setup, SetupContext, Unbinned};
use crate::shading::Shader;

/// One chunk's set-up triangles and, per tile, which of them touch it: tile `t`'s bin is
/// `items[offsets[t]..offsets[t + 1]]`, in submission order.
pub struct Chunk<S: Shader> {
    pub(super) setups: Vec<Setup<S>>,
    pub(super) offsets: Vec<u32>,
    pub(super) items: Vec<u32>,
}

impl<S: Shader> Chunk<S> {
    #[inline]
    pub(super) fn bin(&self, tile: usize) -> &[u32] {
        &self.items[self.offsets[tile] as usize..self.offsets[tile + 1] as usize]
    }
}

/// Binning: a counting sort of the chunk's (tile, triangle) pairs by tile; stable, so each
/// tile keeps submission order.
pub(super) fn bin<S: Shader>(tile_count: usize, u: Unbinned<S>) -> Chunk<S> {
    let Unbinned { setups, pairs } = u;
    let mut offsets = vec![0u32; tile_count + 1];
    for &(t, _) in &pairs {
        offsets[t as usize + 1] += 1;
    }
    for i in 0..tile_count {
        offsets[i + 1] += offsets[i];
    }
    let mut items = vec![0u32; pairs.len()];
    let mut cursor: Vec<u32> = offsets[..tile_count].to_vec();
    for &(t, i) in &pairs {
        let c = &mut cursor[t as usize];
        items[*c as usize] = i;
        *c += 1;
    }
    Chunk { setups, offsets, items }
}

/// Setup and binning of one chunk of triangles.
pub(super) fn setup_chunk<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tris: &[[u32; 3]],
) -> Chunk<S> {
    bin(ctx.target.tile_count, setup_triangles(shader, ctx, tris))
}

/// [`setup_chunk`] with the set-up triangles in `setups` (its capacity reused).
pub(super) fn setup_chunk_into<S: Shader>(
    shader: &S,
    ctx: &SetupContext<S::Vertex>,
    tris: &[[u32; 3]],
    setups: Vec<Setup<S>>,
) -> Chunk<S> {
    bin(ctx.target.tile_count, setup_triangles_into(shader, ctx, tris, setups))
}
