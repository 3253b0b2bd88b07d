//! Shading models: when is the reflection model evaluated?
//!
//! | model | evaluated | interpolated across the triangle |
//! |---|---|---|
//! | [`Flat`] | once per triangle, face normal at the centroid | nothing (one colour) |
//! | [`Gouraud`] | once per vertex, vertex normal | the vertex colours |
//! | [`Phong`](PhongShading) | once per pixel | position and normal (renormalized) |
//!
//! Each is a [`Shader`]: a vertex stage, a per-triangle stage, and a fragment stage, with
//! associated types for what flows between them. The rasterizer is generic over `Shader`,
//! so each (shading model, reflection model) pair gets its own monomorphized pixel loop.
//! Interpolation uses perspective-correct barycentric coordinates.
//!
//! Each shader is generic over the reflection model and evaluates it through
//! [`ReflectionModel::shade`], the lighting crate's one code, over [`Lane`]s: one point at a
//! time (`f32`) or, where the model asks for it ([`ReflectionModel::BATCHED`]), eight at a
//! time (`F32x8`: eight triangles for flat shading, eight vertices for Gouraud, eight
//! pixels for Phong, through [`LaneShader`]). Both are the same code, so they give the same
//! colours, bit for bit.
//!
//! Shadows: each light's visibility V ([`crate::shadow`]) is evaluated where the reflection
//! model is, so it follows the shading model: per pixel for Phong shading, per vertex for
//! Gouraud (a shadow's edge is interpolated across the triangles, as the colours are), and
//! once per triangle at the centroid for flat shading (a triangle is lit or shadowed as a
//! whole, as its colour is one).
//!
//! Two-sided lighting: when the camera sees a triangle's back, the normal is flipped before
//! lighting, so back faces are lit as the side they are.

mod flat;
mod gouraud;
mod masked;
mod phong;

pub use flat::FlatFace;
pub use flat::{Flat, FlatPlain};
pub use gouraud::GouraudColor;
pub use gouraud::{Gouraud, VertexColors};
pub use masked::{draw_masked, Masked};
pub use phong::{
    MappedVertex, PhongMapped, PhongShading, PhongTextured, PhongTwoSets, PositionNormal, TexturedVertex,
    TwoSetVertex, UvGradient,
};

use crate::shadow::ShadowMaps;
use crate::simd::{Lane, Simd8, Vector, LANES};
use glam::{Mat4, Vec2, Vec3, Vec4};
use illume_lighting::texture::{Maps, TexCoords};
use illume_lighting::{Light, Material, ReflectionModel, Rgb, Surface};
use illume_scene::{Mesh, Object, ShadingModel};

/// What a shader needs of the object and the scene: one per draw.
#[derive(Clone, Copy)]
pub struct ShadeContext<'a, R> {
    /// The reflection model.
    pub model: &'a R,
    /// The object's material.
    pub material: &'a Material,
    /// World-space lights.
    pub lights: &'a [Light],
    /// S_ambient.
    pub ambient: Rgb,
    /// Eye position, world space.
    pub eye: Vec3,
    /// Whether the object's transform mirrors (its triangles' winding is reversed).
    pub mirroring: bool,
    /// The lights' shadow maps, where the object receives shadows; `None`: unshadowed.
    pub shadows: Option<&'a ShadowMaps>,
    /// The object's textures, if it has any or its mesh has vertex colours: the material is
    /// then sampled where the shading model evaluates the reflection model
    /// ([`ShadeContext::shade_at`]).
    pub maps: Option<&'a Maps>,
    /// Whether the mesh's vertex colours tint the base colour ([`At::color`]).
    pub vertex_colors: bool,
    /// Whether a normal map is applied with the mesh's tangents ([`At::tangent`]).
    pub tangents: bool,
    /// Whether a texture reads the mesh's second coordinate set (`Mesh::uvs1`), which the
    /// mesh has: Phong shading then interpolates both sets ([`PhongTwoSets`]).
    pub second_set: bool,
}

