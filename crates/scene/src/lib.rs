//! # illume-scene
//!
//! What illume draws: object-space [`Mesh`]es (built-in generators and loaders), vertex
//! normals ([`normals`]), object transforms with their normal matrix, the camera, and the
//! scene that ties objects, materials, lights, camera and environment together; the
//! environment loader ([`environment`]: cube faces, crosses, HDR/EXR panoramas), the scene
//! file ([`file`]), and the OBJ/MTL ([`obj`], [`mtl`]) and glTF 2.0 ([`gltf`]) loaders
//! ([`load`]); the names users pick models by ([`names`]) and the overrides every front
//! end fills ([`overrides`]).
//! All validation of user input happens here; what leaves this crate is valid. What a file
//! may make illume read is confined to its own folder ([`confine`]).

#![forbid(unsafe_code)]

pub mod builtin;
pub mod camera;
pub mod confine;
pub mod environment;
pub mod error;
pub mod file;
pub mod gltf;
pub mod limits;
pub mod load;
pub mod mesh;
pub mod mtl;
pub mod names;
pub mod normals;
pub mod obj;
pub mod outline;
pub mod overrides;
pub mod polygon;
pub mod scene;
pub mod tangents;
pub mod text;
pub mod texture;
pub mod transform;

pub use camera::Camera;
pub use error::{InputError, Location};
pub use load::{open, Imported};
pub use mesh::{Aabb, Mesh, MeshError};
pub use names::{Choice, Named};
pub use outline::{Outline, OutlineEdges};
pub use overrides::{Key, Keys, Overrides};
pub use scene::{Background, Object, OutputEncoding, RenderHints, Scene, ShadingModel};
pub use transform::Transform;
