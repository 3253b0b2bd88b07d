//! Phong shading: normals interpolated, lighting per pixel.
//!
//! 1. the vertex normals;
//! 2. normals (and world positions) interpolated along the edges and scanlines,
//!    perspective-correct;
//! 3. the interpolated normal renormalized and the reflection model evaluated per pixel.
//!
//! Not to be confused with the Phong *illumination* model (a reflection model): any
//! reflection model can be Phong-shaded. Where the model is
//! [batched](ReflectionModel::BATCHED), the renderer draws through [`LaneShader`]: the
//! rasterizer packs the pixels that pass the depth test into full lanes and the model is
//! evaluated eight pixels at a time, with the same code as the one-pixel
//! [`Shader::fragment`].
//!
//! A textured object is drawn by [`PhongTextured`]: texture coordinates are interpolated
//! too, and each pixel samples the material's textures at its own coordinates, at the mip
//! level of its footprint (and so does its alpha, for a mask or per-pixel blending). The footprint comes from the screen-space derivatives of the
//! texture coordinates, exact for the perspective-correct interpolation: with the
//! triangle's corners in homogeneous pixel coordinates `(X_i, Y_i, W_i)` as the columns of a
//! matrix M, the rows `r_i` of `M⁻¹` give the barycentrics `b_i = w·r_i·(x, y, 1)`, with
//! `w = Σ b_i W_i` the pixel's clip w, so
//!
//! ```text
//! ∂u/∂x = w·(Σ u_i r_i,x − u·Σ r_i,x),   ∂u/∂y = w·(Σ u_i r_i,y − u·Σ r_i,y)   (and v)
//! ρ² = max((∂u/∂x)² + (∂v/∂x)², (∂u/∂y)² + (∂v/∂y)²)   in texels of level 0 (u·W, v·H)
//! ```
//!
//! The sums are per triangle ([`UvGradient`], the face stage), so a pixel pays a few
//! multiplications; the level `λ = ½·log₂ ρ²` is taken by the sampler. The derivatives are
//! per sample of the framebuffer (with supersampling, finer than a pixel).
//!
//! Each texture reads its own set of coordinates through its own transform
//! ([`illume_lighting::texture::TexCoord`], applied when it is sampled, ρ² scaled by the
//! transform's stretch). Where the material's textures read the mesh's second set too
//! ([`PhongTwoSets`]), that set is interpolated as well, with its own footprint from its own
//! [`UvGradient`]; every other object interpolates one set, as it did.

use super::{
    blend3, At, LaneShader, ShadeContext, Shader, VertexInput, ATTRIBUTES, MAPPED_ATTRIBUTES,
    TEXTURED_ATTRIBUTES, TWO_SET_ATTRIBUTES,
};
use crate::simd::{Lane, Simd8, Vec3s, Vector};
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use illume_lighting::texture::TexCoords;
use illume_lighting::{ReflectionModel, Rgb};

/// The Phong shading model.
pub struct PhongShading<'a, R> {
    /// The scene and object as the reflection model sees them.
    pub ctx: ShadeContext<'a, R>,
}

/// A world-space position and (unnormalized) normal.
#[derive(Clone, Copy, Debug)]
pub struct PositionNormal {
    /// World-space position.
    pub position: Vec3,
    /// World-space normal, not normalized.
    pub normal: Vec3,
}

/// `Σ w_i v_i` of positions and normals.
#[inline]
pub(crate) fn blend_position_normal(v: &[PositionNormal; 3], w: [f32; 3]) -> PositionNormal {
    PositionNormal {
        position: blend3([v[0].position, v[1].position, v[2].position], w),
        normal: blend3([v[0].normal, v[1].normal, v[2].normal], w),
    }
}

/// `Σ b_i a_i` per lane for corner vectors `a_i`, in the order `blend3` sums.
#[inline(always)]
fn interpolate<L: Lane>(a: [Vec3; 3], b: [L; 3]) -> L::Vec3 {
    let at = |i: usize| L::Vec3::uniform(a[i]);
    at(0) * b[0] + at(1) * b[1] + at(2) * b[2]
}