/// Where a textured material is sampled, per lane: texture coordinates and footprints (of
/// the mesh's two sets), and the interpolated vertex colour and tangent where the object
/// has them.
#[derive(Clone, Copy)]
pub struct At<L: Lane> {
    /// Texture coordinates (u, v) of each set and their squared footprints in texels of
    /// [`Maps::texels`] (0: the base level); each texture reads its own set through its
    /// transform ([`Maps::coords`]).
    pub coords: TexCoords<L>,
    /// The vertex colour (linear RGB), multiplying the base colour.
    pub color: Option<Rgb<L>>,
    /// World tangent (any length) and bitangent sign, for the normal map.
    pub tangent: Option<(L::Vec3, L)>,
}

impl<L: Lane> At<L> {
    /// Coordinates `uv` with footprint `rho2` (in both sets: a mesh with one), no vertex
    /// colour, no tangent.
    #[inline(always)]
    pub fn uv(uv: [L; 2], rho2: L) -> At<L> {
        At { coords: TexCoords::one(uv, rho2), color: None, tangent: None }
    }

    /// The sampling point of `L::N` vertices (or centroids) `input(k)`, at the base level
    /// (ρ² = 0), with their colour where `vertex_colors` and their tangent where
    /// `tangents`; and their vertex alpha. What flat and Gouraud shading sample at.
    #[inline(always)]
    pub fn of_inputs(
        vertex_colors: bool,
        tangents: bool,
        input: impl Fn(usize) -> VertexInput,
    ) -> (At<L>, L) {
        let uv = [L::from_fn(|k| input(k).uv.x), L::from_fn(|k| input(k).uv.y)];
        let uv1 = [L::from_fn(|k| input(k).uv1.x), L::from_fn(|k| input(k).uv1.y)];
        let color = vertex_colors.then(|| Rgb {
            r: L::from_fn(|k| input(k).color.x),
            g: L::from_fn(|k| input(k).color.y),
            b: L::from_fn(|k| input(k).color.z),
        });
        let tangent = tangents
            .then(|| (L::Vec3::from_fn(|k| input(k).tangent.truncate()), L::from_fn(|k| input(k).tangent.w)));
        let coords = TexCoords { uv: [uv, uv1], rho2: [L::splat(0.0); 2] };
        (At { coords, color, tangent }, L::from_fn(|k| input(k).color.w))
    }
}

/// What the vertex stage gives a shader beside position and normal: the vertex's texture
/// coordinates of both sets (zero where the mesh has none; the second set is the first
/// where the mesh has one set), colour (linear RGBA; white where none) and
/// world tangent (xyz, not normalized; w the bitangent sign, already flipped for a
/// mirroring transform; zero where none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VertexInput {
    /// Texture coordinates (`Mesh::uvs`).
    pub uv: Vec2,
    /// Texture coordinates of the second set (`Mesh::uvs1`, else `uv`).
    pub uv1: Vec2,
    /// Linear RGBA.
    pub color: Vec4,
    /// World tangent and bitangent sign.
    pub tangent: Vec4,
}

impl Default for VertexInput {
    fn default() -> VertexInput {
        VertexInput { uv: Vec2::ZERO, uv1: Vec2::ZERO, color: Vec4::ONE, tangent: Vec4::ZERO }
    }
}

impl VertexInput {
    /// Texture coordinates `uv` (both sets), white, no tangent.
    pub fn from_uv(uv: Vec2) -> VertexInput {
        VertexInput { uv, uv1: uv, ..VertexInput::default() }
    }
}

impl<'a, R> ShadeContext<'a, R> {
    /// The context of an untextured, unmirrored object of `material` under `model`,
    /// `lights` and `ambient`, seen from `eye`: no shadows, maps, vertex colours or tangents.
    pub fn plain(model: &'a R, material: &'a Material, lights: &'a [Light], ambient: Rgb, eye: Vec3) -> Self {
        ShadeContext {
            model,
            material,
            lights,
            ambient,
            eye,
            mirroring: false,
            shadows: None,
            maps: None,
            vertex_colors: false,
            tangents: false,
            second_set: false,
        }
    }

