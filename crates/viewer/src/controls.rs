//! What the viewer's controls change: overrides applied to a copy of the loaded scene.
//!
//! The loaded scene (the file or built-in, with the command line's flags applied) is never
//! edited. Each control is an override that is `None` until the user touches it, so the
//! starting view is exactly what `illume render` draws with the same flags; a reloaded scene
//! gets the same overrides applied again. Lights are the exception: they are edited in place
//! as a list of [`LightControl`]s, taken afresh from each reloaded scene.

use glam::Vec3;
use illume_lighting::{
    Directional, Gooch, Light, PhongIllumination, Point, Reflection, RefractOptions, Rgb, Specular, Spot,
    Terms, Toon, ToonSpecular,
};
use illume_scene::{environment, Background, Camera, Scene, ShadingModel};

/// The reflection models the viewer offers, by the name the command line uses, with the
/// configuration each starts from.
pub fn reflection_models() -> Vec<(&'static str, Reflection)> {
    vec![
        ("phong", Reflection::Phong(PhongIllumination::default())),
        ("gooch", Reflection::Gooch(Gooch::default())),
        ("toon", Reflection::Toon(Toon::default())),
        ("cel", Reflection::Cel(Toon::default())),
        ("mirror", Reflection::Mirror(PhongIllumination::default())),
        ("glossy", Reflection::Glossy(PhongIllumination::default())),
        ("refract", Reflection::Refract(RefractOptions::default())),
    ]
}

/// The reflection model called `name` (as [`reflection_models`] spells it).
pub fn reflection_by_name(name: &str) -> Option<Reflection> {
    reflection_models().into_iter().find(|(n, _)| *n == name).map(|(_, r)| r)
}

/// The overrides of the scene's objects and of the camera.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// Shading model for every object.
    pub shading: Option<ShadingModel>,
    /// Reflection model for every object.
    pub reflection: Option<Reflection>,
    /// The specular lobe of every model that has one (Phong; Gooch's and toon's highlight).
    pub specular: Option<Specular>,
    /// Whether Gooch and toon/cel models have their highlight.
    pub highlight: Option<bool>,
    /// Number of even bands of every toon and cel model, 1 to `MAX_BANDS`.
    pub toon_bands: Option<usize>,
    /// The terms of every Phong illumination model.
    pub terms: Option<Terms>,
    /// Specular exponent p of every material, ≥ 0.
    pub shininess: Option<f32>,
    /// Glossiness g of every material (the glossy model's blur), in [0, 1].
    pub glossiness: Option<f32>,
    /// Index of refraction of every material (the refract model), > 0.
    pub ior: Option<f32>,
    /// Use the built-in procedural environment instead of the scene's.
    pub procedural_environment: bool,
    /// Draw the environment as the background (a skybox) rather than a colour.
    pub skybox: Option<bool>,
    /// Outline every object (cel objects are outlined either way).
    pub outline_all: Option<bool>,
    /// Outline width in output pixels, in (0, `MAX_OUTLINE_WIDTH`].
    pub outline_width: Option<f32>,
    /// Outline colour, linear RGB, ≥ 0.
    pub outline_color: Option<Rgb>,
    /// The camera; `None` keeps the scene's (or its framing).
    pub camera: Option<Camera>,
}

impl Overrides {
    /// Applies the overrides to `scene`'s objects and camera (lights are separate: see
    /// [`LightControl::lights`]).
    pub fn apply(&self, scene: &mut Scene) {
        for o in &mut scene.objects {
            if let Some(s) = self.shading {
                o.shading = s;
            }
            if let Some(r) = self.reflection {
                o.reflection = r;
            }
            match &mut o.reflection {
                Reflection::Phong(model)
                | Reflection::Mirror(model)
                | Reflection::Glossy(model)
                | Reflection::Refract(RefractOptions { phong: model, .. }) => {
                    if let Some(s) = self.specular {
                        model.specular = s;
                    }
                    if let Some(t) = self.terms {
                        model.terms = t;
                    }
                }
                Reflection::Gooch(model) => {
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
                    if let Some(bands) = self.toon_bands.and_then(Toon::bands) {
                        let (softness, specular) = (model.softness, model.specular);
                        *model = bands;
                        model.softness = softness.min(model.max_softness());
                        model.specular = specular;
                    }
                    match self.highlight {
                        Some(false) => model.specular = None,
                        Some(true) if model.specular.is_none() => {
                            model.specular = Some(ToonSpecular::default())
                        }
                        _ => {}
                    }
                    if let (Some(s), Some(spec)) = (self.specular, &mut model.specular) {
                        spec.lobe = s;
                    }
                }
            }
            if let Some(p) = self.shininess {
                o.material.shininess = p;
            }
            if let Some(g) = self.glossiness {
                o.material.glossiness = g;
            }
            if let Some(ior) = self.ior {
                o.material.ior = ior;
            }
            if let Some(on) = self.outline_all {
                o.outline = on;
            }
        }
        if let Some(w) = self.outline_width {
            scene.outline.width = w.clamp(0.1, illume_scene::outline::MAX_OUTLINE_WIDTH);
        }
        if let Some(c) = self.outline_color {
            scene.outline.color = c;
        }
        if self.procedural_environment {
            scene.environment = Some(environment::procedural());
        }
        match self.skybox {
            Some(true) => scene.background = Some(Background::Environment),
            Some(false) if scene.background == Some(Background::Environment) => scene.background = None,
            _ => {}
        }
        if let Some(c) = self.camera {
            scene.camera = Some(c);
        }
    }
}

