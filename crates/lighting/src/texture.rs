//! Textures: images that give material inputs (base colour, metallic and roughness,
//! specular colour, normal, emission, occlusion, alpha) per surface point.
//!
//! ```text
//! texel space   x = u·W − ½,  y = (1 − v)·H − ½        (v up, OBJ's convention; row 0 on top)
//! bilinear      c = (1−f_y)·((1−f_x)·t[x0,y0] + f_x·t[x1,y0]) + f_y·((1−f_x)·t[x0,y1] + f_x·t[x1,y1])
//! level         λ = ½·log₂ max(|∂(uW, vH)/∂x|², |∂(uW, vH)/∂y|²)    (screen-space derivatives)
//! trilinear     c = (1 − f)·c_⌊λ⌋ + f·c_⌊λ⌋₊₁,  f = λ − ⌊λ⌋
//! ```
//!
//! A [`Texture`] holds linear RGBA texels (colour images are decoded from sRGB once, when
//! loaded) and their mip chain, each level half the size of the one above (rounded down,
//! at least 1) by a 2×2 box filter in linear light. Its [`Sampler`] says how coordinates
//! outside [0, 1] wrap (repeat, clamp to the edge, mirrored repeat, per axis) and how texels
//! are filtered: `mag` where the texture is magnified (λ ≤ 0, level 0), `min` and `mip`
//! where it is minified, as glTF's samplers (and OpenGL's) say: a minification filter
//! without mipmaps samples level 0 only, `NEAREST_MIPMAP_*` the nearest level,
//! `*_MIPMAP_LINEAR` blends the two nearest levels (trilinear with a linear `min`).
//!
//! The renderer hands [`Texture::sample`] the squared footprint `ρ² = max(...)` above, in
//! texels of level 0; the level λ = ½·log₂ ρ² is taken per point. Sampling is scalar per
//! point; [`Texture::sample_lanes`] runs it lane by lane, so eight points give the bits of
//! eight single ones. Every function is total: NaN or infinite coordinates sample a texel
//! of the image, never outside it.
//!
//! Each texture of [`Maps`] reads one of the mesh's two coordinate sets through its own
//! affine transform ([`TexCoord`]: glTF's `texCoord` and `KHR_texture_transform`), applied
//! per point when it is sampled:
//!
//! ```text
//! uv' = A·uv + o                          (the set the texture reads)
//! ρ'² = σ_max(A)²·ρ²                      (σ_max: A's largest singular value)
//! ```
//!
//! The footprint follows the transform by A's largest stretch: exact where A is a
//! rotation times a uniform scale (what files use), an upper bound otherwise (a
//! non-uniform scale picks the level of its larger axis: blurrier, never aliased).

use crate::{Material, Rgb};
use illume_lane::{Lane, Vector};
use std::sync::Arc;

/// A material's textures: what of the lecture's M varies over the surface, and how.
///
/// Every texture is sampled where the shading model evaluates the reflection model, each at
/// its own coordinates ([`Maps::coords`]: a set of the mesh and a transform); a tint t_v (the vertex colour, interpolated) multiplies the base
/// colour as a texture does. With C' = t·t_v (t the base-colour texture, 1 without):
///
/// | texture | channels | changes |
/// |---|---|---|
/// | `base_color` (sRGB) | RGB, A | `M_a·C'`, `M_d·C'`, `M_s + metal·(C' − 1)` (glTF's `M_s = 0.04·(1 − m) + C·m`, `metal = C·m`; 0 for a diffuse map, MTL's `map_Kd`); A: alpha for [`Mask`] |
/// | `metallic_roughness` (linear) | B metallic, G roughness | m = m_f·B, r = r_f·G, C = C_f·C': `M_a = C`, `M_d = C·(1 − m)`, `M_s = 0.04·(1 − m) + C·m`, p = [`shininess_from_roughness`](crate::material::shininess_from_roughness)(r), g from p (glTF's mapping at every point) |
/// | `specular` (sRGB) | RGB | `M_s·t` (MTL `map_Ks`) |
/// | `normal` (linear) | RGB | the shading normal ([`Maps::normal`]) |
/// | `emissive` (sRGB) | RGB | the material's emission times t |
/// | `occlusion` (linear) | R | `M_a·(1 + s·(R − 1))`: the ambient term only |
/// | `dissolve` (linear) | A | alpha for [`Maps::blend`] (MTL `map_d`) |
///
/// The alpha at a point ([`Maps::alpha`]) is `a_f·A_t·A_v·A_d`: the mask's factor (1
/// without a mask; for a blended object the renderer multiplies its opacity in instead),
/// the base-colour texture's, the vertex's and the dissolve texture's A. A [`Mask`] keeps
/// the points where it reaches the cutoff; [`Maps::blend`] blends each point with it.
///
/// The footprint ρ² the renderer gives is in texels of the largest texture
/// ([`Maps::texels`]); each texture scales it by its own area, exact for textures of the same
/// aspect ratio (the usual case: one size, or powers of two of it).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Maps {
    /// The base colour (glTF `baseColorTexture`, sRGB decoded), if any.
    pub base_color: Option<Arc<Texture>>,
    /// The part of M_s that the base colour multiplies: glTF's `C·m` (linear RGB, ≥ 0).
    pub metal: Rgb,
    /// glTF's `metallicRoughnessTexture` with its material's factors.
    pub metallic_roughness: Option<MetallicRoughness>,
    /// A specular-colour texture (MTL `map_Ks`, sRGB): multiplies M_s.
    pub specular: Option<Arc<Texture>>,
    /// A tangent-space normal map.
    pub normal: Option<NormalMap>,
    /// An emission texture (sRGB): multiplies the material's emission.
    pub emissive: Option<Arc<Texture>>,
    /// An ambient-occlusion texture (its R channel) with its strength.
    pub occlusion: Option<Occlusion>,
    /// glTF's `alphaMode: MASK`: points whose alpha is below the cutoff are not drawn.
    pub mask: Option<Mask>,
    /// Per-point blending (glTF's `alphaMode: BLEND`, MTL's `map_d`): each point is blended
    /// over what lies behind with the object's opacity times [`Maps::alpha`] there, the
    /// object drawn with the transparent ones (sorted, no depth write).
    pub blend: bool,
    /// A dissolve texture (MTL `map_d`, linear): its A channel multiplies the alpha.
    pub dissolve: Option<Arc<Texture>>,
    /// The coordinates each texture reads (by default every one the mesh's first set,
    /// untransformed).
    pub coords: Coords,
}

