//! Tests across the front ends: the command line, scene files and the viewer read the same
//! names from one list and fill the same validated overrides, each naming its own keys.

use crate::args::{Cli, Command};
use crate::scene_args::build_scene;
use clap::{CommandFactory, Parser};
use illume_lighting::{Reflection, Specular, Terms};
use illume_raster::aov::Aov;
use illume_scene::file::parse_scene;
use illume_scene::{Named, OutlineEdges, OutputEncoding, Scene, ShadingModel};
use illume_viewer::{Action, Script};
use std::path::Path;

/// The possible values clap offers for `flag` of `illume render`.
fn cli_values(flag: &str) -> Vec<String> {
    let cmd = Cli::command();
    let render = cmd.find_subcommand("render").expect("render");
    let arg = render.get_arguments().find(|a| a.get_long() == Some(flag)).expect(flag);
    arg.get_possible_values().iter().map(|v| v.get_name().to_string()).collect()
}

fn names<T: Named>() -> Vec<String> {
    T::names().into_iter().map(String::from).collect()
}

fn scene_file(body: &str) -> Result<Scene, illume_scene::InputError> {
    parse_scene(&format!("[[object]]\nmesh = \"cube\"\n{body}\n"), Path::new("s.toml"))
}

fn script(line: &str) -> Result<Action, illume_scene::InputError> {
    Script::parse(line, Path::new("v.txt")).map(|s| s.actions[0].1.clone())
}

#[test]
fn every_front_end_offers_the_one_list() {
    // The command line: clap's values are the lists, in their order.
    assert_eq!(cli_values("shading"), names::<ShadingModel>());
    assert_eq!(cli_values("reflection"), names::<Reflection>());
    assert_eq!(cli_values("specular"), names::<Specular>());
    assert_eq!(cli_values("terms"), names::<Terms>());
    assert_eq!(cli_values("outline-edges"), names::<OutlineEdges>());
    assert_eq!(cli_values("aov"), names::<Aov>());
    assert_eq!(cli_values("encoding"), names::<OutputEncoding>());
    assert_eq!(names::<Reflection>(), ["phong", "gooch", "toon", "cel", "mirror", "glossy", "refract"]);
    // Every reflection model by name: the flag, the scene file's `model`, the viewer's
    // script all give that model.
    for c in Reflection::choices() {
        let a = Cli::try_parse_from(["illume", "render", "--reflection", c.name]).unwrap();
        let Command::Render(r) = a.command else { panic!("render") };
        assert!(r.scene.reflection.is_some_and(|m| m.is(&c.value)), "{}", c.name);
        let s = scene_file(&format!("material = {{ model = \"{}\" }}", c.name)).unwrap();
        assert!(s.objects[0].reflection.is(&c.value), "{}", c.name);
        let Action::Reflection(Some(m)) = script(&format!("reflection {}", c.name)).unwrap() else {
            panic!("{}", c.name)
        };
        assert!(m.is(&c.value), "{}", c.name);
    }
    for c in ShadingModel::choices() {
        let s = scene_file(&format!("shading = \"{}\"", c.name)).unwrap();
        assert_eq!(s.objects[0].shading, c.value);
        assert_eq!(script(&format!("shading {}", c.name)).unwrap(), Action::Shading(Some(c.value)));
    }
    for c in Specular::choices() {
        let s = scene_file(&format!("material = {{ lobe = \"{}\" }}", c.name)).unwrap();
        let Reflection::Phong(m) = s.objects[0].reflection else { panic!("phong") };
        assert_eq!(m.specular, c.value);
        assert_eq!(script(&format!("specular {}", c.name)).unwrap(), Action::Specular(c.value));
    }
    // An unknown name is refused by each, listing the names.
    let e = scene_file("material = { model = \"shiny\" }").unwrap_err().to_string();
    assert!(e.contains("unknown variant `shiny`, expected one of `phong`, `gooch`"), "{e}");
    let e = script("reflection shiny").unwrap_err().to_string();
    assert!(
        e.contains(
            "unknown reflection model 'shiny' (phong, gooch, toon, cel, mirror, glossy, refract, scene)"
        ),
        "{e}"
    );
    assert!(Cli::try_parse_from(["illume", "render", "--reflection", "shiny"]).is_err());
}

#[test]
fn a_bad_value_names_the_key_of_its_front_end() {
    const WRONG: &str = "must be in [0, ∞), not -1";
    // The command line: the flag.
    let a = Cli::try_parse_from(["illume", "render", "--shininess", "-1"]).unwrap();
    let Command::Render(r) = a.command else { panic!("render") };
    let e = build_scene(&r.scene, &r.image).unwrap_err().to_string();
    assert_eq!(e, format!("'--shininess': {WRONG}"));
    // A scene file: the file, the line and the key.
    let e = scene_file("material = { shininess = -1 }").unwrap_err().to_string();
    assert_eq!(e, format!("s.toml:3: 'object[0].material.shininess': {WRONG}"));
    // The viewer's script: the file, the line and the verb.
    let e = script("shininess -1").unwrap_err().to_string();
    assert_eq!(e, format!("v.txt:1: 'shininess': {WRONG}"));
    // The viewer's controls: the control.
    let objects = illume_scene::Overrides { shininess: Some(-1.0), ..Default::default() };
    let viewer = illume_viewer::controls::Overrides { objects, ..Default::default() };
    let e = viewer.apply(&mut Scene::showcase()).unwrap_err().to_string();
    assert_eq!(e, format!("'shininess': {WRONG}"));

    // A value checked against the object (toon softness against its bands' gaps): the same
    // message from the flag and from the scene file's key.
    let a =
        Cli::try_parse_from(["illume", "render", "--reflection", "toon", "--toon-softness", "0.5"]).unwrap();
    let Command::Render(r) = a.command else { panic!("render") };
    let flag = build_scene(&r.scene, &r.image).unwrap_err().to_string();
    let file = scene_file("material = { model = \"toon\", softness = 0.5 }").unwrap_err().to_string();
    let message = "must be in [0, 0.33333334] (the gap between band edges), not 0.5";
    assert_eq!(flag, format!("'--toon-softness': {message}"));
    assert_eq!(file, format!("s.toml:3: 'object[0].material.softness': {message}"));
    // Gooch's four values are one flag and four keys.
    let a = Cli::try_parse_from(["illume", "render", "--reflection", "gooch", "--gooch", "0.4,2,0.2,0.6"])
        .unwrap();
    let Command::Render(r) = a.command else { panic!("render") };
    assert_eq!(
        build_scene(&r.scene, &r.image).unwrap_err().to_string(),
        "'--gooch': y must be in [0, 1], not 2"
    );
    let e = scene_file("material = { model = \"gooch\", yellow = 2 }").unwrap_err().to_string();
    assert_eq!(e, "s.toml:3: 'object[0].material.yellow': must be in [0, 1], not 2");
    // A model's key on another model: refused by the file, at the key.
    let e = scene_file("material = { model = \"phong\", bands = 4 }").unwrap_err().to_string();
    assert_eq!(e, "s.toml:3: 'object[0].material.bands': does not apply to the phong model");
}
