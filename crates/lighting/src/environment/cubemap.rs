//! The cube map: six square faces in the OpenGL order and orientation, sampled by direction
//! with bilinear filtering that is seamless across face edges.
//!
//! A direction d = (x, y, z) selects the face of its major axis (the largest |component|;
//! ties go to x before y before z), and the face coordinates come from OpenGL's table:
//!
//! ```text
//! face   sc    tc    ma          s = (sc/|ma| + 1) / 2   (column, 0 at the left)
//! +X     −z    −y    x           t = (tc/|ma| + 1) / 2   (row, 0 at the top)
//! −X     +z    −y    x
//! +Y     +x    +z    y
//! −Y     +x    −z    y
//! +Z     +x    −y    z
//! −Z     −x    −y    z
//! ```
//!
//! so a face image is stored top row first, as it is seen from the cube's centre with the
//! row axis pointing down (OpenGL's layout for `GL_TEXTURE_CUBE_MAP_*`).
//!
//! **Seamless bilinear filtering.** Each face is stored with a border of one texel on every
//! side, filled at construction from the neighbouring faces: a border texel holds the
//! neighbour's (clamped bilinear) value at the direction of the border texel's centre, as if
//! the face plane went on beyond its edge; a corner border texel is the mean of the three
//! texels that meet at the cube's corner. A lookup then blends four texels of one face with
//! no branch and no second face: at a point on an edge both faces blend the same values, so
//! the result is continuous across the seam.

use crate::Rgb;
use glam::Vec3;
use rayon::prelude::*;

/// A face of the cube, in the OpenGL order: its index is `GL_TEXTURE_CUBE_MAP_POSITIVE_X + i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Face {
    /// +X, looking along +x.
    PosX = 0,
    /// −X.
    NegX = 1,
    /// +Y (up).
    PosY = 2,
    /// −Y (down).
    NegY = 3,
    /// +Z.
    PosZ = 4,
    /// −Z.
    NegZ = 5,
}

impl Face {
    /// The six faces in the OpenGL order.
    pub const ALL: [Face; 6] = [Face::PosX, Face::NegX, Face::PosY, Face::NegY, Face::PosZ, Face::NegZ];

    /// The short name used for face files: `px nx py ny pz nz`.
    pub fn name(self) -> &'static str {
        ["px", "nx", "py", "ny", "pz", "nz"][self as usize]
    }

    /// The (unnormalized) direction through face coordinates `(s, t)`, each in [0, 1] on
    /// the face and beyond it on the face's plane: the inverse of [`face_coordinates`].
    #[inline]
    pub fn direction(self, s: f32, t: f32) -> Vec3 {
        let a = 2.0 * s - 1.0;
        let b = 2.0 * t - 1.0;
        match self {
            Face::PosX => Vec3::new(1.0, -b, -a),
            Face::NegX => Vec3::new(-1.0, -b, a),
            Face::PosY => Vec3::new(a, 1.0, b),
            Face::NegY => Vec3::new(a, -1.0, -b),
            Face::PosZ => Vec3::new(a, -b, 1.0),
            Face::NegZ => Vec3::new(-a, -b, -1.0),
        }
    }
}

/// The face a direction points into and its face coordinates `(s, t)` in [0, 1] (see the
/// module's table). A zero or non-finite direction gives the centre of +X.
#[inline]
pub fn face_coordinates(d: Vec3) -> (Face, f32, f32) {
    let (ax, ay, az) = (d.x.abs(), d.y.abs(), d.z.abs());
    let (face, sc, tc, ma) = if ax >= ay && ax >= az {
        if d.x >= 0.0 {
            (Face::PosX, -d.z, -d.y, ax)
        } else {
            (Face::NegX, d.z, -d.y, ax)
        }
    } else if ay >= az {
        if d.y >= 0.0 {
            (Face::PosY, d.x, d.z, ay)
        } else {
            (Face::NegY, d.x, -d.z, ay)
        }
    } else if d.z >= 0.0 {
        (Face::PosZ, d.x, -d.y, az)
    } else {
        (Face::NegZ, -d.x, -d.y, az)
    };
    if !(ma > 0.0 && ma.is_finite()) {
        return (Face::PosX, 0.5, 0.5);
    }
    let inv = 0.5 / ma;
    ((face), (sc * inv + 0.5).clamp(0.0, 1.0), (tc * inv + 0.5).clamp(0.0, 1.0))
}