    /// The context of `object` drawn with `mesh` (its own, or its triangles sorted) under
    /// `model`, `lights` and `ambient`, seen from `eye`: its maps where it has textures, a
    /// mask, blending or vertex colours (else the untextured shaders draw it, unchanged),
    /// and its tangents where it has a normal map.
    pub fn of_object(
        model: &'a R,
        object: &'a Object,
        mesh: &Mesh,
        lights: &'a [Light],
        ambient: Rgb,
        eye: Vec3,
        shadows: Option<&'a ShadowMaps>,
    ) -> ShadeContext<'a, R> {
        let vertex_colors = mesh.colors.is_some();
        ShadeContext {
            mirroring: object.transform.is_mirroring(),
            shadows,
            maps: (!object.maps.is_empty() || vertex_colors).then_some(&object.maps),
            vertex_colors,
            tangents: object.maps.normal.is_some() && mesh.tangents.is_some(),
            second_set: object.maps.coords.uses_second_set() && mesh.uvs1.is_some(),
            ..ShadeContext::plain(model, &object.material, lights, ambient, eye)
        }
    }
}

/// What draws with the shader [`with_object_shader`] picks for an object.
pub trait UseShader: Sized {
    /// Draws with `shader`.
    fn with<S: Shader>(self, shader: &S);

    /// Draws with `shader`, which may be drawn through packed lanes
    /// ([`pipeline::draw_lanes`](crate::pipeline::draw_lanes)); by default as
    /// [`UseShader::with`].
    fn with_lanes<S: LaneShader>(self, shader: &S) {
        self.with(shader)
    }
}

/// Calls `use_shader` with the shader that draws an object of shading model `shading` with
/// `ctx`, into a target of `width × height` samples seen through `clip_from_world`: the one
/// place it is chosen, so the colour pass and the passes that need its alpha mask (shadow
/// maps, the G-buffer: [`draw_masked`]) agree. Phong shading of an object with maps samples
/// them per pixel at the level of the pixel's footprint ([`PhongTextured`]; [`PhongMapped`]
/// where vertex colours or a normal map's tangents are interpolated too); `with_lanes` is
/// called where the model is [batched](ReflectionModel::BATCHED) under Phong shading.
/// `two_sided`: Gouraud lights the back side too (no back-face culling).
pub fn with_object_shader<R: ReflectionModel>(
    ctx: ShadeContext<R>,
    shading: ShadingModel,
    two_sided: bool,
    clip_from_world: Mat4,
    (width, height): (i32, i32),
    use_shader: impl UseShader,
) {
    if let (ShadingModel::Phong, Some(maps)) = (shading, ctx.maps) {
        let (tw, th) = maps.texels().unwrap_or((1, 1));
        let texels = Vec2::new(tw as f32, th as f32);
        let mapped = ctx.vertex_colors || ctx.tangents;
        let second_set = ctx.second_set;
        let shader = PhongTextured::new(ctx, clip_from_world, width, height, texels);
        if second_set {
            let shader = PhongTwoSets { mapped: PhongMapped { textured: shader } };
            match R::BATCHED {
                true => use_shader.with_lanes(&shader),
                false => use_shader.with(&shader),
            }
            return;
        }
        match (mapped, R::BATCHED) {
            (false, true) => use_shader.with_lanes(&shader),
            (false, false) => use_shader.with(&shader),
            (true, true) => use_shader.with_lanes(&PhongMapped { textured: shader }),
            (true, false) => use_shader.with(&PhongMapped { textured: shader }),
        }
        return;
    }
    match shading {
        ShadingModel::Flat if ctx.maps.is_none() => use_shader.with(&FlatPlain { ctx }),
        ShadingModel::Flat => use_shader.with(&Flat { ctx }),
        ShadingModel::Gouraud => use_shader.with(&Gouraud { ctx, two_sided }),
        ShadingModel::Phong if R::BATCHED => use_shader.with_lanes(&PhongShading { ctx }),
        ShadingModel::Phong => use_shader.with(&PhongShading { ctx }),
    }
}