impl<R: ReflectionModel> Shader for PhongShading<'_, R> {
    type Vertex = PositionNormal;
    type Face = ();
    type Varying = PositionNormal;

    #[inline]
    fn vertex(&self, position: Vec3, normal: Vec3) -> PositionNormal {
        PositionNormal { position, normal }
    }

    #[inline]
    fn face(&self, _c: [&PositionNormal; 3], _front: bool) {}

    #[inline]
    fn varying(&self, v: &PositionNormal, front: bool) -> PositionNormal {
        PositionNormal { position: v.position, normal: if front { v.normal } else { -v.normal } }
    }

    #[inline]
    fn blend(v: &[PositionNormal; 3], w: [f32; 3]) -> PositionNormal {
        blend_position_normal(v, w)
    }

    #[inline]
    fn fragment(&self, _face: &(), c: &[PositionNormal; 3], b: [f32; 3]) -> Rgb {
        let v = Self::blend(c, b);
        // Surface::seen_from renormalizes (and never returns NaN for a zero normal).
        self.ctx.shade::<f32>(v.position, v.normal)
    }
}

impl<R: ReflectionModel> LaneShader for PhongShading<'_, R> {
    type Attributes<W: Simd8> = [W; ATTRIBUTES];

    #[inline(always)]
    fn attributes<W: Simd8>(&self, _face: &(), c: &[PositionNormal; 3], b: [W; 3]) -> [W; ATTRIBUTES] {
        let p = interpolate(c.map(|v| v.position), b);
        let n = interpolate(c.map(|v| v.normal), b);
        [p.x, p.y, p.z, n.x, n.y, n.z]
    }

    #[inline(always)]
    fn shade_lanes<W: Simd8>(&self, a: [W; ATTRIBUTES]) -> [W; 3] {
        let p = Vec3s { x: a[0], y: a[1], z: a[2] };
        let n = Vec3s { x: a[3], y: a[4], z: a[5] };
        let c = self.ctx.shade::<W>(p, n);
        [c.r, c.g, c.b]
    }
}

/// Phong shading of a textured object: [`PhongShading`] plus texture coordinates and the
/// texture's footprint per pixel (module docs).
pub struct PhongTextured<'a, R> {
    /// The scene and object as the reflection model sees them; its `maps` are sampled.
    pub ctx: ShadeContext<'a, R>,
    /// Homogeneous pixel coordinates from world space: `(X, Y, W)` with `X/W`, `Y/W` the
    /// framebuffer position in samples (y down) and W the clip w.
    pub pixel_from_world: Mat4,
    /// The size of the textures' level 0 in texels (width, height), whose footprint picks
    /// the level.
    pub texels: Vec2,
}

impl<'a, R> PhongTextured<'a, R> {
    /// The shader for a framebuffer of `width × height` samples seen through
    /// `clip_from_world`, with textures of `texels` (width, height) at level 0.
    pub fn new(
        ctx: ShadeContext<'a, R>,
        clip_from_world: Mat4,
        width: i32,
        height: i32,
        texels: Vec2,
    ) -> Self {
        // x = (ndc_x·½ + ½)·width, y = (½ − ndc_y·½)·height, as the pipeline projects.
        let (w, h) = (width as f32, height as f32);
        let viewport = Mat4::from_cols(
            glam::Vec4::new(0.5 * w, 0.0, 0.0, 0.0),
            glam::Vec4::new(0.0, -0.5 * h, 0.0, 0.0),
            glam::Vec4::ZERO,
            glam::Vec4::new(0.5 * w, 0.5 * h, 0.0, 1.0),
        );
        // Rows x and y of the viewport, and w of clip space.
        let pixel_from_world = viewport * clip_from_world;
        PhongTextured { ctx, pixel_from_world, texels }
    }
}

/// A vertex for [`PhongTextured`]: world position, normal (not normalized), texture
/// coordinates and clip w.
#[derive(Clone, Copy, Debug)]
pub struct TexturedVertex {
    /// World-space position.
    pub position: Vec3,
    /// World-space normal, not normalized.
    pub normal: Vec3,
    /// Texture coordinates.
    pub uv: Vec2,
    /// Clip-space w (the view depth, for a perspective camera).
    pub w: f32,
}

/// What a triangle gives every pixel's texture footprint (module docs), in texels of level
/// 0: `Σ u_i r_i` and `Σ v_i r_i` (x and y), `Σ r_i` (x and y).
#[derive(Clone, Copy, Debug, Default)]
pub struct UvGradient {
    u: [f32; 2],
    v: [f32; 2],
    r: [f32; 2],
}