/// The solid angle, in steradians, of the texel `(i, j)` of a face of `size × size` texels:
/// the area on the unit sphere of the square `[a0, a1] × [b0, b1]` on the plane at distance 1,
/// `Ω = F(a1, b1) − F(a0, b1) − F(a1, b0) + F(a0, b0)` with `F(x, y) = atan2(xy, √(x²+y²+1))`.
/// The six faces' texels sum to 4π.
pub fn texel_solid_angle(size: usize, i: usize, j: usize) -> f32 {
    let f = |x: f64, y: f64| (x * y).atan2((x * x + y * y + 1.0).sqrt());
    let h = 2.0 / size as f64;
    let (a0, b0) = (-1.0 + i as f64 * h, -1.0 + j as f64 * h);
    let (a1, b1) = (a0 + h, b0 + h);
    (f(a1, b1) - f(a0, b1) - f(a1, b0) + f(a0, b0)) as f32
}

/// A cube map of linear RGB texels (HDR: any finite value ≥ 0), `size × size` per face.
#[derive(Clone, PartialEq)]
pub struct CubeMap {
    size: usize,
    /// Six faces of `(size + 2)²` texels each: the face with its one-texel border.
    data: Vec<Rgb>,
}

impl std::fmt::Debug for CubeMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CubeMap {{ size: {} }}", self.size)
    }
}

impl CubeMap {
    /// A cube map from six faces in the OpenGL order, each `size × size` texels, row-major,
    /// top row first. Panics if a face has the wrong length or `size` is 0 (loaders check).
    pub fn from_faces(size: usize, faces: [Vec<Rgb>; 6]) -> CubeMap {
        assert!(size > 0, "a cube map face has at least one texel");
        let p = size + 2;
        let mut data = vec![Rgb::BLACK; 6 * p * p];
        for (f, face) in faces.iter().enumerate() {
            assert_eq!(face.len(), size * size, "face {f} must have size² texels");
            for j in 0..size {
                let row = &face[j * size..(j + 1) * size];
                let at = f * p * p + (j + 1) * p + 1;
                data[at..at + size].copy_from_slice(row);
            }
        }
        let mut cube = CubeMap { size, data };
        cube.fill_borders();
        cube
    }

    /// A cube map whose texels are `f` at their centre directions (unit vectors), evaluated in
    /// parallel.
    pub fn from_fn(size: usize, f: impl Fn(Vec3) -> Rgb + Sync) -> CubeMap {
        let faces: Vec<Vec<Rgb>> = Face::ALL
            .par_iter()
            .map(|&face| {
                (0..size * size).map(|k| f(texel_direction(face, size, k % size, k / size))).collect()
            })
            .collect();
        let faces: [Vec<Rgb>; 6] = faces.try_into().expect("six faces");
        CubeMap::from_faces(size, faces)
    }

    /// A cube map of one colour.
    pub fn constant(size: usize, c: Rgb) -> CubeMap {
        CubeMap::from_faces(size, std::array::from_fn(|_| vec![c; size * size]))
    }

    /// Texels per face edge.
    #[inline]
    pub fn size(&self) -> usize {
        self.size
    }

    /// The texel in column `i`, row `j` of `face`.
    #[inline]
    pub fn texel(&self, face: Face, i: usize, j: usize) -> Rgb {
        let p = self.size + 2;
        self.data[face as usize * p * p + (j + 1) * p + i + 1]
    }

    /// The unit direction through the centre of texel `(i, j)` of `face`.
    #[inline]
    pub fn texel_direction(&self, face: Face, i: usize, j: usize) -> Vec3 {
        texel_direction(face, self.size, i, j)
    }

    /// The bilinearly filtered, seamless value in direction `d` (any length > 0).
    #[inline]
    pub fn sample(&self, d: Vec3) -> Rgb {
        let (face, s, t) = face_coordinates(d);
        self.sample_face(face, s, t)
    }

    /// Bilinear lookup at face coordinates `(s, t)` in [0, 1], using the border texels.
    #[inline]
    fn sample_face(&self, face: Face, s: f32, t: f32) -> Rgb {
        let n = self.size as f32;
        let p = self.size + 2;
        // Padded texel coordinates: texel i's centre is at i + 1.5 in [0, size + 2).
        let x = s * n + 0.5;
        let y = t * n + 0.5;
        let (i, j) = ((x as usize).min(self.size), (y as usize).min(self.size));
        let (fx, fy) = (x - i as f32, y - j as f32);
        let base = face as usize * p * p + j * p + i;
        let d = &self.data;
        let top = d[base].lerp(d[base + 1], fx);
        let bottom = d[base + p].lerp(d[base + p + 1], fx);
        top.lerp(bottom, fy)
    }

    /// Clamp-to-edge bilinear lookup within one face (no border), for filling the borders.
    fn sample_interior(&self, face: Face, s: f32, t: f32) -> Rgb {
        let n = self.size;
        let x = (s * n as f32 - 0.5).clamp(0.0, (n - 1) as f32);
        let y = (t * n as f32 - 0.5).clamp(0.0, (n - 1) as f32);
        let (i, j) = (x as usize, y as usize);
        let (i1, j1) = ((i + 1).min(n - 1), (j + 1).min(n - 1));
        let (fx, fy) = (x - i as f32, y - j as f32);
        let top = self.texel(face, i, j).lerp(self.texel(face, i1, j), fx);
        let bottom = self.texel(face, i, j1).lerp(self.texel(face, i1, j1), fx);
        top.lerp(bottom, fy)
    }

