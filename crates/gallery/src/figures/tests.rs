//! Every figure renders, and its panels differ where the lecture says they should.

use super::*;
use crate::models::UnclampedLambert;
use illume_lighting::Specular;
use illume_raster::aov::{render_aov, Aov};
use illume_raster::compare::compare;

const SMALL: Options = Options { panel_width: 64, panel_height: 48, samples: 1 };

#[test]
fn every_figure_renders_every_panel_and_neighbours_differ() {
    let ticks = std::sync::atomic::AtomicUsize::new(0);
    let tick = || {
        ticks.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    };
    let mut ids = std::collections::HashSet::new();
    for spec in crate::FIGURES {
        assert!(ids.insert(spec.id), "duplicate id {}", spec.id);
        let fig = spec.render(&SMALL, &tick).unwrap();
        assert_eq!(fig.panels.len(), spec.panel_count, "{}", spec.id);
        for (i, p) in fig.panels.iter().enumerate() {
            assert_eq!((p.image.width, p.image.height), (64, 48), "{} panel {i}", spec.id);
            assert!(!p.label.is_empty());
            assert!(p.image.pixels.iter().all(|c| c.is_finite()), "{} panel {i}", spec.id);
            for (j, q) in fig.panels.iter().enumerate().take(i) {
                assert_ne!(p.image, q.image, "{}: panels {j} and {i} are the same image", spec.id);
            }
        }
        let sheet = crate::sheet::compose(&fig, &SMALL);
        assert!(sheet.width >= spec.columns.min(spec.panel_count) as u32 * 64);
    }
    let total: usize = crate::FIGURES.iter().map(|f| f.panel_count).sum();
    assert_eq!(ticks.into_inner(), total, "one tick per panel");
}

#[test]
fn clamped_and_unclamped_differ_exactly_where_n_dot_l_is_negative() {
    let scene = phong::behind_scene();
    let clamped = with_model(&scene, &SMALL, phong::CLAMPED).unwrap();
    let unclamped = with_model(&scene, &SMALL, UnclampedLambert).unwrap();
    let ndl = render_aov(&scene, &settings(&SMALL), Aov::NDotL, None).unwrap();
    let (mut behind, mut lit) = (0, 0);
    for i in 0..ndl.pixels.len() {
        let n = ndl.pixels[i];
        // n_dot_l is grey n·l where positive, blue −n·l where negative.
        let n_dot_l = if n.r > 0.0 || n.b == 0.0 { n.r } else { -n.b };
        let differ = clamped.pixels[i] != unclamped.pixels[i];
        if n_dot_l < -1e-4 {
            assert!(differ, "pixel {i}: n.l = {n_dot_l} but the images agree");
            assert!(unclamped.pixels[i].max_channel() < clamped.pixels[i].max_channel());
            behind += 1;
        } else if n_dot_l > 1e-4 {
            assert!(!differ, "pixel {i}: n.l = {n_dot_l} but the images differ");
            lit += 1;
        } else if n == illume_lighting::Rgb::BLACK {
            // Background, or n·l ≈ 0: equal up to the sign of a rounding error.
            assert!(
                illume_raster::compare::compare(
                    &illume_raster::Image { width: 1, height: 1, pixels: vec![clamped.pixels[i]] },
                    &illume_raster::Image { width: 1, height: 1, pixels: vec![unclamped.pixels[i]] },
                )
                .unwrap()
                .max_error
                    < 1e-3
            );
        }
    }
    assert!(behind > 300 && lit > 100, "behind {behind}, lit {lit}");
}

/// Pixels of `img` brighter than `luminance`.
fn brighter(img: &illume_raster::Image, luminance: f32) -> usize {
    img.pixels.iter().filter(|p| p.luminance() > luminance).count()
}

#[test]
fn the_highlight_shrinks_as_p_grows() {
    let opts = Options { panel_width: 128, panel_height: 96, samples: 1 };
    let counts: Vec<usize> = phong::EXPONENTS
        .iter()
        .map(|&p| {
            let key = illume_lighting::Directional::new(phong::KEY_DIRECTION, Rgb::splat(0.9));
            let scene = phong::studio(vec![key.into()], Rgb::new(0.2, 0.3, 0.6), 0.8, p, 0.08);
            // Diffuse and ambient stay below luminance 0.3: brighter is highlight.
            brighter(&beauty(&scene, &opts).unwrap(), 0.4)
        })
        .collect();
    assert!(counts.windows(2).all(|w| w[1] < w[0]), "{counts:?}");
    assert!(counts[7] > 0, "{counts:?}");
}

#[test]
fn the_spot_lights_more_as_theta_opens() {
    let counts: Vec<usize> = lights::SPOT_ANGLES
        .iter()
        .map(|&deg| {
            let spot = illume_lighting::Spot::new(
                lights::LIGHT_POSITION,
                -lights::LIGHT_POSITION,
                deg.to_radians(),
                Rgb::splat(0.95),
            );
            brighter(&beauty(&lights::stage(vec![spot.into()]), &SMALL).unwrap(), 0.1)
        })
        .collect();
    assert!(counts.windows(2).all(|w| w[1] > w[0]), "{counts:?}");
}

#[test]
fn blinn_phong_at_four_p_is_closer_to_phong_than_at_p() {
    let opts = Options { panel_width: 96, panel_height: 72, samples: 1 };
    let p = phong::BLINN_P;
    let phong = beauty(&phong::blinn_scene(Specular::Phong, p), &opts).unwrap();
    let blinn = beauty(&phong::blinn_scene(Specular::BlinnPhong, p), &opts).unwrap();
    let blinn4 = beauty(&phong::blinn_scene(Specular::BlinnPhong, 4.0 * p), &opts).unwrap();
    let (same_p, four_p) = (compare(&phong, &blinn).unwrap(), compare(&phong, &blinn4).unwrap());
    assert!(same_p.max_error > 0.05, "equal p should differ visibly: {same_p:?}");
    assert!(four_p.mse < same_p.mse * 0.5, "4p {} vs p {}", four_p.mse, same_p.mse);
}