/// The coordinates each texture slot of [`Maps`] reads: its set and transform.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Coords {
    /// For [`Maps::base_color`] (and the alpha a [`Mask`] tests).
    pub base_color: TexCoord,
    /// For [`Maps::metallic_roughness`].
    pub metallic_roughness: TexCoord,
    /// For [`Maps::specular`].
    pub specular: TexCoord,
    /// For [`Maps::normal`].
    pub normal: TexCoord,
    /// For [`Maps::emissive`].
    pub emissive: TexCoord,
    /// For [`Maps::occlusion`].
    pub occlusion: TexCoord,
}

impl Coords {
    /// Whether a slot reads the mesh's second set ([`TexCoord::set`] 1).
    pub fn uses_second_set(&self) -> bool {
        self.all().iter().any(|c| c.set() == 1)
    }

    fn all(&self) -> [TexCoord; 6] {
        [self.base_color, self.metallic_roughness, self.specular, self.normal, self.emissive, self.occlusion]
    }
}

/// Which of the mesh's two texture coordinate sets a texture reads (0: `Mesh::uvs`, 1:
/// `Mesh::uvs1`) and the affine transform applied to them when it is sampled,
/// `uv' = A·uv + o` in illume's convention (v up, as the mesh stores them); the footprint
/// ρ² is scaled by `σ_max(A)²` (module docs). [`TexCoord::from_gltf`] builds it from glTF's
/// `KHR_texture_transform`, with the sine and cosine of the rotation taken once, there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexCoord {
    second: bool,
    /// A's rows: `[a₀₀, a₀₁, a₁₀, a₁₁]`.
    matrix: [f32; 4],
    offset: [f32; 2],
    /// σ_max(A)².
    stretch: f32,
    identity: bool,
}

impl Default for TexCoord {
    fn default() -> TexCoord {
        TexCoord::IDENTITY
    }
}

impl TexCoord {
    /// The first set, untransformed.
    pub const IDENTITY: TexCoord = TexCoord {
        second: false,
        matrix: [1.0, 0.0, 0.0, 1.0],
        offset: [0.0; 2],
        stretch: 1.0,
        identity: true,
    };

    /// Set `set` (0 or 1; anything else reads 1) through `uv' = A·uv + o` with A's rows
    /// `matrix` and `offset` o, in illume's convention (v up).
    pub fn new(set: usize, matrix: [[f32; 2]; 2], offset: [f32; 2]) -> TexCoord {
        let [[a, b], [c, d]] = matrix;
        // σ_max² = (T + √(T² − 4D²))/2 with T = ‖A‖²_F and D = det A: the larger eigenvalue
        // of AᵀA.
        let t = a * a + b * b + c * c + d * d;
        let det = a * d - b * c;
        let stretch = 0.5 * (t + (t * t - 4.0 * det * det).max(0.0).sqrt());
        TexCoord {
            second: set != 0,
            matrix: [a, b, c, d],
            offset,
            stretch,
            identity: matrix == [[1.0, 0.0], [0.0, 1.0]] && offset == [0.0, 0.0],
        }
    }

    /// glTF's `KHR_texture_transform` on set `set`: in glTF's texture space (v down)
    /// `uv' = T·R·S·uv` with `R = [[cos r, sin r], [−sin r, cos r]]`, that is `u' = sx·cos r·u +
    /// sy·sin r·v + ox`, `v' = −sx·sin r·u + sy·cos r·v + oy`; converted here to illume's
    /// v-up coordinates (`v = 1 − v_glTF` on both sides): with glTF's matrix
    /// `[[a, b], [c, d]]` and offset `(ox, oy)`, `A = [[a, −b], [−c, d]]` and
    /// `o = (ox + b, 1 − oy − d)`.
    pub fn from_gltf(set: usize, offset: [f32; 2], rotation: f32, scale: [f32; 2]) -> TexCoord {
        let (sin, cos) = rotation.sin_cos();
        let [sx, sy] = scale;
        let (a, b, c, d) = (cos * sx, sin * sy, -sin * sx, cos * sy);
        TexCoord::new(set, [[a, -b], [-c, d]], [offset[0] + b, 1.0 - offset[1] - d])
    }

    /// The set read: 0 (`Mesh::uvs`) or 1 (`Mesh::uvs1`).
    pub fn set(&self) -> usize {
        usize::from(self.second)
    }

