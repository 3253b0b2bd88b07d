//! How outlines look: one style per scene, switched on per object.
//!
//! An object is outlined when its [`Object::outline`](crate::Object::outline) is set or its
//! reflection model is [`Reflection::Cel`](illume_lighting::Reflection::Cel). The renderer
//! finds the edges in screen space (see `illume_raster::post`) and draws them in one colour,
//! `width` output pixels wide whatever the supersampling.

use crate::InputError;
use illume_lighting::Rgb;

/// The widest outline, in output pixels.
pub const MAX_OUTLINE_WIDTH: f32 = 64.0;

/// Which edges are outlined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutlineEdges {
    /// Silhouettes: an object against the background or against a surface farther away (a
    /// depth discontinuity), and where front and back faces of an object meet.
    pub silhouettes: bool,
    /// Creases: neighbouring faces of one object whose normals differ by more than the
    /// crease angle (the dihedral angle's supplement).
    pub creases: bool,
    /// Borders: where two different objects meet on screen, touching or not.
    pub borders: bool,
}

impl OutlineEdges {
    /// All three kinds.
    pub const ALL: OutlineEdges = OutlineEdges { silhouettes: true, creases: true, borders: true };
}

impl Default for OutlineEdges {
    fn default() -> OutlineEdges {
        OutlineEdges::ALL
    }
}

/// The outline style.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outline {
    /// Line colour, linear RGB, ≥ 0.
    pub color: Rgb,
    /// Line width in output pixels, in (0, [`MAX_OUTLINE_WIDTH`]]: constant on screen,
    /// whatever the image's supersampling.
    pub width: f32,
    /// Faces whose normals differ by more than this many degrees meet at a crease; in
    /// (0, 180).
    pub crease_angle_deg: f32,
    /// Which edges are drawn.
    pub edges: OutlineEdges,
}

impl Default for Outline {
    /// Near-black lines 2 pixels wide, creases sharper than 40°, every kind of edge.
    fn default() -> Outline {
        Outline { color: Rgb::splat(0.01), width: 2.0, crease_angle_deg: 40.0, edges: OutlineEdges::ALL }
    }
}

impl Outline {
    /// Checks the values; errors name the key (`outline.width`, ...).
    pub fn validate(&self) -> Result<(), InputError> {
        let c = self.color;
        let max = crate::limits::MAX_COLOR;
        if !c.to_array().iter().all(|x| (0.0..=max).contains(x)) {
            return Err(InputError::at_key(
                "outline.color",
                format!("must be finite, ≥ 0 and ≤ {max:e}, not {c:?}"),
            ));
        }
        if !(self.width > 0.0 && self.width <= MAX_OUTLINE_WIDTH) {
            return Err(InputError::at_key(
                "outline.width",
                format!("must be in (0, {MAX_OUTLINE_WIDTH}] pixels, not {}", self.width),
            ));
        }
        if !(self.crease_angle_deg > 0.0 && self.crease_angle_deg < 180.0) {
            return Err(InputError::at_key(
                "outline.crease_angle",
                format!("must be in (0, 180) degrees, not {}", self.crease_angle_deg),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_keys() {
        assert!(Outline::default().validate().is_ok());
        let bad = |o: Outline, key: &str| assert!(o.validate().unwrap_err().to_string().contains(key));
        bad(Outline { width: 0.0, ..Outline::default() }, "outline.width");
        bad(Outline { width: f32::NAN, ..Outline::default() }, "outline.width");
        bad(Outline { width: 65.0, ..Outline::default() }, "outline.width");
        bad(Outline { crease_angle_deg: 180.0, ..Outline::default() }, "outline.crease_angle");
        bad(Outline { color: Rgb::new(0.0, -1.0, 0.0), ..Outline::default() }, "outline.color");
    }
}
