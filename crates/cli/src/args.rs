//! Command-line arguments.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand, ValueEnum};
use illume_lighting::{Reflection, Specular, Terms, ToneMap};
use illume_raster::aov::Aov;
use illume_scene::{Named, OutlineEdges, OutputEncoding, ShadingModel};
use std::ffi::OsStr;
use std::marker::PhantomData;
use std::path::PathBuf;

/// Parses one of the names of `T`'s one list ([`Named`], e.g.
/// `illume_scene::names::REFLECTION`): clap's possible values, in `--help` and in its
/// errors, are that list with each row's description, so no flag mirrors the names.
pub struct Choices<T>(PhantomData<fn() -> T>);

impl<T> Choices<T> {
    /// The parser.
    pub fn new() -> Choices<T> {
        Choices(PhantomData)
    }
}

impl<T> Clone for Choices<T> {
    fn clone(&self) -> Choices<T> {
        Choices(PhantomData)
    }
}

/// clap's possible values for `T` (the description without its final full stop, as clap
/// shows doc comments).
fn possible<T: Named>() -> impl Iterator<Item = PossibleValue> {
    T::choices().iter().map(|c| {
        let help = c.doc.strip_suffix('.').unwrap_or(c.doc);
        PossibleValue::new(c.name).help(help).aliases(c.aliases.iter().copied())
    })
}

impl<T: Named> TypedValueParser for Choices<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<T, clap::Error> {
        // clap's own parser gives clap's own message for a name that is not listed.
        let name = PossibleValuesParser::new(possible::<T>()).parse_ref(cmd, arg, value)?;
        T::by_name(&name).ok_or_else(|| clap::Error::new(clap::error::ErrorKind::InvalidValue).with_cmd(cmd))
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(possible::<T>()))
    }
}

const AFTER_HELP: &str = "\
Exit codes:
  0  success
  1  failure other than bad input (e.g. the output file cannot be written; for diff, a
     threshold is not met)
  2  bad input or usage: an unknown flag, a value out of range, a missing or malformed file

Examples:
  illume render                                   the showcase scene to render.png
  illume render scene.toml                        a scene file (see docs/scene-format.md)
  illume render model.glb                         a glTF with its own lights and camera
  illume render --mesh sphere --shading gouraud   a built-in mesh
  illume render --mesh bunny.obj --out bunny.exr  an OBJ file, float OpenEXR output
  illume render --terms specular --specular blinn-phong --shininess 80
  illume render --aov ambient,diffuse,specular,normal    render.png and render.ambient.png, ...
  illume render --reflection glossy --glossiness 0.8 --background environment
  illume render --mesh sphere --reflection refract --ior 1.5 --fresnel --environment sky.hdr";

/// illume renders the classic lighting lecture on the CPU: light sources (directional,
/// point, spot), reflection models (Phong illumination with Phong or Blinn-Phong
/// highlights) and shading models (flat, Gouraud, Phong).
#[derive(Parser, Debug)]
#[command(name = "illume", version, after_help = AFTER_HELP, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// Instruction set of the pixel loops: auto (the fastest this CPU has), portable (SSE2
    /// on x86-64, any CPU) or avx2. The image is the same on each, bit for bit.
    #[arg(long, global = true, value_enum, default_value_t = SimdArg::Auto)]
    pub simd: SimdArg,
}

