//! Shadows: does the light reach the point at all?
//!
//! The lecture keeps two questions apart: *shading*, how a lit surface looks (the reflection
//! models), and *shadowing*, whether the light reaches the surface point. This module is the
//! second one's seam. A visibility factor `V ∈ [0, 1]` per light and surface point multiplies
//! that light's direct contribution:
//!
//! ```text
//! Color = ambient + environment + Σ_lights V_light · direct_light
//! ```
//!
//! Ambient light and the environment terms have no single direction, so they are not
//! shadowed. `V = 1` is fully lit, `V = 0` fully in shadow, values between are the
//! penumbra of a filtered shadow map.
//!
//! [`Visibility`] is what the renderer hands to
//! [`ReflectionModel::shade_visible`](crate::ReflectionModel::shade_visible);
//! [`Unshadowed`] (every light reaches every point) is what
//! [`ReflectionModel::shade`](crate::ReflectionModel::shade) uses, and compiles away: the
//! image of a scene without shadows is the same, bit for bit, as before shadows existed.
//!
//! [`Shadow`] is a light's shadow switch and parameters, carried by the light itself
//! (`Directional::shadow`, `Point::shadow`, `Spot::shadow`); the renderer's shadow maps
//! (`illume_raster::shadow`) read it.

use crate::{Incident, Surface};
use illume_lane::Lane;

/// The visibility `V ∈ [0, 1]` of each light at surface points, evaluated per lane.
pub trait Visibility: Sync {
    /// `true` where every light is known to reach every point (`V = 1` everywhere): the
    /// reflection models then skip the factor altogether.
    const NONE: bool = false;

    /// `V` of light number `light` (its index in the light list) at each lane's surface
    /// point, for the light's `incident` there, in the lanes of `wanted` (where the light
    /// reaches and its direct term may be non-zero). Must be total: any finite input gives a
    /// value in [0, 1]; the other lanes' values are any in [0, 1] (the caller discards
    /// them), so a lookup may skip its work there.
    fn visibility<L: Lane>(
        &self,
        light: usize,
        surface: &Surface<L>,
        incident: &Incident<L>,
        wanted: L::Mask,
    ) -> L;
}

/// No shadows: every light reaches every point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Unshadowed;

impl Visibility for Unshadowed {
    const NONE: bool = true;

    #[inline(always)]
    fn visibility<L: Lane>(
        &self,
        _light: usize,
        _surface: &Surface<L>,
        _incident: &Incident<L>,
        _wanted: L::Mask,
    ) -> L {
        L::splat(1.0)
    }
}

/// A light's shadow: the resolution of its shadow map, the filter and the biases.
///
/// The biases are counted in *filter footprints* at the receiving point: `f · t`, where `t`
/// is the world-space size of one shadow-map texel there and `f` the radius in texels that
/// the filter reads (`0.75` for a hard shadow, whose nearest texel may be half a texel away
/// along each axis; `softness + 1` for a filtered one, whose bilinear taps reach one texel
/// beyond the kernel). With `c = |n·l|`:
///
/// ```text
/// p'    = p + n_l · normal_offset · f·t          (n_l: the normal on the light's side)
/// depth = depth_light(p') − depth_bias · f·t · min(tan α, 10),   tan α = √(1 − c²) / c
/// lit   ⇔ depth ≤ the depth the map stores
/// ```
///
/// A plane tilted by α from the light changes its stored depth by `tan α` per unit of
/// lateral distance, so a lookup up to `f·t` away may see the plane up to `f·t·tan α`
/// nearer; the normal offset alone lifts the point by `f·t / cos α > f·t·tan α` in depth,
/// so the defaults leave no acne at any angle, and the slope-scaled bias adds a margin
/// where `cos α` is small. Both shift the shadow's edge by under one texel (peter-panning
/// bounded; the tests check both).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shadow {
    /// Texels per side of the shadow map (of each face for a cube map), in
    /// [[`Shadow::MIN_MAP_SIZE`], [`Shadow::MAX_MAP_SIZE`]]. Default 2048.
    pub map_size: u32,
    /// Percentage-closer filtering radius in texels, in [0, [`Shadow::MAX_SOFTNESS`]]:
    /// 0 is a hard shadow (the nearest texel); above, a fixed grid of bilinear comparisons
    /// over `[−softness, softness]²` texels. Default 1.
    pub softness: f32,
    /// Slope-scaled depth bias in filter footprints, in [0, 16]. Default 0.5.
    pub depth_bias: f32,
    /// Normal offset in filter footprints, in [0, 16]. Default 1.
    pub normal_offset: f32,
}

