//! The scene file's shape, as serde reads it: one struct per table, `deny_unknown_fields`
//! everywhere so that a misspelt key is an error that names it and its line.
//!
//! Values are wrapped in [`Spanned`] where they are checked after parsing, so that a value
//! out of range is reported at its own line. What each key means, its unit, default and
//! valid range are in `docs/scene-format.md`; the checks are in [`super::build`].
//!
//! Names (`model = "glossy"`, `shading = "flat"`, `lobe`, `terms`, `edges`) are read by
//! [`ByName`] from the one list in [`crate::names`]. Adding a reflection model's parameter:
//! an optional field of [`MaterialDef`] filling its [`Overrides`](crate::Overrides) field
//! in `build::material`.

use crate::names::{ByName, LightKind};
use crate::outline::OutlineEdges;
use crate::scene::{OutputEncoding, ShadingModel};
use illume_lighting::{Reflection, Specular, Terms, ToneMap};
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use toml::Spanned;

/// A value with its byte range in the file.
pub type S<T> = Spanned<T>;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneDef {
    /// S_ambient.
    pub ambient: Option<S<ColorDef>>,
    /// The environment: `"procedural"` or a file relative to the scene file.
    pub environment: Option<S<String>>,
    /// Cube face size in texels for panoramas and the procedural environment.
    pub environment_size: Option<S<usize>>,
    /// `[camera]`; none frames the scene.
    pub camera: Option<S<CameraDef>>,
    /// `[render]`.
    pub render: Option<S<RenderDef>>,
    /// `[outline]`: the style of every outline.
    pub outline: Option<S<OutlineDef>>,
    /// `[[light]]`, any number.
    #[serde(default)]
    pub light: Vec<S<LightDef>>,
    /// `[[object]]`, at least one.
    #[serde(default)]
    pub object: Vec<S<ObjectDef>>,
}

/// `[camera]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraDef {
    /// Eye position (required).
    pub eye: S<Vec3Def>,
    /// The point looked at (required).
    pub target: S<Vec3Def>,
    /// Up direction.
    pub up: Option<S<Vec3Def>>,
    /// Vertical field of view, degrees.
    pub fov: Option<S<f32>>,
    /// Orthographic view height, world units (absent: perspective).
    pub orthographic: Option<S<f32>>,
    /// Near plane distance.
    pub near: Option<S<f32>>,
    /// Far plane distance.
    pub far: Option<S<f32>>,
}

/// `[outline]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutlineDef {
    /// Line colour.
    pub color: Option<S<ColorDef>>,
    /// Line width, output pixels.
    pub width: Option<S<f32>>,
    /// Crease angle, degrees.
    pub crease_angle: Option<S<f32>>,
    /// Which edges.
    pub edges: Option<S<Vec<ByName<OutlineEdges>>>>,
}

/// `[render]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenderDef {
    /// Image width, pixels.
    pub width: Option<S<u32>>,
    /// Image height, pixels.
    pub height: Option<S<u32>>,
    /// Samples per pixel.
    pub samples: Option<S<u32>>,
    /// Background: a colour (linear RGB) or `"environment"`.
    pub background: Option<S<BackgroundDef>>,
    /// PNG transfer function.
    pub encoding: Option<ByName<OutputEncoding>>,
    /// PNG bits per channel.
    pub bit_depth: Option<S<u8>>,
    /// Skip back faces.
    pub cull_back_faces: Option<bool>,
    /// Exposure in stops (colours × 2^exposure before the tone curve).
    pub exposure: Option<S<f32>>,
    /// The tone-mapping operator, by name (`names::TONE_MAPS`).
    pub tonemap: Option<ByName<ToneMap>>,
}