    /// A's rows.
    pub fn matrix(&self) -> [[f32; 2]; 2] {
        let [a, b, c, d] = self.matrix;
        [[a, b], [c, d]]
    }

    /// The offset o.
    pub fn offset(&self) -> [f32; 2] {
        self.offset
    }

    /// σ_max(A)², by which the footprint ρ² is scaled.
    pub fn stretch(&self) -> f32 {
        self.stretch
    }

    /// Whether the transform is the identity (the coordinates are read as they are).
    pub fn is_identity(&self) -> bool {
        self.identity
    }

    /// `A·uv + o`.
    #[inline]
    pub fn apply(&self, uv: [f32; 2]) -> [f32; 2] {
        self.lanes::<f32>(uv)
    }

    /// `A·uv + o` per lane.
    #[inline(always)]
    fn lanes<L: Lane>(&self, [u, v]: [L; 2]) -> [L; 2] {
        // Element by element: the closure of `array::map` can be left out of line, and out
        // of the AVX2 function (docs/performance.md).
        let m = &self.matrix;
        let [a, b, c, d] = [L::splat(m[0]), L::splat(m[1]), L::splat(m[2]), L::splat(m[3])];
        [a * u + b * v + L::splat(self.offset[0]), c * u + d * v + L::splat(self.offset[1])]
    }
}

/// Where a point samples its textures, per lane: its coordinates in the mesh's two sets
/// and their squared footprints ρ² (texels of [`Maps::texels`]; 0: the base level).
#[derive(Clone, Copy, Debug)]
pub struct TexCoords<L> {
    /// `uv[s]`: the coordinates (u, v) in set s.
    pub uv: [[L; 2]; 2],
    /// `rho2[s]`: the squared footprint of set s.
    pub rho2: [L; 2],
}

impl<L: Lane> TexCoords<L> {
    /// Coordinates `uv` with footprint `rho2` in both sets: a mesh with one set.
    #[inline(always)]
    pub fn one(uv: [L; 2], rho2: L) -> TexCoords<L> {
        TexCoords { uv: [uv, uv], rho2: [rho2, rho2] }
    }

    /// The coordinates and footprint that `c` reads.
    #[inline(always)]
    fn through(&self, c: &TexCoord) -> ([L; 2], L) {
        let (uv, rho2) = if c.second { (self.uv[1], self.rho2[1]) } else { (self.uv[0], self.rho2[0]) };
        if c.identity {
            (uv, rho2)
        } else {
            (c.lanes(uv), rho2 * L::splat(c.stretch))
        }
    }
}

/// glTF's metallic-roughness texture (B metallic, G roughness, linear) and the factors it
/// multiplies, from which the material is mapped again at every point ([`Maps`]).
#[derive(Clone, Debug, PartialEq)]
pub struct MetallicRoughness {
    /// The texture.
    pub texture: Arc<Texture>,
    /// The base colour factor C_f (linear RGB).
    pub base: Rgb,
    /// The metallic factor m_f in [0, 1].
    pub metallic: f32,
    /// The roughness factor r_f in [0, 1].
    pub roughness: f32,
}

/// A tangent-space normal map (linear RGB: `n_t = (2·rgb − 1)`, x and y scaled by `scale`).
#[derive(Clone, Debug, PartialEq)]
pub struct NormalMap {
    /// The texture.
    pub texture: Arc<Texture>,
    /// glTF's `normalTexture.scale`: multiplies the tangent-space x and y.
    pub scale: f32,
}

/// An ambient-occlusion texture: its R channel, blended in by `strength` (glTF
/// `occlusionTexture.strength`, in [0, 1]).
#[derive(Clone, Debug, PartialEq)]
pub struct Occlusion {
    /// The texture.
    pub texture: Arc<Texture>,
    /// 0 ignores the texture, 1 applies it fully.
    pub strength: f32,
}

/// glTF's `alphaMode: MASK`: a point is drawn where `alpha = a_f·A_t·A_v ≥ cutoff` (base
/// colour factor, base-colour texture and vertex alpha), else discarded before the depth
/// write.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mask {
    /// glTF's `alphaCutoff` (default 0.5).
    pub cutoff: f32,
    /// The base colour factor's alpha a_f.
    pub alpha: f32,
}

impl Maps {
    /// Whether there is nothing to sample (and nothing to discard or blend).
    pub fn is_empty(&self) -> bool {
        self.textures().next().is_none() && self.mask.is_none() && !self.blend
    }

    /// Every texture the maps hold.
    fn textures(&self) -> impl Iterator<Item = &Texture> {
        [
            self.base_color.as_deref(),
            self.metallic_roughness.as_ref().map(|m| &*m.texture),
            self.specular.as_deref(),
            self.normal.as_ref().map(|m| &*m.texture),
            self.emissive.as_deref(),
            self.occlusion.as_ref().map(|m| &*m.texture),
            self.dissolve.as_deref(),
        ]
        .into_iter()
        .flatten()
    }

    /// The size (width, height) of the largest texture's level 0: what the renderer's
    /// footprint is measured in; `None` without textures.
    pub fn texels(&self) -> Option<(usize, usize)> {
        self.textures().map(|t| t.size()).max_by_key(|&(w, h)| w * h)
    }

    /// `rho2` (in texels of [`Maps::texels`]) in texels of `t`.
    #[inline(always)]
    fn footprint<L: Lane>(&self, t: &Texture, rho2: L) -> L {
        let (w, h) = t.size();
        let (rw, rh) = self.texels().unwrap_or((w, h));
        rho2 * L::splat((w * h) as f32 / (rw * rh) as f32)
    }

