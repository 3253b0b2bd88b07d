//! Overrides of a scene's objects and outline style: one validated type that every front end
//! fills.
//!
//! The command line's flags (`--shininess 80 --reflection toon`), the viewer's controls and
//! script lines, and a scene file's `[object.material]` keys all say the same things: a
//! shading or reflection model, a lobe, terms, a material value, a model's parameters. Each
//! fills an [`Overrides`] and calls [`Overrides::apply`] (or [`Overrides::apply_to`] for
//! one object); the ranges are checked here, once, and so is how each value lands on each
//! model (a toon model's new bands keep its softness, a Gooch model without a highlight
//! gets none, ...).
//!
//! A bad value is reported through the front end's [`Keys`]: the override says *which*
//! value ([`Key`]) and what is wrong, the front end says how it spells that key and where
//! it is: `'--shininess': ...` for a flag, `scene.toml:4: 'object[2].material.shininess':
//! ...` for a scene file, `session.txt:3: 'shininess': ...` for a script line. No key is a
//! string renamed afterwards.
//!
//! Which value applies to which model is [`Key::applies_to`]: a scene file refuses a key
//! that does not apply to its object's model, the command line refuses `--gooch` when no
//! object uses Gooch, the viewer ignores what does not apply (as the models' controls do).

use crate::error::InputError;
use crate::outline::{Outline, OutlineEdges, MAX_OUTLINE_WIDTH};
use crate::scene::{Object, Scene, ShadingModel};
use illume_lighting::reflection::MAX_BANDS;
use illume_lighting::{Reflection, Rgb, Specular, Terms, Toon, ToonSpecular};

/// One value an override sets, for naming it in messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// [`Overrides::shading`].
    Shading,
    /// [`Overrides::reflection`].
    Reflection,
    /// [`Overrides::specular`].
    Specular,
    /// [`Overrides::terms`].
    Terms,
    /// [`Overrides::highlight`].
    Highlight,
    /// [`Overrides::shininess`].
    Shininess,
    /// [`Overrides::glossiness`].
    Glossiness,
    /// [`Overrides::ior`].
    Ior,
    /// [`Overrides::opacity`].
    Opacity,
    /// One of [`Overrides::gooch`]: 0 b, 1 y, 2 α, 3 β.
    Gooch(usize),
    /// [`Overrides::toon_bands`] given as a number of even bands.
    ToonBands,
    /// [`Overrides::toon_bands`] given as thresholds and levels.
    ToonThresholds,
    /// [`Overrides::toon_softness`].
    ToonSoftness,
    /// [`Overrides::highlight_threshold`].
    HighlightThreshold,
    /// [`Overrides::fresnel`].
    Fresnel,
    /// [`Overrides::dispersion`].
    Dispersion,
    /// [`Overrides::outline`].
    Outline,
    /// [`Overrides::outline_width`].
    OutlineWidth,
    /// [`Overrides::outline_color`].
    OutlineColor,
    /// [`Overrides::outline_crease`].
    OutlineCrease,
    /// [`Overrides::outline_edges`].
    OutlineEdges,
}

impl Key {
    /// Whether the value applies to an object with reflection model `r` (material values,
    /// models, lobes and outlines apply to every object; a model's parameters to that model).
    pub fn applies_to(self, r: &Reflection) -> bool {
        let phong_family = matches!(
            r,
            Reflection::Phong(_) | Reflection::Mirror(_) | Reflection::Glossy(_) | Reflection::Refract(_)
        );
        match self {
            Key::Terms => phong_family,
            Key::Highlight => !phong_family,
            Key::Gooch(_) => matches!(r, Reflection::Gooch(_)),
            Key::ToonBands | Key::ToonThresholds | Key::ToonSoftness | Key::HighlightThreshold => {
                matches!(r, Reflection::Toon(_) | Reflection::Cel(_))
            }
            Key::Fresnel | Key::Dispersion => matches!(r, Reflection::Refract(_)),
            _ => true,
        }
    }
}