impl Shadow {
    /// The default map size, 2048 texels per side.
    pub const DEFAULT_MAP_SIZE: u32 = 2048;
    /// The smallest map size.
    pub const MIN_MAP_SIZE: u32 = 16;
    /// The largest map size (a point light's cube map at this size, with its border and
    /// its min/max tiles, holds about 2.3 GiB).
    pub const MAX_MAP_SIZE: u32 = 8192;
    /// The largest filter radius, in texels.
    pub const MAX_SOFTNESS: f32 = 16.0;
    /// The largest bias or offset, in filter footprints.
    pub const MAX_BIAS: f32 = 16.0;

    /// The filter radius `f` in texels that the biases are counted in (see the type's doc).
    #[inline]
    pub fn footprint(&self) -> f32 {
        if self.softness > 0.0 {
            self.softness + 1.0
        } else {
            0.75
        }
    }

    /// The first value out of range, as `(key, message)`: `map_size`, `softness`,
    /// `depth_bias` or `normal_offset`.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        if !(Shadow::MIN_MAP_SIZE..=Shadow::MAX_MAP_SIZE).contains(&self.map_size) {
            return Err((
                "shadow_map_size",
                format!(
                    "must be in [{}, {}], not {}",
                    Shadow::MIN_MAP_SIZE,
                    Shadow::MAX_MAP_SIZE,
                    self.map_size
                ),
            ));
        }
        let range = |key, v: f32, max: f32| {
            if (0.0..=max).contains(&v) {
                Ok(())
            } else {
                Err((key, format!("must be in [0, {max}], not {v}")))
            }
        };
        range("shadow_softness", self.softness, Shadow::MAX_SOFTNESS)?;
        range("shadow_bias", self.depth_bias, Shadow::MAX_BIAS)?;
        range("shadow_normal_offset", self.normal_offset, Shadow::MAX_BIAS)
    }
}

impl Default for Shadow {
    fn default() -> Shadow {
        Shadow { map_size: Shadow::DEFAULT_MAP_SIZE, softness: 1.0, depth_bias: 0.5, normal_offset: 1.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Directional, Light, Material, PhongIllumination, ReflectionModel, Rgb};
    use glam::Vec3;

    /// Light 0 fully visible, light 1 at half, light 2 in shadow.
    struct Fixed;
    impl Visibility for Fixed {
        fn visibility<L: Lane>(&self, light: usize, _s: &Surface<L>, _i: &Incident<L>, _w: L::Mask) -> L {
            L::splat([1.0, 0.5, 0.0][light])
        }
    }

    #[test]
    fn visibility_scales_each_lights_direct_term_and_leaves_ambient_alone() {
        let m = Material::new(Rgb::new(0.8, 0.4, 0.2));
        let model = PhongIllumination::default();
        let surface = Surface::new(Vec3::ZERO, Vec3::Y, Vec3::new(0.3, 2.0, 0.1));
        let l = |d: Vec3, s: f32| Light::from(Directional::new(d, Rgb::splat(s)));
        let lights =
            [l(Vec3::new(0.2, -1.0, 0.0), 0.5), l(Vec3::new(-0.3, -1.0, 0.4), 0.7), l(Vec3::NEG_Y, 0.9)];
        let sa = Rgb::splat(0.2);
        let got = model.shade_visible(&m, &surface, &lights, sa, &Fixed);
        let ambient = model.ambient(&m, sa);
        let direct = |i: usize| model.shade(&m, &surface, &lights[i..=i], Rgb::BLACK);
        let expect = ambient + direct(0) + direct(1) * 0.5;
        assert!((got - expect).max_channel().abs() < 1e-6, "{got:?} vs {expect:?}");
        // Unshadowed is the plain shade, bit for bit.
        assert_eq!(
            model.shade_visible(&m, &surface, &lights, sa, &Unshadowed),
            model.shade(&m, &surface, &lights, sa)
        );
    }

    #[test]
    fn defaults_are_in_range_and_out_of_range_values_are_named() {
        assert_eq!(Shadow::default().check(), Ok(()));
        assert_eq!(Shadow { map_size: 8, ..Shadow::default() }.check().unwrap_err().0, "shadow_map_size");
        assert_eq!(Shadow { softness: -1.0, ..Shadow::default() }.check().unwrap_err().0, "shadow_softness");
        assert_eq!(
            Shadow { softness: f32::NAN, ..Shadow::default() }.check().unwrap_err().0,
            "shadow_softness"
        );
        assert_eq!(Shadow { depth_bias: 17.0, ..Shadow::default() }.check().unwrap_err().0, "shadow_bias");
        assert_eq!(Shadow::default().footprint(), 2.0);
        assert_eq!(Shadow { softness: 0.0, ..Shadow::default() }.footprint(), 0.75);
    }
}
