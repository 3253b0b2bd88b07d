//! From the parsed scene file to a [`Scene`]: every value checked, every mesh loaded.

use super::line_of;
use super::schema::*;
use crate::camera::Camera;
use crate::error::InputError;
use crate::limits::MAX_INTENSITY;
use crate::load::{self, Imported};
use crate::names::{union_edges, union_terms, LightKind};
use crate::outline::Outline;
use crate::overrides::{in_range, valid_color, Key, Overrides, ToonBands};
use crate::scene::{Background, Object, RenderHints, Scene};
use crate::transform::Transform;
use glam::{Mat4, Vec3};
use illume_lighting::{Attenuation, Directional, Display, Light, Point, Reflection, Rgb, Shadow, Spot};
use std::ops::Range;
use std::path::Path;

/// The file being built, for messages.
pub struct Ctx<'a> {
    /// Its text.
    pub text: &'a str,
    /// Its path.
    pub path: &'a Path,
    /// The warnings of the mesh files it names, gathered for [`Scene::warnings`].
    pub warnings: std::cell::RefCell<Vec<InputError>>,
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

    /// A finite number in `[lo, hi]` (open at an end where `open.0` / `open.1`).
    fn ranged(
        &self,
        v: &S<f32>,
        key: &str,
        lo: f32,
        hi: f32,
        open: (bool, bool),
        unit: &str,
    ) -> Result<f32, InputError> {
        in_range(*v.get_ref(), lo, hi, open, unit).map_err(|m| self.err(v.span(), key, m))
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
        valid_color(v.get_ref().0).map_err(|m| self.err(v.span(), key, m))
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
    // Planes not given are fitted to the objects' bounds (a camera far from the model still
    // sees it).
    let camera = camera.map(|cam| {
        let def = def.camera.as_ref().expect("a camera comes from its table").get_ref();
        let bounds = objects.iter().fold(crate::mesh::Aabb::EMPTY, |b, o| b.union(&o.world_bounds()));
        cam.with_planes(&bounds, def.near.as_ref().map(|_| cam.near), def.far.as_ref().map(|_| cam.far))
    });
    Ok(Scene {
        objects,
        lights,
        ambient,
        camera,
        environment,
        background,
        outline,
        render: RenderHints { source: Some(cx.path.to_path_buf()), ..render },
        warnings: cx.warnings.take(),
        ..Scene::default()
    })
}

fn outline_style(o: &S<OutlineDef>, cx: &Ctx) -> Result<Outline, InputError> {
    let def = o.get_ref();
    let over = Overrides {
        outline_color: def.color.as_ref().map(|c| cx.color(c, "outline.color")).transpose()?,
        outline_width: def.width.as_ref().map(|w| *w.get_ref()),
        outline_crease: def.crease_angle.as_ref().map(|a| *a.get_ref()),
        outline_edges: def
            .edges
            .as_ref()
            .map(|e| union_edges(&e.get_ref().iter().map(|n| n.0).collect::<Vec<_>>())),
        ..Overrides::default()
    };
    let keys = |key: Key, message: String| {
        let (name, span) = match key {
            Key::OutlineWidth => ("width", span(&def.width)),
            Key::OutlineCrease => ("crease_angle", span(&def.crease_angle)),
            Key::OutlineEdges => ("edges", span(&def.edges)),
            _ => ("color", span(&def.color)),
        };
        cx.err(span.unwrap_or_else(|| o.span()), &format!("outline.{name}"), message)
    };
    over.check(&keys)?;
    let mut style = Outline::default();
    over.apply_style(&mut style);
    Ok(style)
}

