//! Reflection models: how is light reflected by a surface, and what colour results?
//!
//! A reflection model turns a [`Surface`], its [`Material`], the light set and the ambient
//! light colour into one colour. The sum over lights lives here, once
//! ([`ReflectionModel::shade`]'s default, over [`Light::reaching`]); a model only says what
//! one light contributes ([`ReflectionModel::direct`]) and what the ambient term is
//! ([`ReflectionModel::ambient`]). Each light's direct term is scaled by its visibility
//! ([`ReflectionModel::shade_visible`], [`crate::shadow`]); ambient and environment terms
//! are not shadowed.
//!
//! Every model is written once over [`Lane`]s: `direct::<f32>` is one point, and
//! `direct::<F32x8>` eight, the same code with the same bits per lane (see
//! [`illume_lane`]). The renderer's shaders call these very functions, eight points at a
//! time where [`ReflectionModel::BATCHED`] says so.
//!
//! [`F32x8`]: illume_lane::F32x8
//!
//! The set of models is closed, so the configuration is the enum [`Reflection`], matched once
//! per draw; the renderer's loops are generic over [`ReflectionModel`] and monomorphized for
//! each model, with no dynamic dispatch per pixel.

pub mod glossy;
mod gooch;
pub mod mirror;
mod phong;
pub mod refract;
mod toon;

pub use glossy::Glossy;
pub use gooch::{blend_weight, Gooch};
pub use mirror::{reflect, Lookup, Mirror, Reflected};
pub use phong::{blinn_phong_lobe, lambert, phong_lobe, PhongIllumination, Specular, Terms};
pub use refract::{refract, schlick, RefractOptions, Refraction};
pub use toon::{Toon, ToonSpecular, MAX_BANDS};

use crate::shadow::{Unshadowed, Visibility};
use crate::{Incident, Light, Material, Rgb, Surface};
use illume_lane::{Lane, Vector};

/// A reflection model: the colour of a surface point, written once over [`Lane`]s so that
/// the renderer evaluates the same code for one point (`f32`) or eight (`F32x8`).
pub trait ReflectionModel: Send + Sync {
    /// Whether the renderer evaluates the model eight points at a time (for Phong shading,
    /// eight pixels; Gouraud, eight vertices; flat, eight triangles). The default: every
    /// model's lane code is the same code as its one-point instance, so batching changes no
    /// bit, only the speed. A model whose per-point work is mostly scalar anyway (a lookup
    /// per lane) may say `false`.
    const BATCHED: bool = true;

    /// Whether the renderer adds the material's emission ([`Material::emission`]) after the
    /// model's colour: true for every model of the image; false for the per-term images
    /// that are not the emission.
    const EMITS: bool = true;

    /// Whether both sides of a surface may share one [`ReflectionModel::direct`] per light
    /// ([`ReflectionModel::shade_sides`]): true where `direct` is black outside
    /// [`ReflectionModel::direct_lanes`], those lanes are `n·l > 0` (so a normal and its flip
    /// are never both in them), and each lane's value depends on that lane's point alone
    /// (the Phong model and the environment-mapped models built on it).
    const SIDES_SHARE_DIRECT: bool = false;

    /// The ambient term for the global ambient light colour `s_ambient`.
    fn ambient<L: Lane>(&self, material: &Material<L>, s_ambient: Rgb) -> Rgb<L>;

    /// What one light contributes at each lane's surface point (where it reaches; the
    /// caller discards the other lanes).
    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L>;

    /// The lanes where [`ReflectionModel::direct`] may be non-zero for the light's
    /// `incident` (every lane by default): elsewhere it must be black, so that
    /// [`ReflectionModel::shade_visible`] skips the light's visibility there (and the
    /// light altogether where no lane is left).
    #[inline(always)]
    fn direct_lanes<L: Lane>(&self, _surface: &Surface<L>, _incident: &Incident<L>) -> L::Mask {
        L::all_set()
    }

    /// What the environment contributes at the surface points (the environment-mapped
    /// models); none by default.
    #[inline(always)]
    fn environment<L: Lane>(&self, _material: &Material<L>, _surface: &Surface<L>) -> Rgb<L> {
        Rgb::black()
    }