#[test]
fn normals_by_inverse_transpose_match_the_core_and_by_m_do_not() {
    use shading::{ellipsoid_reference, ellipsoid_scene, NormalTransform};
    let opts = Options { panel_width: 96, panel_height: 72, samples: 1 };
    let reference = beauty(&ellipsoid_reference(), &opts).unwrap();
    let right = beauty(&ellipsoid_scene(NormalTransform::InverseTranspose), &opts).unwrap();
    let wrong = beauty(&ellipsoid_scene(NormalTransform::M), &opts).unwrap();
    let r = compare(&reference, &right).unwrap();
    let w = compare(&reference, &wrong).unwrap();
    assert!(r.max_error < 1e-3, "{r:?}");
    assert!(w.max_error > 0.2 && w.psnr < 30.0, "{w:?}");
    // Only the shading differs: the silhouettes are the same.
    let bg = settings(&opts).background;
    assert!(right.pixels.iter().zip(&wrong.pixels).all(|(a, b)| (*a == bg) == (*b == bg)));
}

#[test]
fn colour_swatches_are_the_channel_products() {
    let fig = crate::FIGURES[0].render(&SMALL, &|| {}).unwrap();
    for (k, (s, m)) in color::PAIRS.iter().enumerate() {
        let product = fig.panels[3 * k + 2].image.get(10, 10);
        assert_eq!(product, Rgb::new(s.r * m.r, s.g * m.g, s.b * m.b));
    }
    assert_eq!(fig.panels[2].label, "S * M = (0.20, 0.38, 0.54)");
}

#[test]
fn glossier_is_closer_to_the_mirror() {
    use illume_lighting::{PhongIllumination, Reflection};
    let phong = PhongIllumination::default();
    let render = |r, g| beauty(&environment::sphere_in_environment(r, g, 1.5), &SMALL).unwrap();
    let mirror = render(Reflection::Mirror(phong), 1.0);
    let errors: Vec<f64> = environment::GLOSSINESS
        .iter()
        .map(|&g| compare(&mirror, &render(Reflection::Glossy(phong), g)).unwrap().mse)
        .collect();
    // GLOSSINESS runs from sharp to dull: the error to the mirror grows.
    assert!(errors.windows(2).all(|w| w[1] > w[0]), "{errors:?}");
}

/// The sphere's pixels of a metal-rough panel: those within 0.8 of the half height from the
/// centre (the sphere of radius 1 seen from 3.4 with a 40° field of view fills 0.85).
fn sphere_pixels(image: &Image) -> Vec<illume_lighting::Rgb> {
    let (w, h) = (image.width as f32, image.height as f32);
    let r = 0.8 * h / 2.0;
    (0..image.pixels.len())
        .filter(|&i| {
            let (x, y) = ((i % image.width as usize) as f32 + 0.5, (i / image.width as usize) as f32 + 0.5);
            (x - w / 2.0).hypot(y - h / 2.0) < r
        })
        .map(|i| image.pixels[i])
        .collect()
}

#[test]
fn rough_metals_are_dull_and_smooth_ones_bright() {
    // The normalised lobe: the highlight's peak falls as the roughness grows, in every row
    // (the roughest metals are the dullest, as in every other renderer).
    let opts = Options { panel_width: 96, panel_height: 96, samples: 1 };
    let base = illume_lighting::Rgb::new(0.95, 0.64, 0.37);
    for m in materials::METALLIC {
        let peaks: Vec<f32> = materials::ROUGHNESS
            .iter()
            .map(|&r| {
                let image = beauty(&materials::metal_rough_sphere(base, m, r), &opts).unwrap();
                sphere_pixels(&image).iter().map(|c| c.max_channel()).fold(0.0, f32::max)
            })
            .collect();
        // Where the highlight has spread below the diffuse maximum (rough dielectrics), the
        // peak is that maximum, the same in every column: 2% covers its rounding.
        for k in 1..peaks.len() {
            assert!(
                peaks[k] < peaks[k - 1] * 1.02,
                "metallic {m}: peaks {peaks:?} do not fall with roughness"
            );
        }
        if m > 0.0 {
            assert!(peaks.windows(2).all(|p| p[1] < p[0]), "metallic {m}: {peaks:?}");
        }
    }
}

#[test]
fn the_textured_torus_shows_its_texture_under_every_model() {
    // Terracotta tiles are red-dominated (r/g ≥ 3.4 in M_d, still above 1.3 in Gooch's warm
    // tone), cream ones are not (r/g = 1.15): both kinds appear on
    // the torus under every model, as they would not with the texture ignored (M = white).
    let fig = materials::TEXTURED.render(&SMALL, &|| {}).unwrap();
    for p in &fig.panels {
        let lit: Vec<_> = p.image.pixels.iter().filter(|c| c.max_channel() > 0.1).collect();
        let red = lit.iter().filter(|c| c.r > 1.3 * c.g).count();
        let cream = lit.iter().filter(|c| c.r < 1.2 * c.g && c.g > 0.1).count();
        assert!(
            red > lit.len() / 10 && cream > lit.len() / 10,
            "{}: {red} red, {cream} cream of {}",
            p.label,
            lit.len()
        );
    }
}
