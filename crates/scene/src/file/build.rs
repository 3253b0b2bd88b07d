//! From the parsed scene file to a [`Scene`]: every value checked, every mesh loaded.

use super::line_of;
use super::schema::*;
use crate::camera::Camera;
use crate::error::InputError;
use crate::limits::{MAX_COLOR, MAX_INTENSITY};
use crate::load::{self, Imported};
use crate::outline::{Outline, OutlineEdges, MAX_OUTLINE_WIDTH};
use crate::scene::{Background, Object, OutputEncoding, RenderHints, Scene, ShadingModel};
use crate::transform::Transform;
use glam::{Mat4, Vec3};
use illume_lighting::reflection::MAX_BANDS;
use illume_lighting::{
    Attenuation, Directional, Gooch, Light, Material, PhongIllumination, Point, Reflection, RefractOptions,
    Rgb, Specular, Spot, Terms, Toon,
};
use std::ops::Range;
use std::path::Path;

/// The file being built, for messages.
pub struct Ctx<'a> {
    /// Its text.
    pub text: &'a str,
    /// Its path.
    pub path: &'a Path,
}

impl Ctx<'_> {
    /// `path:line: 'key': message`, the line where `span` starts.
    fn err(&self, span: Range<usize>, key: &str, message: impl std::fmt::Display) -> InputError {
        InputError::at_line(self.path, line_of(self.text, span.start), format!("'{key}': {message}"))
    }

    fn finite(&self, v: &S<f32>, key: &str) -> Result<f32, InputError> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(v.span(), key, format!("must be a finite number, not {x}")))
        }
    }

    /// A finite number in `[lo, hi]` (open at an end where `open_lo`/`open_hi`).
    fn ranged(
        &self,
        v: &S<f32>,
        key: &str,
        lo: f32,
        hi: f32,
        open: (bool, bool),
        unit: &str,
    ) -> Result<f32, InputError> {
        let x = self.finite(v, key)?;
        let lo_ok = if open.0 { x > lo } else { x >= lo };
        let hi_ok = if open.1 { x < hi } else { x <= hi };
        if lo_ok && hi_ok {
            return Ok(x);
        }
        let l = if open.0 { "(" } else { "[" };
        let r = if open.1 { ")" } else { "]" };
        let hi_text = if hi == f32::INFINITY { "∞".to_string() } else { hi.to_string() };
        Err(self.err(v.span(), key, format!("must be in {l}{lo}, {hi_text}{r}{unit}, not {x}")))
    }

    fn vec3(&self, v: &S<Vec3Def>, key: &str) -> Result<Vec3, InputError> {
        let a = v.get_ref().0;
        if a.iter().all(|c| c.is_finite()) {
            Ok(Vec3::from_array(a))
        } else {
            Err(self.err(v.span(), key, format!("must be finite, not {a:?}")))
        }
    }

    fn direction(&self, v: &S<Vec3Def>, key: &str) -> Result<Vec3, InputError> {
        let d = self.vec3(v, key)?;
        d.try_normalize().ok_or_else(|| self.err(v.span(), key, "must not be the zero vector"))
    }

    fn color(&self, v: &S<ColorDef>, key: &str) -> Result<Rgb, InputError> {
        let [r, g, b] = v.get_ref().0;
        if [r, g, b].iter().all(|c| (0.0..=MAX_COLOR).contains(c)) {
            Ok(Rgb::new(r, g, b))
        } else {
            Err(self.err(
                v.span(),
                key,
                format!("a colour's channels must be finite, ≥ 0 and ≤ {MAX_COLOR:e}, not {:?}", [r, g, b]),
            ))
        }
    }

    /// An error for a key that does not apply, e.g. `angle` on a point light.
    fn not_for<T>(&self, v: &Option<S<T>>, key: &str, what: &str) -> Result<(), InputError> {
        match v {
            Some(v) => Err(self.err(v.span(), key, format!("does not apply to {what}"))),
            None => Ok(()),
        }
    }
}

