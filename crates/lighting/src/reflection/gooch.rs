//! Gooch shading (Gooch, Gooch, Shirley, Cohen 1998): a blend between a cool and a warm colour.
//!
//! ```text
//! k_cool = k_blue   + α·k_d,      k_blue   = (0, 0, b)
//! k_warm = k_yellow + β·k_d,      k_yellow = (y, y, 0)
//! w      = (1 + n·l) / 2                              (the blend weight, in [0, 1])
//! Color  = w·k_warm + (1 − w)·k_cool  [+ M_s * S · max(0, v·r)^p where n·l > 0]
//! ```
//!
//! with k_d the material's diffuse colour M_d, n the unit normal and l the unit direction to
//! the light. The paper's defaults are b = 0.4, y = 0.4, α = 0.2, β = 0.6.
//!
//! **Convention**: the warm side faces the light. At n·l = 1 the colour is k_warm, at
//! n·l = −1 it is k_cool, and the terminator (n·l = 0) is halfway between. (The paper's
//! equation is often quoted with the weights the other way round; which colour faces the
//! light is what matters, and the paper's figures show the warm side lit.)
//!
//! **Several lights** ([`Gooch::shade`]): the tone is one blend, not a sum, so that any light
//! set stays between k_cool and k_warm. The blend weight is the mean of the lights' weights
//! w_i = (1 + n·l_i)/2, each weighted by the luminance Y(S_i) of the light colour that reaches
//! the point:
//!
//! ```text
//! w = Σ_i Y(S_i)·w_i / Σ_i Y(S_i)          (w = 0, pure k_cool, where no light reaches)
//! ```
//!
//! A single light of any colour therefore gives exactly the paper's formula; light colours
//! and intensities only weigh the lights against each other (the tones replace the light
//! colour). A light that does not reach the point (outside a spot's cone) does not count.
//! The optional highlight is the Phong illumination model's specular term, summed over the
//! lights with their colours as usual; the model has no ambient term (k_cool is the unlit
//! colour).

use super::{ReflectionModel, Specular};
use crate::{Incident, Light, Material, Rgb, Surface};
use illume_lane::{Lane, Vector};

/// The Gooch cool-to-warm tone model with an optional highlight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gooch {
    /// b: the blue of k_blue = (0, 0, b), in [0, 1].
    pub blue: f32,
    /// y: the yellow of k_yellow = (y, y, 0), in [0, 1].
    pub yellow: f32,
    /// α: how much of M_d the cool colour takes, in [0, 1].
    pub alpha: f32,
    /// β: how much of M_d the warm colour takes, in [0, 1].
    pub beta: f32,
    /// The highlight on top: the Phong illumination model's specular term with this lobe,
    /// M_s and p; `None` for no highlight.
    pub highlight: Option<Specular>,
}

impl Default for Gooch {
    /// The paper's values, b = 0.4, y = 0.4, α = 0.2, β = 0.6, with a Phong highlight.
    fn default() -> Gooch {
        Gooch { blue: 0.4, yellow: 0.4, alpha: 0.2, beta: 0.6, highlight: Some(Specular::Phong) }
    }
}

impl Gooch {
    /// k_cool = (0, 0, b) + α·k_d.
    #[inline]
    pub fn k_cool<L: Lane>(&self, kd: Rgb<L>) -> Rgb<L> {
        Rgb::uniform(Rgb::new(0.0, 0.0, self.blue)) + kd * L::splat(self.alpha)
    }

    /// k_warm = (y, y, 0) + β·k_d.
    #[inline]
    pub fn k_warm<L: Lane>(&self, kd: Rgb<L>) -> Rgb<L> {
        Rgb::uniform(Rgb::new(self.yellow, self.yellow, 0.0)) + kd * L::splat(self.beta)
    }

    /// The tone for blend weight `w` ∈ [0, 1]: `w·k_warm + (1 − w)·k_cool`.
    #[inline(always)]
    pub fn tone<L: Lane>(&self, kd: Rgb<L>, w: L) -> Rgb<L> {
        self.k_cool(kd).lerp(self.k_warm(kd), w)
    }

    /// The highlight one light adds (zero where n·l ≤ 0 or without a highlight).
    #[inline(always)]
    fn highlight<L: Lane>(
        &self,
        material: &Material<L>,
        surface: &Surface<L>,
        light: &Incident<L>,
    ) -> Rgb<L> {
        let Some(lobe) = self.highlight else { return Rgb::black() };
        let n_dot_l = surface.normal.dot(light.to_light);
        let lit = n_dot_l.gt(L::splat(0.0));
        if !L::any(lit) {
            return Rgb::black();
        }
        let s = lobe.lobe(surface, light.to_light, n_dot_l, material.shininess);
        Rgb::select(lit, material.specular * light.color * s, Rgb::black())
    }
}

/// The blend weight `w = (1 + n·l) / 2`.
#[inline(always)]
pub fn blend_weight<L: Lane>(n_dot_l: L) -> L {
    ((L::splat(1.0) + n_dot_l) * L::splat(0.5)).clamp(0.0, 1.0)
}

impl ReflectionModel for Gooch {
    /// None: k_cool is the colour a point gets without light.
    #[inline]
    fn ambient<L: Lane>(&self, _material: &Material<L>, _s_ambient: Rgb) -> Rgb<L> {
        Rgb::black()
    }

    /// The colour under this light alone: the tone for its n·l and its highlight.
    #[inline(always)]
    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L> {
        let w = blend_weight(surface.normal.dot(light.to_light));
        self.tone(material.diffuse, w) + self.highlight(material, surface, light)
    }

