//! Shadow maps: the visibility `V` of each shadowed light, from depth rendered by the same
//! rasterizer.
//!
//! For each light whose [`Shadow`] is set, the objects that cast shadows are drawn once per
//! frame, seen from the light, by [`pipeline::draw`](crate::pipeline::draw) with a depth-only shader: the same
//! clipping, fill rule and strict depth test as the image, so a map is the same byte for
//! byte at any thread count. Each texel keeps the *linear* depth along the map's axis
//! (interpolated perspective-correct, as the shader's varying, not the depth buffer's
//! `z/w`), so every kind of map compares distances in world units. A masked object's
//! discarded fragments are discarded here too (alpha-tested shadows, as three.js and
//! Blender draw them: [`draw_masked`](crate::shading::draw_masked)); a blended object casts
//! its shadow whole, as an opaque one (three.js's default).
//!
//! | light | map | depth per texel |
//! |---|---|---|
//! | directional | orthographic, looking along the light, fitted to the scene's bounds | distance along the light's direction |
//! | spot, θ ≤ 80° | perspective, field of view 2θ (the cone's), square | distance along the cone's axis |
//! | point, or spot with θ > 80° | cube map: six 90° faces in the environment cube maps' order and orientation ([`face_coordinates`](illume_lighting::environment::cubemap::face_coordinates)) | distance along the face's axis (the major axis) |
//!
//! A lookup at a surface point `p` with unit normal `n` under a light at `l`
//! ([`Shadow`]'s biases, in filter footprints `f·t`, `t` the world size of one texel at `p`):
//! `p' = p + n_l·normal_offset·f·t`, projected into the map; compared with
//! `depth(p') − depth_bias·f·t·min(tan α, 10)`. A hard shadow (`softness = 0`) compares with
//! the nearest texel; a soft one averages an `N × N` grid of bilinear comparisons
//! (percentage-closer filtering) spread evenly over `[−softness, softness]²` texels, with
//! `N = min(⌈2·softness⌉ + 1, 9)` so that neighbouring taps are at most a texel apart. The
//! kernel depends only on the light's settings: the same at every pixel and every run.
//!
//! Where `2·softness` is integral (the default 1 among them) the taps are exactly one texel
//! apart and share their fractions: the grid is one block of `N + 1` texels per axis with
//! separable weights `[1 − f, 1, …, 1, f]`, read once (16 texels for softness 1, not 36).
//! Each map also keeps, per tile of 2 × 2 texels, the smallest and largest depth that a
//! block starting in the tile can read: a point whose depth is below the smallest is lit
//! (V = 1) and one beyond the largest is shadowed (V = 0) without reading its block; the
//! sums are arranged so that a block read in full gives exactly 1 and 0 there too, so the
//! shortcut changes no value. Only the lanes it leaves open read their blocks, each on its
//! own, row by row (for softness 1, a row is one 4-wide load and compare), and of those only
//! the lanes the caller wants: the reflection model's
//! [`direct_lanes`](illume_lighting::ReflectionModel::direct_lanes), `n·l > 0` for the Phong
//! illumination model, since V scales nothing elsewhere; a group of lanes none of which is
//! wanted is not looked up at all.
//!
//! Each map is drawn `⌈softness⌉ + 1` texels (1 for a hard shadow) beyond its edges (the
//! frustum widened to match), so a kernel near an edge reads drawn depth; for a cube map
//! this border holds, on each face's plane, what the neighbouring faces see next to the
//! seam, so the filter continues across the seams instead of stopping at them. A block
//! beyond the border (only at points outside what the map covers) is moved inside it; a
//! point behind a spot map's light is lit (the spot does not reach it anyway).
//!
//! Evaluated in lanes ([`Lane`]: one point or eight): the projections, offsets, slope and
//! weights are lane arithmetic, only the texel reads are per point, and the same generic code
//! serves one point and eight, so both give the same bits. No allocation, no trigonometry
//! (tangents from `√(1 − c²)/c`) and no dynamic dispatch per pixel.

use crate::framebuffer::Framebuffer;
use crate::pipeline::{DrawParams, Progress};
use crate::shading::Shader;
use glam::{Mat4, Vec3, Vec4};
use illume_lane::LANES;
use illume_lighting::environment::cubemap::Face;
use illume_lighting::{Incident, Lane, Light, Rgb, Shadow, Surface, Vector, Visibility};
use illume_scene::{Aabb, InputError, Scene};
use wide::f32x4;

/// The widest spot cone drawn into one perspective map; wider ones get a cube map.
pub const MAX_PERSPECTIVE_ANGLE_DEG: f32 = 80.0;

/// The largest `tan α` the slope-scaled bias uses (α ≈ 84°).
const MAX_SLOPE: f32 = 10.0;

/// The largest number of bilinear taps per axis of a soft shadow's kernel.
const MAX_TAPS: usize = 9;

/// A right-handed view basis: what a map's texel coordinates and depth are measured along.
#[derive(Clone, Copy, Debug)]
struct Basis {
    origin: Vec3,
    /// Texel columns grow along it.
    right: Vec3,
    /// Texel rows grow against it.
    up: Vec3,
    /// Depth grows along it.
    forward: Vec3,
}

/// `p − origin` along `v`, per lane.
#[inline(always)]
fn along<L: Lane>(basis: &Basis, v: Vec3, p: L::Vec3) -> L {
    L::Vec3::uniform(v).dot(p - L::Vec3::uniform(basis.origin))
}

/// `p` in the basis: along right, up and forward, per lane (functions, not closures, so that
/// they inline into each instruction set's instance of the pixel loop).
#[inline(always)]
fn local<L: Lane>(basis: &Basis, p: L::Vec3) -> (L, L, L) {
    (along::<L>(basis, basis.right, p), along::<L>(basis, basis.up, p), along::<L>(basis, basis.forward, p))
}

impl Basis {
    /// The camera matrix of the basis, looking along `forward` (`view_from_world`); `up` and
    /// `right` need not make a right-handed frame (a cube face's do not).
    fn view(&self) -> Mat4 {
        let (x, y, back, o) = (self.right, self.up, -self.forward, self.origin);
        Mat4::from_cols(
            Vec4::new(x.x, y.x, back.x, 0.0),
            Vec4::new(x.y, y.y, back.y, 0.0),
            Vec4::new(x.z, y.z, back.z, 0.0),
            Vec4::new(-x.dot(o), -y.dot(o), -back.dot(o), 1.0),
        )
    }

    /// `(right, up, forward)` coordinates of `p`.
    #[inline]
    fn local(&self, p: Vec3) -> Vec3 {
        let q = p - self.origin;
        Vec3::new(self.right.dot(q), self.up.dot(q), self.forward.dot(q))
    }

