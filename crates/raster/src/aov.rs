//! Per-term images (AOVs, "arbitrary output variables"): what each part of the formula
//! contributes, one image each, rendered beside the beauty image.
//!
//! | AOV | pixel value | written |
//! |---|---|---|
//! | `ambient` | `M_a * S_ambient` | like the beauty image |
//! | `diffuse` | `Σ_lights M_d * S · max(0, n·l)` | like the beauty image |
//! | `specular` | `Σ_lights M_s * S · (v·r)^p` (or `(n·h)^p`) | like the beauty image |
//! | `environment` | `M_s * L(R)` (mirror, glossy) or `M_s * E` (refraction) | like the beauty image |
//! | `normal` | `(n + 1) / 2` of the world-space normal shaded (face normal for flat shading) | linear |
//! | `depth` | `1 − (d − d_min) / (d_max − d_min)` of the eye distance d: near white, far black, background black | linear |
//! | `n_dot_l` | n·l of the first light: grey `n·l` where positive, blue `−n·l` where the light is behind, black outside a spot's cone | linear |
//! | `shadow` | the first light's visibility V (grey: 1 lit, 0 in shadow; 1 where it casts no shadow or the object receives none), black outside a spot's cone | linear |
//! | `base_color` | M_a after the textures, unlit: glTF's base colour `C·t`; for the lecture's materials their ambient colour (M_d unless set apart) | like the beauty image |
//! | `emission` | the material's emission (glTF `emissiveFactor` × texture × strength) | like the beauty image |
//! | `shading_normal` | `(n + 1) / 2` of the shading normal after the normal map, where the shading model evaluates the model (per pixel, per vertex, per triangle) | linear |
//!
//! The four term AOVs are exact parts of the beauty image of objects lit by the Phong
//! illumination model or an environment-mapped model (which adds its environment term to
//! the Phong model's): each is the same object, material and shading model rendered with
//! only that term switched on (only the terms the object itself sums), so
//! `ambient + diffuse + specular + environment + emission` is the beauty image, before clamping,
//! on a black background (every AOV has a black background: it is no term and no value;
//! blending with opacity is linear, so transparent objects keep the sum exact).
//! Objects with other reflection models (Gooch, toon, cel) are drawn black in them (they
//! still hide what is behind). The geometric AOVs evaluate per pixel with the interpolated normal.
//!
//! Each AOV is an extra pass through the ordinary pipeline ([`passes`](crate::passes)).

use crate::frame::{with_model, UseModel};
use crate::passes::{render_each_cached, render_with_model_cached, render_with_shader_cached, ObjectDraw};
use crate::shading::{face_normal, Shader};
use crate::shadow::{ShadowCache, ShadowMaps};
use crate::simd::{Lane, Vector};
use crate::{Image, RenderSettings};
use glam::Vec3;
use illume_lighting::{Incident, Light, Material, PhongIllumination, ReflectionModel, Rgb, Surface, Terms};
use illume_scene::{Choice, InputError, Named, Object, Scene, ShadingModel};

/// One per-term image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Aov {
    /// The ambient term.
    Ambient,
    /// The diffuse (Lambert) term.
    Diffuse,
    /// The specular term.
    Specular,
    /// The environment term of the environment-mapped models.
    Environment,
    /// World-space normals as colours.
    Normal,
    /// Eye distance, normalized.
    Depth,
    /// n·l of the first light.
    NDotL,
    /// The first light's visibility V.
    Shadow,
    /// The base colour after textures (M_a), unlit.
    BaseColor,
    /// The emission, added after lighting.
    Emission,
    /// The shading normal after the normal map.
    ShadingNormal,
}