impl UvGradient {
    /// The gradient constants of a triangle whose corners have homogeneous pixel
    /// coordinates `corners` and texture coordinates `uv` scaled to texels; zero (the base
    /// level) for a triangle seen edge on.
    pub fn new(corners: [glam::Vec4; 3], uv: [Vec2; 3]) -> UvGradient {
        let m = Mat3::from_cols(
            Vec3::new(corners[0].x, corners[0].y, corners[0].w),
            Vec3::new(corners[1].x, corners[1].y, corners[1].w),
            Vec3::new(corners[2].x, corners[2].y, corners[2].w),
        );
        let det = m.determinant();
        if !(det.is_finite() && det != 0.0) {
            return UvGradient::default();
        }
        let inv = m.inverse();
        let rows = [inv.row(0), inv.row(1), inv.row(2)];
        // Σ a_i r_i, its x and y.
        let sum = |a: [f32; 3]| {
            let s = rows[0] * a[0] + rows[1] * a[1] + rows[2] * a[2];
            [s.x, s.y]
        };
        let g = UvGradient { u: sum(uv.map(|t| t.x)), v: sum(uv.map(|t| t.y)), r: sum([1.0; 3]) };
        let finite = g.u.iter().chain(&g.v).chain(&g.r).all(|x| x.is_finite());
        if finite {
            g
        } else {
            UvGradient::default()
        }
    }

    /// ρ² at a pixel with texture coordinates (in texels) `u`, `v` and clip w `w`.
    #[inline(always)]
    pub fn footprint<L: Lane>(&self, u: L, v: L, w: L) -> L {
        let s = L::splat;
        let ux = w * (s(self.u[0]) - u * s(self.r[0]));
        let uy = w * (s(self.u[1]) - u * s(self.r[1]));
        let vx = w * (s(self.v[0]) - v * s(self.r[0]));
        let vy = w * (s(self.v[1]) - v * s(self.r[1]));
        (ux * ux + vx * vx).max(uy * uy + vy * vy)
    }
}

/// `Σ b_i a_i` per lane for corner numbers `a_i`, in the order the scalar blend sums.
#[inline(always)]
fn interpolate1<L: Lane>(a: [f32; 3], b: [L; 3]) -> L {
    L::splat(a[0]) * b[0] + L::splat(a[1]) * b[1] + L::splat(a[2]) * b[2]
}

impl<R> PhongTextured<'_, R> {
    /// Texture coordinates (u, v) and footprint ρ² at barycentrics `b`.
    #[inline(always)]
    fn texturing<L: Lane>(&self, g: &UvGradient, c: &[TexturedVertex; 3], b: [L; 3]) -> [L; 3] {
        let u = interpolate1(c.map(|v| v.uv.x), b);
        let v = interpolate1(c.map(|v| v.uv.y), b);
        let w = interpolate1(c.map(|v| v.w), b);
        let rho2 = g.footprint(u * L::splat(self.texels.x), v * L::splat(self.texels.y), w);
        [u, v, rho2]
    }
}