    /// One tone for all lights (their weights averaged by luminance, see the module doc),
    /// plus each light's highlight.
    #[inline(always)]
    fn shade<L: Lane>(
        &self,
        material: &Material<L>,
        surface: &Surface<L>,
        lights: &[Light],
        _: Rgb,
    ) -> Rgb<L> {
        let zero = L::splat(0.0);
        let (mut weighted, mut total, mut highlights) = (zero, zero, Rgb::black());
        Light::each::<L>(lights, surface.position, |incident, reaches| {
            let y = L::select(reaches, incident.color.luminance().max(zero), zero);
            weighted = weighted + y * blend_weight(surface.normal.dot(incident.to_light));
            total = total + y;
            highlights += Rgb::select(reaches, self.highlight(material, surface, incident), Rgb::black());
        });
        let w = L::select(total.gt(zero), weighted / total, zero);
        self.tone(material.diffuse, w) + highlights
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Directional, Spot};
    use glam::Vec3;

    fn mat() -> Material {
        Material {
            ambient: Rgb::new(0.9, 0.9, 0.9),
            diffuse: Rgb::new(0.6, 0.3, 0.1),
            specular: Rgb::splat(0.5),
            shininess: 20.0,
            ..Material::default()
        }
    }

    fn close(a: Rgb, b: Rgb) -> bool {
        (a - b).to_array().iter().all(|c| c.abs() < 1e-6)
    }

    #[test]
    fn paper_defaults_give_k_warm_facing_the_light_and_k_cool_away() {
        let m = mat();
        let g = Gooch { highlight: None, ..Gooch::default() };
        // k_warm = (0.4, 0.4, 0) + 0.6·k_d, k_cool = (0, 0, 0.4) + 0.2·k_d, by hand.
        let warm = Rgb::new(0.4 + 0.36, 0.4 + 0.18, 0.06);
        let cool = Rgb::new(0.12, 0.06, 0.4 + 0.02);
        let surface = Surface { position: Vec3::ZERO, normal: Vec3::Y, to_eye: Vec3::Y };
        let from = |dir: Vec3| [Light::from(Directional::new(-dir, Rgb::new(0.7, 0.2, 0.9)))];
        // n·l = 1: the light straight above.
        assert!(close(g.shade(&m, &surface, &from(Vec3::Y), Rgb::WHITE), warm));
        // n·l = −1: the light straight below.
        assert!(close(g.shade(&m, &surface, &from(Vec3::NEG_Y), Rgb::WHITE), cool));
        // n·l = 0: halfway.
        let half = g.shade(&m, &surface, &from(Vec3::X), Rgb::WHITE);
        assert!(close(half, (warm + cool) * 0.5));
        // n·l = cos 60° = 0.5: w = 0.75.
        let l = Vec3::new(60f32.to_radians().sin(), 0.5, 0.0);
        let c = g.shade(&m, &surface, &from(l), Rgb::WHITE);
        assert!(close(c, warm * 0.75 + cool * 0.25), "{c:?}");
    }

    #[test]
    fn several_lights_blend_by_luminance_and_stay_between_cool_and_warm() {
        let m = mat();
        let g = Gooch { highlight: None, ..Gooch::default() };
        let surface = Surface { position: Vec3::ZERO, normal: Vec3::Y, to_eye: Vec3::Y };
        // A bright light above (w = 1) and one a third as bright below (w = 0):
        // w = (3·1 + 1·0) / 4.
        let lights = [
            Light::from(Directional::new(Vec3::NEG_Y, Rgb::splat(0.9))),
            Light::from(Directional::new(Vec3::Y, Rgb::splat(0.3))),
        ];
        let c = g.shade(&m, &surface, &lights, Rgb::BLACK);
        assert!(close(c, g.tone(m.diffuse, 0.75f32)), "{c:?}");
        // Two equal lights from above never go past k_warm.
        let two = [lights[0], lights[0]];
        assert!(close(g.shade(&m, &surface, &two, Rgb::BLACK), g.k_warm(m.diffuse)));
        // No light reaches (a spot pointing away): k_cool.
        let spot = [Light::from(Spot::new(Vec3::Y, Vec3::Y, 0.3, Rgb::WHITE))];
        assert!(close(g.shade(&m, &surface, &spot, Rgb::BLACK), g.k_cool(m.diffuse)));
        assert!(close(g.shade(&m, &surface, &[], Rgb::WHITE), g.k_cool(m.diffuse)));
    }

    #[test]
    fn highlight_is_the_phong_specular_term_on_the_lit_side_only() {
        let m = mat();
        let g = Gooch::default();
        let s = Rgb::new(0.8, 0.8, 0.6);
        // Head on: v = r = n = l, the lobe is 1, the highlight M_s * S.
        let surface = Surface { position: Vec3::ZERO, normal: Vec3::Z, to_eye: Vec3::Z };
        let lights = [Light::from(Directional::new(Vec3::NEG_Z, s))];
        let c = g.shade(&m, &surface, &lights, Rgb::BLACK);
        assert!(close(c, g.k_warm(m.diffuse) + m.specular * s), "{c:?}");
        // Light from behind: no highlight, pure cool.
        let behind = [Light::from(Directional::new(Vec3::Z, s))];
        assert!(close(g.shade(&m, &surface, &behind, Rgb::BLACK), g.k_cool(m.diffuse)));
    }
}