/// Every AOV, in the order of the formula, then geometry: the names on the command line
/// and in file names (`render.diffuse.png`).
pub const AOVS: &[Choice<Aov>] = &[
    Choice { name: "ambient", aliases: &[], doc: "M_a * S_ambient.", value: Aov::Ambient },
    Choice { name: "diffuse", aliases: &[], doc: "Σ M_d * S · max(0, n·l).", value: Aov::Diffuse },
    Choice {
        name: "specular", aliases: &[], doc: "Σ M_s * S · (v·r)^p or (n·h)^p.", value: Aov::Specular
    },
    Choice {
        name: "environment",
        aliases: &[],
        doc: "M_s * the environment looked up (mirror, glossy, refraction).",
        value: Aov::Environment,
    },
    Choice {
        name: "normal",
        aliases: &[],
        doc: "The shaded world-space normal, (n + 1) / 2.",
        value: Aov::Normal,
    },
    Choice { name: "depth", aliases: &[], doc: "Eye distance: near white, far black.", value: Aov::Depth },
    Choice {
        name: "n_dot_l",
        aliases: &["n-dot-l"],
        doc: "n·l of the first light: grey where lit, blue where the light is behind.",
        value: Aov::NDotL,
    },
    Choice {
        name: "shadow",
        aliases: &[],
        doc: "The first light's visibility V: white where lit, black in its shadow.",
        value: Aov::Shadow,
    },
    Choice {
        name: "base_color",
        aliases: &["base-color"],
        doc: "The base colour after textures (M_a; glTF's C·t), unlit.",
        value: Aov::BaseColor,
    },
    Choice {
        name: "emission",
        aliases: &[],
        doc: "The emission (glTF's emissive factor × texture × strength).",
        value: Aov::Emission,
    },
    Choice {
        name: "shading_normal",
        aliases: &["shading-normal"],
        doc: "The shading normal after the normal map, (n + 1) / 2.",
        value: Aov::ShadingNormal,
    },
];

impl Named for Aov {
    const WHAT: &'static str = "AOV";
    fn choices() -> &'static [Choice<Aov>] {
        AOVS
    }
    fn is(&self, other: &Aov) -> bool {
        self == other
    }
}

impl Aov {
    /// Whether the image holds data rather than light, and is written without a transfer
    /// function (so that the stored value is the value).
    pub fn is_data(self) -> bool {
        matches!(self, Aov::Normal | Aov::Depth | Aov::NDotL | Aov::Shadow | Aov::ShadingNormal)
    }
}

/// No term of the Phong illumination model.
const NO_TERMS: Terms = Terms { ambient: false, diffuse: false, specular: false };