impl<R: ReflectionModel> Shader for PhongTextured<'_, R> {
    type Vertex = TexturedVertex;
    type Face = UvGradient;
    type Varying = TexturedVertex;

    #[inline]
    fn vertex(&self, position: Vec3, normal: Vec3) -> TexturedVertex {
        self.vertex_uv(position, normal, &VertexInput::default())
    }

    #[inline]
    fn vertex_uv(&self, position: Vec3, normal: Vec3, input: &VertexInput) -> TexturedVertex {
        let w = self.pixel_from_world.row(3).dot(position.extend(1.0));
        TexturedVertex { position, normal, uv: input.uv, w }
    }

    #[inline]
    fn face(&self, c: [&TexturedVertex; 3], _front: bool) -> UvGradient {
        let corners = c.map(|v| self.pixel_from_world * v.position.extend(1.0));
        UvGradient::new(corners, c.map(|v| v.uv * self.texels))
    }

    #[inline]
    fn varying(&self, v: &TexturedVertex, front: bool) -> TexturedVertex {
        TexturedVertex { normal: if front { v.normal } else { -v.normal }, ..*v }
    }

    #[inline]
    fn blend(v: &[TexturedVertex; 3], w: [f32; 3]) -> TexturedVertex {
        TexturedVertex {
            position: blend3(v.map(|v| v.position), w),
            normal: blend3(v.map(|v| v.normal), w),
            uv: v[0].uv * w[0] + v[1].uv * w[1] + v[2].uv * w[2],
            w: v[0].w * w[0] + v[1].w * w[1] + v[2].w * w[2],
        }
    }

    #[inline]
    fn fragment(&self, face: &UvGradient, c: &[TexturedVertex; 3], b: [f32; 3]) -> Rgb {
        let p = interpolate::<f32>(c.map(|v| v.position), b);
        let n = interpolate::<f32>(c.map(|v| v.normal), b);
        let [u, v, rho2] = self.texturing(face, c, b);
        self.ctx.shade_at::<f32>(p, n, &At::uv([u, v], rho2))
    }

    #[inline(always)]
    fn masks(&self) -> bool {
        self.ctx.masks()
    }

    #[inline(always)]
    fn kept(&self, face: &UvGradient, c: &[TexturedVertex; 3], b: [f32; 3]) -> bool {
        let [u, v, rho2] = self.texturing(face, c, b);
        self.ctx.kept::<f32>(&At::uv([u, v], rho2), 1.0)
    }

    #[inline(always)]
    fn kept_lanes<W: Simd8>(&self, face: &UvGradient, c: &[TexturedVertex; 3], b: [W; 3]) -> u32 {
        let [u, v, rho2] = self.texturing(face, c, b);
        self.ctx.kept::<W>(&At::uv([u, v], rho2), W::splat(1.0)).bitmask()
    }

    #[inline(always)]
    fn blends(&self) -> bool {
        self.ctx.blends()
    }

    #[inline(always)]
    fn alpha(&self, face: &UvGradient, c: &[TexturedVertex; 3], b: [f32; 3]) -> f32 {
        let [u, v, rho2] = self.texturing(face, c, b);
        self.ctx.alpha::<f32>(&At::uv([u, v], rho2), 1.0)
    }

    #[inline(always)]
    fn alpha_lanes<W: Simd8>(&self, face: &UvGradient, c: &[TexturedVertex; 3], b: [W; 3]) -> W {
        let [u, v, rho2] = self.texturing(face, c, b);
        self.ctx.alpha::<W>(&At::uv([u, v], rho2), W::splat(1.0))
    }
}

impl<R: ReflectionModel> LaneShader for PhongTextured<'_, R> {
    type Attributes<W: Simd8> = [W; TEXTURED_ATTRIBUTES];

    #[inline(always)]
    fn attributes<W: Simd8>(
        &self,
        face: &UvGradient,
        c: &[TexturedVertex; 3],
        b: [W; 3],
    ) -> [W; TEXTURED_ATTRIBUTES] {
        let p = interpolate(c.map(|v| v.position), b);
        let n = interpolate(c.map(|v| v.normal), b);
        let [u, v, rho2] = self.texturing(face, c, b);
        [p.x, p.y, p.z, n.x, n.y, n.z, u, v, rho2]
    }

    #[inline(always)]
    fn shade_lanes<W: Simd8>(&self, a: [W; TEXTURED_ATTRIBUTES]) -> [W; 3] {
        let p = Vec3s { x: a[0], y: a[1], z: a[2] };
        let n = Vec3s { x: a[3], y: a[4], z: a[5] };
        let c = self.ctx.shade_at::<W>(p, n, &At::uv([a[6], a[7]], a[8]));
        [c.r, c.g, c.b]
    }
}

/// Phong shading of an object with vertex colours or a normal map: [`PhongTextured`] plus
/// the vertex colour (RGBA) and the tangent (xyz and the bitangent sign) interpolated per
/// pixel, the normal map's frame built per pixel from the interpolated normal and tangent
/// ([`illume_lighting::texture::Maps::normal`]).
pub struct PhongMapped<'a, R> {
    /// What [`PhongTextured`] holds.
    pub textured: PhongTextured<'a, R>,
}

/// A vertex for [`PhongMapped`]: [`TexturedVertex`]'s, the vertex colour and the tangent.
#[derive(Clone, Copy, Debug)]
pub struct MappedVertex {
    /// Position, normal, texture coordinates and clip w.
    pub base: TexturedVertex,
    /// Linear RGBA.
    pub color: Vec4,
    /// World tangent (xyz) and bitangent sign (w).
    pub tangent: Vec4,
}

