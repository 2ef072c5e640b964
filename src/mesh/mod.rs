//! Structured quad meshes of the block (Section 2.5.2), typed node sets,
//! the interior smoother, boundary outline and normals, quality, 3D
//! extrusion, exports.

mod boundary;
mod error;
pub mod export;
mod faces;
mod hex;
mod orient;
pub mod plausible;
mod quad;
mod quality;
mod sets;
mod smooth;
mod stage;
mod structured;

pub use boundary::{averaged_normals, boundary_nodes, node_normals, outline};
pub use error::MeshError;
pub use export::{
    read_inp, read_inp_hex, write_inp, write_inp_hex, write_msh, write_msh_hex, write_vtu,
    write_vtu_fields, write_vtu_hex, PointField,
};
pub use hex::{extrude, HexMesh};
pub use orient::apply_leading;
pub use quad::QuadMesh;
pub use quality::{
    check_hex, check_quad, hex_figures, hex_quality, quad_figures, quad_quality, Quality,
    QualityParams, HEX_FACES,
};
pub use sets::{Grid, NodeSets};
pub use smooth::{smooth_interior, SmoothParams, Smoother};
pub use stage::{
    block_mesh, boundary_fit, mesh_contour, mesh_oriented, BoundaryFit, ContourMesh, MeshParams,
};
pub use structured::{
    boundary_loop, structured_mesh, StructuredMesh, StructuredParams, SLIDE_SWEEPS,
};
