//! The G-buffer: per sample, what the outline pass needs to know of the visible surface.
//!
//! | buffer | per sample |
//! |---|---|
//! | `normal` | the face normal `n_f = normalize((p1 − p0) × (p2 − p0))` in view space, out of the front side |
//! | `id` | the object's draw index + 1 (0: background) |
//! | `front` | whether the camera sees the triangle's front side |
//! | `depth` | the linear view depth `−z_view`, perspective-correct (`+∞`: background) |
//!
//! It is drawn through the same [`pipeline::draw`](crate::pipeline::draw) as the colour, with
//! two small [`Shader`]s whose fragment returns the data as an [`Rgb`]: [`NormalPass`] and
//! [`IdPass`]. Same geometry, same order, same strict depth test: each sample sees the same
//! surface in the G-buffer as in the colour image, and the pipeline needs no extra outputs.

use crate::framebuffer::Framebuffer;
use crate::pipeline::{self, DrawParams, Progress};
use crate::shading::Shader;
use glam::{Mat3, Mat4, Vec3};
use illume_lighting::Rgb;
use rayon::prelude::*;

/// Writes the view-space face normal (out of the front side) as an [`Rgb`].
pub struct NormalPass {
    /// The rotation part of `view_from_world`.
    pub view_from_world: Mat3,
    /// Whether the object's transform mirrors (reverses the winding).
    pub mirroring: bool,
}

impl Shader for NormalPass {
    type Vertex = Vec3;
    type Face = Vec3;
    type Varying = ();

    #[inline]
    fn vertex(&self, world_position: Vec3, _world_normal: Vec3) -> Vec3 {
        world_position
    }

    #[inline]
    fn face(&self, p: [&Vec3; 3], _front: bool) -> Vec3 {
        let cross = (*p[1] - *p[0]).cross(*p[2] - *p[0]);
        let out_of_front = if self.mirroring { -cross } else { cross };
        (self.view_from_world * out_of_front).normalize_or_zero()
    }

    #[inline]
    fn varying(&self, _v: &Vec3, _front: bool) {}

    #[inline]
    fn blend(_v: &[(); 3], _w: [f32; 3]) {}

    #[inline]
    fn fragment(&self, n: &Vec3, _c: &[(); 3], _b: [f32; 3]) -> Rgb {
        Rgb::new(n.x, n.y, n.z)
    }
}

/// Writes `(id, ±1 for front or back, linear view depth)` as an [`Rgb`].
pub struct IdPass {
    /// The object's id (≥ 1), exact as an f32 below 2^24.
    pub id: u32,
    /// The camera's `view_from_world`.
    pub view_from_world: Mat4,
}

impl Shader for IdPass {
    type Vertex = f32;
    type Face = f32;
    type Varying = f32;

    #[inline]
    fn vertex(&self, world_position: Vec3, _world_normal: Vec3) -> f32 {
        -self.view_from_world.transform_point3(world_position).z
    }

    #[inline]
    fn face(&self, _c: [&f32; 3], front: bool) -> f32 {
        if front {
            1.0
        } else {
            -1.0
        }
    }

    #[inline]
    fn varying(&self, depth: &f32, _front: bool) -> f32 {
        *depth
    }

    #[inline]
    fn blend(v: &[f32; 3], w: [f32; 3]) -> f32 {
        v[0] * w[0] + v[1] * w[1] + v[2] * w[2]
    }

    #[inline]
    fn fragment(&self, facing: &f32, c: &[f32; 3], b: [f32; 3]) -> Rgb {
        Rgb::new(self.id as f32, *facing, Self::blend(c, b))
    }
}

/// The two render targets while objects are drawn into them.
pub struct GBufferTargets {
    normals: Framebuffer,
    ids: Framebuffer,
    view_from_world: Mat4,
}

impl GBufferTargets {
    /// Empty targets of `width × height` samples for a camera with `view_from_world`.
    pub fn new(width: i32, height: i32, view_from_world: Mat4) -> GBufferTargets {
        GBufferTargets {
            normals: Framebuffer::new(width, height, Rgb::BLACK),
            ids: Framebuffer::new(width, height, Rgb::BLACK),
            view_from_world,
        }
    }

    /// Draws one object with id `id` (≥ 1) and its (mirroring) transform as `params` says.
    pub fn draw(&mut self, id: u32, params: &DrawParams, progress: &Progress) {
        debug_assert!((1..1 << 24).contains(&id));
        let opaque = DrawParams { opacity: 1.0, ..*params };
        let normal_pass = NormalPass {
            view_from_world: Mat3::from_mat4(self.view_from_world),
            mirroring: params.transform.is_mirroring(),
        };
        pipeline::draw(&mut self.normals, &normal_pass, &opaque, progress);
        pipeline::draw(
            &mut self.ids,
            &IdPass { id, view_from_world: self.view_from_world },
            &opaque,
            progress,
        );
    }

    /// The finished G-buffer, row-major.
    pub fn finish(self) -> GBuffer {
        let (width, height) = (self.ids.width, self.ids.height);
        let normal = self.normals.colors().into_par_iter().map(|c| Vec3::new(c.r, c.g, c.b)).collect();
        drop(self.normals);
        let ids = self.ids.colors();
        drop(self.ids);
        let id = ids.par_iter().map(|c| c.r as u32).collect();
        let front = ids.par_iter().map(|c| c.g > 0.0).collect();
        let depth = ids.par_iter().map(|c| if c.r == 0.0 { f32::INFINITY } else { c.b }).collect();
        GBuffer { width, height, normal, id, front, depth }
    }
}

/// Per sample of the render target, row-major (`y · width + x`): see the module doc.
pub struct GBuffer {
    /// Width in samples.
    pub width: i32,
    /// Height in samples.
    pub height: i32,
    /// View-space unit face normal out of the front side; zero on the background.
    pub normal: Vec<Vec3>,
    /// Object id, 0 for the background.
    pub id: Vec<u32>,
    /// Whether the front side is seen.
    pub front: Vec<bool>,
    /// Linear view depth `−z_view`; `+∞` on the background.
    pub depth: Vec<f32>,
}

/// Bytes per sample the G-buffer and the outline pass need beyond the colour target, at
/// most: two targets of colour and depth (32) while drawing, then the flat buffers (21), the
/// edge marks and distances (2 × 4 + 2) and the mask (1).
pub const BYTES_PER_SAMPLE: u64 = 64;