/// How a front end names the keys of its overrides: it turns a [`Key`] and what is wrong
/// with its value into the error the user sees. Any `Fn(Key, String) -> InputError` is one.
pub trait Keys {
    /// The error for a bad value of `key`.
    fn error(&self, key: Key, message: String) -> InputError;
}

impl<F: Fn(Key, String) -> InputError> Keys for F {
    fn error(&self, key: Key, message: String) -> InputError {
        self(key, message)
    }
}

/// A toon model's bands.
#[derive(Clone, Debug, PartialEq)]
pub enum ToonBands {
    /// N even bands, 1 to [`MAX_BANDS`] (see [`Toon::bands`]).
    Even(usize),
    /// Explicit thresholds in n·l and one more level (see [`Toon::new`]).
    Custom {
        /// Increasing, in (0, 1).
        thresholds: Vec<f32>,
        /// One per band.
        levels: Vec<f32>,
    },
}

/// What a front end changes in a scene: each field `None` (or `false`-like) leaves the
/// scene's own value. See the [module](self) doc.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// Shading model of every object.
    pub shading: Option<ShadingModel>,
    /// Reflection model of every object, with the parameters it starts from (the overrides
    /// below then change them).
    pub reflection: Option<Reflection>,
    /// The specular lobe of every model that has one (Phong; Gooch's and toon's highlight).
    pub specular: Option<Specular>,
    /// The terms of every Phong illumination model.
    pub terms: Option<Terms>,
    /// Whether Gooch and toon/cel models have their highlight.
    pub highlight: Option<bool>,
    /// Specular exponent p of every material, ≥ 0.
    pub shininess: Option<f32>,
    /// Glossiness g of every material (the glossy model's blur), in [0, 1].
    pub glossiness: Option<f32>,
    /// Index of refraction of every material (the refract model), > 0.
    pub ior: Option<f32>,
    /// Opacity α of every material, in [0, 1].
    pub opacity: Option<f32>,
    /// Gooch's b, y, α, β, each in [0, 1].
    pub gooch: [Option<f32>; 4],
    /// The bands of every toon and cel model (a model's softness is kept, within the new gaps).
    pub toon_bands: Option<ToonBands>,
    /// Toon and cel: the width in n·l of each band edge's ramp, in [0, the gap between two
    /// band edges].
    pub toon_softness: Option<f32>,
    /// Toon and cel: the lobe value from which the specular band is lit, in (0, 1].
    pub highlight_threshold: Option<f32>,
    /// Refraction: whether reflection is mixed in with Schlick's Fresnel term.
    pub fresnel: Option<bool>,
    /// Refraction: dispersion δ ≥ 0; every object's `ior − δ` must stay > 0.
    pub dispersion: Option<f32>,
    /// Whether every object is outlined (cel objects are either way).
    pub outline: Option<bool>,
    /// Outline width in output pixels, in (0, [`MAX_OUTLINE_WIDTH`]].
    pub outline_width: Option<f32>,
    /// Outline colour, linear, each channel finite, ≥ 0 and ≤ [`MAX_COLOR`](crate::limits::MAX_COLOR).
    pub outline_color: Option<Rgb>,
    /// Outline crease angle in degrees, in (0, 180).
    pub outline_crease: Option<f32>,
    /// Which edges are outlined.
    pub outline_edges: Option<OutlineEdges>,
}

/// `Ok` if `x` is finite and in `[lo, hi]` (open at an end where `open.0` / `open.1`), else
/// the message: `must be in [0, 1], not 2`, `must be in (0, 180) degrees, not 180`.
pub fn in_range(x: f32, lo: f32, hi: f32, open: (bool, bool), unit: &str) -> Result<f32, String> {
    if !x.is_finite() {
        return Err(format!("must be a finite number, not {x}"));
    }
    let lo_ok = if open.0 { x > lo } else { x >= lo };
    let hi_ok = if open.1 { x < hi } else { x <= hi };
    if lo_ok && hi_ok {
        return Ok(x);
    }
    let l = if open.0 { "(" } else { "[" };
    let r = if open.1 { ")" } else { "]" };
    let hi_text = if hi == f32::INFINITY { "∞".to_string() } else { hi.to_string() };
    Err(format!("must be in {l}{lo}, {hi_text}{r}{unit}, not {x}"))
}