/// The scene the file describes.
pub fn scene(def: SceneDef, cx: &Ctx) -> Result<Scene, InputError> {
    let ambient = match &def.ambient {
        Some(a) => cx.color(a, "ambient")?,
        None => Rgb::splat(0.1),
    };
    let camera = def.camera.as_ref().map(|c| camera(c, cx)).transpose()?;
    let render = def.render.as_ref().map(|r| render(r, cx)).transpose()?.unwrap_or_default();
    let background = match def.render.as_ref().and_then(|r| r.get_ref().background.as_ref()) {
        Some(b) => Some(match *b.get_ref() {
            BackgroundDef::Environment => Background::Environment,
            BackgroundDef::Color(c) => {
                Background::Color(cx.color(&S::new(b.span(), ColorDef(c)), "render.background")?)
            }
        }),
        None => None,
    };
    let outline = match &def.outline {
        Some(o) => outline_style(o, cx)?,
        None => Outline::default(),
    };
    let size = match &def.environment_size {
        Some(n) if !(1..=crate::environment::MAX_SIZE).contains(n.get_ref()) => {
            return Err(cx.err(
                n.span(),
                "environment_size",
                format!("must be between 1 and {} texels, not {}", crate::environment::MAX_SIZE, n.get_ref()),
            ))
        }
        Some(n) => *n.get_ref(),
        None => 256,
    };
    let environment = match &def.environment {
        Some(e) => {
            let base = crate::confine::folder_of(cx.path);
            let env = crate::environment::load_in(e.get_ref(), size, base).map_err(|err| {
                let line = line_of(cx.text, e.span().start);
                if err.path.is_none() {
                    InputError::at_line(cx.path, line, format!("'environment': {}", err.message))
                } else {
                    let used = format!(" (the environment, {}:{line})", cx.path.display());
                    InputError { message: err.message + &used, ..err }
                }
            })?;
            Some(env)
        }
        None => None,
    };
    let mut lights = Vec::with_capacity(def.light.len());
    for (i, l) in def.light.iter().enumerate() {
        lights.push(light(l, &format!("light[{i}]"), cx)?);
    }
    if def.object.is_empty() {
        return Err(InputError::in_file(cx.path, "the scene has no [[object]], so there is nothing to draw"));
    }
    let mut objects = Vec::new();
    for (i, o) in def.object.iter().enumerate() {
        objects.extend(object(o, i, cx)?);
    }
    Ok(Scene {
        objects,
        lights,
        ambient,
        camera,
        environment,
        background,
        outline,
        render: RenderHints { source: Some(cx.path.to_path_buf()), ..render },
    })
}

fn outline_style(o: &S<OutlineDef>, cx: &Ctx) -> Result<Outline, InputError> {
    let def = o.get_ref();
    let mut style = Outline::default();
    if let Some(c) = &def.color {
        style.color = cx.color(c, "outline.color")?;
    }
    if let Some(w) = &def.width {
        style.width = cx.ranged(w, "outline.width", 0.0, MAX_OUTLINE_WIDTH, (true, false), " pixels")?;
    }
    if let Some(a) = &def.crease_angle {
        style.crease_angle_deg =
            cx.ranged(a, "outline.crease_angle", 0.0, 180.0, (true, true), " degrees")?;
    }
    if let Some(e) = &def.edges {
        let e = e.get_ref();
        style.edges = OutlineEdges {
            silhouettes: e.contains(&EdgeName::Silhouettes),
            creases: e.contains(&EdgeName::Creases),
            borders: e.contains(&EdgeName::Borders),
        };
    }
    style.validate().map_err(|e| cx.err(o.span(), "outline", e.message))?;
    Ok(style)
}

fn camera(c: &S<CameraDef>, cx: &Ctx) -> Result<Camera, InputError> {
    let d = Camera::default();
    let c = c.get_ref();
    let cam = Camera {
        eye: cx.vec3(&c.eye, "camera.eye")?,
        target: cx.vec3(&c.target, "camera.target")?,
        up: c.up.as_ref().map(|u| cx.direction(u, "camera.up")).transpose()?.unwrap_or(d.up),
        fov_y_deg: match &c.fov {
            Some(f) => cx.ranged(f, "camera.fov", 0.0, 180.0, (true, true), " degrees")?,
            None => d.fov_y_deg,
        },
        near: match &c.near {
            Some(n) => cx.ranged(n, "camera.near", 0.0, f32::INFINITY, (true, true), "")?,
            None => d.near,
        },
        far: match &c.far {
            Some(f) => cx.finite(f, "camera.far")?,
            None => d.far,
        },
    };
    // The remaining checks relate keys to each other; report them at the camera's keys.
    cam.validate().map_err(|e| {
        let key = match &e.location {
            Some(crate::Location::Key(k)) => k.clone(),
            _ => "camera".into(),
        };
        let span = match key.as_str() {
            "camera.far" => c.far.as_ref().map(|f| f.span()),
            "camera.up" => c.up.as_ref().map(|u| u.span()),
            _ => None,
        }
        .unwrap_or_else(|| c.target.span());
        cx.err(span, &key, e.message)
    })?;
    Ok(cam)
}