impl<R> PhongMapped<'_, R> {
    /// Where the pixels at barycentrics `b` sample, and their vertex alpha.
    #[inline(always)]
    fn at<L: Lane>(&self, face: &UvGradient, c: &[MappedVertex; 3], b: [L; 3]) -> (At<L>, L) {
        let t = &self.textured;
        let [u, v, rho2] = t.texturing(face, &c.map(|v| v.base), b);
        let color = interpolate4(c.map(|v| v.color), b);
        let tangent = interpolate4(c.map(|v| v.tangent), b);
        let rgb = Rgb { r: color[0], g: color[1], b: color[2] };
        let tangent = (L::Vec3::new(tangent[0], tangent[1], tangent[2]), tangent[3]);
        let at = At {
            coords: TexCoords::one([u, v], rho2),
            color: t.ctx.vertex_colors.then_some(rgb),
            tangent: t.ctx.tangents.then_some(tangent),
        };
        (at, color[3])
    }

    /// The sampling point from interpolated attributes.
    #[inline(always)]
    fn at_attributes<W: Simd8>(&self, a: &[W; MAPPED_ATTRIBUTES]) -> At<W> {
        let ctx = &self.textured.ctx;
        At {
            coords: TexCoords::one([a[6], a[7]], a[8]),
            color: ctx.vertex_colors.then_some(Rgb { r: a[9], g: a[10], b: a[11] }),
            tangent: ctx.tangents.then_some((Vec3s { x: a[13], y: a[14], z: a[15] }, a[16])),
        }
    }
}

/// `Σ b_i a_i` per lane for corner 4-vectors.
#[inline(always)]
fn interpolate4<L: Lane>(a: [Vec4; 3], b: [L; 3]) -> [L; 4] {
    [
        interpolate1(a.map(|v| v.x), b),
        interpolate1(a.map(|v| v.y), b),
        interpolate1(a.map(|v| v.z), b),
        interpolate1(a.map(|v| v.w), b),
    ]
}

impl<R: ReflectionModel> Shader for PhongMapped<'_, R> {
    type Vertex = MappedVertex;
    type Face = UvGradient;
    type Varying = MappedVertex;

    #[inline]
    fn vertex(&self, position: Vec3, normal: Vec3) -> MappedVertex {
        self.vertex_uv(position, normal, &VertexInput::default())
    }

    #[inline]
    fn vertex_uv(&self, position: Vec3, normal: Vec3, input: &VertexInput) -> MappedVertex {
        let base = self.textured.vertex_uv(position, normal, input);
        MappedVertex { base, color: input.color, tangent: input.tangent }
    }

    #[inline]
    fn face(&self, c: [&MappedVertex; 3], front: bool) -> UvGradient {
        self.textured.face(c.map(|v| &v.base), front)
    }

    #[inline]
    fn varying(&self, v: &MappedVertex, front: bool) -> MappedVertex {
        // The back side's frame is the front's turned over: −n, −t and −sign.
        let tangent = if front { v.tangent } else { -v.tangent };
        MappedVertex { base: self.textured.varying(&v.base, front), tangent, ..*v }
    }

    #[inline]
    fn blend(v: &[MappedVertex; 3], w: [f32; 3]) -> MappedVertex {
        MappedVertex {
            base: PhongTextured::<R>::blend(&v.map(|v| v.base), w),
            color: v[0].color * w[0] + v[1].color * w[1] + v[2].color * w[2],
            tangent: v[0].tangent * w[0] + v[1].tangent * w[1] + v[2].tangent * w[2],
        }
    }

    #[inline]
    fn fragment(&self, face: &UvGradient, c: &[MappedVertex; 3], b: [f32; 3]) -> Rgb {
        let p = interpolate::<f32>(c.map(|v| v.base.position), b);
        let n = interpolate::<f32>(c.map(|v| v.base.normal), b);
        let (at, _) = self.at(face, c, b);
        self.textured.ctx.shade_at::<f32>(p, n, &at)
    }

    #[inline(always)]
    fn masks(&self) -> bool {
        self.textured.ctx.masks()
    }

    #[inline(always)]
    fn kept(&self, face: &UvGradient, c: &[MappedVertex; 3], b: [f32; 3]) -> bool {
        let (at, alpha) = self.at(face, c, b);
        self.textured.ctx.kept::<f32>(&at, alpha)
    }

    #[inline(always)]
    fn kept_lanes<W: Simd8>(&self, face: &UvGradient, c: &[MappedVertex; 3], b: [W; 3]) -> u32 {
        let (at, alpha) = self.at(face, c, b);
        self.textured.ctx.kept::<W>(&at, alpha).bitmask()
    }

    #[inline(always)]
    fn blends(&self) -> bool {
        self.textured.ctx.blends()
    }

    #[inline(always)]
    fn alpha(&self, face: &UvGradient, c: &[MappedVertex; 3], b: [f32; 3]) -> f32 {
        let (at, alpha) = self.at(face, c, b);
        self.textured.ctx.alpha::<f32>(&at, alpha)
    }

    #[inline(always)]
    fn alpha_lanes<W: Simd8>(&self, face: &UvGradient, c: &[MappedVertex; 3], b: [W; 3]) -> W {
        let (at, alpha) = self.at(face, c, b);
        self.textured.ctx.alpha::<W>(&at, alpha)
    }
}

