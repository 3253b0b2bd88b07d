//! Post passes: what is done to the supersampled image after every object is drawn and
//! before the resolve.
//!
//! - [`gbuffer`]: per-sample face normal, object id, facing and linear depth, drawn through
//!   the same pipeline as the colour with one small shader;
//! - [`outline`]: edges (silhouettes, creases, object borders) found in the G-buffer and
//!   drawn with a constant width in output pixels;
//! - [`distance`]: which samples lie within a given Euclidean distance of the edges, exactly:
//!   what gives lines their width.

pub mod distance;
pub mod gbuffer;
pub mod outline;