fn render(r: &S<RenderDef>, cx: &Ctx) -> Result<RenderHints, InputError> {
    let r = r.get_ref();
    let bit_depth = match &r.bit_depth {
        Some(b) if *b.get_ref() != 8 && *b.get_ref() != 16 => {
            return Err(cx.err(b.span(), "render.bit_depth", format!("must be 8 or 16, not {}", b.get_ref())))
        }
        b => b.as_ref().map(|b| *b.get_ref()),
    };
    // Sizes and samples are checked against the renderer's limits where the settings are
    // made (flags may override them); here only what is wrong whatever the renderer.
    for (key, v) in [("render.width", &r.width), ("render.height", &r.height), ("render.samples", &r.samples)]
    {
        if let Some(v) = v {
            if *v.get_ref() == 0 {
                return Err(cx.err(v.span(), key, "must be at least 1"));
            }
        }
    }
    Ok(RenderHints {
        source: None,
        width: r.width.as_ref().map(|v| *v.get_ref()),
        height: r.height.as_ref().map(|v| *v.get_ref()),
        samples: r.samples.as_ref().map(|v| *v.get_ref()),
        encoding: r.encoding.map(|e| match e {
            EncodingName::Srgb => OutputEncoding::Srgb,
            EncodingName::Linear => OutputEncoding::Linear,
        }),
        bit_depth,
        cull_back_faces: r.cull_back_faces,
    })
}

fn light(l: &S<LightDef>, key: &str, cx: &Ctx) -> Result<Light, InputError> {
    let span = l.span();
    let l = l.get_ref();
    let kind = *l.kind.get_ref();
    let k = |name: &str| format!("{key}.{name}");
    let what = format!("a {} light", kind.name());
    let mut color = match &l.color {
        Some(c) => cx.color(c, &k("color"))?,
        None => Rgb::WHITE,
    };
    if let Some(i) = &l.intensity {
        color *= cx.ranged(i, &k("intensity"), 0.0, MAX_INTENSITY, (false, false), "")?;
    }
    let required = |v: &Option<S<Vec3Def>>, name: &str| -> Result<S<Vec3Def>, InputError> {
        v.clone().ok_or_else(|| cx.err(span.clone(), &k(name), format!("{what} needs a {name}")))
    };
    let attenuation = match &l.attenuation {
        Some(a) => attenuation(a, &k("attenuation"), cx)?,
        None => Attenuation::None,
    };
    match kind {
        LightKind::Directional => {
            cx.not_for(&l.position, &k("position"), &what)?;
            cx.not_for(&l.angle, &k("angle"), &what)?;
            cx.not_for(&l.inner_angle, &k("inner_angle"), &what)?;
            cx.not_for(&l.attenuation, &k("attenuation"), &what)?;
            let direction = cx.direction(&required(&l.direction, "direction")?, &k("direction"))?;
            Ok(Directional::new(direction, color).into())
        }
        LightKind::Point => {
            cx.not_for(&l.direction, &k("direction"), &what)?;
            cx.not_for(&l.angle, &k("angle"), &what)?;
            cx.not_for(&l.inner_angle, &k("inner_angle"), &what)?;
            let position = cx.vec3(&required(&l.position, "position")?, &k("position"))?;
            Ok(Point { attenuation, ..Point::new(position, color) }.into())
        }
        LightKind::Spot => {
            let position = cx.vec3(&required(&l.position, "position")?, &k("position"))?;
            let direction = cx.direction(&required(&l.direction, "direction")?, &k("direction"))?;
            let angle = match &l.angle {
                Some(a) => cx.ranged(a, &k("angle"), 0.0, 180.0, (true, true), " degrees")?,
                None => return Err(cx.err(span, &k("angle"), "a spot light needs an angle θ (degrees)")),
            };
            let mut spot =
                Spot::new(position, direction, angle.to_radians(), color).with_attenuation(attenuation);
            if let Some(i) = &l.inner_angle {
                let inner =
                    cx.ranged(i, &k("inner_angle"), 0.0, angle, (false, true), " degrees (below angle)")?;
                spot = spot.with_inner_angle(inner.to_radians());
            }
            Ok(spot.into())
        }
    }
}