    /// The colour at `surface` under `lights` and ambient light `s_ambient`:
    /// `ambient + environment + Σ_lights direct`, the sum over the lights that reach, with
    /// no shadows: [`ReflectionModel::shade_visible`] with [`Unshadowed`], the same code.
    #[inline(always)]
    fn shade<L: Lane>(
        &self,
        material: &Material<L>,
        surface: &Surface<L>,
        lights: &[Light],
        s_ambient: Rgb,
    ) -> Rgb<L> {
        self.shade_visible(material, surface, lights, s_ambient, &Unshadowed)
    }

    /// [`ReflectionModel::shade`] of both sides of the same points, bit for bit: `front` and
    /// `back` differ only in their normals (two-sided lighting: the back's is the front's
    /// flipped; any other normal gives the same bits too, only slower). Where [`ReflectionModel::SIDES_SHARE_DIRECT`] allows, each light's direct
    /// term is evaluated once, for the side each lane's light falls on (n·l and −n·l are
    /// not both positive), instead of once per side; otherwise `shade` twice.
    #[inline(always)]
    fn shade_sides<L: Lane>(
        &self,
        material: &Material<L>,
        front: &Surface<L>,
        back: &Surface<L>,
        lights: &[Light],
        s_ambient: Rgb,
    ) -> (Rgb<L>, Rgb<L>) {
        if !Self::SIDES_SHARE_DIRECT {
            return (
                self.shade(material, front, lights, s_ambient),
                self.shade(material, back, lights, s_ambient),
            );
        }
        let ambient = self.ambient(material, s_ambient);
        let mut f = ambient + self.environment(material, front);
        let mut b = ambient + self.environment(material, back);
        for (_, incident, reaches) in Light::reaching::<L>(lights, front.position) {
            let incident = &incident;
            // Each side's `direct` is black outside its `direct_lanes` (and `shade` adds that
            // black): one evaluation serves both, each lane on the side its light falls on.
            let front_lit = L::and(reaches, self.direct_lanes(front, incident));
            let back_lit = L::and(reaches, self.direct_lanes(back, incident));
            let lit = Surface {
                position: front.position,
                normal: <L::Vec3 as Vector<L>>::select(front_lit, front.normal, back.normal),
                to_eye: front.to_eye,
            };
            let d = self.direct(material, &lit, incident);
            // A lane lit on both sides has a back normal other than the front's flip (equal
            // normals, a zero one's fallback, are served by `d`): the back's own term there.
            let db =
                if L::any(L::and(front_lit, back_lit)) { self.direct(material, back, incident) } else { d };
            f += Rgb::select(front_lit, d, Rgb::black());
            b += Rgb::select(back_lit, db, Rgb::black());
        }
        (f, b)
    }

    /// The colour at `surface` under `lights`, each light's direct term scaled by its
    /// visibility: `ambient + environment + Σ_lights V · direct` (see [`crate::shadow`]).
    /// The one loop over lights; a model that combines its lights otherwise (Gooch)
    /// overrides this method, not [`ReflectionModel::shade`].
    #[inline(always)]
    fn shade_visible<L: Lane, V: Visibility>(
        &self,
        material: &Material<L>,
        surface: &Surface<L>,
        lights: &[Light],
        s_ambient: Rgb,
        visibility: &V,
    ) -> Rgb<L> {
        let mut color = self.ambient(material, s_ambient) + self.environment(material, surface);
        // A loop, not a closure: every call here must inline into the pixel loop's instance
        // for each instruction set (see illume-raster's `simd`).
        for (index, incident, reaches) in Light::reaching::<L>(lights, surface.position) {
            let incident = &incident;
            if V::NONE {
                let direct = self.direct(material, surface, incident);
                // Where every lane is reached (always, for a directional light) the select is moot.
                color += if L::all(reaches) { direct } else { Rgb::select(reaches, direct, Rgb::black()) };
                continue;
            }
            // Where the direct term is black V changes nothing: no lookup there.
            let wanted = L::and(reaches, self.direct_lanes(surface, incident));
            if !L::any(wanted) {
                continue;
            }
            let v = visibility.visibility(index, surface, incident, wanted);
            let reaches = L::and(reaches, v.gt(L::splat(0.0)));
            if !L::any(reaches) {
                continue;
            }
            let direct = self.direct(material, surface, incident) * v;
            color += if L::all(reaches) { direct } else { Rgb::select(reaches, direct, Rgb::black()) };
        }
        color
    }
}