    /// A basis looking along `forward` (unit) from `origin`.
    fn looking(origin: Vec3, forward: Vec3) -> Basis {
        let hint = if forward.y.abs() < 0.99 { Vec3::Y } else { Vec3::X };
        let right = forward.cross(hint).normalize();
        let up = right.cross(forward);
        Basis { origin, right, up, forward }
    }
}

/// How a map projects.
#[derive(Clone, Copy, Debug)]
enum Projection {
    /// Orthographic over `[−half, half]²` of the basis' right and up.
    Orthographic { basis: Basis, half: f32 },
    /// Perspective with `tan` the tangent of the half field of view.
    Perspective { basis: Basis, tan: f32 },
    /// Six 90° faces around `origin`, in [`Face::ALL`] order.
    Cube { origin: Vec3 },
}

/// One light's shadow map: depth per texel, row-major, faces one after another, each face
/// drawn [`ShadowMap::border`] texels beyond its edges.
#[derive(Clone, Debug)]
pub struct ShadowMap {
    shadow: Shadow,
    projection: Projection,
    /// Texels per side of the map proper (of a face, for a cube map).
    size: usize,
    /// Texels drawn beyond each edge of the map proper: the kernel's reach.
    border: usize,
    /// Texels per side as stored: `size + 2·border`.
    side: usize,
    depth: Vec<f32>,
    kernel: Kernel,
    /// Tiles per side of the min/max bounds (0 for a hard shadow, which reads one texel).
    tiles: usize,
    /// Per tile of `TILE × TILE` stored texels (row-major, faces one after another): the
    /// smallest and largest depth over every texel a kernel whose block starts in the tile
    /// reads.
    bounds: Vec<[f32; 2]>,
}

/// What a lookup reads around the point's texel coordinates.
#[derive(Clone, Debug, PartialEq)]
enum Kernel {
    /// The nearest texel.
    Hard,
    /// `taps × taps` bilinear comparisons exactly one texel apart (`2·softness` integral):
    /// together a block of `taps + 1` texels per axis with separable weights
    /// `[1 − f, 1, …, 1, f]`, read once.
    Unit { taps: usize },
    /// Taps at these offsets in texels from the block's first column (and row), each a
    /// bilinear comparison of its own.
    Spread { offsets: Vec<f32> },
}

/// Texels per side of a tile of the min/max bounds.
const TILE: usize = 2;

/// The shadow maps of a frame's lights, by light index (`None`: the light casts no shadow).
#[derive(Clone, Debug, Default)]
pub struct ShadowMaps {
    maps: Vec<Option<ShadowMap>>,
}

/// The depth-only shader: the linear depth along `basis.forward`, written as the red channel.
struct DepthShader {
    basis: Basis,
}

impl Shader for DepthShader {
    type Vertex = f32;
    type Face = ();
    type Varying = f32;

    #[inline]
    fn vertex(&self, world_position: Vec3, _world_normal: Vec3) -> f32 {
        self.basis.forward.dot(world_position - self.basis.origin)
    }

    #[inline]
    fn face(&self, _c: [&f32; 3], _front: bool) {}

    #[inline]
    fn varying(&self, v: &f32, _front: bool) -> f32 {
        *v
    }

    #[inline]
    fn blend(v: &[f32; 3], w: [f32; 3]) -> f32 {
        v[0] * w[0] + v[1] * w[1] + v[2] * w[2]
    }

    #[inline]
    fn fragment(&self, _face: &(), c: &[f32; 3], b: [f32; 3]) -> Rgb {
        Rgb::new(Self::blend(c, b), 0.0, 0.0)
    }
}

/// The basis of cube face `face` around `origin`: columns along the face's s, rows along its
/// t, depth along its axis ([`Face::direction`]).
fn face_basis(origin: Vec3, face: Face) -> Basis {
    let forward = face.direction(0.5, 0.5);
    let right = face.direction(1.0, 0.5) - forward;
    let down = face.direction(0.5, 1.0) - forward;
    Basis { origin, right, up: -down, forward }
}

/// The bounds of what the maps must cover: every object (receivers and casters).
fn scene_bounds(scene: &Scene) -> Aabb {
    let mut b = Aabb::EMPTY;
    for o in &scene.objects {
        let w = o.world_bounds();
        if !w.is_empty() {
            b.include(w.min);
            b.include(w.max);
        }
    }
    b
}

fn corners(b: &Aabb) -> [Vec3; 8] {
    std::array::from_fn(|i| {
        Vec3::new(
            if i & 1 == 0 { b.min.x } else { b.max.x },
            if i & 2 == 0 { b.min.y } else { b.max.y },
            if i & 4 == 0 { b.min.z } else { b.max.z },
        )
    })
}

/// `(near, far)` distances from `origin` that hold `bounds`.
fn depth_range(origin: Vec3, bounds: &Aabb) -> (f32, f32) {
    let far = corners(bounds).iter().map(|c| c.distance(origin)).fold(0.0f32, f32::max);
    let far = (far * 1.01).max(1e-3);
    (far * 1e-4, far)
}

impl ShadowMaps {
    /// No maps: every light reaches every point.
    pub fn none() -> ShadowMaps {
        ShadowMaps::default()
    }

    /// Whether any light has a map.
    pub fn any(&self) -> bool {
        self.maps.iter().any(Option::is_some)
    }

    /// Light `index`'s map, if it has one.
    pub fn map(&self, index: usize) -> Option<&ShadowMap> {
        self.maps.get(index).and_then(Option::as_ref)
    }

    /// Checks every shadowed light's settings and the maps' memory, naming the light's key
    /// (`light[i].shadow_map_size`, ...).
    pub fn validate(scene: &Scene) -> Result<(), InputError> {
        let mut bytes = 0u64;
        let mut largest = 0u64;
        for (i, light) in scene.lights.iter().enumerate() {
            let Some(shadow) = light.shadow() else { continue };
            shadow
                .check()
                .map_err(|(key, message)| InputError::at_key(format!("light[{i}].{key}"), message))?;
            let (side, face) = stored(&shadow);
            bytes += face * if cube(light) { 6 } else { 1 };
            largest = largest.max(side * side);
        }
        // The maps (with their borders and min/max bounds), and one framebuffer (colour and
        // depth, 16 bytes a texel) to draw them.
        bytes += largest * 16;
        if bytes > crate::settings::MAX_BYTES {
            return Err(InputError::at_key(
                "light.shadow_map_size",
                format!(
                    "the shadow maps need {:.1} GiB of memory; the limit is {} GiB",
                    bytes as f64 / (1u64 << 30) as f64,
                    crate::settings::MAX_BYTES >> 30
                ),
            ));
        }
        Ok(())
    }