    fn fill_borders(&mut self) {
        let n = self.size;
        let p = n + 2;
        let mut border = Vec::with_capacity(6 * 4 * (n + 1));
        for face in Face::ALL {
            // Edge texels: padded (x, y) with exactly one of them outside 1..=n.
            for k in 1..=n {
                for (x, y) in [(0, k), (n + 1, k), (k, 0), (k, n + 1)] {
                    let s = (x as f32 - 0.5) / n as f32;
                    let t = (y as f32 - 0.5) / n as f32;
                    let (nf, ns, nt) = face_coordinates(face.direction(s, t));
                    border.push((face, x, y, self.sample_interior(nf, ns, nt)));
                }
            }
        }
        for &(face, x, y, c) in &border {
            self.data[face as usize * p * p + y * p + x] = c;
        }
        for face in Face::ALL {
            let at = |x: usize, y: usize| face as usize * p * p + y * p + x;
            for (cx, cy, dx, dy) in [(0, 0, 1, 1), (n + 1, 0, n, 1), (0, n + 1, 1, n), (n + 1, n + 1, n, n)] {
                let c = (self.data[at(dx, dy)] + self.data[at(cx, dy)] + self.data[at(dx, cy)]) * (1.0 / 3.0);
                self.data[at(cx, cy)] = c;
            }
        }
    }

    /// The next mip level: half the size (at least 1), each texel the mean of the 2×2 texels
    /// it covers (for an odd size the last row and column join their neighbours).
    pub fn downsample(&self) -> CubeMap {
        let n = self.size;
        let m = (n / 2).max(1);
        let faces: [Vec<Rgb>; 6] = std::array::from_fn(|f| {
            let face = Face::ALL[f];
            let mut out = Vec::with_capacity(m * m);
            for j in 0..m {
                for i in 0..m {
                    let (i0, j0) = ((2 * i).min(n - 1), (2 * j).min(n - 1));
                    let (i1, j1) = ((2 * i + 1).min(n - 1), (2 * j + 1).min(n - 1));
                    let sum = self.texel(face, i0, j0)
                        + self.texel(face, i1, j0)
                        + self.texel(face, i0, j1)
                        + self.texel(face, i1, j1);
                    out.push(sum * 0.25);
                }
            }
            out
        });
        CubeMap::from_faces(m, faces)
    }

    /// The mean over the sphere, `(1/4π) Σ_texels c · Ω_texel` (solid-angle weighted).
    pub fn mean(&self) -> Rgb {
        let n = self.size;
        let mut sum = [0.0f64; 3];
        for face in Face::ALL {
            for j in 0..n {
                for i in 0..n {
                    let w = texel_solid_angle(n, i, j) as f64;
                    let c = self.texel(face, i, j);
                    sum[0] += c.r as f64 * w;
                    sum[1] += c.g as f64 * w;
                    sum[2] += c.b as f64 * w;
                }
            }
        }
        let k = 1.0 / (4.0 * std::f64::consts::PI);
        Rgb::new((sum[0] * k) as f32, (sum[1] * k) as f32, (sum[2] * k) as f32)
    }

    /// Whether every texel is finite.
    pub fn is_finite(&self) -> bool {
        self.data.iter().all(|c| c.is_finite())
    }
}