/// `--simd`: which instruction set the pixel loops run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SimdArg {
    /// The fastest this CPU has.
    Auto,
    /// The portable lanes of the default build (SSE2 on x86-64).
    Portable,
    /// AVX2's 256-bit registers (an error where the CPU lacks AVX2).
    Avx2,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene to an image (PNG or OpenEXR). With no arguments, renders the built-in
    /// showcase (the teapot on a plane under a directional, a point and a spot light) to
    /// render.png.
    #[command(after_help = AFTER_HELP)]
    Render(Box<RenderArgs>),
    /// Compare two images: PSNR, largest and mean absolute error, SSIM, an error heat map
    /// (--out), and thresholds that set the exit code (0 pass, 1 a threshold failed,
    /// 2 bad input).
    #[command(after_help = DIFF_AFTER_HELP)]
    Diff(crate::diff::DiffArgs),
    /// Render every figure of the lecture as a labelled contact sheet into a folder, with
    /// an index.html that shows them in the lecture's order with captions.
    #[command(after_help = AFTER_HELP)]
    Gallery(crate::gallery::GalleryArgs),
    /// Time the renderer: standard scenes (or --mesh) at 1920×1080, no supersampling;
    /// prints median and minimum ms per frame, Mpixel/s, Mtriangle/s and peak memory.
    #[command(after_help = BENCH_HELP)]
    Bench(Box<BenchArgs>),
    /// Open a window with the scene rendered live: orbit, pan and zoom the camera, switch
    /// shading and reflection models, the Phong terms and each light (see README.md for the
    /// keys). Takes the same scene and image flags as render as its starting state.
    #[command(after_help = VIEW_AFTER_HELP)]
    View(Box<ViewArgs>),
}

const DIFF_AFTER_HELP: &str = "\
Exit codes:
  0  every threshold given is met (or none given)
  1  a threshold failed, or the heat map cannot be written
  2  bad input: a file missing or unreadable, images of different sizes, a bad flag value

Examples:
  illume diff golden.png render.png
  illume diff golden.png render.png --out heat.png --min-psnr 40 --max-error 0.02";

const BENCH_HELP: &str = "\
Examples:
  illume bench                                    flat, Gouraud, Phong shading; 720p; 8 lights
  illume bench --suite scaling                    0.1M/1M/10M triangles × 720p/1080p/2160p
  illume bench --suite threads                    1 thread against 2
  illume bench --mesh bunny.obj --shading phong   your own mesh, framed to cover 20%
  illume bench --json > bench.json                machine-readable results
  illume bench --case shadowed                    only the cases named so (here the shadow cases)";

const VIEW_AFTER_HELP: &str = "\
Keys: 0-3 shading (scene/flat/Gouraud/Phong), R reflection model, B Phong/Blinn-Phong,
A D S ambient/diffuse/specular term, [ ] specular exponent p, F1-F9 lights on/off,
E / Shift+E exposure up/down 0.5 EV, T tone curve, M anti-aliasing, F frame, H reset camera,
P screenshot, Q or Esc quit.
Mouse: left drag orbits, right or middle drag pans, the wheel zooms.

Exit codes: 0 success; 2 bad input (a flag, a script line); 1 any other failure (no display,
a screenshot that cannot be written).

Examples:
  illume view --mesh teapot --shading gouraud
  illume view scene.toml                             reloads the scene when its files change
  illume view --screenshot shot.png --frames 3       draw 3 frames, save, exit
  illume view --script session.txt                   see docs/viewer.md";

/// Where vertex normals come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum NormalsArg {
    /// The mesh's own normals; an OBJ without `vn` gets face normals (flat, as Blender and
    /// three.js show it), a glTF without NORMAL averaged ones.
    Auto,
    /// Always average face normals: n_v = normalize(Σ n_k) (smooth, also for an OBJ without
    /// `vn`).
    Average,
}