    /// `t`'s colour where `at` reads it through `c` (its set and transform).
    #[inline(always)]
    fn sample<L: Lane>(&self, t: &Texture, c: &TexCoord, at: &TexCoords<L>) -> Rgb<L> {
        let (uv, rho2) = at.through(c);
        t.sample_lanes(uv[0], uv[1], self.footprint(t, rho2))
    }

    /// The material at texture coordinates `at` (each texture reads its own set through its
    /// transform, [`Maps::coords`]; footprints in texels of [`Maps::texels`], see
    /// [`Texture::sample`]) and the vertex colour `tint` (RGB), per lane: `material` as the
    /// textures change it (the table above).
    #[inline(always)]
    pub fn apply<L: Lane>(&self, material: &mut Material<L>, at: &TexCoords<L>, tint: Option<Rgb<L>>) {
        let coords = &self.coords;
        let base = self.base_color.as_ref().map(|t| self.sample(t, &coords.base_color, at));
        let c = match (base, tint) {
            (Some(t), Some(v)) => Some(t * v),
            (t, v) => t.or(v),
        };
        if let Some(mr) = &self.metallic_roughness {
            let s = self.sample(&mr.texture, &coords.metallic_roughness, at);
            let m = (L::splat(mr.metallic) * s.b).clamp(0.0, 1.0);
            let r = (L::splat(mr.roughness) * s.g).clamp(0.0, 1.0);
            let base = match c {
                Some(c) => Rgb::uniform(mr.base) * c,
                None => Rgb::uniform(mr.base),
            };
            let dielectric = L::splat(1.0) - m;
            material.ambient = base;
            material.diffuse = base * dielectric;
            material.specular = Rgb::splat_lanes(L::splat(0.04) * dielectric) + base * m;
            material.shininess = crate::material::shininess_from_roughness(r);
            material.glossiness = crate::material::glossiness_from_shininess(material.shininess);
        } else if let Some(t) = c {
            material.ambient *= t;
            material.diffuse *= t;
            material.specular += Rgb::uniform(self.metal) * (t - Rgb::uniform(Rgb::WHITE));
        }
        if let Some(t) = &self.specular {
            material.specular *= self.sample(t, &coords.specular, at);
        }
        if let Some(t) = &self.emissive {
            material.emission *= self.sample(t, &coords.emissive, at);
        }
        if let Some(o) = &self.occlusion {
            let ao = self.sample(&o.texture, &coords.occlusion, at).r;
            material.ambient *= L::splat(1.0) + L::splat(o.strength) * (ao - L::splat(1.0));
        }
    }

    /// The shading normal at `at` from the interpolated normal `n` (any length), tangent `t`
    /// (any length) and bitangent sign `sign` (glTF's `w`), per lane: with the unit normal
    /// n̂, the tangent made perpendicular to it `t̂ = normalize(t − n̂(n̂·t))` and the
    /// bitangent `b = sign·(n̂ × t̂)`, the map's `(x, y, z) = 2·rgb − 1` (x, y times the
    /// scale) gives `normalize(x·t̂ + y·b + z·n̂)`. Without a normal map, or where the tangent
    /// is zero or parallel to the normal, `n` itself.
    #[inline(always)]
    pub fn normal<L: Lane>(&self, n: L::Vec3, t: L::Vec3, sign: L, at: &TexCoords<L>) -> L::Vec3 {
        let Some(map) = &self.normal else { return n };
        let (n_hat, n_ok) = n.normalized();
        let (t_hat, t_ok) = (t - n_hat * n_hat.dot(t)).normalized();
        let b = cross::<L>(n_hat, t_hat) * sign;
        let c = self.sample(&map.texture, &self.coords.normal, at);
        let one = L::splat(1.0);
        let two = L::splat(2.0);
        let scale = L::splat(map.scale);
        let x = (c.r * two - one) * scale;
        let y = (c.g * two - one) * scale;
        let z = c.b * two - one;
        let (mapped, ok) = (t_hat * x + b * y + n_hat * z).normalized();
        L::Vec3::select(L::and(L::and(n_ok, t_ok), ok), mapped, n)
    }

    /// Whether each lane at `at` with the vertex alpha `vertex` is kept by the [`Mask`] (`alpha ≥ cutoff`); every lane is kept without a mask.
    #[inline(always)]
    pub fn kept<L: Lane>(&self, at: &TexCoords<L>, vertex: L) -> L::Mask {
        match self.mask {
            Some(mask) => self.alpha(at, vertex).ge(L::splat(mask.cutoff)),
            None => L::all_set(),
        }
    }

    /// The alpha `a_f·A_t·A_v·A_d` at `at` (the base colour's coordinates) with vertex alpha
    /// `vertex` (`a_f` = 1 without a mask, `A_t` = 1 without a base-colour texture, `A_d` = 1
    /// without a dissolve texture, which MTL gives: it reads the base colour's coordinates).
    #[inline(always)]
    pub fn alpha<L: Lane>(&self, at: &TexCoords<L>, vertex: L) -> L {
        let factor = self.mask.map_or(1.0, |m| m.alpha);
        let alpha = L::splat(factor) * vertex;
        let alpha = match &self.base_color {
            Some(t) => {
                let (uv, rho2) = at.through(&self.coords.base_color);
                alpha * t.sample_alpha_lanes(uv[0], uv[1], self.footprint(t, rho2))
            }
            None => alpha,
        };
        match &self.dissolve {
            Some(t) => {
                let (uv, rho2) = at.through(&self.coords.base_color);
                alpha * t.sample_alpha_lanes(uv[0], uv[1], self.footprint(t, rho2))
            }
            None => alpha,
        }
    }
}