/// Renders one AOV of `scene`; the resolved image, in linear values.
pub fn render_aov(
    scene: &Scene,
    settings: &RenderSettings,
    aov: Aov,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<Image, InputError> {
    render_aov_cached(scene, settings, aov, &mut ShadowCache::default(), progress)
}

/// [`render_aov`] with the shadow maps taken from `shadows` when nothing they depend on
/// changed (the image's own, kept by its [`Canvas`](crate::Canvas): the AOVs of a render
/// draw no maps of their own), and kept there otherwise.
pub fn render_aov_cached(
    scene: &Scene,
    settings: &RenderSettings,
    aov: Aov,
    shadows: &mut ShadowCache,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
) -> Result<Image, InputError> {
    let s = settings.grid();
    let term = |ambient, diffuse, specular| {
        let only = Terms { ambient, diffuse, specular };
        // The Phong terms of the Phong model and of the environment-mapped models (which add
        // to it); none for the models without them.
        move |o: &Object| {
            NoEmission(match o.reflection.phong() {
                Some(m) => PhongIllumination {
                    specular: m.specular,
                    terms: Terms {
                        ambient: only.ambient && m.terms.ambient,
                        diffuse: only.diffuse && m.terms.diffuse,
                        specular: only.specular && m.terms.specular,
                    },
                },
                None => PhongIllumination { terms: NO_TERMS, ..Default::default() },
            })
        }
    };
    // Every pass starts from black: the background is no term and no value.
    let data = RenderSettings { background: Rgb::BLACK, ..*settings };
    let light = scene.lights.first().copied();
    let fb = match aov {
        Aov::Ambient => {
            render_with_model_cached(scene, &data, term(true, false, false), progress, Some(shadows))?
        }
        Aov::Diffuse => {
            render_with_model_cached(scene, &data, term(false, true, false), progress, Some(shadows))?
        }
        Aov::Specular => {
            render_with_model_cached(scene, &data, term(false, false, true), progress, Some(shadows))?
        }
        Aov::Environment => render_environment(scene, &data, progress, shadows)?,
        // Sampled where each object's shading model evaluates its model, as in the image.
        Aov::BaseColor => render_with_model_cached(scene, &data, |_| BaseColor, progress, Some(shadows))?,
        Aov::Emission => render_with_model_cached(
            scene,
            &data,
            |_| PhongIllumination { terms: NO_TERMS, ..Default::default() },
            progress,
            Some(shadows),
        )?,
        Aov::ShadingNormal => {
            render_with_model_cached(scene, &data, |_| ShadingNormal, progress, Some(shadows))?
        }
        Aov::Normal => render_with_shader_cached(
            scene,
            &data,
            |o, eye| Probe::new(o, NormalProbe, eye),
            progress,
            Some(shadows),
        )?,
        Aov::NDotL => render_with_shader_cached(
            scene,
            &data,
            |o, eye| Probe::new(o, NDotLProbe { light }, eye),
            progress,
            Some(shadows),
        )?,
        Aov::Shadow => {
            ShadowMaps::validate(scene)?;
            let maps = if scene.lights.iter().any(|l| l.shadow().is_some()) {
                shadows.maps(scene)
            } else {
                std::sync::Arc::new(ShadowMaps::none())
            };
            render_with_shader_cached(
                scene,
                &data,
                |o, eye| {
                    let maps =
                        (o.receive_shadows && light.is_some_and(|l| l.shadow().is_some())).then_some(&*maps);
                    Probe::new(o, ShadowProbe { light, maps }, eye)
                },
                progress,
                Some(shadows),
            )?
        }
        Aov::Depth => {
            let img = render_with_shader_cached(
                scene,
                &data,
                |o, eye| Probe::new(o, DepthProbe, eye),
                progress,
                Some(shadows),
            )?
            .resolve(s);
            return Ok(normalize_depth(img));
        }
    };
    Ok(fb.resolve(s))
}

/// The environment term alone: each environment-mapped object drawn by its own model with
/// the Phong terms left out; every other object black.
fn render_environment(
    scene: &Scene,
    settings: &RenderSettings,
    progress: Option<&(dyn Fn(u64, u64) + Sync)>,
    shadows: &mut ShadowCache,
) -> Result<crate::Framebuffer, InputError> {
    let none = PhongIllumination { terms: NO_TERMS, ..Default::default() };
    /// Draws with a model's environment term alone.
    struct Only<'d, 'p, 'a>(&'d mut ObjectDraw<'p, 'a>);
    impl UseModel for Only<'_, '_, '_> {
        fn with<R: ReflectionModel>(self, model: &R) {
            self.0.with_model(&EnvironmentOnly(model));
        }
    }
    render_each_cached(
        scene,
        settings,
        |o, d| {
            // The object's own environment-mapped model with its Phong terms left out.
            if !o.reflection.uses_environment() {
                return d.with_model(&NoEmission(none));
            }
            let mut own = o.reflection;
            if let Some(phong) = own.phong_mut() {
                *phong = none;
            }
            let env = d.environment();
            with_model(env.as_deref(), &own, Only(d));
        },
        progress,
        Some(shadows),
    )
}

/// The material's base colour M_a (as its textures make it), unlit: `ambient` with
/// `S_ambient = 1`, nothing else.
pub struct BaseColor;

impl ReflectionModel for BaseColor {
    const EMITS: bool = false;
    #[inline]
    fn ambient<L: Lane>(&self, material: &Material<L>, _s_ambient: Rgb) -> Rgb<L> {
        material.ambient
    }

    #[inline(always)]
    fn direct<L: Lane>(
        &self,
        _material: &Material<L>,
        _surface: &Surface<L>,
        _light: &Incident<L>,
    ) -> Rgb<L> {
        Rgb::black()
    }
}

