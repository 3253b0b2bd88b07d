//! Phong shading of the Phong illumination model, eight pixels at a time.
//!
//! The same pipeline as [`PhongShading`](super::PhongShading) (normals and positions
//! interpolated perspective-correct, the normal renormalized, the model evaluated per
//! pixel), specialised to [`PhongIllumination`] so that the per-pixel evaluation runs over
//! [`Lane`]s:
//!
//! ```text
//! Color = M_a * S_ambient + Σ_lights [n·l > 0] (M_d * S · n·l + M_s * S · lobe^p)
//! lobe  = max(0, v·r), r = 2(n·l)n − l        (Phong)
//!       = max(0, n·h), h = (l + v)/|l + v|     (Blinn-Phong)
//! ```
//!
//! exactly as `illume_lighting::reflection::phong` states it, with `x^p` from
//! [`simd::pow`](crate::simd::pow). Directional lights and unattenuated point lights are
//! evaluated in lanes; other lights (spots, attenuated points) ask
//! [`Light::incident`](illume_lighting::Light::incident) lane by lane, so their rules live
//! in one place. The scalar [`Shader::fragment`] runs the same code on one-pixel lanes: the
//! batched and the scalar path give the same colour, bit for bit.
//!
//! What the lights are added to is a [`Start`]: the ambient term ([`AmbientTerm`]), or for
//! the environment-mapped models ambient plus environment
//! ([`EnvLanes`](super::EnvLanes)).

use super::phong::PositionNormal;
use super::{LaneShader, ShadeContext, Shader, ATTRIBUTES};
use crate::simd::{pow, F32x8, Lane, LANES};
use glam::Vec3;
use illume_lighting::{Attenuation, Light, PhongIllumination, Rgb, Specular};

/// What the lights' contributions are added to, per pixel.
pub trait Start: Sync {
    /// The colour before the lights at `N` pixels with positions `p`, unit normals `n` and
    /// unit view vectors `v` (as `Surface::new` makes them), given the ambient term
    /// `M_a * S_ambient`.
    fn start<L: Lane>(&self, ambient: Rgb, p: [L; 3], n: [L; 3], v: [L; 3]) -> [L; 3];
}

/// The Phong illumination model alone: the lights are added to the ambient term.
#[derive(Clone, Copy, Debug)]
pub struct AmbientTerm;

impl Start for AmbientTerm {
    #[inline(always)]
    fn start<L: Lane>(&self, a: Rgb, _p: [L; 3], _n: [L; 3], _v: [L; 3]) -> [L; 3] {
        [L::splat(a.r), L::splat(a.g), L::splat(a.b)]
    }
}

/// Phong shading of the Phong illumination model, evaluated in lanes, with the lights added
/// to `S` ([`AmbientTerm`] unless another model's terms come first).
pub struct PhongLanes<'a, S = AmbientTerm> {
    ctx: ShadeContext<'a, PhongIllumination>,
    /// `M_a * S_ambient`, or black when the ambient term is off.
    ambient: Rgb,
    start: S,
}