/// `a × b` per lane.
#[inline(always)]
fn cross<L: Lane>(a: L::Vec3, b: L::Vec3) -> L::Vec3 {
    L::Vec3::new(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(), a.x() * b.y() - a.y() * b.x())
}

/// How a coordinate outside [0, 1] maps into the image (glTF's `wrapS` / `wrapT`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Wrap {
    /// The image repeats (`REPEAT`, glTF's default).
    #[default]
    Repeat,
    /// The edge texels extend (`CLAMP_TO_EDGE`).
    Clamp,
    /// The image repeats, every other copy mirrored (`MIRRORED_REPEAT`).
    Mirror,
}

/// How texels are combined within one level.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Filter {
    /// The texel the point falls in.
    Nearest,
    /// Bilinear: the four nearest texels, weighted by distance.
    #[default]
    Linear,
}

/// How a texture is read: wrap modes and filters (glTF's sampler; its defaults are
/// repeat, linear, and trilinear minification).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sampler {
    /// Wrap of u (glTF `wrapS`).
    pub wrap_u: Wrap,
    /// Wrap of v (glTF `wrapT`).
    pub wrap_v: Wrap,
    /// Filter where the texture is magnified (λ ≤ 0).
    pub mag: Filter,
    /// Filter within a level where it is minified (λ > 0).
    pub min: Filter,
    /// Between levels where minified: `None` reads level 0 only (no mipmaps), `Nearest` the
    /// nearest level, `Linear` blends the two nearest (trilinear with `min = Linear`).
    pub mip: Option<Filter>,
}

impl Default for Sampler {
    /// Repeat, bilinear magnification, trilinear minification.
    fn default() -> Sampler {
        Sampler {
            wrap_u: Wrap::Repeat,
            wrap_v: Wrap::Repeat,
            mag: Filter::Linear,
            min: Filter::Linear,
            mip: Some(Filter::Linear),
        }
    }
}

/// One level of a mip chain: `width × height` linear RGBA texels, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    width: usize,
    height: usize,
    texels: Vec<[f32; 4]>,
}

impl Level {
    /// Width in texels (≥ 1).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in texels (≥ 1).
    pub fn height(&self) -> usize {
        self.height
    }

    /// The texel at column `x`, row `y` (row 0 at the top).
    #[inline]
    pub fn texel(&self, x: usize, y: usize) -> [f32; 4] {
        self.texels[y * self.width + x]
    }

    /// The next level: half the size (rounded down, at least 1), each texel the mean of the
    /// (up to) 2×2 texels above it.
    fn half(&self) -> Level {
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut texels = Vec::with_capacity(w * h);
        for y in 0..h {
            for x in 0..w {
                let xs = [2 * x, (2 * x + 1).min(self.width - 1)];
                let ys = [2 * y, (2 * y + 1).min(self.height - 1)];
                let mut sum = [0.0f32; 4];
                for &yy in &ys {
                    for &xx in &xs {
                        let t = self.texel(xx, yy);
                        for c in 0..4 {
                            sum[c] += t[c];
                        }
                    }
                }
                texels.push(sum.map(|s| s * 0.25));
            }
        }
        Level { width: w, height: h, texels }
    }
}

/// A texture: its mip chain (linear RGBA) and its sampler.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    levels: Vec<Level>,
    /// How it is read.
    pub sampler: Sampler,
}

impl Texture {
    /// A texture from `width × height` linear RGBA texels (row 0 at the top) with its mip
    /// chain down to 1×1; `None` if the size is zero or does not match `texels`, or a texel
    /// is not finite.
    pub fn new(width: usize, height: usize, texels: Vec<[f32; 4]>, sampler: Sampler) -> Option<Texture> {
        if width == 0 || height == 0 || width.checked_mul(height) != Some(texels.len()) {
            return None;
        }
        if texels.iter().flatten().any(|c| !c.is_finite()) {
            return None;
        }
        let mut levels = vec![Level { width, height, texels }];
        while levels.last().is_some_and(|l| l.width > 1 || l.height > 1) {
            let next = levels.last().expect("a level").half();
            levels.push(next);
        }
        Some(Texture { levels, sampler })
    }

    /// The mip chain, level 0 (the image) first.
    pub fn levels(&self) -> &[Level] {
        &self.levels
    }

    /// Width and height of level 0.
    pub fn size(&self) -> (usize, usize) {
        (self.levels[0].width, self.levels[0].height)
    }

    /// The colour (RGB of the RGBA texels) at `(u, v)` for a footprint of squared size `rho2`
    /// texels of level 0 (`λ = ½·log₂ rho2`; 0 or less magnifies): the module's formulas
    /// with this texture's sampler.
    #[inline]
    pub fn sample(&self, u: f32, v: f32, rho2: f32) -> Rgb {
        let c = self.sample_rgba(u, v, rho2);
        Rgb::new(c[0], c[1], c[2])
    }

