//! Real materials on the lecture's models: a textured model under each reflection model, and
//! glTF's metallic-roughness material as the lecture's model expresses it.
//!
//! ```text
//! texture   M_a = M_a·t,  M_d = M_d·t  (t: the base-colour texel at the point, linear RGB,
//!           sampled where the shading model evaluates the reflection model)
//! normal    n = normalize(T·x + B·y + N·z),  (x, y, z) = 2·rgb − 1 from the normal map
//! glTF      M_a = C,  M_d = C·(1 − m),  M_s = 0.04·(1 − m) + C·m,  p = 2/α² − 2 (α = r²),
//!           highlight normalised by (p + 8)/8, glossy environment level from p
//! ```
//!
//! The textures are procedural (tiles with grout lines, and the tiles' bevels as a normal
//! map), made here in linear light, so the figure needs no file.

use super::{camera, panel, settings};
use crate::{FigureSpec, Options, Panel};
use glam::Vec3;
use illume_lighting::texture::{Maps, NormalMap, Sampler, Texture};
use illume_lighting::{Directional, Gooch, PhongIllumination, Reflection, Rgb, Specular, Toon};
use illume_scene::builtin;
use illume_scene::gltf::metallic_roughness;
use illume_scene::{Background, InputError, Object, Scene, Transform};
use std::sync::Arc;

/// The textured model under the lecture's reflection models.
pub const TEXTURED: FigureSpec = FigureSpec {
    id: "textured-models",
    title: "A texture is a material input",
    caption: "A texture changes what M is from point to point: here a base-colour texture (tiles and \
              grout, sampled per pixel with trilinear mipmaps) multiplies M_a and M_d of a torus, a \
              normal map tilts n at the tiles' bevelled edges (tangents by MikkTSpace), and every \
              reflection model takes the textured M as it takes a uniform one: Phong and \
              Blinn-Phong illumination, Gooch (the texture tints k_cool and k_warm through M_d), toon \
              bands and cel outlines.",
    columns: 5,
    panel_count: 5,
    build: build_textured,
};

/// The metal / rough sphere grid.
pub const METAL_ROUGH: FigureSpec = FigureSpec {
    id: "metallic-roughness",
    title: "glTF's metallic-roughness, in the lecture's terms",
    caption: "glTF materials mapped onto the Phong illumination model with the Blinn-Phong lobe: \
              M_d = C(1 - m), M_s from 0.04 to C by metallic m, p = 2/alpha^2 - 2 with alpha = r^2 \
              from roughness r, the highlight normalised by (p + 8)/8 so a rough surface is dull, not \
              uniformly bright, and the glossy environment level chosen from p. Rows: metallic 0, 0.5 \
              and 1; columns: roughness from smooth to rough. One key light and the procedural \
              environment.",
    columns: 5,
    panel_count: 15,
    build: build_metal_rough,
};

/// The metallic factors of the grid's rows.
pub const METALLIC: [f32; 3] = [0.0, 0.5, 1.0];
/// The roughness factors of its columns.
pub const ROUGHNESS: [f32; 5] = [0.15, 0.3, 0.5, 0.7, 1.0];

/// The procedural tiles texture, `size × size` texels (linear RGBA): 8 × 8 tiles alternating
/// terracotta and cream, each tile's shade varying a little, with dark grout lines.
pub fn tiles(size: usize) -> Texture {
    let terracotta = [0.55, 0.16, 0.07];
    let cream = [0.78, 0.68, 0.48];
    let grout = [0.05, 0.05, 0.06];
    let tile = size / 8;
    let line = (tile / 12).max(1);
    let texels = (0..size * size)
        .map(|i| {
            let (x, y) = (i % size, i / size);
            let (tx, ty) = (x / tile.max(1), y / tile.max(1));
            let (fx, fy) = (x % tile.max(1), y % tile.max(1));
            let c = if fx < line || fy < line {
                grout
            } else {
                // A fixed per-tile shade in [0.85, 1.15], from the tile's coordinates.
                let shade = 0.85 + 0.3 * (((tx * 7 + ty * 13) % 5) as f32 / 4.0);
                let base = if (tx + ty) % 2 == 0 { terracotta } else { cream };
                base.map(|c| c * shade)
            };
            [c[0], c[1], c[2], 1.0]
        })
        .collect();
    Texture::new(size, size, texels, Sampler::default()).expect("a valid texture")
}

/// Texels per side of the figure's textures.
const TEXELS: usize = 256;

/// The tiles' height: 1 on a tile's face, falling linearly to 0 over `bevel` texels
/// towards its edge, 0 in the grout (`tile` texels per tile, `line` of grout).
fn tile_height(x: usize, y: usize, tile: usize, line: usize) -> f32 {
    let bevel = (tile / 6).max(1) as f32;
    let (fx, fy) = ((x % tile) as f32, (y % tile) as f32);
    let inner = (tile - 1) as f32;
    let l = line as f32;
    // Distance into the tile from its nearest edge (the grout is below l).
    let d = (fx - l).min(fy - l).min(inner - fx).min(inner - fy);
    (d / bevel).clamp(0.0, 1.0)
}