/// `illume render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// What to render and how it is shaded.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Image size, sampling and threads.
    #[command(flatten)]
    pub image: ImageArgs,
    /// Output file: .png (8- or 16-bit, see --bit-depth) or .exr (32-bit float, linear).
    #[arg(long, short, default_value = "render.png", value_name = "FILE")]
    pub out: PathBuf,
    /// PNG transfer function; OpenEXR output is always linear. Default: the scene file's
    /// render.encoding, else srgb.
    #[arg(long, value_parser = Choices::<OutputEncoding>::new())]
    pub encoding: Option<OutputEncoding>,
    /// PNG bits per channel: 8 or 16. Default: the scene file's render.bit_depth, else 8.
    #[arg(long, value_name = "BITS")]
    pub bit_depth: Option<u8>,
    /// Exposure in stops, applied before the tone curve: colours × 2^EV. Default: the scene
    /// file's render.exposure, else 0. Not applied to OpenEXR output unless --tonemap-exr.
    #[arg(long, value_name = "EV", allow_negative_numbers = true)]
    pub exposure: Option<f32>,
    /// Tone-mapping operator, after the exposure, before the PNG transfer function: none
    /// (the lecture's clamp), reinhard, aces, khronos-neutral or agx (formulas in
    /// docs/scene-format.md). Default: the scene file's render.tonemap, else none.
    #[arg(long, value_name = "OPERATOR", value_parser = Choices::<ToneMap>::new())]
    pub tonemap: Option<ToneMap>,
    /// Apply the exposure and tone curve to OpenEXR output too (otherwise EXR stays the
    /// linear, unclamped render).
    #[arg(long)]
    pub tonemap_exr: bool,
    /// Also write per-term images beside the output, one per name, comma-separated:
    /// render.png gets render.ambient.png, render.diffuse.png, ... Terms are written like
    /// the image; normal, depth, n_dot_l, shadow and shading_normal as linear data.
    #[arg(long, value_parser = Choices::<Aov>::new(), value_delimiter = ',', value_name = "AOVS")]
    pub aov: Vec<Aov>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Replace a symbolic link or a special file (device, FIFO) at --out or an --aov path with
    /// the image (the link itself is replaced, never written through). Without it they are
    /// refused (exit 2); a folder always is.
    #[arg(long)]
    pub force: bool,
}

/// `illume view`.
#[derive(Args, Debug)]
pub struct ViewArgs {
    /// What to show and how it is shaded, at the start.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The image area's size (the window is larger by the side panel), sampling and threads.
    #[command(flatten)]
    pub image: ImageArgs,
    /// Draw --frames frames, save the view to this PNG (as `illume render` would draw it) and
    /// exit.
    #[arg(long, value_name = "FILE.png", conflicts_with = "script")]
    pub screenshot: Option<PathBuf>,
    /// With --screenshot: frames to draw once the image is complete, before saving.
    #[arg(long, value_name = "N", default_value_t = 1, requires = "screenshot")]
    pub frames: u32,
    /// Run the actions in this file (one per line; see docs/viewer.md), then exit.
    #[arg(long, value_name = "FILE")]
    pub script: Option<PathBuf>,
    /// Starting exposure in stops (colours × 2^EV; the E and Shift+E keys change it).
    /// Default: the scene file's render.exposure, else 0.
    #[arg(long, value_name = "EV", allow_negative_numbers = true)]
    pub exposure: Option<f32>,
    /// Starting tone-mapping operator (the T key cycles them). Default: the scene file's
    /// render.tonemap, else none.
    #[arg(long, value_name = "OPERATOR", value_parser = Choices::<ToneMap>::new())]
    pub tonemap: Option<ToneMap>,
}

