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
//! **Several lights** ([`Gooch::shade`]): the paper lights its figures with one key light,
//! and the tone is one blend between k_cool and k_warm, not a sum. The tone therefore comes
//! from the **key light alone**, the scene's first light (list the light that should set
//! the tone first):
//!
//! ```text
//! w = (1 + n·l_key) / 2    where the key light reaches the point
//! w = 0 (pure k_cool)      where it does not (outside a spot's cone, or no light at all)
//! ```
//!
//! The other lights (fill, rim, spots) change no tone: they add only their highlights. A
//! key spot light therefore draws its cone as the warm-to-cool blend inside and plain
//! k_cool outside. The key light's colour and intensity do not enter the tone (the tones
//! replace the light colour); they scale its highlight. The optional highlight is the Phong
//! illumination model's specular term, summed over all the lights with their colours as
//! usual; the model has no ambient term (k_cool is the unlit colour).
//!
//! (A luminance-weighted mean of every light's w, this model's former rule, left a sphere
//! under a key, a fill and a spot almost entirely warm: the fill from the other side pulls
//! the cool side up, which defeats the model.)
//!
//! **Shadows**: the key light's visibility V scales its blend weight, `w → V·w`, so a point
//! in the key light's shadow takes the unlit tone (k_cool), and every light's visibility
//! scales its highlight.

use super::{ReflectionModel, Specular};
use crate::shadow::Visibility;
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
    #[inline(always)]
    pub fn k_cool<L: Lane>(&self, kd: Rgb<L>) -> Rgb<L> {
        Rgb::uniform(Rgb::new(0.0, 0.0, self.blue)) + kd * L::splat(self.alpha)
    }

    /// k_warm = (y, y, 0) + β·k_d.
    #[inline(always)]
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
    #[inline(always)]
    fn ambient<L: Lane>(&self, _material: &Material<L>, _s_ambient: Rgb) -> Rgb<L> {
        Rgb::black()
    }

    /// The colour under this light alone: the tone for its n·l and its highlight.
    #[inline(always)]
    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L> {
        let w = blend_weight(surface.normal.dot(light.to_light));
        self.tone(material.diffuse, w) + self.highlight(material, surface, light)
    }

    /// The tone of the key light (the first; see the module doc), scaled by its visibility,
    /// plus every light's highlight, scaled by its own.
    #[inline(always)]
    fn shade_visible<L: Lane, V: Visibility>(
        &self,
        material: &Material<L>,
        surface: &Surface<L>,
        lights: &[Light],
        _: Rgb,
        visibility: &V,
    ) -> Rgb<L> {
        let zero = L::splat(0.0);
        let Some((key, others)) = lights.split_first() else {
            return self.tone(material.diffuse, zero);
        };
        let (incident, reaches) = key.reach::<L>(surface.position);
        let mut w = L::select(reaches, blend_weight(surface.normal.dot(incident.to_light)), zero);
        let mut highlights = Rgb::select(reaches, self.highlight(material, surface, &incident), Rgb::black());
        if !V::NONE && L::any(reaches) {
            let v = visibility.visibility(0, surface, &incident, reaches);
            w = w * v;
            highlights *= v;
        }
        // The other lights are numbered from 1 in the scene's list.
        for (index, incident, reaches) in Light::reaching::<L>(others, surface.position) {
            let highlight = Rgb::select(reaches, self.highlight(material, surface, &incident), Rgb::black());
            highlights += if V::NONE {
                highlight
            } else {
                highlight * visibility.visibility(index + 1, surface, &incident, reaches)
            };
        }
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
    fn the_key_light_alone_sets_the_tone() {
        let m = mat();
        let g = Gooch { highlight: None, ..Gooch::default() };
        let surface = Surface { position: Vec3::ZERO, normal: Vec3::Y, to_eye: Vec3::Y };
        let above = Light::from(Directional::new(Vec3::NEG_Y, Rgb::splat(0.3)));
        let below = Light::from(Directional::new(Vec3::Y, Rgb::splat(0.9)));
        // Key light above (w = 1), a brighter fill below: the key's tone, k_warm.
        assert!(close(g.shade(&m, &surface, &[above, below], Rgb::BLACK), g.k_warm(m.diffuse)));
        // The other way round: the key below (w = 0), k_cool, however bright the fill.
        assert!(close(g.shade(&m, &surface, &[below, above], Rgb::BLACK), g.k_cool(m.diffuse)));
        // A key spot pointing away reaches nothing: k_cool, though a second light is above.
        let spot = Light::from(Spot::new(Vec3::Y, Vec3::Y, 0.3, Rgb::WHITE));
        assert!(close(g.shade(&m, &surface, &[spot, above], Rgb::BLACK), g.k_cool(m.diffuse)));
        assert!(close(g.shade(&m, &surface, &[], Rgb::WHITE), g.k_cool(m.diffuse)));
    }

    #[test]
    fn under_key_fill_and_spot_a_sphere_is_both_cool_and_warm() {
        // The default rig's shape: a key from the upper left front, a fill from the right,
        // a spot from above. Over the unit sphere's normals seen from +z, the tone is cool
        // (w < 1/2) exactly where the key light is behind the surface (n·l_key < 0), whatever
        // the fill and the spot add: about a fifth of the disc here.
        let g = Gooch { highlight: None, ..Gooch::default() };
        let m = mat();
        let lights = [
            Light::from(Directional::new(Vec3::new(1.0, -1.0, -1.0), Rgb::splat(0.8))),
            Light::from(crate::Point::new(Vec3::new(3.0, 0.5, 2.0), Rgb::splat(0.4))),
            Light::from(Spot::new(Vec3::new(0.0, 4.0, 0.0), Vec3::NEG_Y, 0.5, Rgb::splat(0.6))),
        ];
        let (cool, warm) = (g.k_cool(m.diffuse), g.k_warm(m.diffuse));
        let l_key = Vec3::new(-1.0, 1.0, 1.0).normalize();
        let (mut cools, mut warms, mut behind_key) = (0, 0, 0);
        for j in 0..64 {
            for i in 0..64 {
                let (x, y) = ((i as f32 + 0.5) / 32.0 - 1.0, 1.0 - (j as f32 + 0.5) / 32.0);
                let r2 = x * x + y * y;
                if r2 >= 1.0 {
                    continue;
                }
                let n = Vec3::new(x, y, (1.0 - r2).sqrt());
                let surface: Surface = Surface { position: n, normal: n, to_eye: Vec3::Z };
                behind_key += (n.dot(l_key) < 0.0) as u32;
                let c = g.shade(&m, &surface, &lights, Rgb::BLACK);
                // The blue channel falls from cool to warm: w from it.
                let w = (c.b - cool.b) / (warm.b - cool.b);
                if w < 0.5 {
                    cools += 1;
                } else {
                    warms += 1;
                }
            }
        }
        assert_eq!(cools, behind_key, "{cools} cool, {warms} warm");
        let all = (cools + warms) as f32;
        assert!(cools as f32 > 0.15 * all && warms as f32 > 0.5 * all, "{cools} cool, {warms} warm");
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