impl<R: ReflectionModel> ShadeContext<'_, R> {
    /// The reflection model at world-space points with normals `normal` (any length), one
    /// per lane.
    #[inline(always)]
    pub fn shade<L: Lane>(&self, position: L::Vec3, normal: L::Vec3) -> Rgb<L> {
        let surface = Surface::seen_from(position, normal, self.eye);
        self.emitted(self.lit(&Material::uniform(self.material), &surface))
    }

    /// `c` with the material's uniform emission added after lighting (unshadowed); most
    /// materials emit nothing.
    #[inline(always)]
    fn emitted<L: Lane>(&self, c: Rgb<L>) -> Rgb<L> {
        if !R::EMITS || self.material.emission == Rgb::BLACK {
            c
        } else {
            c + Rgb::uniform(self.material.emission)
        }
    }

    /// [`ShadeContext::shade`] with the material sampled from the object's textures at `at`
    /// (texture coordinates, footprint in texels of level 0 per pixel, 0 for the base level:
    /// [`illume_lighting::texture`]; vertex colour; tangent for the normal map), the
    /// emission added after lighting; without maps, `shade`.
    #[inline(always)]
    pub fn shade_at<L: Lane>(&self, position: L::Vec3, normal: L::Vec3, at: &At<L>) -> Rgb<L> {
        let Some(maps) = self.maps else { return self.shade(position, normal) };
        let normal = match at.tangent {
            Some((t, sign)) => maps.normal(normal, t, sign, &at.coords),
            None => normal,
        };
        let surface = Surface::seen_from(position, normal, self.eye);
        let mut material = Material::uniform(self.material);
        maps.apply(&mut material, &at.coords, at.color);
        let c = self.lit(&material, &surface);
        if R::EMITS {
            c + material.emission
        } else {
            c
        }
    }

    /// [`ShadeContext::shade_at`] of both sides of the points, bit for bit: with `normal`
    /// at `front` and with `−normal` at `back` (`at` with the tangent frame turned over).
    /// Without maps and shadows each light's direct term is evaluated once for both
    /// ([`ReflectionModel::shade_sides`]); otherwise `shade_at` twice.
    #[inline(always)]
    pub fn shade_sides_at<L: Lane>(
        &self,
        position: L::Vec3,
        normal: L::Vec3,
        front: &At<L>,
        back: &At<L>,
    ) -> (Rgb<L>, Rgb<L>) {
        if self.maps.is_some() || self.shadows.is_some() {
            return (self.shade_at(position, normal, front), self.shade_at(position, -normal, back));
        }
        // What `shade` builds for each side.
        let f = Surface::seen_from(position, normal, self.eye);
        let b = Surface::seen_from(position, -normal, self.eye);
        let material = Material::uniform(self.material);
        let (cf, cb) = self.model.shade_sides(&material, &f, &b, self.lights, self.ambient);
        (self.emitted(cf), self.emitted(cb))
    }

    /// Whether the object's material masks by alpha (glTF `alphaMode: MASK`).
    #[inline(always)]
    pub fn masks(&self) -> bool {
        self.maps.is_some_and(|m| m.mask.is_some())
    }

    /// Whether the object's alpha blends per point (glTF `alphaMode: BLEND`, MTL `map_d`).
    #[inline(always)]
    pub fn blends(&self) -> bool {
        self.maps.is_some_and(|m| m.blend)
    }

    /// The alpha at `at` with vertex alpha `alpha` ([`Maps::alpha`]; 1 without maps).
    #[inline(always)]
    pub fn alpha<L: Lane>(&self, at: &At<L>, alpha: L) -> L {
        match self.maps {
            Some(maps) => maps.alpha(&at.coords, alpha),
            None => L::splat(1.0),
        }
    }

    /// Which lanes are kept by the mask at `at` with vertex alpha `alpha` (all without one).
    #[inline(always)]
    pub fn kept<L: Lane>(&self, at: &At<L>, alpha: L) -> L::Mask {
        match self.maps {
            Some(maps) => maps.kept(&at.coords, alpha),
            None => L::all_set(),
        }
    }

    /// The shading normal at `at` (the normal map applied where there is one and a
    /// tangent): what the shading-normal AOV shows.
    #[inline(always)]
    pub fn shading_normal<L: Lane>(&self, normal: L::Vec3, at: &At<L>) -> L::Vec3 {
        match (self.maps, at.tangent) {
            (Some(maps), Some((t, sign))) => maps.normal(normal, t, sign, &at.coords),
            _ => normal,
        }
    }

    /// The reflection model under the lights, with the shadow maps' visibility where the
    /// object receives shadows (two monomorphized paths; the unshadowed one has no factor).
    #[inline(always)]
    fn lit<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>) -> Rgb<L> {
        match self.shadows {
            None => self.model.shade(material, surface, self.lights, self.ambient),
            Some(maps) => self.model.shade_visible(material, surface, self.lights, self.ambient, maps),
        }
    }
}

