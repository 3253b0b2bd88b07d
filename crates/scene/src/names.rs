//! The names of the lecture's choices, listed once.
//!
//! Every closed set a user picks from by name (shading models, reflection models, specular
//! lobes, Phong terms, outline edges, light types, output encodings; the renderer adds its
//! AOVs) has one table here of
//! [`Choice`]s: the name, any aliases, a one-line description and the value. Everything
//! that spells the names is derived from that table:
//!
//! - the command line's values and their help (the `illume` binary's `args::Choices` value
//!   parser hands clap [`Named::choices`] as its possible values),
//! - the scene file's keys (`model = "glossy"`, `shading = "flat"`, read by [`ByName`]),
//! - the viewer's menus and its script verbs,
//! - the benchmark's cases (one per reflection model),
//!
//! so a new variant appears everywhere once it has its row. A test per table checks that
//! every variant of the enum has one (the match there fails to compile for a new variant).
//!
//! A term of the Phong illumination model is a [`Terms`] with that one term on, and an
//! outline edge kind an [`OutlineEdges`] with that one kind on: a list of them is their
//! union ([`union_terms`], [`union_edges`]), so no second enum mirrors the flags.

use crate::outline::OutlineEdges;
use crate::scene::{OutputEncoding, ShadingModel};
use illume_lighting::{Gooch, PhongIllumination, Reflection, RefractOptions, Specular, Terms, ToneMap, Toon};
use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::fmt;
use std::marker::PhantomData;
use std::sync::LazyLock;

/// One choice of a [`Named`] set: how every front end spells it, and what it is.
#[derive(Clone, Copy, Debug)]
pub struct Choice<T: 'static> {
    /// The name on the command line, in scene files, menus and scripts.
    pub name: &'static str,
    /// Other spellings accepted on input (never printed).
    pub aliases: &'static [&'static str],
    /// One line for help texts and tooltips.
    pub doc: &'static str,
    /// The value (for reflection models: the model with its default parameters).
    pub value: T,
}

/// A closed set whose members users pick by name. See the [module](self) doc.
pub trait Named: Copy + Send + Sync + 'static {
    /// What one member is called in messages, e.g. `reflection model`.
    const WHAT: &'static str;

    /// Every member, in the lecture's order.
    fn choices() -> &'static [Choice<Self>];

    /// Whether `self` is the member `other` (the same variant, whatever its parameters).
    fn is(&self, other: &Self) -> bool;

    /// The row of `self`, if it is one of [`Named::choices`] (a combination of terms or
    /// edges is none).
    fn choice(&self) -> Option<&'static Choice<Self>> {
        Self::choices().iter().find(|c| self.is(&c.value))
    }

    /// The name of `self` (`""` for a combination that is no single member).
    fn name(&self) -> &'static str {
        self.choice().map_or("", |c| c.name)
    }

    /// The member called `name` (or one of its aliases).
    fn by_name(name: &str) -> Option<Self> {
        Self::choices().iter().find(|c| c.name == name || c.aliases.contains(&name)).map(|c| c.value)
    }

    /// Every name, in order.
    fn names() -> Vec<&'static str> {
        Self::choices().iter().map(|c| c.name).collect()
    }
}

/// The shading models.
pub const SHADING: &[Choice<ShadingModel>] = &[
    Choice {
        name: "flat",
        aliases: &[],
        doc: "Once per triangle (face normal at the centroid).",
        value: ShadingModel::Flat,
    },
    Choice {
        name: "gouraud",
        aliases: &[],
        doc: "Once per vertex, colours interpolated.",
        value: ShadingModel::Gouraud,
    },
    Choice {
        name: "phong",
        aliases: &[],
        doc: "Once per pixel, normals interpolated.",
        value: ShadingModel::Phong,
    },
];

impl Named for ShadingModel {
    const WHAT: &'static str = "shading model";
    fn choices() -> &'static [Choice<ShadingModel>] {
        SHADING
    }
    fn is(&self, other: &ShadingModel) -> bool {
        self == other
    }
}