/// `Ok` if every channel of `c` is finite, ≥ 0 and ≤ [`MAX_COLOR`](crate::limits::MAX_COLOR).
pub fn valid_color(c: [f32; 3]) -> Result<Rgb, String> {
    let max = crate::limits::MAX_COLOR;
    if c.iter().all(|v| (0.0..=max).contains(v)) {
        Ok(Rgb::new(c[0], c[1], c[2]))
    } else {
        Err(format!("a colour's channels must be finite, ≥ 0 and ≤ {max:e}, not {c:?}"))
    }
}

impl Overrides {
    /// The keys that are set, in the order of [`Key`].
    pub fn given(&self) -> Vec<Key> {
        let mut out = Vec::new();
        let mut add = |on: bool, k: Key| {
            if on {
                out.push(k)
            }
        };
        add(self.shading.is_some(), Key::Shading);
        add(self.reflection.is_some(), Key::Reflection);
        add(self.specular.is_some(), Key::Specular);
        add(self.terms.is_some(), Key::Terms);
        add(self.highlight.is_some(), Key::Highlight);
        add(self.shininess.is_some(), Key::Shininess);
        add(self.glossiness.is_some(), Key::Glossiness);
        add(self.ior.is_some(), Key::Ior);
        add(self.opacity.is_some(), Key::Opacity);
        for (i, g) in self.gooch.iter().enumerate() {
            add(g.is_some(), Key::Gooch(i));
        }
        add(matches!(self.toon_bands, Some(ToonBands::Even(_))), Key::ToonBands);
        add(matches!(self.toon_bands, Some(ToonBands::Custom { .. })), Key::ToonThresholds);
        add(self.toon_softness.is_some(), Key::ToonSoftness);
        add(self.highlight_threshold.is_some(), Key::HighlightThreshold);
        add(self.fresnel.is_some(), Key::Fresnel);
        add(self.dispersion.is_some(), Key::Dispersion);
        add(self.outline.is_some(), Key::Outline);
        add(self.outline_width.is_some(), Key::OutlineWidth);
        add(self.outline_color.is_some(), Key::OutlineColor);
        add(self.outline_crease.is_some(), Key::OutlineCrease);
        add(self.outline_edges.is_some(), Key::OutlineEdges);
        out
    }

    /// Checks every value on its own (the checks that depend on an object, a toon model's
    /// softness against its gaps and the dispersion against the index of refraction, are
    /// made by [`Overrides::apply_to`]); errors name the key as `keys` spells it.
    pub fn check(&self, keys: &dyn Keys) -> Result<(), InputError> {
        let bad = |k: Key, r: Result<f32, String>| r.map(|_| ()).map_err(|m| keys.error(k, m));
        let unbounded = f32::INFINITY;
        if let Some(p) = self.shininess {
            bad(Key::Shininess, in_range(p, 0.0, unbounded, (false, true), ""))?;
        }
        if let Some(g) = self.glossiness {
            bad(Key::Glossiness, in_range(g, 0.0, 1.0, (false, false), ""))?;
        }
        if let Some(n) = self.ior {
            bad(Key::Ior, in_range(n, 0.0, unbounded, (true, true), ""))?;
        }
        if let Some(a) = self.opacity {
            bad(Key::Opacity, in_range(a, 0.0, 1.0, (false, false), ""))?;
        }
        for (i, g) in self.gooch.iter().enumerate() {
            if let Some(g) = *g {
                bad(Key::Gooch(i), in_range(g, 0.0, 1.0, (false, false), ""))?;
            }
        }
        if let Some(bands) = &self.toon_bands {
            toon_bands(bands).map_err(|(k, m)| keys.error(k, m))?;
        }
        if let Some(t) = self.highlight_threshold {
            bad(Key::HighlightThreshold, in_range(t, 0.0, 1.0, (true, false), ""))?;
        }
        if let Some(d) = self.dispersion {
            bad(Key::Dispersion, in_range(d, 0.0, unbounded, (false, true), ""))?;
        }
        if let Some(w) = self.outline_width {
            bad(Key::OutlineWidth, in_range(w, 0.0, MAX_OUTLINE_WIDTH, (true, false), " pixels"))?;
        }
        if let Some(c) = self.outline_color {
            valid_color([c.r, c.g, c.b]).map_err(|m| keys.error(Key::OutlineColor, m))?;
        }
        if let Some(a) = self.outline_crease {
            bad(Key::OutlineCrease, in_range(a, 0.0, 180.0, (true, true), " degrees"))?;
        }
        Ok(())
    }