/// The face normal `(p1 − p0) × (p2 − p0)` of a triangle, unnormalized, out of its front
/// side: the counter-clockwise normal, reversed where the object's transform mirrors (which
/// reverses the winding). Flat shading, the normal AOV and the G-buffer all take it from here.
#[inline]
pub fn face_normal(p: [Vec3; 3], mirroring: bool) -> Vec3 {
    let cross = (p[1] - p[0]).cross(p[2] - p[0]);
    if mirroring {
        -cross
    } else {
        cross
    }
}

/// One shading model's stages.
pub trait Shader: Sync {
    /// The vertex stage's output for one mesh vertex (beside its clip position).
    type Vertex: Copy + Send + Sync + 'static;
    /// Constant over a triangle.
    type Face: Copy + Send + Sync + 'static;
    /// Interpolated across a triangle.
    type Varying: Copy + Send + Sync + 'static;

    /// The vertex stage, from the world-space position and unit (or zero) world normal.
    fn vertex(&self, world_position: Vec3, world_normal: Vec3) -> Self::Vertex;

    /// The vertex stage with the vertex's texture coordinates, colour and tangent
    /// ([`VertexInput`]); what the pipeline calls. The default ignores them.
    #[inline]
    fn vertex_uv(&self, world_position: Vec3, world_normal: Vec3, _input: &VertexInput) -> Self::Vertex {
        self.vertex(world_position, world_normal)
    }

    /// Whether the vertex stage should hand vertices to [`Shader::vertices`],
    /// [`LANES`](crate::simd::LANES) at a time (worth it where `vertex` is expensive).
    const VERTEX_BATCHED: bool = false;

    /// The vertex stage for [`LANES`](crate::simd::LANES) vertices at once, on lanes `W`
    /// (the instruction set the pipeline runs on, [`Simd`](crate::simd::Simd)); a short
    /// last group repeats its last vertex. Must give what [`Shader::vertex`] gives for each,
    /// bit for bit; the default calls it. An implementation is `#[inline(always)]`, so that
    /// it is compiled for `W`'s instruction set where the pipeline calls it.
    #[inline(always)]
    fn vertices<W: Simd8>(
        &self,
        world_positions: [Vec3; crate::simd::LANES],
        world_normals: [Vec3; crate::simd::LANES],
    ) -> [Self::Vertex; crate::simd::LANES] {
        std::array::from_fn(|k| self.vertex(world_positions[k], world_normals[k]))
    }