/// Where a value is, if it is given.
fn span<T>(v: &Option<S<T>>) -> Option<Range<usize>> {
    v.as_ref().map(|v| v.span())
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
        orthographic: c
            .orthographic
            .as_ref()
            .map(|h| cx.ranged(h, "camera.orthographic", 0.0, f32::INFINITY, (true, true), ""))
            .transpose()?,
        near: match &c.near {
            Some(n) => cx.ranged(n, "camera.near", 0.0, f32::INFINITY, (true, true), "")?,
            None => d.near,
        },
        // Without a far plane the value here only passes validation; it is fitted to the
        // objects once they are read.
        far: match &c.far {
            Some(f) => cx.finite(f, "camera.far")?,
            None => f32::MAX,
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
    let exposure = match &r.exposure {
        Some(e) => Some(cx.ranged(
            e,
            "render.exposure",
            -Display::MAX_EXPOSURE,
            Display::MAX_EXPOSURE,
            (false, false),
            " stops",
        )?),
        None => None,
    };
    Ok(RenderHints {
        source: None,
        exposure,
        tone_map: r.tonemap.map(|t| t.0),
        width: r.width.as_ref().map(|v| *v.get_ref()),
        height: r.height.as_ref().map(|v| *v.get_ref()),
        samples: r.samples.as_ref().map(|v| *v.get_ref()),
        encoding: r.encoding.map(|e| e.0),
        bit_depth,
        cull_back_faces: r.cull_back_faces,
    })
}

fn light(l: &S<LightDef>, key: &str, cx: &Ctx) -> Result<Light, InputError> {
    let mut light = light_source(l, key, cx)?;
    light.set_shadow(shadow(l.get_ref(), key, cx)?);
    Ok(light)
}

/// The light's `shadows` and `shadow_*` keys: `None` without `shadows = true`.
fn shadow(l: &LightDef, key: &str, cx: &Ctx) -> Result<Option<Shadow>, InputError> {
    let k = |name: &str| format!("{key}.{name}");
    if !l.shadows.as_ref().is_some_and(|s| *s.get_ref()) {
        let what = "a light without shadows = true";
        cx.not_for(&l.shadow_map_size, &k("shadow_map_size"), what)?;
        cx.not_for(&l.shadow_softness, &k("shadow_softness"), what)?;
        cx.not_for(&l.shadow_bias, &k("shadow_bias"), what)?;
        cx.not_for(&l.shadow_normal_offset, &k("shadow_normal_offset"), what)?;
        return Ok(None);
    }
    let mut shadow = Shadow::default();
    if let Some(size) = &l.shadow_map_size {
        shadow.map_size = *size.get_ref();
        let (lo, hi) = (Shadow::MIN_MAP_SIZE, Shadow::MAX_MAP_SIZE);
        if !(lo..=hi).contains(&shadow.map_size) {
            return Err(cx.err(
                size.span(),
                &k("shadow_map_size"),
                format!("must be in [{lo}, {hi}], not {}", size.get_ref()),
            ));
        }
    }
    if let Some(v) = &l.shadow_softness {
        shadow.softness =
            cx.ranged(v, &k("shadow_softness"), 0.0, Shadow::MAX_SOFTNESS, (false, false), " texels")?;
    }
    if let Some(v) = &l.shadow_bias {
        shadow.depth_bias = cx.ranged(v, &k("shadow_bias"), 0.0, Shadow::MAX_BIAS, (false, false), "")?;
    }
    if let Some(v) = &l.shadow_normal_offset {
        shadow.normal_offset =
            cx.ranged(v, &k("shadow_normal_offset"), 0.0, Shadow::MAX_BIAS, (false, false), "")?;
    }
    Ok(Some(shadow))
}

fn light_source(l: &S<LightDef>, key: &str, cx: &Ctx) -> Result<Light, InputError> {
    let span = l.span();
    let l = l.get_ref();
    let kind = l.kind.get_ref().0;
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

/// The object's material colours, then its reflection model with the model's parameters
/// and the material values, as [`Overrides`] named by this file's keys. Keys of other
/// models are refused.
/// A material's texture files (docs/scene-format.md), each read relative to the scene
/// file's folder and confined to it ([`crate::confine`]), trilinear and repeating.
fn maps(m: &MaterialDef, obj: &mut Object, k: &dyn Fn(&str) -> String, cx: &Ctx) -> Result<(), InputError> {
    use crate::texture::Encoding;
    use illume_lighting::texture::{NormalMap, Occlusion, Sampler};
    use std::sync::Arc;
    let read = |v: &Option<S<String>>, name: &str, encoding: Encoding| -> Result<_, InputError> {
        let Some(v) = v else { return Ok(None) };
        let (_, bytes) = crate::confine::read_referenced(crate::confine::folder_of(cx.path), v.get_ref())
            .map_err(|msg| cx.err(v.span(), &k(name), msg))?;
        let t = crate::texture::decode(&bytes, encoding, Sampler::default())
            .map_err(|msg| cx.err(v.span(), &k(name), format!("'{}' {msg}", v.get_ref())))?;
        Ok(Some(Arc::new(t)))
    };
    let unit = |v: &Option<S<f32>>, name: &str, lo: f32, hi: f32, default: f32| match v {
        Some(x) if !(lo..=hi).contains(x.get_ref()) => {
            Err(cx.err(x.span(), &k(name), format!("must be in [{lo}, {hi}], not {}", x.get_ref())))
        }
        Some(x) => Ok(*x.get_ref()),
        None => Ok(default),
    };
    if let Some(t) = read(&m.diffuse_map, "diffuse_map", Encoding::Srgb)? {
        obj.maps.base_color = Some(t);
    }
    if let Some(t) = read(&m.specular_map, "specular_map", Encoding::Srgb)? {
        obj.maps.specular = Some(t);
    }
    let scale = unit(&m.normal_scale, "normal_scale", -100.0, 100.0, 1.0)?;
    if let Some(texture) = read(&m.normal_map, "normal_map", Encoding::Linear)? {
        obj.maps.normal = Some(NormalMap { texture, scale });
        if obj.mesh.tangents.is_none() {
            crate::tangents::generate(Arc::make_mut(&mut obj.mesh));
        }
    }
    if let Some(t) = read(&m.emissive_map, "emissive_map", Encoding::Srgb)? {
        obj.maps.emissive = Some(t);
    }
    let strength = unit(&m.occlusion_strength, "occlusion_strength", 0.0, 1.0, 1.0)?;
    if let Some(texture) = read(&m.occlusion_map, "occlusion_map", Encoding::Linear)? {
        obj.maps.occlusion = Some(Occlusion { texture, strength });
    }
    Ok(())
}

fn material(m: &S<MaterialDef>, obj: &mut Object, key: &str, cx: &Ctx) -> Result<(), InputError> {
    let span_all = m.span();
    let m = m.get_ref();
    let k = |name: &str| format!("{key}.{name}");
    maps(m, obj, &k, cx)?;
    let material = &mut obj.material;
    if let Some(c) = &m.emission {
        material.emission = cx.color(c, &k("emission"))?;
    }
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
    let number = |v: &Option<S<f32>>| v.as_ref().map(|v| *v.get_ref());
    let toon_bands = match (&m.bands, &m.thresholds, &m.levels) {
        (Some(b), None, None) => Some(ToonBands::Even(*b.get_ref())),
        (None, Some(t), Some(l)) => {
            Some(ToonBands::Custom { thresholds: t.get_ref().clone(), levels: l.get_ref().clone() })
        }
        (None, None, None) => None,
        (Some(b), _, _) => {
            return Err(cx.err(b.span(), &k("bands"), "give either bands or thresholds and levels, not both"))
        }
        (None, Some(t), None) => return Err(cx.err(t.span(), &k("levels"), "thresholds need levels")),
        (None, None, Some(l)) => return Err(cx.err(l.span(), &k("thresholds"), "levels need thresholds")),
    };
    let model = m.model.as_ref().map_or_else(Reflection::default, |r| r.get_ref().0);
    let over = Overrides {
        reflection: Some(model),
        specular: m.lobe.as_ref().map(|l| l.get_ref().0),
        terms: m.terms.as_ref().map(|t| union_terms(&t.get_ref().iter().map(|n| n.0).collect::<Vec<_>>())),
        highlight: m.highlight.as_ref().map(|h| *h.get_ref()),
        shininess: number(&m.shininess),
        glossiness: number(&m.glossiness),
        ior: number(&m.ior),
        opacity: number(&m.opacity),
        gooch: [number(&m.blue), number(&m.yellow), number(&m.alpha), number(&m.beta)],
        toon_bands,
        toon_softness: number(&m.softness),
        highlight_threshold: number(&m.highlight_threshold),
        fresnel: m.fresnel.as_ref().map(|f| *f.get_ref()),
        dispersion: number(&m.dispersion),
        ..Overrides::default()
    };
    // This file's name and place for each value an override sets.
    let keys = |key: Key, message: String| {
        let (name, span) = match key {
            Key::Reflection => ("model", span(&m.model)),
            Key::Specular => ("lobe", span(&m.lobe)),
            Key::Terms => ("terms", span(&m.terms)),
            Key::Highlight => ("highlight", span(&m.highlight)),
            Key::Shininess => ("shininess", span(&m.shininess)),
            Key::Glossiness => ("glossiness", span(&m.glossiness)),
            Key::Ior => ("ior", span(&m.ior)),
            Key::Opacity => ("opacity", span(&m.opacity)),
            Key::Gooch(0) => ("blue", span(&m.blue)),
            Key::Gooch(1) => ("yellow", span(&m.yellow)),
            Key::Gooch(2) => ("alpha", span(&m.alpha)),
            Key::Gooch(_) => ("beta", span(&m.beta)),
            Key::ToonBands => ("bands", span(&m.bands)),
            Key::ToonThresholds => ("thresholds", span(&m.thresholds)),
            Key::ToonSoftness => ("softness", span(&m.softness)),
            Key::HighlightThreshold => ("highlight_threshold", span(&m.highlight_threshold)),
            Key::Fresnel => ("fresnel", span(&m.fresnel)),
            Key::Dispersion => ("dispersion", span(&m.dispersion)),
            _ => ("model", None),
        };
        cx.err(span.unwrap_or_else(|| span_all.clone()), &k(name), message)
    };
    over.check(&keys)?;
    if let Some(key) = over.given().into_iter().find(|key| !key.applies_to(&model)) {
        return Err(keys(key, format!("does not apply to the {} model", model.name())));
    }
    over.apply_to(obj, &keys)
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
    let Imported { objects, warnings, .. } = imported;
    cx.warnings.borrow_mut().extend(warnings);
    let outer = o.transform.as_ref().map(|t| transform(t, &k("transform"), cx)).transpose()?;
    let shading = o.shading.map(|s| s.0);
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
            material(m, &mut obj, &k("material"), cx)?;
        }
        if let Some(s) = shading {
            obj.shading = s;
        }
        if let Some(outlined) = o.outline {
            obj.outline = outlined;
        }
        if let Some(cast) = o.cast_shadows {
            obj.cast_shadows = cast;
        }
        if let Some(receive) = o.receive_shadows {
            obj.receive_shadows = receive;
        }
        out.push(obj);
    }
    Ok(out)
}
