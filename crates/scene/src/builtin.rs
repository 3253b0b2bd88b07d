//! Built-in meshes, so that a scene needs nothing on disk.
//!
//! | name        | shape                                                        | `Level(n)` means                        | triangles        | default         |
//! |-------------|--------------------------------------------------------------|-----------------------------------------|------------------|-----------------|
//! | `sphere`    | UV sphere, radius 1, centre at the origin, poles on ±y       | `n` rings, `2n` segments, n in 2..=4096  | 4n(n - 1)        | n = 32: 3 968    |
//! | `icosphere` | subdivided icosahedron, radius 1, centre at the origin       | `n` subdivisions, n in 0..=10           | 20 · 4ⁿ          | n = 4: 5 120     |
//! | `cube`      | the cube [-1, 1]³, flat faces                                | no levels                               | 12               | 12              |
//! | `plane`     | the square [-1, 1]² in XZ at y = 0, facing +y                | n × n quads, n in 1..=4096              | 2n²              | n = 16: 512      |
//! | `torus`     | in the XZ plane, major radius 1, minor radius 0.35           | `2n` around, `n` around the tube, n in 3..=4096 | 4n²      | n = 32: 4 096    |
//! | `teapot`    | Newell's teapot, y up, on y = 0, height 1.575                | n × n steps per patch, n in 2..=1024    | 64n² - 8n        | n = 12: 9 120    |
//!
//! Levels outside the range are clamped. [`Detail::Triangles`] picks the level whose triangle
//! count is closest to the request (the lower one on a tie), e.g. `Triangles(70_000)` gives a
//! teapot with n = 33 (69 432 triangles), `Triangles(1_000_000)` one with n = 125 (999 000)
//! and `Triangles(10_000_000)` a sphere with n = 1582 (10 004 568).
//!
//! Every mesh has unit normals from its analytic surface (flat per face for the cube and the
//! plane, whose vertices are split per face; the position direction for the spheres; the
//! surface derivatives for the torus and the teapot). Triangles are counter-clockwise seen from
//! outside. Texture coordinates follow the OBJ/OpenGL convention (v points up) and are present
//! where a parameterization is natural: sphere (longitude, latitude), cube and plane (per face
//! [0, 1]²) and torus (around, around the tube); the icosphere and the teapot have none.

mod cube;
mod icosphere;
mod plane;
mod sphere;
mod teapot;
mod teapot_data;
mod torus;

pub use cube::cube;
pub use icosphere::icosphere;
pub use plane::plane;
pub use sphere::uv_sphere;
pub use teapot::{teapot, TEAPOT_HEIGHT, TEAPOT_SCALE};
pub use torus::{torus, TORUS_MAJOR_RADIUS, TORUS_MINOR_RADIUS};

use crate::mesh::Mesh;

/// How finely a built-in mesh is tessellated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Detail {
    /// The mesh's default level (see the table in the module docs): smooth at 512 × 512,
    /// still small.
    #[default]
    Default,
    /// The mesh's own subdivision parameter (see the module docs), clamped to its range.
    Level(u32),
    /// The level whose triangle count is closest to this many triangles.
    Triangles(u64),
}

/// The names [`by_name`] knows.
pub const NAMES: [&str; 6] = ["sphere", "icosphere", "cube", "plane", "torus", "teapot"];

/// One family of built-in meshes: its levels, their triangle counts and the generator.
struct Family {
    name: &'static str,
    default: u32,
    min: u32,
    max: u32,
    triangles: fn(u32) -> u64,
    build: fn(u32) -> Mesh,
}