/// The normal map of [`tiles`]' bevels (linear RGB, `n_t = 2·rgb − 1`): from the height's
/// central differences, `n_t ∝ (−∂h/∂u, −∂h/∂v, 1)` with a bevel as steep as 45° (u along
/// the columns, v up the rows: row 0 is the top of the image).
pub fn tile_bevels(size: usize) -> Texture {
    let tile = (size / 8).max(1);
    let line = (tile / 12).max(1);
    let bevel = (tile / 6).max(1) as f32;
    let h = |x: isize, y: isize| {
        let wrap = |c: isize| c.rem_euclid(size as isize) as usize;
        tile_height(wrap(x), wrap(y), tile, line)
    };
    let texels = (0..size * size)
        .map(|i| {
            let (x, y) = ((i % size) as isize, (i / size) as isize);
            // Per texel; one bevel rises by 1 over `bevel` texels, a slope of 1 (45°) here.
            let du = (h(x + 1, y) - h(x - 1, y)) * 0.5 * bevel;
            let dv = -(h(x, y + 1) - h(x, y - 1)) * 0.5 * bevel;
            let n = Vec3::new(-du, -dv, 1.0).normalize();
            [n.x * 0.5 + 0.5, n.y * 0.5 + 0.5, n.z * 0.5 + 0.5, 1.0]
        })
        .collect();
    Texture::new(size, size, texels, Sampler::default()).expect("a valid texture")
}

/// A torus with the tiles texture and their bevels as a normal map (repeated twice around
/// it), lit by `reflection`, under one key light, slightly from above.
pub fn textured_torus(reflection: Reflection) -> Scene {
    let mut mesh = builtin::torus(96, 48);
    if let Some(uvs) = &mut mesh.uvs {
        for uv in uvs {
            uv.x *= 2.0;
        }
    }
    illume_scene::tangents::generate(&mut mesh);
    let tilt = Transform::new(glam::Mat4::from_rotation_x(0.9)).expect("a rotation is invertible");
    let mut torus = Object::new("torus", mesh, tilt);
    torus.material = illume_lighting::Material {
        ambient: Rgb::WHITE,
        diffuse: Rgb::WHITE,
        specular: Rgb::splat(0.35),
        shininess: 40.0,
        ..illume_lighting::Material::default()
    };
    torus.maps = Maps {
        base_color: Some(Arc::new(tiles(TEXELS))),
        metal: Rgb::BLACK,
        normal: Some(NormalMap { texture: Arc::new(tile_bevels(TEXELS)), scale: 1.0 }),
        ..Maps::default()
    };
    torus.reflection = reflection;
    Scene {
        objects: vec![torus],
        lights: vec![Directional::new(Vec3::new(0.6, -0.7, -0.5), Rgb::splat(0.9)).into()],
        ambient: Rgb::splat(0.12),
        camera: Some(camera(Vec3::new(0.0, 0.6, 3.4), Vec3::ZERO, 40.0)),
        ..Scene::default()
    }
}

fn build_textured(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let st = settings(opts);
    let toon = Toon::bands(3).expect("a valid band count");
    let models: [(&str, Reflection); 5] = [
        ("Phong", Reflection::Phong(PhongIllumination::default())),
        (
            "Blinn-Phong",
            Reflection::Phong(PhongIllumination {
                specular: Specular::BlinnPhong,
                ..PhongIllumination::default()
            }),
        ),
        ("Gooch", Reflection::Gooch(Gooch::default())),
        ("toon, 3 bands", Reflection::Toon(toon)),
        ("cel", Reflection::Cel(toon)),
    ];
    models
        .into_iter()
        .map(|(label, model)| Ok(panel(label, illume_raster::render(&textured_torus(model), &st)?, tick)))
        .collect()
}

/// A sphere with glTF's metallic-roughness material of base colour `base`, `metallic` and
/// `roughness`, glossy-environment-mapped, in the procedural environment (also the
/// background), under one key light.
pub fn metal_rough_sphere(base: Rgb, metallic: f32, roughness: f32) -> Scene {
    let mut ball = Object::new("sphere", builtin::uv_sphere(96, 48), Transform::IDENTITY);
    ball.material = metallic_roughness(base, metallic, roughness);
    ball.reflection = Reflection::Glossy(PhongIllumination {
        specular: Specular::BlinnPhong,
        ..PhongIllumination::default()
    });
    Scene {
        objects: vec![ball],
        lights: vec![Directional::new(Vec3::new(0.5, -0.6, -0.6), Rgb::splat(1.0)).into()],
        ambient: Rgb::splat(0.04),
        camera: Some(camera(Vec3::new(0.0, 0.0, 3.4), Vec3::ZERO, 40.0)),
        background: Some(Background::Environment),
        ..Scene::default()
    }
}

fn build_metal_rough(opts: &Options, tick: &dyn Fn()) -> Result<Vec<Panel>, InputError> {
    let st = settings(opts);
    // A gold-like base colour (linear).
    let base = Rgb::new(0.95, 0.64, 0.37);
    let mut out = Vec::with_capacity(METALLIC.len() * ROUGHNESS.len());
    for m in METALLIC {
        for r in ROUGHNESS {
            let image = illume_raster::render(&metal_rough_sphere(base, m, r), &st)?;
            out.push(panel(format!("metallic {m}, roughness {r}"), image, tick));
        }
    }
    Ok(out)
}
