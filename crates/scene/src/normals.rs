//! Vertex normals (to be written).
