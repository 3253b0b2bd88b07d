//! Render settings and their limits.

use illume_lighting::Rgb;
use illume_scene::InputError;

/// Largest width or height of an output image, in pixels.
pub const MAX_SIZE: u32 = 16384;
/// Largest width or height of the supersampled target, in samples.
pub const MAX_TARGET_SIZE: u32 = 32768;
/// Most memory a render may ask for, in bytes (8 GiB).
pub const MAX_BYTES: u64 = 8 << 30;

/// How an image is rendered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Output width in pixels, 1..=16384.
    pub width: u32,
    /// Output height in pixels, 1..=16384.
    pub height: u32,
    /// Supersampling: samples per pixel on an ordered `s×s` grid, a square number
    /// (1, 4, 9, 16, ..., 64); 1 is no anti-aliasing.
    pub samples: u32,
    /// Colour where nothing is drawn, linear RGB.
    pub background: Rgb,
    /// Skip triangles whose back faces the camera. Off by default: back faces are drawn and
    /// lit with the flipped normal (two-sided lighting).
    pub cull_back_faces: bool,
}

impl Default for RenderSettings {
    fn default() -> RenderSettings {
        RenderSettings {
            width: 960,
            height: 720,
            samples: 1,
            background: Rgb::splat(0.02),
            cull_back_faces: false,
        }
    }
}

impl RenderSettings {
    /// `s`, the grid size: `samples = s²`.
    pub fn grid(&self) -> u32 {
        (self.samples as f64).sqrt().round() as u32
    }

    /// Bytes the render needs: per sample colour (12) and depth (4), per pixel the resolved
    /// colour (12) and the encoded output (up to 8).
    pub fn memory_needed(&self) -> u64 {
        let pixels = self.width as u64 * self.height as u64;
        pixels * self.samples as u64 * 16 + pixels * 20
    }

    /// Checks sizes and samples; errors name the key (`render.width`, ...).
    pub fn validate(&self) -> Result<(), InputError> {
        for (key, v) in [("render.width", self.width), ("render.height", self.height)] {
            if v == 0 || v > MAX_SIZE {
                return Err(InputError::at_key(
                    key,
                    format!("must be between 1 and {MAX_SIZE} pixels, not {v}"),
                ));
            }
        }
        let s = self.grid();
        if self.samples == 0 || s * s != self.samples || s > 8 {
            return Err(InputError::at_key(
                "render.samples",
                format!(
                    "must be a square number of samples per pixel (1, 4, 9, ..., 64), not {}",
                    self.samples
                ),
            ));
        }
        if self.width * s > MAX_TARGET_SIZE || self.height * s > MAX_TARGET_SIZE {
            return Err(InputError::at_key(
                "render.samples",
                format!(
                    "{}×{} pixels with {} samples makes a {}×{} target; the limit is {MAX_TARGET_SIZE} per side",
                    self.width,
                    self.height,
                    self.samples,
                    self.width * s,
                    self.height * s
                ),
            ));
        }
        let bytes = self.memory_needed();
        if bytes > MAX_BYTES {
            return Err(InputError::at_key(
                "render.width",
                format!(
                    "a {}×{} image with {} samples per pixel needs {:.1} GiB of memory; the limit is {} GiB",
                    self.width,
                    self.height,
                    self.samples,
                    bytes as f64 / (1u64 << 30) as f64,
                    MAX_BYTES >> 30
                ),
            ));
        }
        if !self.background.is_finite() {
            return Err(InputError::at_key("render.background", "must be finite"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_zero_huge_and_odd_samples() {
        let ok = RenderSettings::default();
        assert!(ok.validate().is_ok());
        assert!(RenderSettings { width: 0, ..ok }
            .validate()
            .unwrap_err()
            .to_string()
            .contains("render.width"));
        assert!(RenderSettings { samples: 2, ..ok }.validate().is_err());
        assert!(RenderSettings { samples: 16, ..ok }.validate().is_ok());
        let huge = RenderSettings { width: 16384, height: 16384, samples: 4, ..ok };
        let msg = huge.validate().unwrap_err().to_string();
        assert!(msg.contains("GiB"), "{msg}");
    }
}