/// The scene and the overrides of its objects' models: shared by every command that renders.
#[derive(Args, Debug, Clone)]
pub struct SceneArgs {
    /// What to render: a scene file (.toml, see docs/scene-format.md), a mesh file (.obj with
    /// its .mtl, .gltf, .glb: with its own lights and camera, or framed under the default
    /// light rig) or a built-in mesh name. Default: the showcase. Flags override the file.
    #[arg(value_name = "INPUT")]
    pub input: Option<String>,
    /// Render this mesh alone, with the default light rig and a camera that frames it:
    /// a built-in name (sphere, icosphere, cube, plane, torus, teapot) or a .obj, .gltf or .glb
    /// file, whose objects and materials are kept and whose lights and cameras are not (given
    /// as INPUT, a file keeps them).
    #[arg(long, value_name = "NAME|FILE")]
    pub mesh: Option<String>,
    /// Camera eye position, world space; the camera keeps its target (the scene's centre if
    /// it has none). Planes not given are fitted to the scene.
    #[arg(long, value_delimiter = ',', value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub eye: Option<Vec<f32>>,
    /// The point the camera looks at, world space.
    #[arg(long, value_delimiter = ',', value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub target: Option<Vec<f32>>,
    /// The camera's up direction (default +y).
    #[arg(long, value_delimiter = ',', value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub up: Option<Vec<f32>>,
    /// A perspective camera with this vertical field of view, degrees in (0, 180).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true, conflicts_with = "orthographic")]
    pub fov: Option<f32>,
    /// An orthographic camera whose view is HEIGHT world units tall (parallel rays; no
    /// outlines). With --frame the height is fitted instead (give any value).
    #[arg(long, value_name = "HEIGHT", allow_negative_numbers = true)]
    pub orthographic: Option<f32>,
    /// Near plane distance (default: fitted to the scene's bounds).
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub near: Option<f32>,
    /// Far plane distance (default: fitted to the scene's bounds).
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub far: Option<f32>,
    /// Look through one of INPUT's cameras (a glTF's): its name, or its index from 0 in the
    /// order of the file's nodes. Default: the first.
    #[arg(long, value_name = "NAME|INDEX", conflicts_with_all = ["mesh", "no_file_camera"])]
    pub camera: Option<String>,
    /// Fit the scene: look at the centre of its bounds from the camera's direction, from the
    /// distance at which its bounding sphere fills the view.
    #[arg(long)]
    pub frame: bool,
    /// Drop INPUT's lights and light it with the default light rig, placed around the scene.
    #[arg(long)]
    pub no_file_lights: bool,
    /// Drop INPUT's camera: frame the scene from the front and above.
    #[arg(long)]
    pub no_file_camera: bool,
    /// Level of detail for a built-in mesh (its subdivision parameter; see the README).
    #[arg(long, value_name = "N")]
    pub detail: Option<u32>,
    /// Shading model for every object.
    #[arg(long, value_parser = Choices::<ShadingModel>::new())]
    pub shading: Option<ShadingModel>,
    /// Reflection model for every object.
    #[arg(long, value_parser = Choices::<Reflection>::new())]
    pub reflection: Option<Reflection>,
    /// Specular lobe of the Phong illumination model.
    #[arg(long, value_parser = Choices::<Specular>::new())]
    pub specular: Option<Specular>,
    /// Specular exponent p for every object (≥ 0; large is shiny).
    #[arg(long, value_name = "P", allow_negative_numbers = true)]
    pub shininess: Option<f32>,
    /// Which terms of the Phong illumination model to sum, comma-separated.
    #[arg(long, value_parser = Choices::<Terms>::new(), value_delimiter = ',', value_name = "TERMS")]
    pub terms: Option<Vec<Terms>>,
    /// Gooch's b, y, α, β: k_cool = (0,0,b) + α·M_d, k_warm = (y,y,0) + β·M_d
    /// (default 0.4,0.4,0.2,0.6, the paper's).
    #[arg(long, value_delimiter = ',', value_name = "B,Y,ALPHA,BETA", allow_hyphen_values = true)]
    pub gooch: Option<Vec<f32>>,
    /// Toon and cel: the number of even diffuse bands (1 to 16; default 3).
    #[arg(long, value_name = "N")]
    pub toon_bands: Option<usize>,
    /// Toon and cel: soften each band edge over this width in n·l (0 = hard, the default).
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    pub toon_softness: Option<f32>,
    /// Gooch, toon and cel: no highlight (Gooch's Phong highlight, toon's specular band).
    #[arg(long)]
    pub no_highlight: bool,
    /// Every light casts shadows (shadow maps; see docs/scene-format.md for the defaults).
    #[arg(long)]
    pub shadows: bool,
    /// Shadow map texels per side for every shadowed light (default 2048; 16 to 8192).
    #[arg(long, value_name = "TEXELS")]
    pub shadow_map_size: Option<u32>,
    /// Shadow softness for every shadowed light: the filter radius in shadow-map texels,
    /// 0 for hard shadows (default 1; at most 16).
    #[arg(long, value_name = "TEXELS", allow_negative_numbers = true)]
    pub shadow_softness: Option<f32>,
    /// Outline every object, whatever its reflection model (cel objects always are).
    #[arg(long)]
    pub outline: bool,
    /// Outline width in output pixels, whatever --samples (default 2; at most 64).
    #[arg(long, value_name = "PIXELS", allow_negative_numbers = true)]
    pub outline_width: Option<f32>,
    /// Outline colour, linear R,G,B ≥ 0 (default 0.01,0.01,0.01).
    #[arg(long, value_delimiter = ',', value_name = "R,G,B", allow_hyphen_values = true)]
    pub outline_color: Option<Vec<f32>>,
    /// Outline creases where face normals differ by more than this many degrees (default 40).
    #[arg(long, value_name = "DEGREES", allow_negative_numbers = true)]
    pub outline_crease: Option<f32>,
    /// Which edges to outline, comma-separated (default all).
    #[arg(long, value_parser = Choices::<OutlineEdges>::new(), value_delimiter = ',', value_name = "EDGES")]
    pub outline_edges: Option<Vec<OutlineEdges>>,
    /// Vertex normals: the mesh's own, or averaged from face normals.
    #[arg(long, value_enum, default_value_t = NormalsArg::Auto)]
    pub normals: NormalsArg,
    /// When averaging normals, weld vertices that share a position (smooth across seams).
    #[arg(long)]
    pub weld: bool,
    /// When averaging normals, keep faces apart whose normals differ by more than this many
    /// degrees (sharp creases stay sharp).
    #[arg(long, value_name = "DEGREES", allow_negative_numbers = true)]
    pub crease_angle: Option<f32>,
    /// Skip triangles whose back faces the camera (default: draw them, lit two-sided).
    #[arg(long)]
    pub cull_back_faces: bool,
    /// The environment for the mirror, glossy and refract models and the skybox: an
    /// equirectangular .hdr/.exr panorama, a cube cross (4:3 or 3:4), six faces (a path with
    /// {face}, or a directory of px nx py ny pz nz images), or `procedural` (the default).
    #[arg(long, value_name = "FILE|procedural")]
    pub environment: Option<String>,
    /// Cube face size in texels for panoramas and the procedural environment.
    #[arg(long, value_name = "N", default_value_t = 256)]
    pub environment_size: usize,
    /// Background: `environment` (a skybox) or a colour: #rrggbb (sRGB), r,g,b (linear) or
    /// one linear grey value.
    #[arg(long, value_name = "environment|COLOUR", allow_hyphen_values = true)]
    pub background: Option<String>,
    /// Glossiness g in [0, 1] of the glossy model for every object: lobe exponent n = 4^(7g).
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    pub glossiness: Option<f32>,
    /// Index of refraction (> 0) for every object; the ratio η1/η2 is 1/ior.
    #[arg(long, value_name = "N", allow_negative_numbers = true, conflicts_with = "eta")]
    pub ior: Option<f32>,
    /// Refraction ratio η = η1/η2 (> 0) for every object; the same as --ior 1/η.
    #[arg(long, value_name = "RATIO", allow_negative_numbers = true)]
    pub eta: Option<f32>,
    /// Refraction: mix in the reflection with Schlick's Fresnel term.
    #[arg(long)]
    pub fresnel: bool,
    /// Refraction: dispersion δ ≥ 0, per-channel indices ior + δ·(−1, 0, +1) for R, G, B.
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub dispersion: Option<f32>,
    /// Opacity α in [0, 1] for every object: below 1 objects are blended over what is behind.
    #[arg(long, value_name = "ALPHA", allow_negative_numbers = true)]
    pub opacity: Option<f32>,
    /// Make every warning an error (exit code 2): a flaw a loader reads with a default (a
    /// missing material or .mtl, an undecodable name, a harmless value out of range), a
    /// camera that sees no object, a light that reaches none.
    #[arg(long)]
    pub strict: bool,
    /// Let files refer to files outside their own folder (absolute paths, `..`, links that
    /// lead out). Without it a scene, glTF or OBJ file may only name regular files in its
    /// folder; devices, FIFOs and folders are refused either way.
    #[arg(long)]
    pub allow_outside: bool,
}

