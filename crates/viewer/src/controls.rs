//! What the viewer's controls change: overrides applied to a copy of the loaded scene.
//!
//! The loaded scene (the file or built-in, with the command line's flags applied) is never
//! edited. Each control is an override that is `None` until the user touches it, so the
//! starting view is exactly what `illume render` draws with the same flags; a reloaded scene
//! gets the same overrides applied again. Lights are the exception: they are edited in place
//! as a list of [`LightControl`]s, taken afresh from each reloaded scene.

use glam::Vec3;
use illume_lighting::{Directional, Light, Point, Rgb, Spot};
use illume_scene::{environment, Background, Camera, InputError, Key, Scene};

/// How the viewer names the values its controls set, in messages: the script's verb where
/// there is one (`shininess`, `terms`), else the control's label.
pub fn control_name(key: Key) -> &'static str {
    match key {
        Key::Shading => "shading",
        Key::Reflection => "reflection",
        Key::Specular => "specular",
        Key::Terms => "terms",
        Key::Shininess => "shininess",
        Key::Highlight => "highlight",
        Key::ToonBands | Key::ToonThresholds => "toon bands",
        Key::Glossiness => "glossiness g",
        Key::Ior => "index of refraction",
        Key::Opacity => "opacity",
        Key::Gooch(_) => "gooch",
        Key::ToonSoftness => "toon softness",
        Key::HighlightThreshold => "highlight threshold",
        Key::Fresnel => "fresnel",
        Key::Dispersion => "dispersion",
        Key::Outline => "outlines: every object",
        Key::OutlineWidth => "outlines: width",
        Key::OutlineColor => "outlines: colour",
        Key::OutlineCrease => "outlines: crease",
        Key::OutlineEdges => "outlines: edges",
    }
}

/// The error for a bad control value, named as [`control_name`] spells it.
pub fn control_error(key: Key, message: String) -> InputError {
    InputError::at_key(control_name(key), message)
}

/// The overrides of the scene: what the controls change in its objects and outline style
/// (the scene layer's [`illume_scene::Overrides`], which the command line and scene files
/// fill too), and what only the viewer changes: the environment, the background, the camera.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// The objects' models, material values and outlines, and the outline style.
    pub objects: illume_scene::Overrides,
    /// Use the built-in procedural environment instead of the scene's.
    pub procedural_environment: bool,
    /// Draw the environment as the background (a skybox) rather than a colour.
    pub skybox: Option<bool>,
    /// The camera; `None` keeps the scene's (or its framing).
    pub camera: Option<Camera>,
    /// Shadows: `Some(true)` makes every light cast one (a light's own settings kept, else
    /// the defaults), `Some(false)` none; `None` keeps each light's own switch.
    pub shadows: Option<bool>,
}

impl Overrides {
    /// Applies the overrides to `scene`'s objects, outline style, environment, background
    /// and camera (lights are separate: see [`LightControl::lights`]). An error (a value
    /// out of range) names the control; the controls keep their values in range, and the
    /// script's are checked when it is read.
    pub fn apply(&self, scene: &mut Scene) -> Result<(), InputError> {
        self.objects.apply(scene, &control_error)?;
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
        Ok(())
    }

    /// Applies the shadow switch to `lights` (the lights the controls give).
    pub fn apply_shadows(&self, lights: &mut [Light]) {
        for l in lights {
            match self.shadows {
                Some(true) => l.set_shadow(Some(l.shadow().unwrap_or_default())),
                Some(false) => l.set_shadow(None),
                None => {}
            }
        }
    }
}

/// The kinds of light the light controls offer: the scene layer's one list.
pub use illume_scene::names::LightKind;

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
        let shadow = self.light.shadow();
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
        }
        .with_shadow(shadow);
    }

    /// The lights that are on.
    pub fn lights(controls: &[LightControl]) -> Vec<Light> {
        controls.iter().filter(|c| c.enabled).map(|c| c.light).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use illume_lighting::{Reflection, Specular, Terms};
    use illume_scene::overrides::ToonBands;
    use illume_scene::{Named, ShadingModel};

    #[test]
    fn no_overrides_leave_the_scene_as_it_is() {
        let scene = Scene::showcase();
        let mut copy = scene.clone();
        Overrides::default().apply(&mut copy).unwrap();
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
        let objects = illume_scene::Overrides {
            shading: Some(ShadingModel::Flat),
            specular: Some(Specular::BlinnPhong),
            terms: Some(Terms { ambient: false, diffuse: true, specular: false }),
            shininess: Some(7.0),
            ..Default::default()
        };
        Overrides { objects, ..Overrides::default() }.apply(&mut scene).unwrap();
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
        let objects = illume_scene::Overrides {
            reflection: Reflection::by_name("cel"),
            toon_bands: Some(ToonBands::Even(5)),
            specular: Some(Specular::BlinnPhong),
            ..Default::default()
        };
        Overrides { objects, ..Overrides::default() }.apply(&mut scene).unwrap();
        let Reflection::Cel(t) = scene.objects[0].reflection else { panic!("cel") };
        assert_eq!(t.levels().len(), 5);
        assert_eq!(t.specular.unwrap().lobe, Specular::BlinnPhong);
        let mut scene = Scene::showcase();
        let objects = illume_scene::Overrides {
            reflection: Reflection::by_name("gooch"),
            highlight: Some(false),
            ..Default::default()
        };
        Overrides { objects, ..Overrides::default() }.apply(&mut scene).unwrap();
        let Reflection::Gooch(g) = scene.objects[1].reflection else { panic!("gooch") };
        assert_eq!(g.highlight, None);
    }

    #[test]
    fn a_bad_value_names_the_control() {
        let objects = illume_scene::Overrides { outline_width: Some(0.0), ..Default::default() };
        let e = Overrides { objects, ..Overrides::default() }.apply(&mut Scene::showcase()).unwrap_err();
        assert!(e.to_string().starts_with("'outlines: width': must be in (0, 64] pixels"), "{e}");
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

    #[test]
    fn the_shadow_switch_and_edited_lights_keep_their_shadows() {
        let scene = Scene::showcase();
        let mut lights = scene.lights.clone();
        let mut o = Overrides::default();
        o.apply_shadows(&mut lights);
        assert_eq!(lights, scene.lights, "untouched: each light's own switch");
        o.shadows = Some(true);
        o.apply_shadows(&mut lights);
        assert!(lights.iter().all(|l| l.shadow().is_some()));
        assert_eq!(lights[0].shadow(), scene.lights[0].shadow(), "a light's own settings kept");
        o.shadows = Some(false);
        o.apply_shadows(&mut lights);
        assert!(lights.iter().all(|l| l.shadow().is_none()));
        // An edited light keeps its shadow.
        let mut c = LightControl::new(scene.lights[2]);
        c.angle_deg = 10.0;
        c.rebuild();
        assert_eq!(c.light.shadow(), scene.lights[2].shadow());
        assert!(c.light.shadow().is_some());
    }
}