/// An environment-mapped model: a Phong illumination model plus an environment term. Its
/// [`ReflectionModel`] is `(ambient + environment) + Σ_lights direct` with the Phong model's
/// ambient and direct terms.
pub trait WithEnvironment: Send + Sync {
    /// The Phong illumination model it adds to.
    fn phong(&self) -> &PhongIllumination;

    /// What the environment contributes at the surface points.
    fn environment_term<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>) -> Rgb<L>;
}

impl<T: WithEnvironment> ReflectionModel for T {
    const SIDES_SHARE_DIRECT: bool = true;

    #[inline(always)]
    fn ambient<L: Lane>(&self, material: &Material<L>, s_ambient: Rgb) -> Rgb<L> {
        self.phong().ambient(material, s_ambient)
    }

    #[inline(always)]
    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L> {
        self.phong().direct(material, surface, light)
    }

    #[inline(always)]
    fn direct_lanes<L: Lane>(&self, surface: &Surface<L>, incident: &Incident<L>) -> L::Mask {
        self.phong().direct_lanes(surface, incident)
    }

    #[inline(always)]
    fn environment<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>) -> Rgb<L> {
        self.environment_term(material, surface)
    }
}

/// The reflection model of an object, as configured. The environment-mapped variants hold
/// only their configuration; the renderer passes the prepared environment in at draw time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reflection {
    /// The Phong illumination model: ambient + diffuse + specular (Phong or Blinn-Phong lobe).
    Phong(PhongIllumination),
    /// Gooch's cool-to-warm tones, with an optional highlight.
    Gooch(Gooch),
    /// Toon shading: banded diffuse, an optional specular band.
    Toon(Toon),
    /// Cel shading: toon bands here; the renderer also outlines the object (silhouettes,
    /// creases, borders), as it does for any object whose outline is switched on.
    Cel(Toon),
    /// [`Mirror`]: the environment in the reflected direction, plus this Phong model.
    Mirror(PhongIllumination),
    /// [`Glossy`]: the pre-filtered environment chosen by glossiness, plus this Phong model.
    Glossy(PhongIllumination),
    /// [`Refraction`]: the environment through the surface (Snell, optional Fresnel and
    /// dispersion), plus the Phong model in the options.
    Refract(RefractOptions),
}

impl Default for Reflection {
    fn default() -> Reflection {
        Reflection::Phong(PhongIllumination::default())
    }
}

