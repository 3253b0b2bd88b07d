//! Shadow maps: the visibility `V` of each shadowed light, from depth rendered by the same
//! rasterizer.
//!
//! For each light whose [`Shadow`] is set, the objects that cast shadows are drawn once per
//! frame, seen from the light, by [`pipeline::draw`] with a depth-only shader: the same
//! clipping, fill rule and strict depth test as the image, so a map is the same byte for
//! byte at any thread count. Each texel keeps the *linear* depth along the map's axis
//! (interpolated perspective-correct, as the shader's varying, not the depth buffer's
//! `z/w`), so every kind of map compares distances in world units.
//!
//! | light | map | depth per texel |
//! |---|---|---|
//! | directional | orthographic, looking along the light, fitted to the scene's bounds | distance along the light's direction |
//! | spot, θ ≤ 80° | perspective, field of view 2θ (the cone's), square | distance along the cone's axis |
//! | point, or spot with θ > 80° | cube map: six 90° faces in the environment cube maps' order and orientation ([`face_coordinates`]) | distance along the face's axis (the major axis) |
//!
//! A lookup at a surface point `p` with unit normal `n` under a light at `l`
//! ([`Shadow`]'s biases, in filter footprints `f·t`, `t` the world size of one texel at `p`):
//! `p' = p + n_l·normal_offset·f·t`, projected into the map; compared with
//! `depth(p') − depth_bias·f·t·min(tan α, 10)`. A hard shadow (`softness = 0`) compares with
//! the nearest texel; a soft one averages an `N × N` grid of bilinear comparisons
//! (percentage-closer filtering) spread evenly over `[−softness, softness]²` texels, with
//! `N = min(⌈2·softness⌉ + 1, 9)` so that neighbouring taps are at most a texel apart. The
//! kernel depends only on the light's settings: the same at every pixel and every run.
//! Lookups beyond a map's edge take its edge texels (clamped); a point behind a spot map's
//! light is lit (the spot does not reach it anyway).
//!
//! Evaluated per point of each lane, as the cube-map lookups are: the same scalar code for
//! one point and for eight, so lanes and one-at-a-time give the same bits. No allocation, no
//! trigonometry (tangents from `√(1 − c²)/c`) and no dynamic dispatch per pixel.

use crate::framebuffer::Framebuffer;
use crate::pipeline::{self, DrawParams, Progress};
use crate::shading::Shader;
use glam::{Mat4, Vec3, Vec4};
use illume_lighting::environment::cubemap::{face_coordinates, Face};
use illume_lighting::{Incident, Lane, Light, Rgb, Shadow, Surface, Vector, Visibility};
use illume_scene::{Aabb, InputError, Scene};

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

/// One light's shadow map: depth per texel, row-major, faces one after another.
#[derive(Clone, Debug)]
pub struct ShadowMap {
    shadow: Shadow,
    projection: Projection,
    size: usize,
    depth: Vec<f32>,
    /// Bilinear tap offsets of the kernel in texels (empty: a hard shadow).
    taps: Vec<f32>,
}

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
            let texels = shadow.map_size as u64 * shadow.map_size as u64;
            bytes += texels * 4 * if cube(light) { 6 } else { 1 };
            largest = largest.max(texels);
        }
        // The maps, and one framebuffer (colour and depth, 16 bytes a texel) to draw them.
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

impl ShadowMap {
    fn build(scene: &Scene, light: &Light, shadow: Shadow, bounds: &Aabb, fb: &mut Framebuffer) -> ShadowMap {
        let size = shadow.map_size as usize;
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
                let clip = Mat4::orthographic_rh_gl(-half, half, -half, half, 0.0, far) * basis.view();
                (Projection::Orthographic { basis, half }, vec![(basis, clip)])
            }
            Light::Spot(s) if !cube(light) => {
                let basis = Basis::looking(s.position, s.direction());
                let (near, far) = depth_range(s.position, bounds);
                let fov = 2.0 * s.angle();
                let clip = Mat4::perspective_rh_gl(fov, 1.0, near, far) * basis.view();
                (Projection::Perspective { basis, tan: s.angle().tan() }, vec![(basis, clip)])
            }
            Light::Spot(_) | Light::Point(_) => {
                let origin = match light {
                    Light::Spot(s) => s.position,
                    Light::Point(p) => p.position,
                    Light::Directional(_) => unreachable!("a directional light has an orthographic map"),
                };
                let (near, far) = depth_range(origin, bounds);
                let projection = Mat4::perspective_rh_gl(std::f32::consts::FRAC_PI_2, 1.0, near, far);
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
        let mut depth = vec![f32::INFINITY; size * size * views.len()];
        let background = Rgb::new(f32::INFINITY, 0.0, 0.0);
        let progress = Progress::new(0, None);
        for (face, (basis, clip)) in views.iter().enumerate() {
            if fb.width == size as i32 && fb.height == size as i32 {
                fb.clear(background);
            } else {
                *fb = Framebuffer::new(size as i32, size as i32, background);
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
                pipeline::draw(fb, &shader, &params, &progress);
            }
            let out = &mut depth[face * size * size..(face + 1) * size * size];
            for tile in fb.tiles() {
                if tile.is_blank() {
                    continue;
                }
                let (w, h) = (tile.width as usize, tile.height as usize);
                for y in 0..h {
                    let row = (tile.y0 as usize + y) * size + tile.x0 as usize;
                    for (d, c) in out[row..row + w].iter_mut().zip(&tile.color()[y * w..(y + 1) * w]) {
                        *d = c.r;
                    }
                }
            }
        }
        ShadowMap { shadow, projection, size, depth, taps: kernel(shadow.softness) }
    }