/// The kinds of light, as the light controls offer them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightKind {
    /// Parallel light from a direction.
    Directional,
    /// Light from a point, in all directions.
    Point,
    /// Light from a point, within a cone.
    Spot,
}

impl LightKind {
    /// All kinds.
    pub const ALL: [LightKind; 3] = [LightKind::Directional, LightKind::Point, LightKind::Spot];

    /// The kind's name.
    pub fn name(self) -> &'static str {
        match self {
            LightKind::Directional => "directional",
            LightKind::Point => "point",
            LightKind::Spot => "spot",
        }
    }
}

/// One light as the controls edit it: the light itself, and the editable values it is
/// rebuilt from when one of them changes (so an untouched light stays bit for bit the one
/// the scene has).
#[derive(Clone, Debug, PartialEq)]
pub struct LightControl {
    /// Whether the light is on.
    pub enabled: bool,
    /// The light the render uses.
    pub light: Light,
    /// Its kind.
    pub kind: LightKind,
    /// Linear colour S.
    pub color: [f32; 3],
    /// Position (point and spot), world space.
    pub position: Vec3,
    /// Direction the light travels (directional and spot), world space; need not be unit.
    pub direction: Vec3,
    /// Spot: angle θ from the axis to the cone's edge, degrees in (0, 180).
    pub angle_deg: f32,
}

impl LightControl {
    /// The controls for `light`, switched on.
    pub fn new(light: Light) -> LightControl {
        let (kind, position, direction, angle_deg) = match &light {
            Light::Directional(l) => (LightKind::Directional, Vec3::new(0.0, 3.0, 0.0), l.direction(), 30.0),
            Light::Point(l) => (LightKind::Point, l.position, -l.position, 30.0),
            Light::Spot(l) => (LightKind::Spot, l.position, l.direction(), l.angle().to_degrees()),
        };
        let c = light.color();
        LightControl { enabled: true, light, kind, color: [c.r, c.g, c.b], position, direction, angle_deg }
    }

    /// One control per light of `scene`.
    pub fn for_scene(scene: &Scene) -> Vec<LightControl> {
        scene.lights.iter().map(|&l| LightControl::new(l)).collect()
    }

    /// Rebuilds [`Self::light`] from the edited values (keeping a spot's soft edge and a
    /// point or spot light's attenuation where the kind stays the same). Values out of range
    /// are brought into range: a zero direction points down, the angle is kept in
    /// [0.1°, 179.9°], colours are made finite and ≥ 0.
    pub fn rebuild(&mut self) {
        for c in &mut self.color {
            *c = if c.is_finite() { c.max(0.0) } else { 0.0 };
        }
        if !self.position.is_finite() {
            self.position = Vec3::ZERO;
        }
        if !self.direction.is_finite() || self.direction.length_squared() == 0.0 {
            self.direction = Vec3::NEG_Y;
        }
        self.angle_deg = if self.angle_deg.is_finite() { self.angle_deg.clamp(0.1, 179.9) } else { 30.0 };
        let color = Rgb::new(self.color[0], self.color[1], self.color[2]);
        self.light = match self.kind {
            LightKind::Directional => Light::from(Directional::new(self.direction, color)),
            LightKind::Point => {
                let mut p = Point::new(self.position, color);
                p.attenuation = match &self.light {
                    Light::Point(old) => old.attenuation,
                    Light::Spot(old) => old.attenuation,
                    Light::Directional(_) => p.attenuation,
                };
                Light::from(p)
            }
            LightKind::Spot => {
                let mut s = Spot::new(self.position, self.direction, self.angle_deg.to_radians(), color);
                match &self.light {
                    Light::Spot(old) => {
                        s = s.with_attenuation(old.attenuation);
                        if let Some(inner) = old.inner_angle() {
                            s = s.with_inner_angle(inner.min(self.angle_deg.to_radians()));
                        }
                    }
                    Light::Point(old) => s = s.with_attenuation(old.attenuation),
                    Light::Directional(_) => {}
                }
                Light::from(s)
            }
        };
    }