/// Image size, sampling and threads: shared by every command that renders. Sizes and
/// samples not given come from the scene file's `[render]`, else the defaults below.
#[derive(Args, Debug, Clone)]
pub struct ImageArgs {
    /// Image width in pixels (1 to 16384) [default: 960].
    #[arg(long, allow_negative_numbers = true)]
    pub width: Option<u32>,
    /// Image height in pixels (1 to 16384) [default: 720].
    #[arg(long, allow_negative_numbers = true)]
    pub height: Option<u32>,
    /// Supersampling anti-aliasing: samples per pixel, a square number (1, 4, 9, 16, ..., 64)
    /// [default: 4].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub samples: Option<u32>,
    /// Worker threads, 1 to 4 × the cores (default: one per core). The image is the same at
    /// any count.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub threads: Option<usize>,
}

/// Which standard cases `illume bench` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BenchSuite {
    /// The ~70k-triangle teapot at 1920×1080: each shading model, 1280×720, the Phong lobe,
    /// eight lights.
    Standard,
    /// Phong shading for 0.1M, 1M and 10M triangles at 1280×720, 1920×1080 and 3840×2160.
    Scaling,
    /// Each shading model with one thread and with two.
    Threads,
    /// The 1M-triangle sphere at 1920×1080 under Phong shading, untextured and with a
    /// 1024×1024 base-colour texture (trilinear), alternating, two of each.
    Textures,
    /// All of the above.
    All,
}