const FAMILIES: [Family; 6] = [
    Family {
        name: "sphere",
        default: 32,
        min: 2,
        max: 4096,
        triangles: |n| 4 * n as u64 * (n as u64 - 1),
        build: |n| uv_sphere(2 * n, n),
    },
    Family { name: "icosphere", default: 4, min: 0, max: 10, triangles: |n| 20 << (2 * n), build: icosphere },
    Family { name: "cube", default: 1, min: 1, max: 1, triangles: |_| 12, build: |_| cube() },
    Family {
        name: "plane",
        default: 16,
        min: 1,
        max: 4096,
        triangles: |n| 2 * n as u64 * n as u64,
        build: plane,
    },
    Family {
        name: "torus",
        default: 32,
        min: 3,
        max: 4096,
        triangles: |n| 4 * n as u64 * n as u64,
        build: |n| torus(2 * n, n),
    },
    Family {
        name: "teapot",
        default: 12,
        min: 2,
        max: 1024,
        triangles: |n| 64 * n as u64 * n as u64 - 8 * n as u64,
        build: teapot,
    },
];

fn family(name: &str) -> Option<&'static Family> {
    FAMILIES.iter().find(|f| f.name == name)
}

impl Family {
    fn level(&self, detail: Detail) -> u32 {
        match detail {
            Detail::Default => self.default,
            Detail::Level(n) => n.clamp(self.min, self.max),
            Detail::Triangles(want) => {
                // Counts grow with the level, so stop at the first level at or above `want`.
                let mut best = self.min;
                for n in self.min..=self.max {
                    let count = (self.triangles)(n);
                    if count.abs_diff(want) < (self.triangles)(best).abs_diff(want) {
                        best = n;
                    }
                    if count >= want {
                        break;
                    }
                }
                best
            }
        }
    }
}

/// The built-in mesh `name` (one of [`NAMES`]) at `detail`, or `None` for an unknown name.
pub fn by_name(name: &str, detail: Detail) -> Option<Mesh> {
    family(name).map(|f| (f.build)(f.level(detail)))
}

/// The level `detail` resolves to for the mesh `name` (see the module docs for what a level
/// means per mesh), or `None` for an unknown name. The cube has the single level 1.
pub fn level(name: &str, detail: Detail) -> Option<u32> {
    family(name).map(|f| f.level(detail))
}