fn attenuation(a: &S<AttenuationDef>, key: &str, cx: &Ctx) -> Result<Attenuation, InputError> {
    let span = a.span();
    let a = a.get_ref();
    let k = |name: &str| format!("{key}.{name}");
    match *a.kind.get_ref() {
        AttenuationKind::None => {
            for (v, name) in [
                (&a.constant, "constant"),
                (&a.linear, "linear"),
                (&a.quadratic, "quadratic"),
                (&a.range, "range"),
            ] {
                cx.not_for(v, &k(name), "no attenuation")?;
            }
            Ok(Attenuation::None)
        }
        AttenuationKind::Polynomial => {
            cx.not_for(&a.range, &k("range"), "polynomial attenuation (use type = \"inverse-square\")")?;
            let coef = |v: &Option<S<f32>>, name: &str, default: f32| match v {
                Some(v) => cx.ranged(v, &k(name), 0.0, f32::INFINITY, (false, true), ""),
                None => Ok(default),
            };
            let constant = coef(&a.constant, "constant", 1.0)?;
            let linear = coef(&a.linear, "linear", 0.0)?;
            let quadratic = coef(&a.quadratic, "quadratic", 0.0)?;
            if constant == 0.0 && linear == 0.0 && quadratic == 0.0 {
                return Err(cx.err(span, key, "constant, linear and quadratic must not all be 0"));
            }
            Ok(Attenuation::Polynomial { constant, linear, quadratic })
        }
        AttenuationKind::InverseSquare => {
            for (v, name) in [(&a.constant, "constant"), (&a.linear, "linear"), (&a.quadratic, "quadratic")] {
                cx.not_for(v, &k(name), "inverse-square attenuation")?;
            }
            let range = a
                .range
                .as_ref()
                .map(|r| cx.ranged(r, &k("range"), 0.0, f32::INFINITY, (true, true), " scene units"))
                .transpose()?;
            Ok(Attenuation::InverseSquare { range })
        }
    }
}

fn transform(t: &S<TransformDef>, key: &str, cx: &Ctx) -> Result<Transform, InputError> {
    let span = t.span();
    let t = t.get_ref();
    let k = |name: &str| format!("{key}.{name}");
    if let Some(m) = &t.matrix {
        for (v, name) in [(&t.translate, "translate"), (&t.rotate, "rotate"), (&t.scale, "scale")] {
            cx.not_for(v, &k(name), "a transform given as a matrix")?;
        }
        let rows = m.get_ref();
        if rows.iter().flatten().any(|x| !x.is_finite()) {
            return Err(cx.err(m.span(), &k("matrix"), "must be finite"));
        }
        // Rows as written; glam stores columns.
        let matrix = Mat4::from_cols_array_2d(rows).transpose();
        return Transform::new(matrix).ok_or_else(|| {
            cx.err(
                m.span(),
                &k("matrix"),
                "must be affine (last row 0 0 0 1) with an invertible upper 3×3 (it would flatten the object)",
            )
        });
    }
    let translate =
        t.translate.as_ref().map(|v| cx.vec3(v, &k("translate"))).transpose()?.unwrap_or(Vec3::ZERO);
    let rotate = t.rotate.as_ref().map(|v| cx.vec3(v, &k("rotate"))).transpose()?.unwrap_or(Vec3::ZERO);
    let scale = t.scale.as_ref().map(|v| cx.vec3(v, &k("scale"))).transpose()?.unwrap_or(Vec3::ONE);
    Transform::from_trs(translate, rotate, scale).ok_or_else(|| {
        let span = t.scale.as_ref().map_or(span, |s| s.span());
        cx.err(
            span,
            &k("scale"),
            format!("must not be 0 on any axis (it would flatten the object), not {scale:?}"),
        )
    })
}