/// The reflection models, each with its default parameters. (Not a `const`: the toon
/// model's default bands are computed.)
pub static REFLECTION: LazyLock<[Choice<Reflection>; 7]> = LazyLock::new(|| {
    let phong = PhongIllumination::default();
    [
        Choice {
            name: "phong",
            aliases: &[],
            doc: "The Phong illumination model: ambient + diffuse + specular.",
            value: Reflection::Phong(phong),
        },
        Choice {
            name: "gooch",
            aliases: &[],
            doc: "Gooch: a blend from a cool colour (facing away from the light) to a warm one.",
            value: Reflection::Gooch(Gooch::default()),
        },
        Choice {
            name: "toon",
            aliases: &[],
            doc: "Toon: diffuse in discrete bands, a hard specular band.",
            value: Reflection::Toon(Toon::default()),
        },
        Choice {
            name: "cel",
            aliases: &[],
            doc: "Cel: toon bands and outlines (silhouettes, creases, object borders).",
            value: Reflection::Cel(Toon::default()),
        },
        Choice {
            name: "mirror",
            aliases: &[],
            doc: "Mirror: M_s * environment(reflect(V, N)), plus the Phong illumination model.",
            value: Reflection::Mirror(phong),
        },
        Choice {
            name: "glossy",
            aliases: &[],
            doc: "Glossy: M_s * environment pre-filtered with a cos^n lobe (n from --glossiness), plus Phong.",
            value: Reflection::Glossy(phong),
        },
        Choice {
            name: "refract",
            aliases: &[],
            doc: "Refraction: M_s * environment(refract(V, N, 1/ior)) (Snell, total internal reflection), plus Phong.",
            value: Reflection::Refract(RefractOptions::default()),
        },
    ]
});

impl Named for Reflection {
    const WHAT: &'static str = "reflection model";
    fn choices() -> &'static [Choice<Reflection>] {
        &REFLECTION[..]
    }
    fn is(&self, other: &Reflection) -> bool {
        std::mem::discriminant(self) == std::mem::discriminant(other)
    }
}

/// The specular lobes of the Phong illumination model (and of Gooch's and toon's highlight).
pub const SPECULAR: &[Choice<Specular>] = &[
    Choice {
        name: "phong",
        aliases: &[],
        doc: "(v·r)^p, r the mirrored light direction.",
        value: Specular::Phong,
    },
    Choice {
        name: "blinn-phong",
        aliases: &[],
        doc: "(n·h)^p, h the halfway vector.",
        value: Specular::BlinnPhong,
    },
];

impl Named for Specular {
    const WHAT: &'static str = "specular lobe";
    fn choices() -> &'static [Choice<Specular>] {
        SPECULAR
    }
    fn is(&self, other: &Specular) -> bool {
        self == other
    }
}

const NO_TERMS: Terms = Terms { ambient: false, diffuse: false, specular: false };

/// The terms of the Phong illumination model, each a [`Terms`] with one term on.
pub const TERMS: &[Choice<Terms>] = &[
    Choice {
        name: "ambient",
        aliases: &[],
        doc: "M_a * S_ambient.",
        value: Terms { ambient: true, ..NO_TERMS },
    },
    Choice {
        name: "diffuse",
        aliases: &[],
        doc: "M_d * S · max(0, n·l).",
        value: Terms { diffuse: true, ..NO_TERMS },
    },
    Choice {
        name: "specular",
        aliases: &[],
        doc: "M_s * S · (v·r)^p or (n·h)^p.",
        value: Terms { specular: true, ..NO_TERMS },
    },
];

impl Named for Terms {
    const WHAT: &'static str = "term";
    fn choices() -> &'static [Choice<Terms>] {
        TERMS
    }
    fn is(&self, other: &Terms) -> bool {
        self == other
    }
}

/// The terms listed, together.
pub fn union_terms(list: &[Terms]) -> Terms {
    list.iter().fold(NO_TERMS, |a, t| Terms {
        ambient: a.ambient || t.ambient,
        diffuse: a.diffuse || t.diffuse,
        specular: a.specular || t.specular,
    })
}

/// `t` with the terms of `one` switched (on where off, off where on).
pub fn toggle_terms(t: Terms, one: Terms) -> Terms {
    Terms {
        ambient: t.ambient != one.ambient,
        diffuse: t.diffuse != one.diffuse,
        specular: t.specular != one.specular,
    }
}

/// The terms that are on, in the table's order.
pub fn terms_in(t: Terms) -> impl Iterator<Item = &'static Choice<Terms>> {
    TERMS.iter().filter(move |c| union_terms(&[t, c.value]) == t)
}

const NO_EDGES: OutlineEdges = OutlineEdges { silhouettes: false, creases: false, borders: false };

/// The kinds of edge outlines are drawn along, each an [`OutlineEdges`] with one kind on.
pub const EDGES: &[Choice<OutlineEdges>] = &[
    Choice {
        name: "silhouettes",
        aliases: &[],
        doc: "Against the background or a surface farther away, and front/back transitions.",
        value: OutlineEdges { silhouettes: true, ..NO_EDGES },
    },
    Choice {
        name: "creases",
        aliases: &[],
        doc: "Between faces of one object that meet at more than the crease angle.",
        value: OutlineEdges { creases: true, ..NO_EDGES },
    },
    Choice {
        name: "borders",
        aliases: &[],
        doc: "Between two objects.",
        value: OutlineEdges { borders: true, ..NO_EDGES },
    },
];