/// `[[light]]`: one struct for every kind; `build` checks that each key fits the kind.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightDef {
    /// The kind.
    #[serde(rename = "type")]
    pub kind: S<ByName<LightKind>>,
    /// Light colour S, linear RGB.
    pub color: Option<S<ColorDef>>,
    /// Multiplies `color`.
    pub intensity: Option<S<f32>>,
    /// Where the light travels (directional) or the cone's axis (spot).
    pub direction: Option<S<Vec3Def>>,
    /// Position (point, spot).
    pub position: Option<S<Vec3Def>>,
    /// Spot: θ, degrees from the axis to the cone's edge.
    pub angle: Option<S<f32>>,
    /// Spot: θ_i, degrees; a soft edge from θ_i to θ.
    pub inner_angle: Option<S<f32>>,
    /// Point, spot: falloff with distance.
    pub attenuation: Option<S<AttenuationDef>>,
    /// Cast shadows (a shadow map per light).
    pub shadows: Option<S<bool>>,
    /// Shadow map texels per side (per cube face for a point light).
    pub shadow_map_size: Option<S<u32>>,
    /// Percentage-closer filtering radius in texels; 0 is hard.
    pub shadow_softness: Option<S<f32>>,
    /// Slope-scaled depth bias, in filter footprints.
    pub shadow_bias: Option<S<f32>>,
    /// Normal offset, in filter footprints.
    pub shadow_normal_offset: Option<S<f32>>,
}

/// `light.attenuation.type`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AttenuationKind {
    /// No falloff.
    None,
    /// `1 / (k_c + k_l·d + k_q·d²)`.
    Polynomial,
    /// `1 / d²` with an optional range window.
    InverseSquare,
}

/// `light.attenuation`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttenuationDef {
    /// The model.
    #[serde(rename = "type")]
    pub kind: S<AttenuationKind>,
    /// k_c.
    pub constant: Option<S<f32>>,
    /// k_l.
    pub linear: Option<S<f32>>,
    /// k_q.
    pub quadratic: Option<S<f32>>,
    /// Inverse square: distance where the light reaches zero.
    pub range: Option<S<f32>>,
}

/// `[[object]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectDef {
    /// A name for messages.
    pub name: Option<String>,
    /// Built-in name or a path (relative to the scene file).
    pub mesh: S<String>,
    /// Level of detail of a built-in mesh.
    pub detail: Option<S<u32>>,
    /// Shading model.
    pub shading: Option<ByName<ShadingModel>>,
    /// Object to world.
    pub transform: Option<S<TransformDef>>,
    /// Material and reflection model.
    pub material: Option<S<MaterialDef>>,
    /// Draw outlines around it.
    pub outline: Option<bool>,
    /// Drawn into the shadow maps (default true).
    pub cast_shadows: Option<bool>,
    /// Shadows fall on it (default true).
    pub receive_shadows: Option<bool>,
}

/// `object.transform`: translate / rotate / scale, or a matrix.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformDef {
    /// Translation.
    pub translate: Option<S<Vec3Def>>,
    /// Euler angles in degrees about x, y, z (applied in that order).
    pub rotate: Option<S<Vec3Def>>,
    /// Uniform (a number) or per-axis scale.
    pub scale: Option<S<Vec3Def>>,
    /// A 4×4 matrix, four rows.
    pub matrix: Option<S<[[f32; 4]; 4]>>,
}