    /// The maps of `scene`'s shadowed lights, drawn from its objects that cast shadows
    /// (the settings must have passed [`ShadowMaps::validate`]).
    pub fn build(scene: &Scene) -> ShadowMaps {
        let bounds = scene_bounds(scene);
        let mut fb = Framebuffer::new(0, 0, Rgb::BLACK);
        let maps = scene
            .lights
            .iter()
            .map(|light| {
                let shadow = light.shadow()?;
                (!bounds.is_empty()).then(|| ShadowMap::build(scene, light, shadow, &bounds, &mut fb))
            })
            .collect();
        ShadowMaps { maps }
    }
}

/// What a frame's shadow maps depend on: the lights (with their shadow settings) and every
/// object's mesh (by identity: the `Arc` is held, so it cannot be freed and reused),
/// transform and shadow switches. Equal keys give the same maps, bit for bit.
#[derive(Clone, Debug)]
struct CacheKey {
    lights: Vec<Light>,
    objects: Vec<(std::sync::Arc<illume_scene::Mesh>, [f32; 16], bool)>,
    /// Per object, what its alpha mask depends on (`None` without one).
    masks: Vec<Option<MaskKey>>,
}

/// What a masked object's shadow depends on beside its mesh: the mask, the shading model
/// (where the mask is evaluated) and the alpha textures (by identity).
type MaskKey = (
    illume_lighting::texture::Mask,
    illume_scene::ShadingModel,
    [Option<std::sync::Arc<illume_lighting::texture::Texture>>; 2],
);

fn mask_key(o: &illume_scene::Object) -> Option<MaskKey> {
    let m = &o.maps;
    m.mask.map(|mask| (mask, o.shading, [m.base_color.clone(), m.dissolve.clone()]))
}

fn same_mask(a: &Option<MaskKey>, b: &Option<MaskKey>) -> bool {
    let same = |x: &Option<std::sync::Arc<_>>, y: &Option<std::sync::Arc<_>>| match (x, y) {
        (Some(x), Some(y)) => std::sync::Arc::ptr_eq(x, y),
        (x, y) => x.is_none() && y.is_none(),
    };
    match (a, b) {
        (Some(a), Some(b)) => a.0 == b.0 && a.1 == b.1 && same(&a.2[0], &b.2[0]) && same(&a.2[1], &b.2[1]),
        (a, b) => a.is_none() && b.is_none(),
    }
}

impl CacheKey {
    fn of(scene: &Scene) -> CacheKey {
        CacheKey {
            lights: scene.lights.clone(),
            objects: scene
                .objects
                .iter()
                .map(|o| (o.mesh.clone(), o.transform.world_from_object().to_cols_array(), o.cast_shadows))
                .collect(),
            masks: scene.objects.iter().map(mask_key).collect(),
        }
    }

    fn matches(&self, scene: &Scene) -> bool {
        self.lights == scene.lights
            && self.objects.len() == scene.objects.len()
            && self.objects.iter().zip(&scene.objects).all(|((mesh, m, cast), o)| {
                std::sync::Arc::ptr_eq(mesh, &o.mesh)
                    && *m == o.transform.world_from_object().to_cols_array()
                    && *cast == o.cast_shadows
            })
            && self.masks.iter().zip(&scene.objects).all(|(k, o)| same_mask(k, &mask_key(o)))
    }
}

/// The last frame's shadow maps, kept (in a [`Canvas`](crate::Canvas)) and reused while
/// neither the lights nor the geometry change: a viewer or a benchmark drawing frame after
/// frame of a still scene draws its maps once.
#[derive(Clone, Debug, Default)]
pub struct ShadowCache {
    last: Option<(CacheKey, std::sync::Arc<ShadowMaps>)>,
}

impl ShadowCache {
    /// The maps of `scene`: the cached ones if nothing they depend on changed, else newly
    /// built (and kept).
    pub fn maps(&mut self, scene: &Scene) -> std::sync::Arc<ShadowMaps> {
        if let Some((key, maps)) = &self.last {
            if key.matches(scene) {
                return maps.clone();
            }
        }
        let maps = std::sync::Arc::new(ShadowMaps::build(scene));
        self.last = Some((CacheKey::of(scene), maps.clone()));
        maps
    }

    /// Whether `scene`'s maps would come from the cache.
    pub fn is_current(&self, scene: &Scene) -> bool {
        self.last.as_ref().is_some_and(|(key, _)| key.matches(scene))
    }
}

/// Whether `light`'s map is a cube map.
fn cube(light: &Light) -> bool {
    match light {
        Light::Directional(_) => false,
        Light::Point(_) => true,
        Light::Spot(s) => s.angle() > MAX_PERSPECTIVE_ANGLE_DEG.to_radians(),
    }
}

/// A perspective projection (OpenGL's clip space) with `tan` the tangent of the half field
/// of view, square: what `Mat4::perspective_rh_gl` builds, from the tangent itself.
fn perspective(tan: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / tan;
    let r = 1.0 / (near - far);
    Mat4::from_cols(
        Vec4::new(f, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, (near + far) * r, -1.0),
        Vec4::new(0.0, 0.0, 2.0 * near * far * r, 0.0),
    )
}

/// The kernel of a shadow's softness: hard at 0; `N = min(⌈2r⌉ + 1, 9)` taps per axis
/// spread evenly over `[−r, r]` above.
fn kernel(softness: f32) -> Kernel {
    if softness.is_nan() || softness <= 0.0 {
        return Kernel::Hard;
    }
    let n = ((2.0 * softness).ceil() as usize + 1).min(MAX_TAPS);
    if (2.0 * softness).fract() == 0.0 && n == (2.0 * softness) as usize + 1 {
        return Kernel::Unit { taps: n };
    }
    // Offsets from the block's first column, `−r`.
    Kernel::Spread { offsets: (0..n).map(|k| 2.0 * softness * k as f32 / (n - 1) as f32).collect() }
}

/// Texels per axis that a lookup reads from its block's first one: 1 for a hard shadow,
/// `⌈2r⌉ + 2` for a soft one (its taps span `2r`, each bilinear tap one texel more).
fn reach(softness: f32) -> usize {
    if softness.is_nan() || softness <= 0.0 {
        1
    } else {
        (2.0 * softness).ceil() as usize + 2
    }
}

/// Texels drawn beyond each edge of a map: enough that every lookup at a point the map
/// proper covers reads drawn texels (`⌈r⌉ + 1`, 1 for a hard shadow).
fn border(softness: f32) -> usize {
    if softness.is_nan() || softness <= 0.0 {
        1
    } else {
        softness.ceil() as usize + 1
    }
}