    /// The lights that are on.
    pub fn lights(controls: &[LightControl]) -> Vec<Light> {
        controls.iter().filter(|c| c.enabled).map(|c| c.light).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_overrides_leave_the_scene_as_it_is() {
        let scene = Scene::showcase();
        let mut copy = scene.clone();
        Overrides::default().apply(&mut copy);
        assert_eq!(copy.camera, scene.camera);
        for (a, b) in copy.objects.iter().zip(&scene.objects) {
            assert_eq!((a.shading, a.reflection, a.material), (b.shading, b.reflection, b.material));
        }
        let lights = LightControl::lights(&LightControl::for_scene(&scene));
        assert_eq!(lights, scene.lights, "untouched lights are the scene's, bit for bit");
    }

    #[test]
    fn overrides_reach_every_object() {
        let mut scene = Scene::showcase();
        let o = Overrides {
            shading: Some(ShadingModel::Flat),
            specular: Some(Specular::BlinnPhong),
            terms: Some(Terms { ambient: false, diffuse: true, specular: false }),
            shininess: Some(7.0),
            ..Overrides::default()
        };
        o.apply(&mut scene);
        for obj in &scene.objects {
            assert_eq!(obj.shading, ShadingModel::Flat);
            assert_eq!(obj.material.shininess, 7.0);
            let Reflection::Phong(m) = obj.reflection else { panic!("the showcase uses Phong") };
            assert_eq!(m.specular, Specular::BlinnPhong);
            assert!(!m.terms.ambient && m.terms.diffuse && !m.terms.specular);
        }
    }

    #[test]
    fn toon_overrides_set_bands_highlight_and_lobe() {
        let mut scene = Scene::showcase();
        let o = Overrides {
            reflection: reflection_by_name("cel"),
            toon_bands: Some(5),
            specular: Some(Specular::BlinnPhong),
            ..Overrides::default()
        };
        o.apply(&mut scene);
        let Reflection::Cel(t) = scene.objects[0].reflection else { panic!("cel") };
        assert_eq!(t.levels().len(), 5);
        assert_eq!(t.specular.unwrap().lobe, Specular::BlinnPhong);
        let mut scene = Scene::showcase();
        let o = Overrides {
            reflection: reflection_by_name("gooch"),
            highlight: Some(false),
            ..Overrides::default()
        };
        o.apply(&mut scene);
        let Reflection::Gooch(g) = scene.objects[1].reflection else { panic!("gooch") };
        assert_eq!(g.highlight, None);
        assert_eq!(reflection_models().len(), 7, "phong, gooch, toon, cel, mirror, glossy, refract");
        for (name, r) in reflection_models() {
            assert_eq!(r.name(), name);
        }
    }

    #[test]
    fn switching_a_light_off_removes_it() {
        let scene = Scene::showcase();
        let mut c = LightControl::for_scene(&scene);
        c[1].enabled = false;
        assert_eq!(LightControl::lights(&c), vec![scene.lights[0], scene.lights[2]]);
    }

    #[test]
    fn edited_spot_has_the_new_cone() {
        let spot = Spot::new(Vec3::new(0.0, 1.0, 0.0), Vec3::NEG_Y, 30f32.to_radians(), Rgb::WHITE);
        let mut c = LightControl::new(Light::from(spot));
        c.angle_deg = 10.0;
        c.rebuild();
        let Light::Spot(s) = c.light else { panic!("still a spot") };
        // A floor point at 15° off the axis is outside a 10° cone, one at 5° inside.
        let at = |deg: f32| Vec3::new(deg.to_radians().tan(), 0.0, 0.0);
        assert!(s.incident(at(15.0)).is_none() && s.incident(at(5.0)).is_some());
    }

    #[test]
    fn changing_the_kind_keeps_position_and_colour() {
        let mut c =
            LightControl::new(Light::from(Point::new(Vec3::new(1.0, 2.0, 3.0), Rgb::new(0.5, 0.25, 1.0))));
        c.kind = LightKind::Spot;
        c.direction = Vec3::new(0.0, -2.0, 0.0);
        c.rebuild();
        let Light::Spot(s) = c.light else { panic!("now a spot") };
        assert_eq!(s.position, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(s.color, Rgb::new(0.5, 0.25, 1.0));
        assert!((s.direction() - Vec3::NEG_Y).length() < 1e-6);
        c.kind = LightKind::Directional;
        c.direction = Vec3::ZERO;
        c.color = [f32::NAN, -1.0, 2.0];
        c.rebuild();
        let Light::Directional(d) = c.light else { panic!("now directional") };
        assert_eq!(d.direction(), Vec3::NEG_Y, "a zero direction points down");
        assert_eq!(d.color, Rgb::new(0.0, 0.0, 2.0), "colours made finite and ≥ 0");
    }
}