impl Named for OutlineEdges {
    const WHAT: &'static str = "edge kind";
    fn choices() -> &'static [Choice<OutlineEdges>] {
        EDGES
    }
    fn is(&self, other: &OutlineEdges) -> bool {
        self == other
    }
}

/// The edge kinds listed, together.
pub fn union_edges(list: &[OutlineEdges]) -> OutlineEdges {
    list.iter().fold(NO_EDGES, |a, e| OutlineEdges {
        silhouettes: a.silhouettes || e.silhouettes,
        creases: a.creases || e.creases,
        borders: a.borders || e.borders,
    })
}

/// A kind of light source, as scene files (`type = "spot"`) and the viewer's light
/// controls name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightKind {
    /// Parallel rays along a direction.
    Directional,
    /// From a position in all directions.
    Point,
    /// From a position into a cone around a direction.
    Spot,
}

/// The kinds of light.
pub const LIGHTS: &[Choice<LightKind>] = &[
    Choice {
        name: "directional",
        aliases: &[],
        doc: "Parallel rays along `direction`.",
        value: LightKind::Directional,
    },
    Choice {
        name: "point",
        aliases: &[],
        doc: "From `position` in all directions.",
        value: LightKind::Point,
    },
    Choice {
        name: "spot",
        aliases: &[],
        doc: "From `position` into a cone around `direction`.",
        value: LightKind::Spot,
    },
];

impl Named for LightKind {
    const WHAT: &'static str = "light type";
    fn choices() -> &'static [Choice<LightKind>] {
        LIGHTS
    }
    fn is(&self, other: &LightKind) -> bool {
        self == other
    }
}

impl LightKind {
    /// Every kind, in the order of [`LIGHTS`].
    pub fn all() -> impl Iterator<Item = LightKind> {
        LIGHTS.iter().map(|c| c.value)
    }

    /// The kind's name (from [`LIGHTS`]).
    pub fn name(self) -> &'static str {
        Named::name(&self)
    }
}

/// The transfer functions of PNG output (`--encoding`, `render.encoding`).
pub const ENCODINGS: &[Choice<OutputEncoding>] = &[
    Choice {
        name: "srgb",
        aliases: &[],
        doc: "The sRGB curve (what displays expect).",
        value: OutputEncoding::Srgb,
    },
    Choice {
        name: "linear",
        aliases: &[],
        doc: "No transfer function (classic fixed-function OpenGL look).",
        value: OutputEncoding::Linear,
    },
];

impl Named for OutputEncoding {
    const WHAT: &'static str = "encoding";
    fn choices() -> &'static [Choice<OutputEncoding>] {
        ENCODINGS
    }
    fn is(&self, other: &OutputEncoding) -> bool {
        self == other
    }
}

/// The tone-mapping operators (`--tonemap`, `render.tonemap`; formulas in
/// [`illume_lighting::tonemap`]).
pub const TONE_MAPS: &[Choice<ToneMap>] = &[
    Choice {
        name: "none",
        aliases: &[],
        doc: "Clamp to [0, 1]: the lecture's output.",
        value: ToneMap::None,
    },
    Choice { name: "reinhard", aliases: &[], doc: "c / (1 + c) per channel.", value: ToneMap::Reinhard },
    Choice {
        name: "aces",
        aliases: &[],
        doc: "Stephen Hill's ACES fit, as three.js's ACESFilmicToneMapping.",
        value: ToneMap::Aces,
    },
    Choice {
        name: "khronos-neutral",
        aliases: &[],
        doc: "The Khronos PBR Neutral operator.",
        value: ToneMap::KhronosNeutral,
    },
    Choice { name: "agx", aliases: &[], doc: "AgX, as Blender and three.js ship it.", value: ToneMap::Agx },
];

impl Named for ToneMap {
    const WHAT: &'static str = "tone-mapping operator";
    fn choices() -> &'static [Choice<ToneMap>] {
        TONE_MAPS
    }
    fn is(&self, other: &ToneMap) -> bool {
        self == other
    }
}

/// A member of a [`Named`] set as a scene file gives it: a string, one of the names.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ByName<T>(pub T);

impl<'de, T: Named> Deserialize<'de> for ByName<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<ByName<T>, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<T: Named> Visitor<'_> for V<T> {
            type Value = ByName<T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(f, "a {}: {}", T::WHAT, one_of(&T::names()))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<ByName<T>, E> {
                // The wording of serde's derived enums, which this replaces.
                T::by_name(v).map(ByName).ok_or_else(|| {
                    E::custom(format_args!("unknown variant `{v}`, expected {}", one_of(&T::names())))
                })
            }
        }
        d.deserialize_str(V(PhantomData))
    }
}