    /// [`Shader::vertices`] with the vertices' [`VertexInput`]s, as [`Shader::vertex_uv`];
    /// the default ignores them.
    #[inline(always)]
    fn vertices_uv<W: Simd8>(
        &self,
        world_positions: [Vec3; LANES],
        world_normals: [Vec3; LANES],
        _inputs: [VertexInput; LANES],
    ) -> [Self::Vertex; LANES] {
        self.vertices::<W>(world_positions, world_normals)
    }

    /// The per-triangle stage; `front` tells whether the camera sees the front side.
    fn face(&self, corners: [&Self::Vertex; 3], front: bool) -> Self::Face;

    /// Whether triangle setup should compute faces [`LANES`](crate::simd::LANES) at a time
    /// through [`Shader::faces`] (worth it where `face` is expensive).
    const FACE_BATCHED: bool = false;

    /// The per-triangle stage for [`LANES`](crate::simd::LANES) triangles at once, on lanes
    /// `W` (as [`Shader::vertices`]). Must give what [`Shader::face`] gives for each, bit
    /// for bit; the default calls it.
    #[inline(always)]
    fn faces<W: Simd8>(
        &self,
        corners: [[&Self::Vertex; 3]; crate::simd::LANES],
        front: [bool; crate::simd::LANES],
    ) -> [Self::Face; crate::simd::LANES] {
        std::array::from_fn(|k| self.face(corners[k], front[k]))
    }

    /// What one corner contributes to the interpolation.
    fn varying(&self, vertex: &Self::Vertex, front: bool) -> Self::Varying;

    /// A weighted combination of three varyings (weights sum to 1); used for clipped corners
    /// and for interpolation.
    fn blend(v: &[Self::Varying; 3], w: [f32; 3]) -> Self::Varying;

    /// The colour at a pixel with perspective-correct barycentric coordinates `b`.
    fn fragment(&self, face: &Self::Face, corners: &[Self::Varying; 3], b: [f32; 3]) -> Rgb;

    /// [`Shader::fragment`] for eight pixels of one triangle (red, green and blue lanes);
    /// must give what `fragment` gives for each lane, bit for bit. The default calls it per
    /// lane; a shader whose fragment is a few IEEE operations (Gouraud's blend of colours,
    /// flat's constant) computes all eight at once.
    #[inline(always)]
    fn fragment_lanes<W: Simd8>(&self, face: &Self::Face, corners: &[Self::Varying; 3], b: [W; 3]) -> [W; 3] {
        let b = b.map(|v| v.array());
        let c: [Rgb; LANES] =
            std::array::from_fn(|k| self.fragment(face, corners, [b[0][k], b[1][k], b[2][k]]));
        [
            W::new(std::array::from_fn(|k| c[k].r)),
            W::new(std::array::from_fn(|k| c[k].g)),
            W::new(std::array::from_fn(|k| c[k].b)),
        ]
    }

    /// Whether this draw may discard fragments ([`Shader::kept`]; glTF's `alphaMode:
    /// MASK`): checked once per span, so a draw that never discards pays nothing more.
    #[inline(always)]
    fn masks(&self) -> bool {
        false
    }

    /// Whether the fragment at `b` is drawn: asked (where [`Shader::masks`]) after the depth
    /// test and before the depth write, so that what lies behind a discarded fragment shows.
    #[inline(always)]
    fn kept(&self, _face: &Self::Face, _corners: &[Self::Varying; 3], _b: [f32; 3]) -> bool {
        true
    }

    /// [`Shader::kept`] for eight pixels, as a bit mask (bit k: lane k kept); must give
    /// what `kept` gives for each lane. The default calls it.
    #[inline(always)]
    fn kept_lanes<W: Simd8>(&self, face: &Self::Face, corners: &[Self::Varying; 3], b: [W; 3]) -> u32 {
        let b = b.map(|v| v.array());
        (0..LANES)
            .filter(|&k| self.kept(face, corners, [b[0][k], b[1][k], b[2][k]]))
            .fold(0, |m, k| m | 1 << k)
    }