impl<'a> PhongLanes<'a> {
    /// The shader for one draw.
    pub fn new(ctx: ShadeContext<'a, PhongIllumination>) -> PhongLanes<'a> {
        PhongLanes::starting_from(ctx, AmbientTerm)
    }
}

impl<'a, S: Start> PhongLanes<'a, S> {
    /// The shader for one draw, with the lights added to `start`.
    pub fn starting_from(ctx: ShadeContext<'a, PhongIllumination>, start: S) -> PhongLanes<'a, S> {
        use illume_lighting::ReflectionModel;
        let ambient = ctx.model.ambient(ctx.material, ctx.ambient);
        PhongLanes { ctx, ambient, start }
    }

    /// The colour at `N` pixels with interpolated positions `p` and normals `n`.
    #[inline(always)]
    pub(crate) fn shade<L: Lane>(&self, p: [L; 3], n: [L; 3]) -> [L; 3] {
        let zero = L::splat(0.0);
        let one = L::splat(1.0);
        let eye = self.ctx.eye;
        // Surface::new: v = normalize(eye − p) (else +z), n normalized (else v).
        let v = [L::splat(eye.x) - p[0], L::splat(eye.y) - p[1], L::splat(eye.z) - p[2]];
        let v = try_normalize(v, [zero, zero, one]);
        let n = try_normalize(n, v);

        let model = self.ctx.model;
        let m = self.ctx.material;
        let mut c = self.start.start(self.ambient, p, n, v);
        for light in self.ctx.lights {
            let (l, s, valid) = incident(light, p);
            let n_dot_l = dot(n, l);
            let lit = L::and(valid, n_dot_l.gt(zero));
            if !L::any(lit) {
                continue;
            }
            let mut add = [zero; 3];
            if model.terms.diffuse {
                let k = [m.diffuse.r, m.diffuse.g, m.diffuse.b];
                for i in 0..3 {
                    add[i] = add[i] + L::splat(k[i]) * s[i] * n_dot_l;
                }
            }
            if model.terms.specular {
                let lobe = match model.specular {
                    Specular::Phong => {
                        let two_ndl = L::splat(2.0) * n_dot_l;
                        let r = [two_ndl * n[0] - l[0], two_ndl * n[1] - l[1], two_ndl * n[2] - l[2]];
                        pow(dot(v, r).max(zero), m.shininess)
                    }
                    Specular::BlinnPhong => {
                        let h = [l[0] + v[0], l[1] + v[1], l[2] + v[2]];
                        let (h, ok) = normalized(h);
                        L::select(ok, pow(dot(n, h).max(zero), m.shininess), zero)
                    }
                };
                let k = [m.specular.r, m.specular.g, m.specular.b];
                for i in 0..3 {
                    add[i] = add[i] + L::splat(k[i]) * s[i] * lobe;
                }
            }
            for i in 0..3 {
                c[i] = c[i] + L::select(lit, add[i], zero);
            }
        }
        c
    }
}

#[inline(always)]
fn dot<L: Lane>(a: [L; 3], b: [L; 3]) -> L {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a/|a|` and whether that is finite and nonzero (glam's `try_normalize` test).
#[inline(always)]
fn normalized<L: Lane>(a: [L; 3]) -> ([L; 3], L::Mask) {
    let rcp = L::splat(1.0) / dot(a, a).sqrt();
    let ok = L::and(rcp.finite(), rcp.gt(L::splat(0.0)));
    ([a[0] * rcp, a[1] * rcp, a[2] * rcp], ok)
}

#[inline(always)]
fn try_normalize<L: Lane>(a: [L; 3], fallback: [L; 3]) -> [L; 3] {
    let (u, ok) = normalized(a);
    [L::select(ok, u[0], fallback[0]), L::select(ok, u[1], fallback[1]), L::select(ok, u[2], fallback[2])]
}

/// `(l, S, reaches)` per lane for `light` at positions `p`.
#[inline(always)]
fn incident<L: Lane>(light: &Light, p: [L; 3]) -> ([L; 3], [L; 3], L::Mask) {
    let color = |c: Rgb| [L::splat(c.r), L::splat(c.g), L::splat(c.b)];
    match light {
        Light::Directional(d) => {
            let l = -d.direction();
            let all = L::splat(0.0).gt(L::splat(-1.0));
            ([L::splat(l.x), L::splat(l.y), L::splat(l.z)], color(d.color), all)
        }
        Light::Point(pt) if pt.attenuation == Attenuation::None => {
            // direction_and_distance: d / |d|, none where |d|² is zero or not finite.
            let d = [
                L::splat(pt.position.x) - p[0],
                L::splat(pt.position.y) - p[1],
                L::splat(pt.position.z) - p[2],
            ];
            let len2 = dot(d, d);
            let ok = L::and(len2.gt(L::splat(0.0)), len2.finite());
            let len = len2.sqrt();
            ([d[0] / len, d[1] / len, d[2] / len], color(pt.color), ok)
        }
        _ => {
            // Lane by lane through the light's own rules.
            let mut l = [[0.0f32; LANES]; 3];
            let mut s = [[0.0f32; LANES]; 3];
            let mut ok = [0.0f32; LANES];
            for k in 0..L::N {
                let at = Vec3::new(p[0].lane(k), p[1].lane(k), p[2].lane(k));
                if let Some(i) = light.incident(at) {
                    l[0][k] = i.to_light.x;
                    l[1][k] = i.to_light.y;
                    l[2][k] = i.to_light.z;
                    s[0][k] = i.color.r;
                    s[1][k] = i.color.g;
                    s[2][k] = i.color.b;
                    ok[k] = 1.0;
                }
            }
            let lanes = |a: &[f32; LANES]| L::from_fn(|k| a[k]);
            let reach = lanes(&ok).gt(L::splat(0.5));
            ([lanes(&l[0]), lanes(&l[1]), lanes(&l[2])], [lanes(&s[0]), lanes(&s[1]), lanes(&s[2])], reach)
        }
    }
}

/// Interpolates a corner attribute: `Σ w_i a_i` in the order the scalar `blend3` uses.
#[inline(always)]
pub(crate) fn interpolate<L: Lane>(corner: impl Fn(usize) -> [L; 3], b: [L; 3]) -> [L; 3] {
    let (a0, a1, a2) = (corner(0), corner(1), corner(2));
    std::array::from_fn(|i| a0[i] * b[0] + a1[i] * b[1] + a2[i] * b[2])
}

impl<S: Start> Shader for PhongLanes<'_, S> {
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
        super::phong::blend_position_normal(v, w)
    }

    #[inline]
    fn fragment(&self, _face: &(), c: &[PositionNormal; 3], b: [f32; 3]) -> Rgb {
        let p = interpolate(|i| c[i].position.to_array(), b);
        let n = interpolate(|i| c[i].normal.to_array(), b);
        let [r, g, bl] = self.shade::<f32>(p, n);
        Rgb::new(r, g, bl)
    }
}

impl<S: Start> LaneShader for PhongLanes<'_, S> {
    #[inline(always)]
    fn attributes(&self, _face: &(), c: &[PositionNormal; 3], b: [F32x8; 3]) -> [F32x8; ATTRIBUTES] {
        let splat = |v: Vec3| [F32x8::splat(v.x), F32x8::splat(v.y), F32x8::splat(v.z)];
        let p = interpolate(|i| splat(c[i].position), b);
        let n = interpolate(|i| splat(c[i].normal), b);
        [p[0], p[1], p[2], n[0], n[1], n[2]]
    }

    #[inline(always)]
    fn shade_lanes(&self, a: [F32x8; ATTRIBUTES]) -> [F32x8; 3] {
        self.shade::<F32x8>([a[0], a[1], a[2]], [a[3], a[4], a[5]])
    }
}