/// "`a`", "`a` or `b`", "one of `a`, `b`, `c`".
fn one_of(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.len() {
        0 => "nothing".into(),
        1 => quoted[0].clone(),
        2 => format!("{} or {}", quoted[0], quoted[1]),
        _ => format!("one of {}", quoted.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every variant of `T` (listed by an exhaustive match in the caller) has exactly one
    /// row, and every name reads back as that variant.
    fn listed_once<T: Named + fmt::Debug>(all: &[T]) {
        assert_eq!(T::choices().len(), all.len(), "{}: one row per variant", T::WHAT);
        for v in all {
            let rows = T::choices().iter().filter(|c| v.is(&c.value)).count();
            assert_eq!(rows, 1, "{v:?}");
            assert!(T::by_name(v.name()).is_some_and(|w| w.is(v)), "{v:?}");
        }
        let mut names = T::names();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), all.len(), "{}: names are distinct", T::WHAT);
    }

    #[test]
    fn every_variant_has_one_row() {
        // A new variant fails to compile here until it is added to the list (and to the
        // table, or the length check fails).
        let shading = |s: ShadingModel| match s {
            ShadingModel::Flat | ShadingModel::Gouraud | ShadingModel::Phong => s,
        };
        listed_once(&[ShadingModel::Flat, ShadingModel::Gouraud, ShadingModel::Phong].map(shading));
        let reflection = |r: Reflection| match r {
            Reflection::Phong(_)
            | Reflection::Gooch(_)
            | Reflection::Toon(_)
            | Reflection::Cel(_)
            | Reflection::Mirror(_)
            | Reflection::Glossy(_)
            | Reflection::Refract(_) => r,
        };
        let all: Vec<Reflection> = REFLECTION.iter().map(|c| reflection(c.value)).collect();
        listed_once(&all);
        for c in REFLECTION.iter() {
            assert_eq!(c.value.name(), c.name, "the lighting crate's name agrees");
        }
        let lobe = |s: Specular| match s {
            Specular::Phong | Specular::BlinnPhong => s,
        };
        listed_once(&[Specular::Phong, Specular::BlinnPhong].map(lobe));
        listed_once(&TERMS.iter().map(|c| c.value).collect::<Vec<_>>());
        assert_eq!(union_terms(&TERMS.iter().map(|c| c.value).collect::<Vec<_>>()), Terms::ALL);
        assert_eq!(union_edges(&EDGES.iter().map(|c| c.value).collect::<Vec<_>>()), OutlineEdges::ALL);
        listed_once(&EDGES.iter().map(|c| c.value).collect::<Vec<_>>());
        let light = |k: LightKind| match k {
            LightKind::Directional | LightKind::Point | LightKind::Spot => k,
        };
        listed_once(&[LightKind::Directional, LightKind::Point, LightKind::Spot].map(light));
        let encoding = |e: OutputEncoding| match e {
            OutputEncoding::Srgb | OutputEncoding::Linear => e,
        };
        listed_once(&[OutputEncoding::Srgb, OutputEncoding::Linear].map(encoding));
    }

    #[test]
    fn terms_round_trip() {
        let t = Terms { ambient: true, diffuse: false, specular: true };
        let names: Vec<_> = terms_in(t).map(|c| c.name).collect();
        assert_eq!(names, ["ambient", "specular"]);
        assert_eq!(union_terms(&names.iter().map(|n| Terms::by_name(n).unwrap()).collect::<Vec<_>>()), t);
        assert_eq!(t.name(), "", "a combination is no single term");
    }

    #[test]
    fn scene_files_read_names_with_serde_wording() {
        #[derive(Deserialize)]
        struct T {
            m: ByName<Reflection>,
        }
        let t: T = toml::from_str("m = \"glossy\"").unwrap();
        assert!(matches!(t.m.0, Reflection::Glossy(_)));
        let e = toml::from_str::<T>("m = \"shiny\"").err().unwrap().to_string();
        assert!(
            e.contains("unknown variant `shiny`, expected one of `phong`, `gooch`, `toon`, `cel`, `mirror`, `glossy`, `refract`"),
            "{e}"
        );
        #[derive(Deserialize)]
        struct L {
            #[allow(dead_code)]
            l: ByName<Specular>,
        }
        let e = toml::from_str::<L>("l = \"blinn\"").err().unwrap().to_string();
        assert!(e.contains("unknown variant `blinn`, expected `phong` or `blinn-phong`"), "{e}");
        let e = toml::from_str::<L>("l = 3").err().unwrap().to_string();
        assert!(e.contains("a specular lobe: `phong` or `blinn-phong`"), "{e}");
    }
}