/// Stored texels per side and per-face bytes (depth and min/max bounds) of a map.
fn stored(shadow: &Shadow) -> (u64, u64) {
    let side = (shadow.map_size as usize + 2 * border(shadow.softness)) as u64;
    let tiles = side.div_ceil(TILE as u64);
    (side, side * side * 4 + if reach(shadow.softness) > 1 { tiles * tiles * 8 } else { 0 })
}

/// `|x|` per lane.
#[inline(always)]
fn abs<L: Lane>(x: L) -> L {
    x.max(-x)
}

/// The depth at `offset` texels from each lane's `base` index.
#[inline(always)]
fn gather<L: Lane>(data: &[f32], base: &[usize; LANES], offset: usize) -> L {
    L::from_fn(|k| data[base[k] + offset])
}

/// Each lane's index of stored texel `(i, j)` of face `face` (integral values in range;
/// converted to integers in lanes, then combined per lane, since an index may exceed the
/// integers that f32 holds exactly).
#[inline(always)]
fn indices<L: Lane>(face: L, i: L, j: L, side: usize) -> [usize; LANES] {
    let (f, i, j) = (face.ints(), i.ints(), j.ints());
    std::array::from_fn(|k| (f[k] as usize * side + j[k] as usize) * side + i[k] as usize)
}

/// The smallest and largest depth over the texels that a block of `reach` texels per
/// axis starting in each tile reads (clamped to the face).
fn tile_bounds(depth: &[f32], side: usize, faces: usize, reach: usize) -> (usize, Vec<[f32; 2]>) {
    let tiles = side.div_ceil(TILE);
    let span = (TILE - 1 + reach).div_ceil(TILE);
    let none = [f32::INFINITY, f32::NEG_INFINITY];
    let merge = |a: [f32; 2], b: [f32; 2]| [a[0].min(b[0]), a[1].max(b[1])];
    let mut out = Vec::with_capacity(tiles * tiles * faces);
    let mut own = vec![none; tiles * tiles];
    let mut rows = vec![none; tiles * tiles];
    for face in depth.chunks_exact(side * side) {
        own.fill(none);
        for (j, row) in face.chunks_exact(side).enumerate() {
            for (i, &d) in row.iter().enumerate() {
                let t = &mut own[(j / TILE) * tiles + i / TILE];
                *t = merge(*t, [d, d]);
            }
        }
        for tj in 0..tiles {
            for ti in 0..tiles {
                rows[tj * tiles + ti] =
                    (ti..(ti + span).min(tiles)).fold(none, |m, k| merge(m, own[tj * tiles + k]));
            }
        }
        for tj in 0..tiles {
            for ti in 0..tiles {
                out.push((tj..(tj + span).min(tiles)).fold(none, |m, k| merge(m, rows[k * tiles + ti])));
            }
        }
    }
    (tiles, out)
}

/// The major-axis distance of direction `q` as [`cube_coordinates`] picks it, per lane.
#[inline(always)]
fn cube_major<L: Lane>(q: L::Vec3) -> L {
    // The axis picked is the largest one (ties pick equal values).
    abs(q.x()).max(abs(q.y())).max(abs(q.z()))
}

/// The face, `(s, t)` in `[0, 1]²` and major-axis distance of direction `q`, per lane: the
/// environment cube maps' [`face_coordinates`](illume_lighting::environment::cubemap::face_coordinates), as selects (the face as 0 to 5, in
/// [`Face::ALL`] order).
#[inline(always)]
fn cube_coordinates<L: Lane>(q: L::Vec3) -> (L, L, L, L) {
    let (x, y, z) = (q.x(), q.y(), q.z());
    let (ax, ay, az) = (abs(x), abs(y), abs(z));
    let zero = L::splat(0.0);
    let on_x = L::and(ax.ge(ay), ax.ge(az));
    let on_y = ay.ge(az);
    let (px, py, pz) = (x.ge(zero), y.ge(zero), z.ge(zero));
    let pick = |m, a: f32, b: f32| L::select(m, L::splat(a), L::splat(b));
    let face = L::select(on_x, pick(px, 0.0, 1.0), L::select(on_y, pick(py, 2.0, 3.0), pick(pz, 4.0, 5.0)));
    let sc = L::select(on_x, L::select(px, -z, z), L::select(on_y, x, L::select(pz, x, -x)));
    let tc = L::select(on_x, -y, L::select(on_y, L::select(py, z, -z), -y));
    // The largest of the three, as the axis picked (ties pick equal values).
    let major = ax.max(ay).max(az);
    let inv = L::splat(0.5) / major;
    let half = L::splat(0.5);
    ((face), (sc * inv + half).clamp(0.0, 1.0), (tc * inv + half).clamp(0.0, 1.0), major)
}

impl ShadowMap {
    fn build(scene: &Scene, light: &Light, shadow: Shadow, bounds: &Aabb, fb: &mut Framebuffer) -> ShadowMap {
        let size = shadow.map_size as usize;
        let border = border(shadow.softness);
        let side = size + 2 * border;
        // The map proper widened by the border on each side.
        let widen = side as f32 / size as f32;
        let (projection, views): (Projection, Vec<(Basis, Mat4)>) = match light {
            Light::Directional(d) => {
                let center = (bounds.min + bounds.max) * 0.5;
                let radius = (bounds.max - bounds.min).length() * 0.5;
                let forward = d.direction();
                // Back from the centre, so that every depth is positive.
                let basis = Basis::looking(center - forward * (radius * 1.01 + 1e-3), forward);
                let half = corners(bounds)
                    .iter()
                    .map(|&c| {
                        let q = basis.local(c);
                        q.x.abs().max(q.y.abs())
                    })
                    .fold(0.0f32, f32::max);
                // One texel of margin on each side, so that no point of the scene is at the edge.
                let half = (half * (1.0 + 2.0 / size as f32)).max(1e-3);
                let far = 2.0 * (radius * 1.01 + 1e-3);
                let w = half * widen;
                let clip = Mat4::orthographic_rh_gl(-w, w, -w, w, 0.0, far) * basis.view();
                (Projection::Orthographic { basis, half }, vec![(basis, clip)])
            }
            Light::Spot(s) if !cube(light) => {
                let basis = Basis::looking(s.position, s.direction());
                let (near, far) = depth_range(s.position, bounds);
                let tan = s.angle().tan();
                let clip = perspective(tan * widen, near, far) * basis.view();
                (Projection::Perspective { basis, tan }, vec![(basis, clip)])
            }
            Light::Spot(_) | Light::Point(_) => {
                let origin = match light {
                    Light::Spot(s) => s.position,
                    Light::Point(p) => p.position,
                    Light::Directional(_) => unreachable!("a directional light has an orthographic map"),
                };
                let (near, far) = depth_range(origin, bounds);
                // Each 90° face widened: its border holds what the neighbouring faces see
                // next to the seam, drawn as seen on this face's plane.
                let projection = perspective(widen, near, far);
                let views = Face::ALL
                    .iter()
                    .map(|&face| {
                        let basis = face_basis(origin, face);
                        (basis, projection * basis.view())
                    })
                    .collect();
                (Projection::Cube { origin }, views)
            }
        };
        let mut depth = vec![f32::INFINITY; side * side * views.len()];
        let background = Rgb::new(f32::INFINITY, 0.0, 0.0);
        let progress = Progress::new(0, None);
        for (face, (basis, clip)) in views.iter().enumerate() {
            if fb.width == side as i32 && fb.height == side as i32 {
                fb.clear(background);
            } else {
                *fb = Framebuffer::new(side as i32, side as i32, background);
            }
            let shader = DepthShader { basis: *basis };
            for o in scene.objects.iter().filter(|o| o.cast_shadows) {
                let params = DrawParams {
                    mesh: &o.mesh,
                    transform: &o.transform,
                    clip_from_world: *clip,
                    cull_back_faces: false,
                    opacity: 1.0,
                };
                // Alpha-tested: what the object's mask discards casts no shadow.
                crate::shading::draw_masked(fb, &shader, o, &params, &progress);
            }
            let out = &mut depth[face * side * side..(face + 1) * side * side];
            for tile in fb.tiles() {
                if tile.is_blank() {
                    continue;
                }
                let (w, h) = (tile.width as usize, tile.height as usize);
                for y in 0..h {
                    let row = (tile.y0 as usize + y) * side + tile.x0 as usize;
                    for (d, c) in out[row..row + w].iter_mut().zip(&tile.color()[y * w..(y + 1) * w]) {
                        *d = c.r;
                    }
                }
            }
        }
        let reach = reach(shadow.softness);
        let (tiles, bounds) =
            if reach > 1 { tile_bounds(&depth, side, views.len(), reach) } else { (0, Vec::new()) };
        ShadowMap {
            shadow,
            projection,
            size,
            border,
            side,
            depth,
            kernel: kernel(shadow.softness),
            tiles,
            bounds,
        }
    }