    /// The map's resolution, texels per side.
    pub fn size(&self) -> usize {
        self.size
    }

    /// The light's shadow settings.
    pub fn shadow(&self) -> Shadow {
        self.shadow
    }

    /// The stored depth of texel `(column, row)` of face `face` (0 unless a cube map).
    pub fn texel(&self, face: usize, column: usize, row: usize) -> f32 {
        self.depth[(face * self.size + row) * self.size + column]
    }

    /// `(face, column, row, depth)` of world point `p` in the map, columns and rows in
    /// texels (texel `i` spans `[i, i + 1)`), or `None` behind a perspective map's light.
    #[inline]
    pub fn project(&self, p: Vec3) -> Option<(usize, f32, f32, f32)> {
        let n = self.size as f32;
        match self.projection {
            Projection::Orthographic { basis, half } => {
                let q = basis.local(p);
                Some((0, (q.x / half * 0.5 + 0.5) * n, (0.5 - q.y / half * 0.5) * n, q.z))
            }
            Projection::Perspective { basis, tan } => {
                let q = basis.local(p);
                if q.z.is_nan() || q.z <= 0.0 {
                    return None;
                }
                let s = 1.0 / (q.z * tan);
                Some((0, (q.x * s * 0.5 + 0.5) * n, (0.5 - q.y * s * 0.5) * n, q.z))
            }
            Projection::Cube { origin } => {
                let q = p - origin;
                let (face, s, t) = face_coordinates(q);
                let d = q.x.abs().max(q.y.abs()).max(q.z.abs());
                Some((face as usize, s * n, t * n, d))
            }
        }
    }

    /// The world-space size of one texel at depth `depth`.
    #[inline]
    fn texel_size(&self, depth: f32) -> f32 {
        let n = self.size as f32;
        match self.projection {
            Projection::Orthographic { half, .. } => 2.0 * half / n,
            Projection::Perspective { tan, .. } => 2.0 * depth.max(0.0) * tan / n,
            Projection::Cube { .. } => 2.0 * depth.max(0.0) / n,
        }
    }

    /// 1 where the stored depth of texel `(i, j)` (clamped to the face) is not nearer than
    /// `depth`, else 0.
    #[inline]
    fn lit(&self, face: usize, i: i32, j: i32, depth: f32) -> f32 {
        let last = self.size as i32 - 1;
        let (i, j) = (i.clamp(0, last) as usize, j.clamp(0, last) as usize);
        if depth <= self.texel(face, i, j) {
            1.0
        } else {
            0.0
        }
    }

    /// The bilinear comparison at `(x, y)` in texels.
    #[inline]
    fn bilinear(&self, face: usize, x: f32, y: f32, depth: f32) -> f32 {
        let (x, y) = (x - 0.5, y - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (i, j) = (x0 as i32, y0 as i32);
        let top = self.lit(face, i, j, depth) * (1.0 - fx) + self.lit(face, i + 1, j, depth) * fx;
        let bottom = self.lit(face, i, j + 1, depth) * (1.0 - fx) + self.lit(face, i + 1, j + 1, depth) * fx;
        top * (1.0 - fy) + bottom * fy
    }

    /// V at one world point `p` with unit normal `n`, for the unit direction to the light `l`.
    #[inline]
    pub fn visibility_at(&self, p: Vec3, n: Vec3, l: Vec3) -> f32 {
        let Some((_, _, _, d0)) = self.project(p) else { return 1.0 };
        let c = n.dot(l);
        let (n_l, c) = if c >= 0.0 { (n, c) } else { (-n, -c) };
        let step = self.shadow.footprint() * self.texel_size(d0);
        let moved = p + n_l * (self.shadow.normal_offset * step);
        let Some((face, x, y, d)) = self.project(moved) else { return 1.0 };
        let slope = if c > 0.0 { ((1.0 - c * c).max(0.0).sqrt() / c).min(MAX_SLOPE) } else { MAX_SLOPE };
        let depth = d - self.shadow.depth_bias * step * slope;
        if self.taps.is_empty() {
            return self.lit(face, x.floor() as i32, y.floor() as i32, depth);
        }
        let mut sum = 0.0;
        for &oy in &self.taps {
            for &ox in &self.taps {
                sum += self.bilinear(face, x + ox, y + oy, depth);
            }
        }
        sum / (self.taps.len() * self.taps.len()) as f32
    }
}

/// The tap offsets per axis of a soft shadow's kernel: `N = min(⌈2r⌉ + 1, 9)` taps spread
/// evenly over `[−r, r]`; none for a hard shadow.
fn kernel(softness: f32) -> Vec<f32> {
    if softness.is_nan() || softness <= 0.0 {
        return Vec::new();
    }
    let n = ((2.0 * softness).ceil() as usize + 1).min(MAX_TAPS);
    (0..n).map(|k| -softness + 2.0 * softness * k as f32 / (n - 1) as f32).collect()
}

impl Visibility for ShadowMaps {
    #[inline(always)]
    fn visibility<L: Lane>(&self, light: usize, surface: &Surface<L>, incident: &Incident<L>) -> L {
        match self.map(light) {
            None => L::splat(1.0),
            Some(map) => L::from_fn(|k| {
                map.visibility_at(surface.position.lane(k), surface.normal.lane(k), incident.to_light.lane(k))
            }),
        }
    }
}