impl<R: ReflectionModel> LaneShader for PhongMapped<'_, R> {
    type Attributes<W: Simd8> = [W; MAPPED_ATTRIBUTES];

    #[inline(always)]
    fn attributes<W: Simd8>(
        &self,
        face: &UvGradient,
        c: &[MappedVertex; 3],
        b: [W; 3],
    ) -> [W; MAPPED_ATTRIBUTES] {
        let p = interpolate(c.map(|v| v.base.position), b);
        let n = interpolate(c.map(|v| v.base.normal), b);
        let [u, v, rho2] = self.textured.texturing(face, &c.map(|v| v.base), b);
        let k = interpolate4(c.map(|v| v.color), b);
        let t = interpolate4(c.map(|v| v.tangent), b);
        [p.x, p.y, p.z, n.x, n.y, n.z, u, v, rho2, k[0], k[1], k[2], k[3], t[0], t[1], t[2], t[3]]
    }

    #[inline(always)]
    fn shade_lanes<W: Simd8>(&self, a: [W; MAPPED_ATTRIBUTES]) -> [W; 3] {
        let p = Vec3s { x: a[0], y: a[1], z: a[2] };
        let n = Vec3s { x: a[3], y: a[4], z: a[5] };
        let c = self.textured.ctx.shade_at::<W>(p, n, &self.at_attributes(&a));
        [c.r, c.g, c.b]
    }
}

/// Phong shading of an object whose textures read both of the mesh's coordinate sets
/// (glTF's `texCoord` 0 and 1): [`PhongMapped`] plus the second set's coordinates,
/// interpolated per pixel, and its footprint from its own [`UvGradient`] (module docs).
pub struct PhongTwoSets<'a, R> {
    /// What [`PhongMapped`] holds.
    pub mapped: PhongMapped<'a, R>,
}

/// A vertex for [`PhongTwoSets`]: [`MappedVertex`]'s and the second set's coordinates.
#[derive(Clone, Copy, Debug)]
pub struct TwoSetVertex {
    /// Position, normal, first set, clip w, colour and tangent.
    pub mapped: MappedVertex,
    /// Texture coordinates of the second set.
    pub uv1: Vec2,
}

impl<R> PhongTwoSets<'_, R> {
    /// Where the pixels at barycentrics `b` sample (both sets), and their vertex alpha.
    #[inline(always)]
    fn at<L: Lane>(&self, face: &[UvGradient; 2], c: &[TwoSetVertex; 3], b: [L; 3]) -> (At<L>, L) {
        let (mut at, alpha) = self.mapped.at(&face[0], &c.map(|v| v.mapped), b);
        let [u1, v1, rho2] = self.second(&face[1], c, b);
        at.coords.uv[1] = [u1, v1];
        at.coords.rho2[1] = rho2;
        (at, alpha)
    }

    /// The second set's (u, v) and footprint at barycentrics `b`.
    #[inline(always)]
    fn second<L: Lane>(&self, g: &UvGradient, c: &[TwoSetVertex; 3], b: [L; 3]) -> [L; 3] {
        let texels = self.mapped.textured.texels;
        let u = interpolate1(c.map(|v| v.uv1.x), b);
        let v = interpolate1(c.map(|v| v.uv1.y), b);
        let w = interpolate1(c.map(|v| v.mapped.base.w), b);
        [u, v, g.footprint(u * L::splat(texels.x), v * L::splat(texels.y), w)]
    }
}