    /// The map's resolution, texels per side of the map proper.
    pub fn size(&self) -> usize {
        self.size
    }

    /// Texels drawn beyond each edge of the map proper (`⌈softness⌉ + 1`, 1 for a hard
    /// shadow), so that a kernel near an edge (or a cube face's seam) reads drawn depth.
    pub fn border(&self) -> usize {
        self.border
    }

    /// The light's shadow settings.
    pub fn shadow(&self) -> Shadow {
        self.shadow
    }

    /// The stored depth of texel `(column, row)` of face `face` (0 unless a cube map), in the
    /// map proper's texels: −[`ShadowMap::border`] to `size + border − 1`.
    pub fn texel(&self, face: usize, column: isize, row: isize) -> f32 {
        let b = self.border as isize;
        self.depth[(face * self.side + (row + b) as usize) * self.side + (column + b) as usize]
    }

    /// `(face, column, row, depth)` of world point `p` in the map, columns and rows in
    /// texels of the map proper (texel `i` spans `[i, i + 1)`), or `None` behind a perspective
    /// map's light.
    pub fn project(&self, p: Vec3) -> Option<(usize, f32, f32, f32)> {
        let (face, x, y, d, reached) = self.locate::<f32>(p);
        reached.then_some((face as usize, x, y, d))
    }

    /// [`ShadowMap::project`] per lane: the face (as 0 to 5), column, row and depth, and
    /// whether the point is in front of the light (always, but for a perspective map).
    #[inline(always)]
    fn locate<L: Lane>(&self, p: L::Vec3) -> (L, L, L, L, L::Mask) {
        let n = self.size as f32;
        let zero = L::splat(0.0);
        match self.projection {
            Projection::Orthographic { basis, half } => {
                let (x, y, z) = local::<L>(&basis, p);
                let k = L::splat(0.5 * n / half);
                let c = L::splat(0.5 * n);
                (zero, x * k + c, c - y * k, z, L::all_set())
            }
            Projection::Perspective { basis, tan } => {
                let (x, y, z) = local::<L>(&basis, p);
                let k = L::splat(0.5 * n / tan) / z;
                let c = L::splat(0.5 * n);
                (zero, x * k + c, c - y * k, z, z.gt(zero))
            }
            Projection::Cube { origin } => {
                let (face, s, t, d) = cube_coordinates::<L>(p - L::Vec3::uniform(origin));
                (face, s * L::splat(n), t * L::splat(n), d, L::all_set())
            }
        }
    }

    /// The depth of [`ShadowMap::locate`] alone, and whether the point is in front of the
    /// light: the same values, without the texel coordinates (or a cube map's face).
    #[inline(always)]
    fn depth<L: Lane>(&self, p: L::Vec3) -> (L, L::Mask) {
        match self.projection {
            Projection::Orthographic { basis, .. } => (along::<L>(&basis, basis.forward, p), L::all_set()),
            Projection::Perspective { basis, .. } => {
                let z = along::<L>(&basis, basis.forward, p);
                (z, z.gt(L::splat(0.0)))
            }
            Projection::Cube { origin } => (cube_major::<L>(p - L::Vec3::uniform(origin)), L::all_set()),
        }
    }

    /// The world-space size of one texel at depth `depth`.
    #[inline(always)]
    fn texel_size<L: Lane>(&self, depth: L) -> L {
        let n = self.size as f32;
        match self.projection {
            Projection::Orthographic { half, .. } => L::splat(2.0 * half / n),
            Projection::Perspective { tan, .. } => depth.max(L::splat(0.0)) * L::splat(2.0 * tan / n),
            Projection::Cube { .. } => depth.max(L::splat(0.0)) * L::splat(2.0 / n),
        }
    }

    /// V at one world point `p` with unit normal `n`, for the unit direction to the light `l`:
    /// [`ShadowMap::visibility`] for one point, the same bits as each lane of eight.
    pub fn visibility_at(&self, p: Vec3, n: Vec3, l: Vec3) -> f32 {
        self.visibility::<f32>(p, n, l, true)
    }