/// The unit direction through the centre of texel `(i, j)` of a `size`-texel face.
#[inline]
pub fn texel_direction(face: Face, size: usize, i: usize, j: usize) -> Vec3 {
    let n = size as f32;
    face.direction((i as f32 + 0.5) / n, (j as f32 + 0.5) / n).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_major_axis_picks_the_face_with_the_opengl_orientation() {
        // Each face's centre and where its top-left corner (s, t) = (0, 0) points.
        let cases = [
            (Vec3::X, Face::PosX, Vec3::new(1.0, 1.0, 1.0)),
            (Vec3::NEG_X, Face::NegX, Vec3::new(-1.0, 1.0, -1.0)),
            (Vec3::Y, Face::PosY, Vec3::new(-1.0, 1.0, -1.0)),
            (Vec3::NEG_Y, Face::NegY, Vec3::new(-1.0, -1.0, 1.0)),
            (Vec3::Z, Face::PosZ, Vec3::new(-1.0, 1.0, 1.0)),
            (Vec3::NEG_Z, Face::NegZ, Vec3::new(1.0, 1.0, -1.0)),
        ];
        for (d, face, corner) in cases {
            let (f, s, t) = face_coordinates(d);
            assert_eq!((f, s, t), (face, 0.5, 0.5));
            assert_eq!(face.direction(0.0, 0.0), corner, "{face:?}");
            assert_eq!(face.direction(0.5, 0.5), d);
        }
    }

    #[test]
    fn face_coordinates_invert_face_directions() {
        for face in Face::ALL {
            for (s, t) in [(0.1, 0.2), (0.9, 0.35), (0.5, 0.99), (0.01, 0.6)] {
                let d = face.direction(s, t) * 3.7;
                let (f, s2, t2) = face_coordinates(d);
                assert_eq!(f, face);
                assert!((s - s2).abs() < 1e-6 && (t - t2).abs() < 1e-6);
            }
        }
        assert_eq!(face_coordinates(Vec3::ZERO), (Face::PosX, 0.5, 0.5));
    }

    #[test]
    fn texel_solid_angles_sum_to_the_sphere() {
        let n = 7;
        let sum: f64 = (0..n).flat_map(|j| (0..n).map(move |i| texel_solid_angle(n, i, j) as f64)).sum();
        assert!((sum * 6.0 - 4.0 * std::f64::consts::PI).abs() < 1e-5);
        // A face is a sixth of the sphere; the centre texel of a 1×1 face is that.
        assert!((texel_solid_angle(1, 0, 0) as f64 - 4.0 * std::f64::consts::PI / 6.0).abs() < 1e-6);
    }

    #[test]
    fn texel_centres_are_reproduced_exactly() {
        let cube = CubeMap::from_fn(4, |d| Rgb::new(d.x, d.y, d.z));
        for face in Face::ALL {
            for (i, j) in [(0, 0), (3, 1), (2, 3)] {
                let d = cube.texel_direction(face, i, j);
                let c = cube.sample(d);
                assert!((c - cube.texel(face, i, j)).max_channel().abs() < 1e-6);
                assert!((c.r - d.x).abs() < 1e-6 && (c.g - d.y).abs() < 1e-6 && (c.b - d.z).abs() < 1e-6);
            }
        }
    }

    /// Walking across every edge (and near the corners) in small steps, the value never
    /// jumps by more than the texels change: sampling is continuous across the seams. A
    /// lookup clamped within each face would jump by up to half a texel's change at once.
    #[test]
    fn sampling_is_continuous_across_face_edges() {
        let n = 8;
        // A smooth function of direction, so texel neighbours differ by about 2/n·|∇|.
        let cube = CubeMap::from_fn(n, |d| Rgb::new(d.x + 1.0, d.y + 1.0, d.z + 1.0));
        let texel_step = 2.0 / n as f32 * 1.8;
        let steps = 4000;
        for face in Face::ALL {
            for (s_from, t_from, s_to, t_to) in [
                (0.5, 0.5, 1.5, 0.5),
                (0.5, 0.5, -0.5, 0.5),
                (0.5, 0.5, 0.5, 1.5),
                (0.5, 0.5, 0.5, -0.5),
                (0.5, 0.9, 1.5, 0.9),
                (0.7, 0.5, 0.7, 1.5),
                (0.5, 0.5, 1.4, 1.45),
            ] {
                let mut prev = cube.sample(face.direction(s_from, t_from));
                for k in 1..=steps {
                    let a = k as f32 / steps as f32;
                    let s = s_from + (s_to - s_from) * a;
                    let t = t_from + (t_to - t_from) * a;
                    let c = cube.sample(face.direction(s, t));
                    // Per step the lookup moves by under 1/1000 of a face: a jump would be a
                    // large fraction of a texel's change at once.
                    let jump = (c - prev).to_array().iter().fold(0.0f32, |m, x| m.max(x.abs()));
                    assert!(jump < texel_step * 0.1, "{face:?} at ({s}, {t}): jump {jump}");
                    prev = c;
                }
            }
        }
    }

    #[test]
    fn downsampling_averages_and_keeps_the_mean() {
        let cube = CubeMap::from_fn(8, |d| Rgb::new(d.x.max(0.0), d.y * d.y, 0.5));
        let half = cube.downsample();
        assert_eq!(half.size(), 4);
        let expect = (cube.texel(Face::PosZ, 2, 4)
            + cube.texel(Face::PosZ, 3, 4)
            + cube.texel(Face::PosZ, 2, 5)
            + cube.texel(Face::PosZ, 3, 5))
            * 0.25;
        assert!((half.texel(Face::PosZ, 1, 2) - expect).max_channel().abs() < 1e-6);
        let (a, b) = (cube.mean(), half.mean());
        assert!((a - b).max_channel().abs() < 0.01 * a.max_channel(), "{a:?} {b:?}");
        assert_eq!(CubeMap::constant(1, Rgb::WHITE).downsample().size(), 1);
    }
}
