//! # illume-scene
//!
//! What illume draws: object-space [`Mesh`]es (built-in generators and loaders), vertex
//! normals ([`normals`]), object transforms with their normal matrix, the camera, and the
//! scene that ties objects, materials, lights, camera and environment together, and the
//! environment loader ([`environment`]: cube faces, crosses, HDR/EXR panoramas).
//! All validation of user input happens here; what leaves this crate is valid.

pub mod builtin;
pub mod camera;
pub mod environment;
pub mod error;
pub mod mesh;
pub mod normals;
pub mod obj;
pub mod outline;
pub mod scene;
pub mod transform;

pub use camera::Camera;
pub use error::{InputError, Location};
pub use mesh::{Aabb, Mesh, MeshError};
pub use outline::{Outline, OutlineEdges};
pub use scene::{Background, Object, Scene, ShadingModel};
pub use transform::Transform;