    /// V per lane at world points `p` with unit normals `n`, for unit directions to the light
    /// `l`: the offsets, projections and weights computed in lanes, only the texel reads per
    /// point. Only the lanes of `wanted` read a unit kernel's block, the others are 1 there
    /// (the hard kernel's one texel and a spread kernel's taps are read in every lane).
    #[inline(always)]
    pub fn visibility<L: Lane>(&self, p: L::Vec3, n: L::Vec3, l: L::Vec3, wanted: L::Mask) -> L {
        let footprint = self.shadow.footprint();
        // The offsets' unit: f·t, t the texel size at `p` (a constant for an orthographic
        // map, whose depth at `p` is then not needed).
        let (step, reached0) = match self.projection {
            Projection::Orthographic { half, .. } => {
                (L::splat(footprint) * L::splat(2.0 * half / self.size as f32), L::all_set())
            }
            Projection::Perspective { .. } | Projection::Cube { .. } => {
                let (d0, reached0) = self.depth::<L>(p);
                (L::splat(footprint) * self.texel_size(d0), reached0)
            }
        };
        // The normal turned toward the light and c = |n·l|: a multiplication by ±1 is the
        // select of `n` or `−n` (the same bits), in fewer operations.
        let c = n.dot(l);
        let sign = L::select(c.ge(L::splat(0.0)), L::splat(1.0), L::splat(-1.0));
        let (n_l, c) = (n * sign, c * sign);
        let moved = p + n_l * (L::splat(self.shadow.normal_offset) * step);
        let (face, x, y, d, reached) = self.locate::<L>(moved);
        let tan = ((L::splat(1.0) - c * c).max(L::splat(0.0)).sqrt() / c).min(L::splat(MAX_SLOPE));
        let slope = L::select(c.gt(L::splat(0.0)), tan, L::splat(MAX_SLOPE));
        let depth = d - L::splat(self.shadow.depth_bias) * step * slope;
        let v = self.filter(face, x, y, depth, wanted);
        L::select(L::and(reached0, reached), v, L::splat(1.0))
    }

    /// The kernel's V at `(x, y)` (texels of the map proper) on face `face` for `depth`.
    #[inline(always)]
    fn filter<L: Lane>(&self, face: L, x: L, y: L, depth: L, wanted: L::Mask) -> L {
        let (one, zero) = (L::splat(1.0), L::splat(0.0));
        let side = self.side;
        let lit = |t: L| L::select(t.ge(depth), one, zero);
        let soft = match &self.kernel {
            Kernel::Hard => {
                // The nearest texel; beyond the border, the edge's.
                let b = L::splat(self.border as f32);
                let last = (side - 1) as f32;
                // (`trunc` is `floor` on the clamped, non-negative values.)
                let (i, j) = ((x + b).clamp(0.0, last).trunc(), (y + b).clamp(0.0, last).trunc());
                return lit(gather(&self.depth, &indices(face, i, j, side), 0));
            }
            Kernel::Unit { .. } | Kernel::Spread { .. } => self.shadow.softness,
        };
        // The block's first texel (its first tap's, half a texel before the tap); a block
        // beyond the border (only points outside what the map covers) is moved inside.
        let w = reach(soft);
        let start = L::splat(self.border as f32 - 0.5 - soft);
        let last = (side - w) as f32;
        let (u, v) = (x + start, y + start);
        // `trunc` and `floor` differ only below 0, which both clamp to 0.
        let (i0, j0) = (u.trunc().clamp(0.0, last), v.trunc().clamp(0.0, last));
        // The fractions within the first texel (0 or 1 for a block moved inside).
        let (fx, fy) = ((u - i0).clamp(0.0, 1.0), (v - j0).clamp(0.0, 1.0));
        // Surely lit or surely shadowed where the bounds of the tile say so.
        let half = L::splat(1.0 / TILE as f32);
        let (ti, tj) = ((i0 * half).trunc(), (j0 * half).trunc());
        let (low, high) = if self.bounds.len() <= 1 << f32::MANTISSA_DIGITS {
            // Every tile index is exact in f32: computed in lanes, converted all at once.
            let t = L::splat(self.tiles as f32);
            let tile = ((face * t + tj) * t + ti).ints();
            let bound = |k: usize| self.bounds[tile[k] as usize];
            (L::from_fn(|k| bound(k)[0]), L::from_fn(|k| bound(k)[1]))
        } else {
            let tile = indices(face, ti, tj, self.tiles);
            (L::from_fn(|k| self.bounds[tile[k]][0]), L::from_fn(|k| self.bounds[tile[k]][1]))
        };
        let known = L::select(low.ge(depth), one, L::select(depth.gt(high), zero, L::splat(-1.0)));
        // A lane that is not wanted reads nothing (and is 1).
        let known = L::select(wanted, known, one);
        let open = zero.gt(known);
        if !L::any(open) {
            return known;
        }
        let full = match &self.kernel {
            Kernel::Unit { taps } => {
                // Only the lanes the bounds left open read their block, one lane at a
                // time, row by row (each row contiguous in the map).
                let (gx, gy) = ((one - fx).array(), (one - fy).array());
                let n = (taps * taps) as f32;
                let (at, known, d) = (indices(face, i0, j0, side), known.array(), depth.array());
                let mut sums = [0.0f32; LANES];
                for k in (0..L::N).filter(|&k| known[k] < 0.0) {
                    // The default softness (1) with the block's width a constant.
                    let sum = match w {
                        4 => self.unit_block_4(at[k], gx[k], gy[k], d[k]),
                        _ => self.unit_block(at[k], w, gx[k], gy[k], d[k]),
                    };
                    sums[k] = sum / n;
                }
                L::from_fn(|k| sums[k])
            }
            Kernel::Spread { offsets } => {
                // Each tap a bilinear comparison of its own (taps more than a texel apart,
                // or a fraction of one).
                let top = L::splat((side - 1) as f32);
                let (u, v) = (i0 + fx, j0 + fy);
                let mut sum = zero;
                for &oy in offsets {
                    let ty = v + L::splat(oy);
                    let j = ty.trunc().min(top - one);
                    let gy = one - (ty - j);
                    for &ox in offsets {
                        let tx = u + L::splat(ox);
                        let i = tx.trunc().min(top - one);
                        let gx = one - (tx - i);
                        let at = indices(face, i, j, side);
                        let t = |o| lit(gather(&self.depth, &at, o));
                        let (a, b, c, d) = (t(0), t(1), t(side), t(side + 1));
                        let upper = b + (a - b) * gx;
                        let lower = d + (c - d) * gx;
                        sum = sum + lower + (upper - lower) * gy;
                    }
                }
                sum / L::splat((offsets.len() * offsets.len()) as f32)
            }
            Kernel::Hard => unreachable!("a hard shadow returned above"),
        };
        L::select(open, full.clamp(0.0, 1.0), known)
    }
}