    /// Checks the values ([`Overrides::check`]) and applies them to every object of
    /// `scene` and to its outline style.
    pub fn apply(&self, scene: &mut Scene, keys: &dyn Keys) -> Result<(), InputError> {
        self.check(keys)?;
        for o in &mut scene.objects {
            self.apply_checked(o, keys)?;
        }
        self.apply_style(&mut scene.outline);
        Ok(())
    }

    /// Checks the values and applies them to one object (the outline style is the scene's:
    /// see [`Overrides::apply`]).
    pub fn apply_to(&self, o: &mut Object, keys: &dyn Keys) -> Result<(), InputError> {
        self.check(keys)?;
        self.apply_checked(o, keys)
    }

    /// The outline style with the overrides.
    pub fn apply_style(&self, style: &mut Outline) {
        if let Some(w) = self.outline_width {
            style.width = w;
        }
        if let Some(c) = self.outline_color {
            style.color = c;
        }
        if let Some(a) = self.outline_crease {
            style.crease_angle_deg = a;
        }
        if let Some(e) = self.outline_edges {
            style.edges = e;
        }
    }

    fn apply_checked(&self, o: &mut Object, keys: &dyn Keys) -> Result<(), InputError> {
        if let Some(s) = self.shading {
            o.shading = s;
        }
        if let Some(r) = self.reflection {
            o.reflection = r;
        }
        let m = &mut o.material;
        if let Some(p) = self.shininess {
            m.shininess = p;
        }
        if let Some(g) = self.glossiness {
            m.glossiness = g;
        }
        if let Some(n) = self.ior {
            m.ior = n;
        }
        if let Some(a) = self.opacity {
            m.opacity = a;
        }
        if let Some(d) = self.dispersion {
            // Every object's: a dispersion too large for any index is an error whether or
            // not that object refracts.
            if m.ior - d <= 0.0 {
                return Err(keys.error(
                    Key::Dispersion,
                    format!("the red channel's index ior − δ = {} − {d} must stay > 0", m.ior),
                ));
            }
        }
        // The Phong illumination model of every model that is or adds to one.
        if let Some(model) = o.reflection.phong_mut() {
            if let Some(s) = self.specular {
                model.specular = s;
            }
            if let Some(t) = self.terms {
                model.terms = t;
            }
        }
        match &mut o.reflection {
            Reflection::Gooch(model) => {
                for (slot, v) in [&mut model.blue, &mut model.yellow, &mut model.alpha, &mut model.beta]
                    .into_iter()
                    .zip(self.gooch)
                {
                    if let Some(v) = v {
                        *slot = v;
                    }
                }
                match self.highlight {
                    Some(false) => model.highlight = None,
                    Some(true) if model.highlight.is_none() => model.highlight = Some(Specular::Phong),
                    _ => {}
                }
                if let (Some(s), Some(h)) = (self.specular, &mut model.highlight) {
                    *h = s;
                }
            }
            Reflection::Toon(model) | Reflection::Cel(model) => {
                if let Some(bands) = &self.toon_bands {
                    let new = toon_bands(bands).map_err(|(k, m)| keys.error(k, m))?;
                    let (softness, specular) = (model.softness, model.specular);
                    *model = new;
                    model.softness = softness.min(model.max_softness());
                    model.specular = specular;
                }
                if let Some(w) = self.toon_softness {
                    let max = model.max_softness();
                    model.softness = in_range(w, 0.0, max, (false, false), " (the gap between band edges)")
                        .map_err(|m| keys.error(Key::ToonSoftness, m))?;
                }
                match self.highlight {
                    Some(false) => model.specular = None,
                    Some(true) if model.specular.is_none() => model.specular = Some(ToonSpecular::default()),
                    _ => {}
                }
                if let Some(spec) = &mut model.specular {
                    if let Some(s) = self.specular {
                        spec.lobe = s;
                    }
                    if let Some(t) = self.highlight_threshold {
                        spec.threshold = t;
                    }
                }
            }
            // The Phong family: above.
            _ => {}
        }
        if let Reflection::Refract(options) = &mut o.reflection {
            if let Some(f) = self.fresnel {
                options.fresnel = f;
            }
            if let Some(d) = self.dispersion {
                options.dispersion = d;
            }
        }
        if let Some(on) = self.outline {
            o.outline = on;
        }
        Ok(())
    }
}

