//! Alpha masks in the passes that draw depth only: the shadow maps and the outline pass's
//! G-buffer (its depth pre-pass).
//!
//! A masked object (glTF `alphaMode: MASK`) discards the fragments whose alpha is below the
//! cutoff; a pass that drew it whole would cast a shadow through its holes and, in the
//! G-buffer, outline them and hide what the image shows behind them. [`draw_masked`] draws
//! such an object with the pass's shader `P` beside the object's own colour shader `M`
//! ([`Masked`]): `M`'s vertex and triangle stages run, and its [`Shader::kept`] decides,
//! so the mask is evaluated where the colour pass evaluates it (per pixel under Phong
//! shading, at the level of the pixel's footprint in this target; per vertex and
//! interpolated under Gouraud; at the centroid under flat), by the same code. In the
//! G-buffer, the camera's own target, the fragments discarded are exactly the colour
//! pass's, bit for bit, as its depth pre-pass needs. The colour shader runs with a model
//! that lights nothing ([`Unlit`]) and its colours are never used.
//!
//! The cost is the masked objects' only: an object without a mask is drawn by `P` alone.
//! Blended objects ([`Maps::blend`](illume_lighting::texture::Maps::blend)) are not
//! masked: they cast a shadow as opaque objects do (three.js's default for transparent
//! materials, which alpha-test only where `alphaTest` is set) and stay out of the G-buffer.

use super::{with_object_shader, ShadeContext, Shader, UseShader, VertexInput};
use crate::framebuffer::Framebuffer;
use crate::pipeline::{self, DrawParams, Progress};
use crate::simd::Simd8;
use glam::Vec3;
use illume_lighting::{Incident, Lane, Material, ReflectionModel, Rgb, Surface};
use illume_scene::Object;

/// A pass's shader `P` with the alpha mask of an object's colour shader `M`: `P`'s colour,
/// `M`'s discards.
pub struct Masked<'a, P, M> {
    /// What the pass writes.
    pub pass: &'a P,
    /// The object's colour shader, for its mask.
    pub mask: &'a M,
}

impl<P: Shader, M: Shader> Shader for Masked<'_, P, M> {
    type Vertex = (P::Vertex, M::Vertex);
    type Face = (P::Face, M::Face);
    type Varying = (P::Varying, M::Varying);

    #[inline]
    fn vertex(&self, world_position: Vec3, world_normal: Vec3) -> Self::Vertex {
        self.vertex_uv(world_position, world_normal, &VertexInput::default())
    }

    #[inline]
    fn vertex_uv(&self, world_position: Vec3, world_normal: Vec3, input: &VertexInput) -> Self::Vertex {
        (
            self.pass.vertex_uv(world_position, world_normal, input),
            self.mask.vertex_uv(world_position, world_normal, input),
        )
    }

    #[inline]
    fn face(&self, c: [&Self::Vertex; 3], front: bool) -> Self::Face {
        (self.pass.face(c.map(|c| &c.0), front), self.mask.face(c.map(|c| &c.1), front))
    }

    #[inline]
    fn varying(&self, v: &Self::Vertex, front: bool) -> Self::Varying {
        (self.pass.varying(&v.0, front), self.mask.varying(&v.1, front))
    }

    #[inline]
    fn blend(v: &[Self::Varying; 3], w: [f32; 3]) -> Self::Varying {
        (P::blend(&v.map(|v| v.0), w), M::blend(&v.map(|v| v.1), w))
    }

    #[inline]
    fn fragment(&self, face: &Self::Face, c: &[Self::Varying; 3], b: [f32; 3]) -> Rgb {
        self.pass.fragment(&face.0, &c.map(|c| c.0), b)
    }

    #[inline(always)]
    fn fragment_lanes<W: Simd8>(&self, face: &Self::Face, c: &[Self::Varying; 3], b: [W; 3]) -> [W; 3] {
        self.pass.fragment_lanes(&face.0, &c.map(|c| c.0), b)
    }

    #[inline(always)]
    fn masks(&self) -> bool {
        self.mask.masks()
    }

    #[inline(always)]
    fn kept(&self, face: &Self::Face, c: &[Self::Varying; 3], b: [f32; 3]) -> bool {
        self.mask.kept(&face.1, &c.map(|c| c.1), b)
    }

    #[inline(always)]
    fn kept_lanes<W: Simd8>(&self, face: &Self::Face, c: &[Self::Varying; 3], b: [W; 3]) -> u32 {
        self.mask.kept_lanes(&face.1, &c.map(|c| c.1), b)
    }
}

/// A reflection model that lights nothing: the colour shader's model in a mask pass, whose
/// colours are not used.
struct Unlit;

impl ReflectionModel for Unlit {
    #[inline(always)]
    fn ambient<L: Lane>(&self, _material: &Material<L>, _s_ambient: Rgb) -> Rgb<L> {
        Rgb::black()
    }

    #[inline(always)]
    fn direct<L: Lane>(&self, _m: &Material<L>, _s: &Surface<L>, _l: &Incident<L>) -> Rgb<L> {
        Rgb::black()
    }
}

/// Draws `object` (as `params` says; `params.mesh` its own mesh or its triangles sorted)
/// into `fb` with the pass's shader `pass`, discarding the fragments that the object's
/// alpha mask discards in its colour pass (module docs); an object without a mask is drawn
/// by `pass` alone, as [`pipeline::draw`] draws it.
pub fn draw_masked<P: Shader>(
    fb: &mut Framebuffer,
    pass: &P,
    object: &Object,
    params: &DrawParams,
    progress: &Progress,
) {
    if object.maps.mask.is_none() {
        pipeline::draw(fb, pass, params, progress);
        return;
    }
    let ctx = ShadeContext::of_object(&Unlit, object, params.mesh, &[], Rgb::BLACK, Vec3::ZERO, None);
    let size = (fb.width, fb.height);
    let two_sided = !params.cull_back_faces;
    with_object_shader(
        ctx,
        object.shading,
        two_sided,
        params.clip_from_world,
        size,
        MaskedDraw { fb, pass, params, progress },
    );
}

/// [`UseShader`] that draws a pass with the mask of the shader it is given.
struct MaskedDraw<'f, P> {
    fb: &'f mut Framebuffer,
    pass: &'f P,
    params: &'f DrawParams<'f>,
    progress: &'f Progress<'f>,
}

impl<P: Shader> UseShader for MaskedDraw<'_, P> {
    fn with<S: Shader>(self, mask: &S) {
        pipeline::draw(self.fb, &Masked { pass: self.pass, mask }, self.params, self.progress);
    }
}