/// The shading normal as a colour, `(n + 1)/2`, where the shading model evaluates the
/// reflection model, with the object's maps (so after its normal map); nothing else.
pub struct ShadingNormal;

impl ReflectionModel for ShadingNormal {
    const EMITS: bool = false;

    #[inline]
    fn ambient<L: Lane>(&self, _material: &Material<L>, _s_ambient: Rgb) -> Rgb<L> {
        Rgb::black()
    }

    #[inline(always)]
    fn direct<L: Lane>(
        &self,
        _material: &Material<L>,
        _surface: &Surface<L>,
        _light: &Incident<L>,
    ) -> Rgb<L> {
        Rgb::black()
    }

    #[inline(always)]
    fn shade_visible<L: Lane, V: illume_lighting::Visibility>(
        &self,
        _material: &Material<L>,
        surface: &Surface<L>,
        _lights: &[Light],
        _s_ambient: Rgb,
        _visibility: &V,
    ) -> Rgb<L> {
        let half = L::splat(0.5);
        let n = surface.normal;
        Rgb { r: n.x() * half + half, g: n.y() * half + half, b: n.z() * half + half }
    }
}

/// A model without the emission: one of the per-term images.
pub struct NoEmission<R>(pub R);

impl<R: ReflectionModel> ReflectionModel for NoEmission<R> {
    const BATCHED: bool = R::BATCHED;
    const EMITS: bool = false;

    #[inline]
    fn ambient<L: Lane>(&self, material: &Material<L>, s_ambient: Rgb) -> Rgb<L> {
        self.0.ambient(material, s_ambient)
    }

    #[inline(always)]
    fn direct<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>, light: &Incident<L>) -> Rgb<L> {
        self.0.direct(material, surface, light)
    }

    #[inline(always)]
    fn direct_lanes<L: Lane>(&self, surface: &Surface<L>, incident: &Incident<L>) -> L::Mask {
        self.0.direct_lanes(surface, incident)
    }

    #[inline(always)]
    fn environment<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>) -> Rgb<L> {
        self.0.environment(material, surface)
    }

    /// The wrapped model's own light loop (a model that combines its lights otherwise,
    /// Gooch, keeps doing so without its emission).
    #[inline(always)]
    fn shade_visible<L: Lane, V: illume_lighting::Visibility>(
        &self,
        material: &Material<L>,
        surface: &Surface<L>,
        lights: &[Light],
        s_ambient: Rgb,
        visibility: &V,
    ) -> Rgb<L> {
        self.0.shade_visible(material, surface, lights, s_ambient, visibility)
    }
}

/// A model's environment term alone: no ambient, no direct light.
pub struct EnvironmentOnly<'m, R>(pub &'m R);

impl<R: ReflectionModel> ReflectionModel for EnvironmentOnly<'_, R> {
    const BATCHED: bool = R::BATCHED;
    const EMITS: bool = false;

    #[inline]
    fn ambient<L: Lane>(&self, _material: &Material<L>, _s_ambient: Rgb) -> Rgb<L> {
        Rgb::black()
    }

    #[inline(always)]
    fn direct<L: Lane>(
        &self,
        _material: &Material<L>,
        _surface: &Surface<L>,
        _light: &Incident<L>,
    ) -> Rgb<L> {
        Rgb::black()
    }

    #[inline(always)]
    fn environment<L: Lane>(&self, material: &Material<L>, surface: &Surface<L>) -> Rgb<L> {
        self.0.environment(material, surface)
    }
}

/// From (distance · coverage, coverage) per pixel to the normalized depth image.
fn normalize_depth(mut img: Image) -> Image {
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for p in &img.pixels {
        if p.g > 0.0 {
            let d = p.r / p.g;
            lo = lo.min(d);
            hi = hi.max(d);
        }
    }
    let range = if hi > lo { hi - lo } else { 1.0 };
    for p in &mut img.pixels {
        let v = if p.g > 0.0 { (1.0 - (p.r / p.g - lo) / range) * p.g } else { 0.0 };
        *p = Rgb::splat(v);
    }
    img
}

