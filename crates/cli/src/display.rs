//! The display step of `illume render`: exposure and tone curve, from the flags over the
//! scene file's `[render]` over the lecture's default (none: a clamp).

use illume_lighting::{Display, ToneMap};
use illume_raster::{Format, Image};
use illume_scene::{InputError, Scene};

/// The display step for the `--exposure` and `--tonemap` flags (of `render` or `view`) and
/// the scene; the exposure is checked against [`Display::MAX_EXPOSURE`], naming the flag or
/// the scene file's key.
pub fn display_of(
    exposure: Option<f32>,
    tonemap: Option<ToneMap>,
    scene: &Scene,
) -> Result<Display, InputError> {
    let exposure = match (exposure, scene.render.exposure) {
        (Some(ev), _) => {
            if !(ev.is_finite() && ev.abs() <= Display::MAX_EXPOSURE) {
                return Err(InputError::at_key(
                    "--exposure",
                    format!("must be in [-{m}, {m}] stops, not {ev}", m = Display::MAX_EXPOSURE),
                ));
            }
            ev
        }
        // The scene file's value was checked where it was read.
        (None, Some(ev)) => ev,
        (None, None) => 0.0,
    };
    let tone_map = tonemap.or(scene.render.tone_map).unwrap_or(ToneMap::None);
    Ok(Display::new(exposure, tone_map))
}

/// `image` as it is to be encoded in `format`: mapped by `display` for PNG (and for EXR
/// when `exr` is set); unchanged when the step is the lecture's clamp, which the encoder
/// applies anyway.
pub fn displayed(image: Image, display: Display, format: Format, exr: bool) -> Image {
    if display.is_lecture() || (format == Format::Exr && !exr) {
        return image;
    }
    let mut image = image;
    display.map_all(&mut image.pixels);
    image
}