    /// [`Texture::sample`] with the alpha channel.
    pub fn sample_rgba(&self, u: f32, v: f32, rho2: f32) -> [f32; 4] {
        let s = &self.sampler;
        // λ ≤ 0 (ρ ≤ 1 texel per pixel, or no footprint at all): magnified.
        let magnified = rho2.is_nan() || rho2 <= 1.0;
        if magnified || s.mip.is_none() && s.min == s.mag {
            let filter = if magnified { s.mag } else { s.min };
            return self.sample_level(0, u, v, filter);
        }
        let top = (self.levels.len() - 1) as f32;
        let lambda = (0.5 * rho2.log2()).min(top);
        match s.mip {
            None => self.sample_level(0, u, v, s.min),
            Some(Filter::Nearest) => {
                // The nearest level: ⌊λ + ½⌋, OpenGL's choice for NEAREST_MIPMAP_*.
                self.sample_level((lambda + 0.5).floor() as usize, u, v, s.min)
            }
            Some(Filter::Linear) => {
                let l0 = lambda.floor();
                let f = lambda - l0;
                let a = self.sample_level(l0 as usize, u, v, s.min);
                if f == 0.0 {
                    return a;
                }
                let b = self.sample_level(l0 as usize + 1, u, v, s.min);
                std::array::from_fn(|c| a[c] + (b[c] - a[c]) * f)
            }
        }
    }

    /// [`Texture::sample`] at each lane's point.
    #[inline]
    pub fn sample_lanes<L: Lane>(&self, u: L, v: L, rho2: L) -> Rgb<L> {
        Rgb::from_fn(|k| self.sample(u.lane(k), v.lane(k), rho2.lane(k)))
    }

    /// The alpha channel of [`Texture::sample_rgba`] at each lane's point.
    #[inline]
    pub fn sample_alpha_lanes<L: Lane>(&self, u: L, v: L, rho2: L) -> L {
        L::from_fn(|k| self.sample_rgba(u.lane(k), v.lane(k), rho2.lane(k))[3])
    }

    /// Level `level` at `(u, v)` with `filter`.
    fn sample_level(&self, level: usize, u: f32, v: f32, filter: Filter) -> [f32; 4] {
        let l = &self.levels[level.min(self.levels.len() - 1)];
        let (w, h) = (l.width, l.height);
        let x = u * w as f32;
        let y = (1.0 - v) * h as f32;
        let (wu, wv) = (self.sampler.wrap_u, self.sampler.wrap_v);
        match filter {
            Filter::Nearest => l.texel(wrap(x.floor(), w, wu), wrap(y.floor(), h, wv)),
            Filter::Linear => {
                let (x, y) = (x - 0.5, y - 0.5);
                let (x0, y0) = (x.floor(), y.floor());
                let (fx, fy) = (finite_fraction(x - x0), finite_fraction(y - y0));
                let (xa, xb) = (wrap(x0, w, wu), wrap(x0 + 1.0, w, wu));
                let (ya, yb) = (wrap(y0, h, wv), wrap(y0 + 1.0, h, wv));
                let (t00, t10, t01, t11) =
                    (l.texel(xa, ya), l.texel(xb, ya), l.texel(xa, yb), l.texel(xb, yb));
                std::array::from_fn(|c| {
                    let top = t00[c] + (t10[c] - t00[c]) * fx;
                    let bottom = t01[c] + (t11[c] - t01[c]) * fx;
                    top + (bottom - top) * fy
                })
            }
        }
    }
}

/// A fraction in [0, 1) that is 0 where the coordinate was not finite.
#[inline]
fn finite_fraction(f: f32) -> f32 {
    if f.is_finite() {
        f
    } else {
        0.0
    }
}

/// The texel index for integer coordinate `i` (a whole number as f32, possibly huge, or
/// NaN) in a row of `n` texels.
#[inline]
fn wrap(i: f32, n: usize, mode: Wrap) -> usize {
    // Saturating conversion (NaN is 0); i64 holds any f32 integer of interest exactly.
    let i = i as i64;
    let n = n as i64;
    let k = match mode {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Clamp => i.clamp(0, n - 1),
        Wrap::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m < n {
                m
            } else {
                2 * n - 1 - m
            }
        }
    };
    k as usize
}

