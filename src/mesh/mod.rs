//! Structured quad meshes of the block (Section 2.5.2), quality, 3D extrusion, exports.

mod quad;

pub use quad::QuadMesh;