/// The object's material on top of `base` (the mesh file's own, or the default), and its
/// reflection model with the model's parameters. Keys of other models are refused.
fn material(
    m: &S<MaterialDef>,
    base: Material,
    key: &str,
    cx: &Ctx,
) -> Result<(Material, Reflection), InputError> {
    let m = m.get_ref();
    let k = |name: &str| format!("{key}.{name}");
    let mut material = base;
    if let Some(c) = &m.color {
        let c = cx.color(c, &k("color"))?;
        material.ambient = c;
        material.diffuse = c;
    }
    if let Some(c) = &m.ambient {
        material.ambient = cx.color(c, &k("ambient"))?;
    }
    if let Some(c) = &m.diffuse {
        material.diffuse = cx.color(c, &k("diffuse"))?;
    }
    if let Some(c) = &m.specular {
        material.specular = cx.color(c, &k("specular"))?;
    }
    if let Some(p) = &m.shininess {
        material.shininess = cx.ranged(p, &k("shininess"), 0.0, f32::INFINITY, (false, true), "")?;
    }
    if let Some(v) = &m.ior {
        material.ior = cx.ranged(v, &k("ior"), 0.0, f32::INFINITY, (true, true), "")?;
    }
    if let Some(v) = &m.opacity {
        material.opacity = cx.ranged(v, &k("opacity"), 0.0, 1.0, (false, false), "")?;
    }
    if let Some(v) = &m.glossiness {
        material.glossiness = cx.ranged(v, &k("glossiness"), 0.0, 1.0, (false, false), "")?;
    }
    let model = m.model.as_ref().map_or(ModelName::Phong, |m| *m.get_ref());
    let what = format!("the {} model", model.name());
    let lobe = m.lobe.as_ref().map(|l| match *l.get_ref() {
        LobeName::BlinnPhong => Specular::BlinnPhong,
        LobeName::Phong => Specular::Phong,
    });
    let phong_family =
        matches!(model, ModelName::Phong | ModelName::Mirror | ModelName::Glossy | ModelName::Refract);
    let toon_family = matches!(model, ModelName::Toon | ModelName::Cel);
    if !phong_family {
        cx.not_for(&m.terms, &k("terms"), &what)?;
    }
    if model != ModelName::Gooch {
        for (v, name) in [(&m.blue, "blue"), (&m.yellow, "yellow"), (&m.alpha, "alpha"), (&m.beta, "beta")] {
            cx.not_for(v, &k(name), &what)?;
        }
    }
    if !toon_family {
        cx.not_for(&m.bands, &k("bands"), &what)?;
        cx.not_for(&m.thresholds, &k("thresholds"), &what)?;
        cx.not_for(&m.levels, &k("levels"), &what)?;
        cx.not_for(&m.softness, &k("softness"), &what)?;
        cx.not_for(&m.highlight_threshold, &k("highlight_threshold"), &what)?;
    }
    if phong_family {
        cx.not_for(&m.highlight, &k("highlight"), &what)?;
    }
    if model != ModelName::Refract {
        cx.not_for(&m.fresnel, &k("fresnel"), &what)?;
        cx.not_for(&m.dispersion, &k("dispersion"), &what)?;
    }
    let phong = PhongIllumination {
        specular: lobe.unwrap_or_default(),
        terms: match &m.terms {
            Some(t) => {
                let t = t.get_ref();
                Terms {
                    ambient: t.contains(&TermName::Ambient),
                    diffuse: t.contains(&TermName::Diffuse),
                    specular: t.contains(&TermName::Specular),
                }
            }
            None => Terms::ALL,
        },
    };
    let highlight = m.highlight.as_ref().is_none_or(|h| *h.get_ref());
    let reflection = match model {
        ModelName::Phong => Reflection::Phong(phong),
        ModelName::Mirror => Reflection::Mirror(phong),
        ModelName::Glossy => Reflection::Glossy(phong),
        ModelName::Refract => {
            let dispersion = match &m.dispersion {
                Some(d) => {
                    let x = cx.ranged(d, &k("dispersion"), 0.0, f32::INFINITY, (false, true), "")?;
                    if material.ior - x <= 0.0 {
                        return Err(cx.err(
                            d.span(),
                            &k("dispersion"),
                            format!("the red channel's index ior − δ = {} − {x} must stay > 0", material.ior),
                        ));
                    }
                    x
                }
                None => 0.0,
            };
            let fresnel = m.fresnel.as_ref().is_some_and(|f| *f.get_ref());
            Reflection::Refract(RefractOptions { phong, fresnel, dispersion })
        }
        ModelName::Gooch => {
            let d = Gooch::default();
            let unit = |v: &Option<S<f32>>, name: &str, default: f32| match v {
                Some(v) => cx.ranged(v, &k(name), 0.0, 1.0, (false, false), ""),
                None => Ok(default),
            };
            Reflection::Gooch(Gooch {
                blue: unit(&m.blue, "blue", d.blue)?,
                yellow: unit(&m.yellow, "yellow", d.yellow)?,
                alpha: unit(&m.alpha, "alpha", d.alpha)?,
                beta: unit(&m.beta, "beta", d.beta)?,
                highlight: highlight.then(|| lobe.unwrap_or(d.highlight.unwrap_or_default())),
            })
        }
        ModelName::Toon | ModelName::Cel => {
            let mut toon = match (&m.bands, &m.thresholds, &m.levels) {
                (Some(b), None, None) => Toon::bands(*b.get_ref()).ok_or_else(|| {
                    cx.err(
                        b.span(),
                        &k("bands"),
                        format!("must be between 1 and {MAX_BANDS}, not {}", b.get_ref()),
                    )
                })?,
                (None, Some(t), Some(l)) => {
                    Toon::new(t.get_ref(), l.get_ref()).map_err(|e| cx.err(t.span(), &k("thresholds"), e))?
                }
                (None, None, None) => Toon::default(),
                (Some(b), _, _) => {
                    return Err(cx.err(
                        b.span(),
                        &k("bands"),
                        "give either bands or thresholds and levels, not both",
                    ))
                }
                (None, Some(t), None) => {
                    return Err(cx.err(t.span(), &k("levels"), "thresholds need levels"))
                }
                (None, None, Some(l)) => {
                    return Err(cx.err(l.span(), &k("thresholds"), "levels need thresholds"))
                }
            };
            if let Some(w) = &m.softness {
                let max = toon.max_softness();
                toon.softness =
                    cx.ranged(w, &k("softness"), 0.0, max, (false, false), " (the gap between band edges)")?;
            }
            if !highlight {
                toon.specular = None;
            } else if let Some(spec) = &mut toon.specular {
                if let Some(l) = lobe {
                    spec.lobe = l;
                }
                if let Some(t) = &m.highlight_threshold {
                    spec.threshold = cx.ranged(t, &k("highlight_threshold"), 0.0, 1.0, (true, false), "")?;
                }
            }
            if model == ModelName::Cel {
                Reflection::Cel(toon)
            } else {
                Reflection::Toon(toon)
            }
        }
    };
    Ok((material, reflection))
}