/// `illume bench`.
#[derive(Args, Debug)]
#[command(
    mut_arg("width", |a| a.default_value("1920")),
    mut_arg("height", |a| a.default_value("1080")),
    mut_arg("samples", |a| a.default_value("1"))
)]
pub struct BenchArgs {
    /// With --mesh: time that mesh (each shading model unless --shading), framed to cover
    /// 20% of the frame under a directional and a point light. Without: the standard suite.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Image size (default 1920×1080 here), samples (default 1 here) and threads.
    #[command(flatten)]
    pub image: ImageArgs,
    /// Which standard cases to run when no --mesh is given.
    #[arg(long, value_enum, default_value_t = BenchSuite::Standard)]
    pub suite: BenchSuite,
    /// Only the cases whose name contains this text (`--case shadowed` times the shadow
    /// cases alone), or, after `=`, the case of exactly that name (`--case =phong`); an
    /// error names the cases when none matches.
    #[arg(long, value_name = "TEXT")]
    pub case: Option<String>,
    /// Timed frames per case (the median and minimum are reported).
    #[arg(long, default_value_t = 20, value_name = "N")]
    pub frames: u32,
    /// Untimed frames before the timed ones.
    #[arg(long, default_value_t = 3, value_name = "N")]
    pub warmup: u32,
    /// Print the results as JSON on stdout instead of a table (also on stdout).
    #[arg(long)]
    pub json: bool,
    /// Compare with Mesa's llvmpipe through glref (the path to its binary, see
    /// shared/peers/glref and scripts/vs-llvmpipe.sh): the standard teapot and a generated
    /// small-triangle relief in each shading model, the same scene through both, images
    /// compared, runs interleaved; prints each median and the ratio (threads default 2).
    #[arg(long, value_name = "GLREF")]
    pub vs_llvmpipe: Option<PathBuf>,
    /// With --vs-llvmpipe: rounds of alternating runs (each a median of --frames frames).
    #[arg(long, default_value_t = 6, value_name = "N")]
    pub rounds: u32,
}