/// sRGB-encoded 8-bit values to linear light: the sRGB transfer function's inverse,
/// `c ≤ 0.04045 ? c/12.92 : ((c + 0.055)/1.055)^2.4` with `c = byte/255`, as a table.
pub fn srgb_to_linear_table() -> [f32; 256] {
    std::array::from_fn(|i| {
        let c = i as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker(n: usize) -> Vec<[f32; 4]> {
        (0..n * n)
            .map(|i| if (i % n + i / n).is_multiple_of(2) { [1.0; 4] } else { [0.0, 0.0, 0.0, 1.0] })
            .collect()
    }

    fn nearest() -> Sampler {
        Sampler { mag: Filter::Nearest, min: Filter::Nearest, mip: None, ..Sampler::default() }
    }

    #[test]
    fn the_mip_chain_halves_down_to_one_texel_and_keeps_the_mean() {
        let t = Texture::new(8, 4, (0..32).map(|i| [i as f32, 0.0, 1.0, 1.0]).collect(), Sampler::default())
            .unwrap();
        let sizes: Vec<(usize, usize)> = t.levels().iter().map(|l| (l.width(), l.height())).collect();
        assert_eq!(sizes, vec![(8, 4), (4, 2), (2, 1), (1, 1)]);
        // The mean of 0..32 is 15.5, kept by every level of a power-of-two box filter.
        assert_eq!(t.levels()[3].texel(0, 0), [15.5, 0.0, 1.0, 1.0]);
        // Level 1's first texel: texels 0, 1, 8, 9.
        assert_eq!(t.levels()[1].texel(0, 0)[0], (0.0 + 1.0 + 8.0 + 9.0) / 4.0);
        assert!(Texture::new(0, 1, vec![], Sampler::default()).is_none());
        assert!(Texture::new(2, 2, vec![[0.0; 4]; 3], Sampler::default()).is_none());
        assert!(Texture::new(1, 1, vec![[f32::NAN; 4]], Sampler::default()).is_none());
    }

    #[test]
    fn nearest_reads_the_texel_the_point_is_in_with_v_up() {
        let t = Texture::new(4, 4, checker(4), nearest()).unwrap();
        // u = 0.1 → column 0; v = 0.9 → y = 0.1·4 → row 0: texel (0, 0) is white.
        assert_eq!(t.sample(0.1, 0.9, 0.0), Rgb::WHITE);
        assert_eq!(t.sample(0.3, 0.9, 0.0), Rgb::BLACK);
        assert_eq!(t.sample(0.1, 0.7, 0.0), Rgb::BLACK);
    }

    #[test]
    fn bilinear_weights_the_four_nearest_texels() {
        let texels =
            vec![[0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 1.0], [1.0, 1.0, 1.0, 1.0]];
        let s = Sampler { wrap_u: Wrap::Clamp, wrap_v: Wrap::Clamp, ..Sampler::default() };
        let t = Texture::new(2, 2, texels, s).unwrap();
        // x = u·2 − ½ = 0.25 → f_x = 0.25; y = (1 − v)·2 − ½ = 0.5 → f_y = 0.5.
        let c = t.sample(0.375, 0.5, 0.0);
        let red = 0.5 * 0.25 + 0.5 * 0.25; // top row (0, 1) and bottom row (0, 1), f_x = 0.25
        let green = 0.5; // the bottom row is green
        let blue = 0.5 * 0.25;
        assert!((c.r - red).abs() < 1e-6 && (c.g - green).abs() < 1e-6 && (c.b - blue).abs() < 1e-6, "{c:?}");
        // At a texel's centre, exactly that texel.
        assert_eq!(t.sample(0.75, 0.25, 0.0), Rgb::WHITE);
    }

    #[test]
    fn wrap_modes_repeat_clamp_and_mirror() {
        assert_eq!([-1.0, 0.0, 3.0, 4.0, 5.0].map(|i| wrap(i, 4, Wrap::Repeat)), [3, 0, 3, 0, 1]);
        assert_eq!([-1.0, 0.0, 3.0, 4.0, 1e30].map(|i| wrap(i, 4, Wrap::Clamp)), [0, 0, 3, 3, 3]);
        assert_eq!([-1.0, 0.0, 3.0, 4.0, 7.0, 8.0].map(|i| wrap(i, 4, Wrap::Mirror)), [0, 0, 3, 3, 0, 0]);
        assert_eq!(wrap(f32::NAN, 4, Wrap::Repeat), 0);
        let t = Texture::new(4, 4, checker(4), Sampler::default()).unwrap();
        for (u, v) in [(f32::NAN, 0.5), (f32::INFINITY, -1e30), (1e30, f32::NEG_INFINITY)] {
            assert!(t.sample(u, v, 4.0).is_finite());
        }
    }

    #[test]
    fn minified_trilinear_blends_levels_and_far_away_is_the_mean() {
        let t = Texture::new(8, 8, checker(8), Sampler::default()).unwrap();
        // ρ² = 64²: λ = 6, beyond the last level (3): the 1×1 mean, 0.5.
        assert_eq!(t.sample(0.3, 0.6, 4096.0), Rgb::splat(0.5));
        // λ = 0.5: halfway between level 0 and level 1 (all grey 0.5: a 2×2 checker mean).
        let l0 = t.sample_level(0, 0.3, 0.6, Filter::Linear)[0];
        let got = t.sample(0.3, 0.6, 2.0).r;
        assert!((got - (l0 + (0.5 - l0) * 0.5)).abs() < 1e-6, "{got} vs {l0}");
        // Without mipmaps, minification reads level 0.
        let flat = Texture::new(8, 8, checker(8), Sampler { mip: None, ..Sampler::default() }).unwrap();
        assert_eq!(flat.sample(0.3, 0.6, 4096.0).r, l0);
    }

    #[test]
    fn lanes_sample_what_points_sample() {
        use illume_lane::F32x8;
        let t = Texture::new(8, 8, checker(8), Sampler::default()).unwrap();
        let u = F32x8::from_fn(|k| k as f32 * 0.13 - 0.2);
        let v = F32x8::from_fn(|k| k as f32 * 0.07 + 0.1);
        let r = F32x8::from_fn(|k| k as f32 * 3.0);
        let c = t.sample_lanes(u, v, r);
        for k in 0..8 {
            assert_eq!(c.lane(k), t.sample(u.lane(k), v.lane(k), r.lane(k)));
        }
    }

    #[test]
    fn the_base_colour_multiplies_every_term_taken_from_it() {
        let t = Texture::new(1, 1, vec![[0.5, 0.25, 1.0, 1.0]], nearest()).unwrap();
        let maps = Maps { base_color: Some(Arc::new(t)), metal: Rgb::new(0.4, 0.2, 0.0), ..Maps::default() };
        let m = Material { specular: Rgb::new(0.5, 0.3, 0.04), ..Material::default() };
        let mut got = m;
        maps.apply::<f32>(&mut got, &TexCoords::one([0.3, 0.3], 0.0), None);
        let tex = Rgb::new(0.5, 0.25, 1.0);
        assert_eq!(got.diffuse, m.diffuse * tex);
        assert_eq!(got.ambient, m.ambient * tex);
        // M_s = 0.04·(1 − m) + C·m with C·m = metal: the metal part times t.
        let want = Rgb::new(0.1 + 0.4 * 0.5, 0.1 + 0.2 * 0.25, 0.04);
        assert!((got.specular - want).to_array().iter().all(|d| d.abs() < 1e-6), "{:?}", got.specular);
        let mut none = m;
        Maps::default().apply::<f32>(&mut none, &TexCoords::one([0.3, 0.3], 0.0), None);
        assert_eq!(none, m);
    }

    #[test]
    fn a_gltf_transform_is_the_extension_s_formula_in_v_up_coordinates() {
        let (offset, rotation, scale) = ([0.25, -0.5], 0.6f32, [2.0, 0.5]);
        let c = TexCoord::from_gltf(1, offset, rotation, scale);
        assert_eq!(c.set(), 1);
        assert!(!c.is_identity());
        let (sin, cos) = rotation.sin_cos();
        for [u, v] in [[0.0, 0.0], [0.3, 0.9], [-1.5, 2.25]] {
            // The extension's formula on glTF's coordinates (v down), then back to v up.
            let g = 1.0 - v;
            let gu = scale[0] * cos * u + scale[1] * sin * g + offset[0];
            let gv = -scale[0] * sin * u + scale[1] * cos * g + offset[1];
            let got = c.apply([u, v]);
            assert!((got[0] - gu).abs() < 1e-5 && (got[1] - (1.0 - gv)).abs() < 1e-5, "{got:?}");
        }
        // A rotation keeps lengths: σ_max² is the larger scale's square.
        assert!((c.stretch() - 4.0).abs() < 1e-5, "{}", c.stretch());
        let uniform = TexCoord::from_gltf(0, [0.0; 2], 1.0, [3.0, 3.0]);
        assert!((uniform.stretch() - 9.0).abs() < 1e-4, "{}", uniform.stretch());
        let plain = TexCoord::from_gltf(0, [0.0; 2], 0.0, [1.0; 2]);
        assert!(plain.is_identity() && plain == TexCoord::IDENTITY, "{plain:?}");
        // A shear's largest singular value: [[1, 1], [0, 1]] has σ² = (3 + √5)/2.
        let shear = TexCoord::new(0, [[1.0, 1.0], [0.0, 1.0]], [0.0; 2]);
        assert!((shear.stretch() - (3.0 + 5f32.sqrt()) / 2.0).abs() < 1e-5);
    }

    #[test]
    fn each_slot_reads_its_own_set_through_its_own_transform() {
        // A 2×1 emission texture (left black, right white), nearest: on set 1, shifted by
        // half its width; the base colour (1×1) on set 0.
        let emissive = Texture::new(2, 1, vec![[0.0, 0.0, 0.0, 1.0], [1.0; 4]], nearest()).unwrap();
        let shift = TexCoord::new(1, [[1.0, 0.0], [0.0, 1.0]], [0.5, 0.0]);
        let maps = Maps {
            emissive: Some(Arc::new(emissive)),
            coords: Coords { emissive: shift, ..Coords::default() },
            ..Maps::default()
        };
        assert!(maps.coords.uses_second_set());
        let m = Material { emission: Rgb::WHITE, ..Material::default() };
        // Set 0 at u = 0.25 (left), set 1 at u = 0.25 → 0.75 (right): white.
        let at = TexCoords { uv: [[0.25, 0.5], [0.25, 0.5]], rho2: [0.0, 0.0] };
        let mut got = m;
        maps.apply::<f32>(&mut got, &at, None);
        assert_eq!(got.emission, Rgb::WHITE);
        // Set 1 at u = 0.6 → 1.1, wrapping to 0.1 (left): black, whatever set 0 holds.
        let at = TexCoords { uv: [[0.75, 0.5], [0.6, 0.5]], rho2: [0.0, 0.0] };
        let mut got = m;
        maps.apply::<f32>(&mut got, &at, None);
        assert_eq!(got.emission, Rgb::BLACK);
        // The footprint follows the transform: a scale of 4 on an 8×8 checker minifies a
        // one-texel footprint to λ = 2 (the grey mean), where the identity reads level 0.
        let checker = Arc::new(Texture::new(8, 8, checker(8), Sampler::default()).unwrap());
        let scaled = Maps {
            emissive: Some(checker.clone()),
            coords: Coords {
                emissive: TexCoord::from_gltf(0, [0.0; 2], 0.0, [4.0, 4.0]),
                ..Coords::default()
            },
            ..Maps::default()
        };
        let at = TexCoords::one([0.3, 0.3], 1.0);
        let mut got = m;
        scaled.apply::<f32>(&mut got, &at, None);
        assert_eq!(got.emission, checker.sample(0.3 * 4.0, 1.0 - 4.0 * 0.7, 16.0));
        assert!((got.emission.r - 0.5).abs() < 1e-6, "{:?}", got.emission);
    }

    #[test]
    fn srgb_table_is_the_transfer_function() {
        let t = srgb_to_linear_table();
        assert_eq!(t[0], 0.0);
        assert_eq!(t[255], 1.0);
        assert!((t[128] - 0.2158605).abs() < 1e-6);
    }
}