impl ShadowMap {
    /// A unit kernel's sum over the block of `w × w` texels from stored index `base`:
    /// `Σ_j w_j Σ_i w_i lit(i, j)` with `w = [1 − f, 1, …, 1, f]` (`g = 1 − f` per axis),
    /// summed as `lit_1 + … + lit_last + (lit_0 − lit_last)·g`, so exactly the number of taps
    /// (squared) where all are lit and 0 where none is. The same operations, in the same
    /// order, as one lane of a lane-wide sum would do.
    #[inline(always)]
    fn unit_block(&self, base: usize, w: usize, gx: f32, gy: f32, depth: f32) -> f32 {
        let side = self.side;
        let block = &self.depth[base..base + (w - 1) * side + w];
        let lit = |t: f32| if t >= depth { 1.0f32 } else { 0.0 };
        let row = |r: usize| {
            let texels = &block[r * side..r * side + w];
            let (first, end) = (lit(texels[0]), lit(texels[w - 1]));
            let mut sum = lit(texels[1]);
            for &t in &texels[2..w - 1] {
                sum += lit(t);
            }
            sum + end + (first - end) * gx
        };
        let (first, end) = (row(0), row(w - 1));
        let mut sum = row(1);
        for r in 2..w - 1 {
            sum += row(r);
        }
        sum + end + (first - end) * gy
    }

    /// [`ShadowMap::unit_block`] for the default softness (a block of 4 × 4 texels): each
    /// row read as one 4-wide load and compared at once; a row with lit texels `b₀…b₃` sums
    /// to `(b₁ + b₂ + b₃) + (b₀ − b₃)·g`, the same operations on the same values (the
    /// integers exact), so the same bits.
    #[inline(always)]
    fn unit_block_4(&self, base: usize, gx: f32, gy: f32, depth: f32) -> f32 {
        let side = self.side;
        let block = &self.depth[base..base + 3 * side + 4];
        let d = f32x4::splat(depth);
        let lit = |r: usize| {
            let t = &block[r * side..r * side + 4];
            f32x4::new([t[0], t[1], t[2], t[3]]).simd_ge(d).to_bitmask()
        };
        let rows = [lit(0), lit(1), lit(2), lit(3)];
        // All lit sums to exactly 9, none to 0.
        if rows == [0b1111; 4] {
            return 9.0;
        }
        if rows == [0; 4] {
            return 0.0;
        }
        let row = |m: u32| {
            let bit = |k: u32| ((m >> k) & 1) as f32;
            (bit(1) + bit(2) + bit(3)) + (bit(0) - bit(3)) * gx
        };
        let (first, end) = (row(rows[0]), row(rows[3]));
        let sum = row(rows[1]) + row(rows[2]);
        sum + end + (first - end) * gy
    }
}