/// What a geometric AOV computes from a shaded point.
pub trait ProbeKind: Copy + Send + Sync {
    /// The value at world position `position` with unit normal `normal`, seen from `eye`.
    fn value(&self, position: Vec3, normal: Vec3, eye: Vec3) -> Rgb;
}

/// `(n + 1) / 2`.
#[derive(Clone, Copy, Debug)]
pub struct NormalProbe;

impl ProbeKind for NormalProbe {
    #[inline]
    fn value(&self, _p: Vec3, n: Vec3, _eye: Vec3) -> Rgb {
        Rgb::new(n.x * 0.5 + 0.5, n.y * 0.5 + 0.5, n.z * 0.5 + 0.5)
    }
}

/// (eye distance, 1, 0): resolved, the green channel is the coverage.
#[derive(Clone, Copy, Debug)]
pub struct DepthProbe;

impl ProbeKind for DepthProbe {
    #[inline]
    fn value(&self, p: Vec3, _n: Vec3, eye: Vec3) -> Rgb {
        Rgb::new((p - eye).length(), 1.0, 0.0)
    }
}

/// n·l of one light (none: black): grey where positive, blue where negative.
#[derive(Clone, Copy, Debug)]
pub struct NDotLProbe {
    /// The light; `None` draws black.
    pub light: Option<Light>,
}

impl ProbeKind for NDotLProbe {
    #[inline]
    fn value(&self, p: Vec3, n: Vec3, _eye: Vec3) -> Rgb {
        match self.light.and_then(|l| l.incident(p)) {
            Some(i) => n_dot_l_color(n.dot(i.to_light)),
            None => Rgb::BLACK,
        }
    }
}

/// The visibility V of the first light (light 0) where it reaches, from `maps` (`None`: 1).
#[derive(Clone, Copy, Debug)]
pub struct ShadowProbe<'a> {
    /// The light; `None` draws black.
    pub light: Option<Light>,
    /// The scene's shadow maps, where the object receives shadows.
    pub maps: Option<&'a ShadowMaps>,
}

impl ProbeKind for ShadowProbe<'_> {
    #[inline]
    fn value(&self, p: Vec3, n: Vec3, _eye: Vec3) -> Rgb {
        let Some(incident) = self.light.and_then(|l| l.incident(p)) else { return Rgb::BLACK };
        match self.maps.and_then(|m| m.map(0)) {
            Some(map) => Rgb::splat(map.visibility_at(p, n, incident.to_light)),
            None => Rgb::WHITE,
        }
    }
}

/// The `n_dot_l` colour of a value: `(d, d, d)` for d ≥ 0, `(0, 0.35|d|, |d|)` below.
#[inline]
pub fn n_dot_l_color(d: f32) -> Rgb {
    if d >= 0.0 {
        Rgb::splat(d)
    } else {
        Rgb::new(0.0, -0.35 * d, -d)
    }
}

/// A shader that evaluates a [`ProbeKind`] per pixel at the interpolated position and
/// renormalized normal (or the face normal, for flat-shaded objects), two-sided.
pub struct Probe<P> {
    kind: P,
    eye: Vec3,
    flat: bool,
    mirroring: bool,
}

impl<P: ProbeKind> Probe<P> {
    /// The probe `kind` for `object` seen from `eye`.
    pub fn new(object: &Object, kind: P, eye: Vec3) -> Probe<P> {
        Probe {
            kind,
            eye,
            flat: object.shading == ShadingModel::Flat,
            mirroring: object.transform.is_mirroring(),
        }
    }
}

/// A world-space position and (unnormalized) normal.
#[derive(Clone, Copy, Debug)]
pub struct ProbePoint {
    position: Vec3,
    normal: Vec3,
}

impl<P: ProbeKind> Shader for Probe<P> {
    type Vertex = ProbePoint;
    type Face = Vec3;
    type Varying = ProbePoint;