impl<R: ReflectionModel> Shader for PhongTwoSets<'_, R> {
    type Vertex = TwoSetVertex;
    type Face = [UvGradient; 2];
    type Varying = TwoSetVertex;

    #[inline]
    fn vertex(&self, position: Vec3, normal: Vec3) -> TwoSetVertex {
        self.vertex_uv(position, normal, &VertexInput::default())
    }

    #[inline]
    fn vertex_uv(&self, position: Vec3, normal: Vec3, input: &VertexInput) -> TwoSetVertex {
        TwoSetVertex { mapped: self.mapped.vertex_uv(position, normal, input), uv1: input.uv1 }
    }

    #[inline]
    fn face(&self, c: [&TwoSetVertex; 3], front: bool) -> [UvGradient; 2] {
        let t = &self.mapped.textured;
        let first = self.mapped.face(c.map(|v| &v.mapped), front);
        let corners = c.map(|v| t.pixel_from_world * v.mapped.base.position.extend(1.0));
        [first, UvGradient::new(corners, c.map(|v| v.uv1 * t.texels))]
    }

    #[inline]
    fn varying(&self, v: &TwoSetVertex, front: bool) -> TwoSetVertex {
        TwoSetVertex { mapped: self.mapped.varying(&v.mapped, front), uv1: v.uv1 }
    }

    #[inline]
    fn blend(v: &[TwoSetVertex; 3], w: [f32; 3]) -> TwoSetVertex {
        TwoSetVertex {
            mapped: PhongMapped::<R>::blend(&v.map(|v| v.mapped), w),
            uv1: v[0].uv1 * w[0] + v[1].uv1 * w[1] + v[2].uv1 * w[2],
        }
    }

    #[inline]
    fn fragment(&self, face: &[UvGradient; 2], c: &[TwoSetVertex; 3], b: [f32; 3]) -> Rgb {
        let p = interpolate::<f32>(c.map(|v| v.mapped.base.position), b);
        let n = interpolate::<f32>(c.map(|v| v.mapped.base.normal), b);
        let (at, _) = self.at(face, c, b);
        self.mapped.textured.ctx.shade_at::<f32>(p, n, &at)
    }

    #[inline(always)]
    fn masks(&self) -> bool {
        self.mapped.textured.ctx.masks()
    }

    #[inline(always)]
    fn kept(&self, face: &[UvGradient; 2], c: &[TwoSetVertex; 3], b: [f32; 3]) -> bool {
        let (at, alpha) = self.at(face, c, b);
        self.mapped.textured.ctx.kept::<f32>(&at, alpha)
    }

    #[inline(always)]
    fn kept_lanes<W: Simd8>(&self, face: &[UvGradient; 2], c: &[TwoSetVertex; 3], b: [W; 3]) -> u32 {
        let (at, alpha) = self.at(face, c, b);
        self.mapped.textured.ctx.kept::<W>(&at, alpha).bitmask()
    }
}

impl<R: ReflectionModel> LaneShader for PhongTwoSets<'_, R> {
    type Attributes<W: Simd8> = [W; TWO_SET_ATTRIBUTES];

    #[inline(always)]
    fn attributes<W: Simd8>(
        &self,
        face: &[UvGradient; 2],
        c: &[TwoSetVertex; 3],
        b: [W; 3],
    ) -> [W; TWO_SET_ATTRIBUTES] {
        let first = self.mapped.attributes(&face[0], &c.map(|v| v.mapped), b);
        let [u1, v1, rho2] = self.second(&face[1], c, b);
        std::array::from_fn(|i| match i {
            i if i < MAPPED_ATTRIBUTES => first[i],
            17 => u1,
            18 => v1,
            _ => rho2,
        })
    }

    #[inline(always)]
    fn shade_lanes<W: Simd8>(&self, a: [W; TWO_SET_ATTRIBUTES]) -> [W; 3] {
        let p = Vec3s { x: a[0], y: a[1], z: a[2] };
        let n = Vec3s { x: a[3], y: a[4], z: a[5] };
        let first: [W; MAPPED_ATTRIBUTES] = std::array::from_fn(|i| a[i]);
        let mut at = self.mapped.at_attributes(&first);
        at.coords.uv[1] = [a[17], a[18]];
        at.coords.rho2[1] = a[19];
        let c = self.mapped.textured.ctx.shade_at::<W>(p, n, &at);
        [c.r, c.g, c.b]
    }
}