/// The number of triangles [`by_name`] would produce, without building the mesh.
pub fn triangle_count(name: &str, detail: Detail) -> Option<u64> {
    family(name).map(|f| (f.triangles)(f.level(detail)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normals::face_normal;
    use glam::Vec3;

    /// Every non-degenerate triangle agrees with its vertex normals: `n_f · n_v > 0`.
    fn assert_ccw_matches_normals(name: &str, m: &Mesh) {
        let normals = m.normals.as_ref().unwrap();
        for (t, tri) in m.indices.iter().enumerate() {
            let [a, b, c] = m.triangle(t);
            let Some(nf) = face_normal(a, b, c) else { continue };
            for &v in tri {
                let d = nf.dot(normals[v as usize]);
                assert!(d > 0.0, "{name}: triangle {t} {tri:?} normal {nf} vs vertex {v} ({d})");
            }
        }
    }

    #[test]
    fn every_builtin_validates_with_unit_normals_and_ccw_triangles() {
        for name in NAMES {
            let m = by_name(name, Detail::Default).unwrap();
            assert_eq!(m.validate(), Ok(()), "{name}");
            assert_eq!(m.triangle_count() as u64, triangle_count(name, Detail::Default).unwrap(), "{name}");
            let normals = m.normals.as_ref().unwrap();
            assert!(normals.iter().all(|n| n.is_normalized()), "{name}");
            assert_ccw_matches_normals(name, &m);
        }
        assert_eq!(by_name("dodecahedron", Detail::Default), None);
    }

    #[test]
    fn triangle_counts_per_level_match_the_table() {
        for name in NAMES {
            for level in [1, 2, 3, 5, 6, 8] {
                let m = by_name(name, Detail::Level(level)).unwrap();
                assert_eq!(m.validate(), Ok(()), "{name} {level}");
                assert_eq!(
                    m.triangle_count() as u64,
                    triangle_count(name, Detail::Level(level)).unwrap(),
                    "{name} level {level}"
                );
                // Below 6 steps a triangle at the spout's rolled lip spans more of the curve
                // than it can follow, so its face normal leaves the analytic ones.
                if name != "teapot" || level >= 6 {
                    assert_ccw_matches_normals(name, &m);
                }
            }
        }
        assert_eq!(by_name("sphere", Detail::Default).unwrap().triangle_count(), 3968);
        assert_eq!(by_name("icosphere", Detail::Default).unwrap().triangle_count(), 5120);
        assert_eq!(by_name("plane", Detail::Default).unwrap().triangle_count(), 512);
        assert_eq!(by_name("torus", Detail::Default).unwrap().triangle_count(), 4096);
        assert_eq!(by_name("teapot", Detail::Default).unwrap().triangle_count(), 9120);
        assert_eq!(by_name("cube", Detail::Level(7)).unwrap().triangle_count(), 12);
    }

    #[test]
    fn triangles_picks_the_closest_level() {
        assert_eq!(level("teapot", Detail::Triangles(70_000)), Some(33));
        let n = triangle_count("teapot", Detail::Triangles(70_000)).unwrap();
        assert!((63_000..=77_000).contains(&n), "{n}");
        assert_eq!(triangle_count("teapot", Detail::Triangles(1_000_000)), Some(999_000));
        assert_eq!(triangle_count("sphere", Detail::Triangles(10_000_000)), Some(10_004_568));
        assert_eq!(level("icosphere", Detail::Triangles(1)), Some(0));
        assert_eq!(level("icosphere", Detail::Triangles(u64::MAX)), Some(10));
        assert_eq!(level("plane", Detail::Triangles(0)), Some(1));
        assert_eq!(level("plane", Detail::Level(0)), Some(1));
        assert_eq!(level("cube", Detail::Triangles(1 << 40)), Some(1));
        // Tie between 2 (8 triangles) and 3 (18): the lower level.
        assert_eq!(level("plane", Detail::Triangles(13)), Some(2));
        let m = by_name("teapot", Detail::Triangles(70_000)).unwrap();
        assert_eq!(m.triangle_count() as u64, n);
    }

    #[test]
    fn bounds_are_as_documented() {
        let close = |a: Vec3, b: Vec3, eps: f32| a.abs_diff_eq(b, eps);
        let b = by_name("sphere", Detail::Default).unwrap().bounds();
        assert!(close(b.min, Vec3::splat(-1.0), 1e-2) && close(b.max, Vec3::ONE, 1e-2), "{b:?}");
        assert_eq!((b.min.y, b.max.y), (-1.0, 1.0));
        let b = by_name("icosphere", Detail::Default).unwrap().bounds();
        assert!(close(b.min, Vec3::splat(-1.0), 1e-2) && close(b.max, Vec3::ONE, 1e-2), "{b:?}");
        let b = cube().bounds();
        assert_eq!((b.min, b.max), (Vec3::splat(-1.0), Vec3::ONE));
        let b = plane(3).bounds();
        assert_eq!((b.min, b.max), (Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0)));
        let b = by_name("torus", Detail::Default).unwrap().bounds();
        let r = TORUS_MAJOR_RADIUS + TORUS_MINOR_RADIUS;
        assert!(close(b.min, Vec3::new(-r, -TORUS_MINOR_RADIUS, -r), 1e-3), "{b:?}");
        assert!(close(b.max, Vec3::new(r, TORUS_MINOR_RADIUS, r), 1e-3), "{b:?}");
    }

    #[test]
    fn spheres_have_unit_radius_and_outward_normals() {
        for m in [uv_sphere(64, 32), uv_sphere(3, 2), icosphere(3)] {
            for (p, n) in m.positions.iter().zip(m.normals.as_ref().unwrap()) {
                assert!((p.length() - 1.0).abs() < 1e-6, "{p}");
                assert!(n.abs_diff_eq(*p, 1e-6), "{p} {n}");
            }
            for t in 0..m.triangle_count() {
                let [a, b, c] = m.triangle(t);
                let nf = face_normal(a, b, c).expect("no degenerate triangles");
                assert!(nf.dot((a + b + c) / 3.0) > 0.0, "triangle {t} faces inward");
            }
        }
    }
}