    #[inline]
    fn vertex(&self, position: Vec3, normal: Vec3) -> ProbePoint {
        ProbePoint { position, normal }
    }

    #[inline]
    fn face(&self, p: [&ProbePoint; 3], front: bool) -> Vec3 {
        let out_of_front = face_normal([p[0].position, p[1].position, p[2].position], self.mirroring);
        (if front { out_of_front } else { -out_of_front }).normalize_or_zero()
    }

    #[inline]
    fn varying(&self, v: &ProbePoint, front: bool) -> ProbePoint {
        ProbePoint { position: v.position, normal: if front { v.normal } else { -v.normal } }
    }

    #[inline]
    fn blend(v: &[ProbePoint; 3], w: [f32; 3]) -> ProbePoint {
        ProbePoint {
            position: v[0].position * w[0] + v[1].position * w[1] + v[2].position * w[2],
            normal: v[0].normal * w[0] + v[1].normal * w[1] + v[2].normal * w[2],
        }
    }

    #[inline]
    fn fragment(&self, face: &Vec3, c: &[ProbePoint; 3], b: [f32; 3]) -> Rgb {
        let v = Self::blend(c, b);
        let n = if self.flat { *face } else { v.normal.normalize_or_zero() };
        self.kind.value(v.position, n, self.eye)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_emission_a_model_keeps_its_own_light_loop() {
        // Gooch takes its tone from the key light alone and overrides the light loop; the
        // default loop would add a tone per light. Two lights tell them apart.
        let gooch = illume_lighting::Gooch::default();
        let lights = [
            Light::Directional(illume_lighting::Directional::new(Vec3::new(0.0, -1.0, -1.0), Rgb::WHITE)),
            Light::Directional(illume_lighting::Directional::new(
                Vec3::new(1.0, 0.0, -0.5),
                Rgb::new(0.5, 0.5, 0.5),
            )),
        ];
        let material = Material::new(Rgb::new(0.8, 0.3, 0.2));
        let surface =
            Surface::new(Vec3::ZERO, Vec3::new(0.3, 0.4, 1.0).normalize(), Vec3::new(0.0, 0.0, 5.0));
        let ambient = Rgb::new(0.1, 0.1, 0.1);
        let own = gooch.shade(&material, &surface, &lights, ambient);
        let wrapped = NoEmission(gooch).shade(&material, &surface, &lights, ambient);
        assert_eq!(wrapped, own);
        // The test tells the loops apart: Gooch's direct terms summed are not its shade.
        let summed = lights.iter().fold(gooch.ambient(&material, ambient), |c, l| {
            c + gooch.direct(
                &material,
                &surface,
                &l.incident(surface.position).expect("a directional light reaches"),
            )
        });
        assert_ne!(summed, own);
    }

    #[test]
    fn every_aov_is_listed_once() {
        // A new variant fails to compile here until it is listed (and has its row).
        let all = [
            Aov::Ambient,
            Aov::Diffuse,
            Aov::Specular,
            Aov::Environment,
            Aov::Normal,
            Aov::Depth,
            Aov::NDotL,
            Aov::Shadow,
            Aov::BaseColor,
            Aov::Emission,
            Aov::ShadingNormal,
        ]
        .map(|a| match a {
            Aov::Ambient
            | Aov::Diffuse
            | Aov::Specular
            | Aov::Environment
            | Aov::Normal
            | Aov::Depth
            | Aov::NDotL
            | Aov::Shadow => a,
            Aov::BaseColor | Aov::Emission | Aov::ShadingNormal => a,
        });
        assert_eq!(AOVS.len(), all.len());
        for a in all {
            assert_eq!(AOVS.iter().filter(|c| c.value == a).count(), 1, "{a:?}");
            assert_eq!(Aov::by_name(a.name()), Some(a));
        }
        assert_eq!(Aov::by_name("n-dot-l"), Some(Aov::NDotL), "the alias");
    }
}