    /// Whether this draw blends each fragment with its own alpha ([`Shader::alpha`]; glTF's
    /// `alphaMode: BLEND`, MTL's `map_d`): checked once per draw, so a draw that does not
    /// (every opaque one) computes no alpha.
    #[inline(always)]
    fn blends(&self) -> bool {
        false
    }

    /// The fragment's alpha at `b` (where [`Shader::blends`]), asked after the depth test:
    /// the draw's opacity times it blends the fragment, `α·C + (1 − α)·C_dst`.
    #[inline(always)]
    fn alpha(&self, _face: &Self::Face, _corners: &[Self::Varying; 3], _b: [f32; 3]) -> f32 {
        1.0
    }

    /// [`Shader::alpha`] for eight pixels; must give what `alpha` gives for each lane. The
    /// default calls it.
    #[inline(always)]
    fn alpha_lanes<W: Simd8>(&self, face: &Self::Face, corners: &[Self::Varying; 3], b: [W; 3]) -> W {
        let b = b.map(|v| v.array());
        W::new(std::array::from_fn(|k| self.alpha(face, corners, [b[0][k], b[1][k], b[2][k]])))
    }
}

/// Floats per pixel that [`PhongShading`] interpolates (position and normal).
pub const ATTRIBUTES: usize = 6;

/// Floats per pixel that [`PhongTextured`] interpolates (position, normal, texture
/// coordinates and the texture footprint ρ²).
pub const TEXTURED_ATTRIBUTES: usize = 9;

/// Floats per pixel that [`PhongMapped`] interpolates (those of [`PhongTextured`], the
/// vertex colour RGBA and the tangent with its sign).
pub const MAPPED_ATTRIBUTES: usize = 17;

/// Floats per pixel that [`PhongTwoSets`] interpolates (those of [`PhongMapped`], the
/// second set's texture coordinates and footprint).
pub const TWO_SET_ATTRIBUTES: usize = 20;

/// A [`LaneShader`]'s attributes for eight pixels, `[W; N]` for N floats per pixel: how
/// the rasterizer keeps them per lane while it packs pixels into full lanes.
pub trait Attributes: Copy + Send + Sync {
    /// The lane type.
    type Lane: Simd8;
    /// All zero.
    fn empty() -> Self;
    /// Lane `k` of `src` into lane `slot` of `self`.
    fn copy_lane(&mut self, slot: usize, src: &Self, k: usize);
    /// Lanes `n..` repeat lane `n − 1` (n ≥ 1).
    fn repeat_last(&mut self, n: usize);
    /// Floats per pixel: the planes [`Attributes::store_lane`] writes.
    const FLOATS: usize;
    /// Lane `k` into sample `at` of `planes`: float `j` of the pixel at
    /// `planes[j·stride + at]`, for j < [`Attributes::FLOATS`].
    fn store_lane(&self, k: usize, planes: &mut [f32], stride: usize, at: usize);
    /// The lanes set in `mask` into the samples of `planes` (laid out as for
    /// [`Attributes::store_lane`]): lanes 0–3 to `at..at + 4`, lanes 4–7 to `at_hi..at_hi + 4`
    /// (`at + 4 ≤ at_hi`, `at_hi + 4 ≤ stride`); the other lanes' samples keep their values.
    fn store_lanes(&self, mask: Self::Lane, planes: &mut [f32], stride: usize, at: usize, at_hi: usize);
    /// Samples `at..at + 8` of `planes` (as [`Attributes::store_lane`] lays them out) into
    /// lanes 0–7.
    fn load(planes: &[f32], stride: usize, at: usize) -> Self;
}