/// `[object.material]`: the material colours and the reflection model with its
/// parameters. Flat: `build` checks which keys apply to `model`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialDef {
    /// The reflection model.
    pub model: Option<S<ByName<Reflection>>>,
    /// Sets both M_a and M_d.
    pub color: Option<S<ColorDef>>,
    /// M_a.
    pub ambient: Option<S<ColorDef>>,
    /// M_d.
    pub diffuse: Option<S<ColorDef>>,
    /// M_s.
    pub specular: Option<S<ColorDef>>,
    /// p.
    pub shininess: Option<S<f32>>,
    /// The specular lobe (of the highlight, for Gooch, toon and cel).
    pub lobe: Option<S<ByName<Specular>>>,
    /// Phong, mirror, glossy, refract: the Phong terms summed.
    pub terms: Option<S<Vec<ByName<Terms>>>>,
    /// Index of refraction.
    pub ior: Option<S<f32>>,
    /// Opacity.
    pub opacity: Option<S<f32>>,
    /// Glossiness g of the glossy model.
    pub glossiness: Option<S<f32>>,
    /// Gooch: b.
    pub blue: Option<S<f32>>,
    /// Gooch: y.
    pub yellow: Option<S<f32>>,
    /// Gooch: α.
    pub alpha: Option<S<f32>>,
    /// Gooch: β.
    pub beta: Option<S<f32>>,
    /// Gooch, toon, cel: whether there is a highlight / specular band.
    pub highlight: Option<S<bool>>,
    /// Toon, cel: N even bands.
    pub bands: Option<S<usize>>,
    /// Toon, cel: explicit band thresholds in n·l.
    pub thresholds: Option<S<Vec<f32>>>,
    /// Toon, cel: explicit band levels (one more than thresholds).
    pub levels: Option<S<Vec<f32>>>,
    /// Toon, cel: ramp width at band edges.
    pub softness: Option<S<f32>>,
    /// Toon, cel: lobe value from which the specular band is lit.
    pub highlight_threshold: Option<S<f32>>,
    /// Refract: Schlick's Fresnel mix.
    pub fresnel: Option<S<bool>>,
    /// Refract: dispersion δ.
    pub dispersion: Option<S<f32>>,
    /// Emission, added after lighting.
    pub emission: Option<S<ColorDef>>,
    /// A diffuse (base-colour) texture, sRGB: multiplies M_a and M_d.
    pub diffuse_map: Option<S<String>>,
    /// A specular texture, sRGB: multiplies M_s.
    pub specular_map: Option<S<String>>,
    /// A tangent-space normal map, linear.
    pub normal_map: Option<S<String>>,
    /// The normal map's x and y scale (default 1).
    pub normal_scale: Option<S<f32>>,
    /// An emission texture, sRGB: multiplies the emission.
    pub emissive_map: Option<S<String>>,
    /// An ambient-occlusion texture (R), linear.
    pub occlusion_map: Option<S<String>>,
    /// The occlusion's strength in [0, 1] (default 1).
    pub occlusion_strength: Option<S<f32>>,
}

/// A colour: `[r, g, b]` or one number for a grey.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorDef(pub [f32; 3]);

/// `render.background`: a colour, or the environment as a skybox.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BackgroundDef {
    /// `[r, g, b]` or a grey.
    Color([f32; 3]),
    /// `"environment"`.
    Environment,
}

impl<'de> Deserialize<'de> for BackgroundDef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<BackgroundDef, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = BackgroundDef;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a colour ([r, g, b] or one number) or \"environment\"")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<BackgroundDef, E> {
                if v == "environment" {
                    Ok(BackgroundDef::Environment)
                } else {
                    Err(de::Error::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<BackgroundDef, E> {
                Ok(BackgroundDef::Color([v as f32; 3]))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<BackgroundDef, E> {
                Ok(BackgroundDef::Color([v as f32; 3]))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<BackgroundDef, A::Error> {
                Triple("a colour").visit_seq(seq).map(BackgroundDef::Color)
            }
        }
        d.deserialize_any(V)
    }
}

/// A vector: `[x, y, z]`, or one number for all three (`scale = 2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3Def(pub [f32; 3]);

/// Reads a number or an array of three numbers.
struct Triple(&'static str);

impl<'de> Visitor<'de> for Triple {
    type Value = [f32; 3];

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.0)
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<[f32; 3], E> {
        Ok([v as f32; 3])
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<[f32; 3], E> {
        Ok([v as f32; 3])
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<[f32; 3], E> {
        Ok([v as f32; 3])
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f32; 3], A::Error> {
        let mut out = [0.0; 3];
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<f32>()?.is_some() {
            return Err(de::Error::invalid_length(4, &self));
        }
        Ok(out)
    }
}

impl<'de> Deserialize<'de> for ColorDef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<ColorDef, D::Error> {
        d.deserialize_any(Triple("a colour: [r, g, b] or one number for a grey")).map(ColorDef)
    }
}

impl<'de> Deserialize<'de> for Vec3Def {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Vec3Def, D::Error> {
        d.deserialize_any(Triple("a vector: [x, y, z] (or one number for all three)")).map(Vec3Def)
    }
}