fn object(o: &S<ObjectDef>, index: usize, cx: &Ctx) -> Result<Vec<Object>, InputError> {
    let key = format!("object[{index}]");
    let k = |name: &str| format!("{key}.{name}");
    let o = o.get_ref();
    let spec = o.mesh.get_ref();
    let detail = o.detail.as_ref().map(|d| *d.get_ref());
    let base_dir = cx.path.parent().unwrap_or(Path::new(""));
    let imported = load::mesh_objects(spec, detail, base_dir).map_err(|e| {
        let line = line_of(cx.text, o.mesh.span().start);
        if e.path.is_none() || e.path.as_deref() == Some(cx.path) {
            // Not found, or not a mesh at all: the scene file's line.
            InputError::at_line(cx.path, line, format!("'{}': {}", k("mesh"), e.message))
        } else {
            // A problem inside the mesh file: its own file and line, and where it is used.
            let used = format!(" (the mesh of {key}, {}:{line})", cx.path.display());
            InputError { message: e.message + &used, ..e }
        }
    })?;
    if let Some(d) = &o.detail {
        if crate::builtin::by_name(spec, crate::builtin::Detail::Default).is_none() {
            return Err(cx.err(d.span(), &k("detail"), "applies to built-in meshes only"));
        }
    }
    let Imported { objects, .. } = imported;
    let outer = o.transform.as_ref().map(|t| transform(t, &k("transform"), cx)).transpose()?;
    let shading = o.shading.map(|s| match s {
        ShadingName::Flat => ShadingModel::Flat,
        ShadingName::Gouraud => ShadingModel::Gouraud,
        ShadingName::Phong => ShadingModel::Phong,
    });
    let name = o.name.clone().unwrap_or_else(|| spec.clone());
    let count = objects.len();
    let mut out = Vec::with_capacity(count);
    for mut obj in objects {
        obj.name = if count == 1 { name.clone() } else { format!("{name}/{}", obj.name) };
        if let Some(outer) = &outer {
            obj.transform = obj.transform.then(outer).ok_or_else(|| {
                cx.err(
                    o.transform.as_ref().expect("given").span(),
                    &k("transform"),
                    "makes a singular matrix",
                )
            })?;
        }
        if let Some(m) = &o.material {
            (obj.material, obj.reflection) = material(m, obj.material, &k("material"), cx)?;
        }
        if let Some(s) = shading {
            obj.shading = s;
        }
        if let Some(outlined) = o.outline {
            obj.outline = outlined;
        }
        out.push(obj);
    }
    Ok(out)
}