impl Visibility for ShadowMaps {
    #[inline(always)]
    fn visibility<L: Lane>(
        &self,
        light: usize,
        surface: &Surface<L>,
        incident: &Incident<L>,
        wanted: L::Mask,
    ) -> L {
        match self.map(light) {
            None => L::splat(1.0),
            Some(map) => map.visibility::<L>(surface.position, surface.normal, incident.to_light, wanted),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use illume_lane::F32x8;

    /// The showcase with every light shadowed at `softness` (small maps), and points spread
    /// over its bounds with their normals and directions to each light.
    fn setup(softness: f32) -> (Scene, ShadowMaps) {
        let mut s = Scene::showcase();
        for l in &mut s.lights {
            l.set_shadow(Some(Shadow { map_size: 64, softness, ..Shadow::default() }));
        }
        let maps = ShadowMaps::build(&s);
        (s, maps)
    }

    /// Points on the objects' triangles (random barycentric, the face normal) and in the
    /// air around them (random normals).
    fn points(scene: &Scene) -> Vec<(Vec3, Vec3)> {
        let b = scene_bounds(scene);
        let mut state = 0x9e37_79b9_u64;
        let mut unit = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut out = Vec::new();
        for o in &scene.objects {
            let m = o.transform.world_from_object();
            let step = o.mesh.indices.len().div_ceil(1500).max(1);
            for t in o.mesh.indices.iter().step_by(step) {
                let [a, b, c] = t.map(|i| m.transform_point3(o.mesh.positions[i as usize]));
                let (u, v) = (unit(), unit());
                let (u, v) = if u + v > 1.0 { (1.0 - u, 1.0 - v) } else { (u, v) };
                let n = (b - a).cross(c - a).try_normalize().unwrap_or(Vec3::Y);
                out.push((a + (b - a) * u + (c - a) * v, n));
            }
        }
        for _ in 0..1000 {
            let p = b.min + (b.max - b.min) * Vec3::new(unit(), unit(), unit());
            let n = Vec3::new(unit() - 0.5, unit() - 0.5, unit() - 0.5).try_normalize().unwrap_or(Vec3::Y);
            out.push((p, n));
        }
        out.truncate(out.len() / 8 * 8);
        out
    }

    /// The points in groups of eight, each with its lanes `(p, n, l)` for `light` and the
    /// same values per point.
    type Group =
        ([(Vec3, Vec3, Vec3); 8], <F32x8 as Lane>::Vec3, <F32x8 as Lane>::Vec3, <F32x8 as Lane>::Vec3);
    fn groups(scene: &Scene, light: &Light) -> Vec<Group> {
        points(scene)
            .chunks_exact(8)
            .map(|chunk| {
                let one: [(Vec3, Vec3, Vec3); 8] =
                    std::array::from_fn(|k| (chunk[k].0, chunk[k].1, to_light(light, chunk[k].0)));
                let lanes = |f: fn(&(Vec3, Vec3, Vec3)) -> Vec3| Vector::from_fn(|k| f(&one[k]));
                (one, lanes(|o| o.0), lanes(|o| o.1), lanes(|o| o.2))
            })
            .collect()
    }

    fn to_light(light: &Light, p: Vec3) -> Vec3 {
        match light {
            Light::Directional(d) => -d.direction(),
            Light::Point(q) => (q.position - p).normalize_or(Vec3::Y),
            Light::Spot(s) => (s.position - p).normalize_or(Vec3::Y),
        }
    }

    #[test]
    fn the_tile_bounds_change_no_value() {
        // The same map with bounds that decide nothing reads every block in full.
        for softness in [0.5, 1.0, 1.3, 2.0] {
            let (s, maps) = setup(softness);
            for (i, light) in s.lights.iter().enumerate() {
                let map = maps.map(i).unwrap();
                let mut open = map.clone();
                open.bounds.fill([f32::NEG_INFINITY, f32::INFINITY]);
                let (mut lit, mut dark) = (0, 0);
                for (p, n) in points(&s) {
                    let l = to_light(light, p);
                    let v = map.visibility_at(p, n, l);
                    assert_eq!(v.to_bits(), open.visibility_at(p, n, l).to_bits(), "{softness} {p} {n}");
                    lit += (v == 1.0) as usize;
                    dark += (v == 0.0) as usize;
                }
                assert!(lit > 100 && dark > 10, "softness {softness}, light {i}: {lit} lit, {dark} dark");
            }
        }
    }

    #[test]
    fn the_unit_block_is_the_grid_of_bilinear_taps() {
        // Taps one texel apart read as one block give what each tap's own bilinear
        // comparison gives, up to rounding.
        for softness in [0.5, 1.0, 2.0] {
            let (s, maps) = setup(softness);
            for (i, light) in s.lights.iter().enumerate() {
                let map = maps.map(i).unwrap();
                let Kernel::Unit { taps } = map.kernel else {
                    panic!("softness {softness} is a unit kernel")
                };
                let mut spread = map.clone();
                spread.kernel = Kernel::Spread { offsets: (0..taps).map(|k| k as f32).collect() };
                let mut between = 0;
                for (p, n) in points(&s) {
                    let l = to_light(light, p);
                    let (a, b) = (map.visibility_at(p, n, l), spread.visibility_at(p, n, l));
                    assert!((a - b).abs() < 1e-5, "softness {softness} at {p}: {a} vs {b}");
                    between += (a > 0.0 && a < 1.0) as usize;
                }
                assert!(between > 10, "softness {softness}, light {i}: {between} points in a penumbra");
            }
        }
    }

    /// V of a unit kernel with every lane's block read in full, texel by texel across the
    /// lanes, and no tile bounds: the lookup as it was before the first projection was cut
    /// to the depth, lanes the bounds decide were skipped and open lanes read their blocks
    /// row by row.
    fn gathered<L: Lane>(map: &ShadowMap, p: L::Vec3, n: L::Vec3, l: L::Vec3) -> L {
        let Kernel::Unit { taps } = map.kernel else { panic!("a unit kernel") };
        // The offsets and projections: both points located in full.
        let (_, _, _, d0, reached0) = map.locate::<L>(p);
        let c = n.dot(l);
        let front = c.ge(L::splat(0.0));
        let n_l = L::Vec3::select(front, n, -n);
        let c = L::select(front, c, -c);
        let step = L::splat(map.shadow.footprint()) * map.texel_size(d0);
        let moved = p + n_l * (L::splat(map.shadow.normal_offset) * step);
        let (face, x, y, d, reached) = map.locate::<L>(moved);
        let tan = ((L::splat(1.0) - c * c).max(L::splat(0.0)).sqrt() / c).min(L::splat(MAX_SLOPE));
        let slope = L::select(c.gt(L::splat(0.0)), tan, L::splat(MAX_SLOPE));
        let depth = d - L::splat(map.shadow.depth_bias) * step * slope;
        let (one, zero) = (L::splat(1.0), L::splat(0.0));
        let side = map.side;
        let soft = map.shadow.softness;
        let w = reach(soft);
        let start = L::splat(map.border as f32 - 0.5 - soft);
        let last = (side - w) as f32;
        let (u, v) = (x + start, y + start);
        let (i0, j0) = (u.floor().clamp(0.0, last), v.floor().clamp(0.0, last));
        let (fx, fy) = ((u - i0).clamp(0.0, 1.0), (v - j0).clamp(0.0, 1.0));
        let base = indices(face, i0, j0, side);
        let lit = |o: usize| {
            let t: L = gather(&map.depth, &base, o);
            L::select(t.ge(depth), one, zero)
        };
        let (gx, gy) = (one - fx, one - fy);
        let row = |r: usize| {
            let o = r * side;
            let (first, end) = (lit(o), lit(o + w - 1));
            let mut sum = lit(o + 1);
            for di in 2..w - 1 {
                sum = sum + lit(o + di);
            }
            sum + end + (first - end) * gx
        };
        let (first, end) = (row(0), row(w - 1));
        let mut sum = row(1);
        for r in 2..w - 1 {
            sum = sum + row(r);
        }
        let v = ((sum + end + (first - end) * gy) / L::splat((taps * taps) as f32)).clamp(0.0, 1.0);
        L::select(L::and(reached0, reached), v, L::splat(1.0))
    }

    #[test]
    fn open_lanes_read_alone_give_the_gathered_bits() {
        // Lanes the bounds decide skip their block, the others read theirs row by row: the
        // same bits as every lane's block gathered across the lanes.
        for softness in [0.5, 1.0, 2.0] {
            let (s, maps) = setup(softness);
            for (i, light) in s.lights.iter().enumerate() {
                let map = maps.map(i).unwrap();
                let mut between = 0;
                for (one, p, n, l) in groups(&s, light) {
                    let v = map.visibility::<F32x8>(p, n, l, F32x8::all_set());
                    let reference = gathered::<F32x8>(map, p, n, l);
                    for (k, &(pk, nk, lk)) in one.iter().enumerate() {
                        assert_eq!(
                            v.lane(k).to_bits(),
                            reference.lane(k).to_bits(),
                            "softness {softness}, lane {k}"
                        );
                        let reference = gathered::<f32>(map, pk, nk, lk);
                        assert_eq!(map.visibility_at(pk, nk, lk).to_bits(), reference.to_bits());
                        between += (v.lane(k) > 0.0 && v.lane(k) < 1.0) as usize;
                    }
                }
                assert!(between > 10, "softness {softness}, light {i}: {between} points in a penumbra");
            }
        }
    }

    #[test]
    fn unwanted_lanes_leave_the_wanted_lanes_bits() {
        // Every other lane wanted: those keep the bits of a lookup of all eight, the others
        // are in [0, 1] whatever their block holds (what `Visibility` allows them).
        let wanted = F32x8::from_fn(|k| if k % 2 == 0 { 1.0 } else { -1.0 }).gt(F32x8::splat(0.0));
        for softness in [0.0, 1.0, 1.3] {
            let (s, maps) = setup(softness);
            for (i, light) in s.lights.iter().enumerate() {
                let map = maps.map(i).unwrap();
                for (_, p, n, l) in groups(&s, light) {
                    let all = map.visibility::<F32x8>(p, n, l, F32x8::all_set());
                    let some = map.visibility::<F32x8>(p, n, l, wanted);
                    for k in 0..8 {
                        if k % 2 == 0 {
                            assert_eq!(
                                some.lane(k).to_bits(),
                                all.lane(k).to_bits(),
                                "softness {softness}, lane {k}"
                            );
                        } else {
                            assert!((0.0..=1.0).contains(&some.lane(k)), "softness {softness}, lane {k}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn eight_lanes_give_each_points_bits() {
        for softness in [0.0, 1.0, 1.3] {
            let (s, maps) = setup(softness);
            for (i, light) in s.lights.iter().enumerate() {
                let map = maps.map(i).unwrap();
                for (one, p, n, l) in groups(&s, light) {
                    let v = map.visibility::<F32x8>(p, n, l, F32x8::all_set());
                    for (k, &(pk, nk, lk)) in one.iter().enumerate() {
                        let one = map.visibility_at(pk, nk, lk);
                        assert_eq!(v.lane(k).to_bits(), one.to_bits(), "softness {softness}, lane {k}");
                    }
                }
            }
        }
    }
}