/// Kept as the lanes themselves, each read and written lane by lane through its view as
/// eight floats: storing them as arrays of floats instead made copies of the whole set (up
/// to 640 bytes) per group of pixels, calls to `memmove` in a profile.
impl<W: Simd8, const N: usize> Attributes for [W; N] {
    type Lane = W;

    #[inline(always)]
    fn empty() -> Self {
        [W::splat(0.0); N]
    }

    #[inline(always)]
    fn copy_lane(&mut self, slot: usize, src: &Self, k: usize) {
        for (d, s) in self.iter_mut().zip(src) {
            d.as_array_mut()[slot] = s.as_array()[k];
        }
    }

    #[inline(always)]
    fn repeat_last(&mut self, n: usize) {
        for a in self {
            let a = a.as_array_mut();
            let last = a[n - 1];
            a[n..].fill(last);
        }
    }

    const FLOATS: usize = N;

    #[inline(always)]
    fn store_lane(&self, k: usize, planes: &mut [f32], stride: usize, at: usize) {
        for (j, a) in self.iter().enumerate() {
            planes[j * stride + at] = a.as_array()[k];
        }
    }

    #[inline(always)]
    fn store_lanes(&self, mask: W, planes: &mut [f32], stride: usize, at: usize, at_hi: usize) {
        for (j, a) in self.iter().enumerate() {
            let (first, second) = planes[j * stride..(j + 1) * stride].split_at_mut(at_hi);
            let (lo, hi) = (&mut first[at..at + 4], &mut second[..4]);
            let old = W::new([lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]]);
            let new = W::select(mask, *a, old).array();
            lo.copy_from_slice(&new[..4]);
            hi.copy_from_slice(&new[4..]);
        }
    }

    #[inline(always)]
    fn load(planes: &[f32], stride: usize, at: usize) -> Self {
        // Element by element (no closure of array::from_fn, which could be left out of the
        // AVX2 function).
        let mut out = [W::splat(0.0); N];
        for (j, o) in out.iter_mut().enumerate() {
            let mut v = [0.0; LANES];
            v.copy_from_slice(&planes[j * stride + at..j * stride + at + LANES]);
            *o = W::new(v);
        }
        out
    }
}

/// A shader whose fragment stage works on lanes of interpolated attributes, for
/// [`pipeline::draw_lanes`](crate::pipeline::draw_lanes): the rasterizer interpolates the
/// shader's [`Attributes`] (N floats per pixel) eight pixels at a time, packs the pixels
/// that pass the depth test (from any number of triangles) into full lanes, and shades them
/// eight at a time, on whichever lane type ([`Simd8`]) the CPU runs fastest.
pub trait LaneShader: Shader {
    /// What is interpolated per pixel: `[W; N]`.
    type Attributes<W: Simd8>: Attributes<Lane = W>;

    /// The attributes at eight pixels of one triangle with perspective-correct barycentric
    /// coordinates `b`: per lane, bit for bit, what [`Shader::fragment`] interpolates.
    fn attributes<W: Simd8>(
        &self,
        face: &Self::Face,
        corners: &[Self::Varying; 3],
        b: [W; 3],
    ) -> Self::Attributes<W>;

    /// The colours of eight pixels from their attributes: per lane, bit for bit, what
    /// [`Shader::fragment`] gives.
    fn shade_lanes<W: Simd8>(&self, attributes: Self::Attributes<W>) -> [W; 3];
}

/// `Σ w_i v_i` for three vectors.
#[inline]
pub(crate) fn blend3(v: [Vec3; 3], w: [f32; 3]) -> Vec3 {
    v[0] * w[0] + v[1] * w[1] + v[2] * w[2]
}

/// `Σ w_i c_i` for three colours, per lane (one pixel, or eight with the same bits each).
#[inline(always)]
pub(crate) fn blend_rgb<L: Lane>(c: [Rgb<L>; 3], w: [L; 3]) -> Rgb<L> {
    c[0] * w[0] + c[1] * w[1] + c[2] * w[2]
}