/// The toon model `bands` describe, or the key and message of what is wrong.
fn toon_bands(bands: &ToonBands) -> Result<Toon, (Key, String)> {
    match bands {
        ToonBands::Even(n) => Toon::bands(*n)
            .ok_or_else(|| (Key::ToonBands, format!("must be between 1 and {MAX_BANDS}, not {n}"))),
        ToonBands::Custom { thresholds, levels } => {
            Toon::new(thresholds, levels).map_err(|m| (Key::ToonThresholds, m))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::names::Named;

    fn flags(k: Key, m: String) -> InputError {
        InputError::at_key(format!("--{k:?}").to_lowercase(), m)
    }

    #[test]
    fn nothing_set_leaves_the_scene_as_it_is() {
        let scene = Scene::showcase();
        let mut copy = scene.clone();
        Overrides::default().apply(&mut copy, &flags).unwrap();
        for (a, b) in copy.objects.iter().zip(&scene.objects) {
            assert_eq!(
                (a.shading, a.reflection, a.material, a.outline),
                (b.shading, b.reflection, b.material, b.outline)
            );
        }
        assert_eq!(copy.outline, scene.outline);
        assert!(Overrides::default().given().is_empty());
    }

    #[test]
    fn each_range_is_checked_and_named_by_the_front_end() {
        let bad = |o: Overrides, key: &str, text: &str| {
            let e = o.apply(&mut Scene::showcase(), &flags).unwrap_err().to_string();
            assert!(e.starts_with(&format!("'{key}': ")) && e.contains(text), "{e}");
        };
        bad(
            Overrides { shininess: Some(-1.0), ..Default::default() },
            "--shininess",
            "must be in [0, ∞), not -1",
        );
        bad(Overrides { shininess: Some(f32::NAN), ..Default::default() }, "--shininess", "finite");
        bad(Overrides { glossiness: Some(1.5), ..Default::default() }, "--glossiness", "[0, 1]");
        bad(Overrides { opacity: Some(-0.1), ..Default::default() }, "--opacity", "[0, 1]");
        bad(Overrides { ior: Some(0.0), ..Default::default() }, "--ior", "(0, ∞)");
        bad(Overrides { gooch: [None, Some(2.0), None, None], ..Default::default() }, "--gooch(1)", "[0, 1]");
        bad(
            Overrides { toon_bands: Some(ToonBands::Even(17)), ..Default::default() },
            "--toonbands",
            "1 and 16",
        );
        bad(Overrides { outline_width: Some(0.0), ..Default::default() }, "--outlinewidth", "(0, 64] pixels");
        bad(
            Overrides { outline_crease: Some(180.0), ..Default::default() },
            "--outlinecrease",
            "(0, 180) degrees",
        );
        bad(
            Overrides { outline_color: Some(Rgb::new(1.0, -1.0, 0.0)), ..Default::default() },
            "--outlinecolor",
            "finite, ≥ 0 and ≤ 1e6",
        );
        // Checks that depend on the object: the red index of the showcase's materials
        // (ior 1.5), and the gaps of three even bands (1/3).
        bad(
            Overrides { dispersion: Some(2.0), ..Default::default() },
            "--dispersion",
            "1.5 − 2 must stay > 0",
        );
        bad(
            Overrides {
                reflection: Reflection::by_name("toon"),
                toon_softness: Some(0.5),
                ..Default::default()
            },
            "--toonsoftness",
            "(the gap between band edges)",
        );
    }

    #[test]
    fn values_land_on_each_model() {
        let mut scene = Scene::showcase();
        let o = Overrides {
            reflection: Reflection::by_name("cel"),
            toon_bands: Some(ToonBands::Even(5)),
            specular: Some(Specular::BlinnPhong),
            highlight_threshold: Some(0.25),
            shininess: Some(7.0),
            ..Overrides::default()
        };
        o.apply(&mut scene, &flags).unwrap();
        for obj in &scene.objects {
            let Reflection::Cel(t) = obj.reflection else { panic!("cel") };
            assert_eq!(t.levels().len(), 5);
            assert_eq!(t.specular, Some(ToonSpecular { lobe: Specular::BlinnPhong, threshold: 0.25 }));
            assert_eq!(obj.material.shininess, 7.0);
        }
        let mut scene = Scene::showcase();
        let o = Overrides {
            reflection: Reflection::by_name("gooch"),
            gooch: [Some(0.6), None, None, Some(0.5)],
            highlight: Some(false),
            ..Overrides::default()
        };
        o.apply(&mut scene, &flags).unwrap();
        let Reflection::Gooch(g) = scene.objects[0].reflection else { panic!("gooch") };
        assert_eq!((g.blue, g.yellow, g.alpha, g.beta, g.highlight), (0.6, 0.4, 0.2, 0.5, None));
        let mut scene = Scene::showcase();
        let o = Overrides {
            reflection: Reflection::by_name("refract"),
            terms: Some(Terms { ambient: false, diffuse: true, specular: false }),
            fresnel: Some(true),
            dispersion: Some(0.05),
            outline: Some(true),
            outline_width: Some(3.0),
            ..Overrides::default()
        };
        o.apply(&mut scene, &flags).unwrap();
        let Reflection::Refract(r) = scene.objects[0].reflection else { panic!("refract") };
        assert!(r.fresnel && r.dispersion == 0.05 && !r.phong.terms.ambient && r.phong.terms.diffuse);
        assert!(scene.objects[0].outline && scene.outline.width == 3.0);
    }

    #[test]
    fn model_parameters_apply_to_their_models_only() {
        let phong = Reflection::by_name("phong").unwrap();
        let gooch = Reflection::by_name("gooch").unwrap();
        assert!(Key::Terms.applies_to(&phong) && !Key::Terms.applies_to(&gooch));
        assert!(Key::Gooch(0).applies_to(&gooch) && !Key::Gooch(0).applies_to(&phong));
        assert!(Key::Highlight.applies_to(&gooch) && !Key::Highlight.applies_to(&phong));
        assert!(Key::Shininess.applies_to(&gooch) && Key::Specular.applies_to(&phong));
        let o = Overrides { gooch: [Some(0.5); 4], toon_softness: Some(0.1), ..Default::default() };
        assert_eq!(
            o.given(),
            [Key::Gooch(0), Key::Gooch(1), Key::Gooch(2), Key::Gooch(3), Key::ToonSoftness]
        );
    }
}