impl Reflection {
    /// The model's name as the command line spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Reflection::Phong(_) => "phong",
            Reflection::Gooch(_) => "gooch",
            Reflection::Toon(_) => "toon",
            Reflection::Cel(_) => "cel",
            Reflection::Mirror(_) => "mirror",
            Reflection::Glossy(_) => "glossy",
            Reflection::Refract(_) => "refract",
        }
    }

    /// Whether the model looks up the environment.
    pub fn uses_environment(&self) -> bool {
        matches!(self, Reflection::Mirror(_) | Reflection::Glossy(_) | Reflection::Refract(_))
    }

    /// The Phong illumination model this model is or combines with, if any.
    pub fn phong(&self) -> Option<&PhongIllumination> {
        match self {
            Reflection::Phong(p) | Reflection::Mirror(p) | Reflection::Glossy(p) => Some(p),
            Reflection::Refract(o) => Some(&o.phong),
            Reflection::Gooch(_) | Reflection::Toon(_) | Reflection::Cel(_) => None,
        }
    }

    /// The Phong illumination model this model is or combines with, to change it, if any.
    pub fn phong_mut(&mut self) -> Option<&mut PhongIllumination> {
        match self {
            Reflection::Phong(p) | Reflection::Mirror(p) | Reflection::Glossy(p) => Some(p),
            Reflection::Refract(o) => Some(&mut o.phong),
            Reflection::Gooch(_) | Reflection::Toon(_) | Reflection::Cel(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Directional, Point, Spot};
    use glam::Vec3;
    use illume_lane::F32x8;

    /// A small deterministic generator (xorshift), for the points below.
    struct Rng(u32);
    impl Rng {
        fn unit(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 17;
            self.0 ^= self.0 << 5;
            (self.0 >> 8) as f32 / (1u32 << 24) as f32 * 2.0 - 1.0
        }
        fn vec(&mut self) -> Vec3 {
            Vec3::new(self.unit(), self.unit(), self.unit())
        }
    }

    fn bits(c: Rgb) -> [u32; 3] {
        [c.r.to_bits(), c.g.to_bits(), c.b.to_bits()]
    }

    /// `shade_sides` gives what two `shade`s give, bit for bit, one point and eight at a time,
    /// for the Phong model's lobes and terms under mixed lights, with the eight lanes' normals
    /// lit from either side and some zero (the fallback normal faces the eye on both sides)
    /// or perpendicular to a light; and with a back that is not the front's flip.
    #[test]
    fn both_sides_at_once_are_each_side_bit_for_bit() {
        let lights = [
            Light::from(Directional::new(Vec3::new(-0.3, -1.0, -0.4), Rgb::new(1.0, 0.9, 0.8))),
            Light::from(Point::new(Vec3::new(0.5, 2.0, 1.0), Rgb::new(0.4, 0.5, 0.6))),
            Light::from(Spot::new(
                Vec3::new(-1.0, 1.0, 2.0),
                Vec3::new(0.4, -0.4, -0.8),
                0.6,
                Rgb::splat(0.7),
            )),
        ];
        let eye = Vec3::new(0.2, 0.5, 4.0);
        let mut rng = Rng(0x9e37_79b9);
        let mut materials = vec![Material {
            ambient: Rgb::new(0.1, 0.2, 0.3),
            diffuse: Rgb::new(0.5, 0.4, 0.3),
            specular: Rgb::new(0.3, 0.3, 0.3),
            shininess: 40.0,
            ..Material::default()
        }];
        materials.push(Material { normalized: true, shininess: 8.0, ..materials[0] });
        let mut compared = [0usize; 2];
        for specular in [Specular::Phong, Specular::BlinnPhong] {
            for terms in [Terms::ALL, Terms { ambient: false, diffuse: false, specular: true }] {
                let model = PhongIllumination { specular, terms };
                for m in &materials {
                    for round in 0..64 {
                        let p: [Vec3; 8] = std::array::from_fn(|_| rng.vec());
                        let n: [Vec3; 8] = std::array::from_fn(|k| match (round + k) % 11 {
                            0 => Vec3::ZERO,
                            // Perpendicular to the directional light: n·l = 0 on both sides.
                            1 => Vec3::new(-0.3, -1.0, -0.4).cross(Vec3::X),
                            _ => rng.vec(),
                        });
                        // The back: the front's flip, or (every third round) an unrelated
                        // normal, lit on the same side as the front on some lanes.
                        let other: [Vec3; 8] = std::array::from_fn(|_| rng.vec());
                        let back = |k: usize| if round % 3 == 2 { other[k] } else { -n[k] };
                        let sides = |p: Vec3, k: usize| {
                            let f = Surface::seen_from(p, n[k], eye);
                            let b = Surface::seen_from(p, back(k), eye);
                            (f, b)
                        };
                        for (k, &pk) in p.iter().enumerate() {
                            let (f, b) = sides(pk, k);
                            let (cf, cb) = model.shade_sides(m, &f, &b, &lights, Rgb::splat(0.2));
                            assert_eq!(bits(cf), bits(model.shade(m, &f, &lights, Rgb::splat(0.2))));
                            assert_eq!(bits(cb), bits(model.shade(m, &b, &lights, Rgb::splat(0.2))));
                            compared[0] += 1;
                        }
                        let p8 = <Vec3s8 as Vector<F32x8>>::from_fn(|k| p[k]);
                        let n8 = <Vec3s8 as Vector<F32x8>>::from_fn(|k| n[k]);
                        let back8 = <Vec3s8 as Vector<F32x8>>::from_fn(back);
                        let (f, b) = (
                            Surface::<F32x8>::seen_from(p8, n8, eye),
                            Surface::<F32x8>::seen_from(p8, back8, eye),
                        );
                        let m8: Material<F32x8> = Material::uniform(m);
                        let (cf, cb) = model.shade_sides(&m8, &f, &b, &lights, Rgb::splat(0.2));
                        for (k, &pk) in p.iter().enumerate() {
                            let (f1, b1) = sides(pk, k);
                            assert_eq!(bits(cf.lane(k)), bits(model.shade(m, &f1, &lights, Rgb::splat(0.2))));
                            assert_eq!(bits(cb.lane(k)), bits(model.shade(m, &b1, &lights, Rgb::splat(0.2))));
                            compared[1] += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(compared, [4096, 4096]);
    }

    type Vec3s8 = <F32x8 as Lane>::Vec3;
}
