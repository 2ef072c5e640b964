//! Structured quad meshes of the block (Section 2.5.2), quality, 3D extrusion, exports.

mod error;
pub mod export;
mod hex;
mod quad;
mod quality;
mod stage;
mod structured;

pub use error::MeshError;
pub use export::{
    read_inp, read_inp_hex, write_inp, write_inp_hex, write_msh, write_msh_hex, write_vtu,
    write_vtu_hex,
};
pub use hex::{extrude, HexMesh};
pub use quad::QuadMesh;
pub use quality::{
    check_hex, check_quad, hex_figures, hex_quality, quad_figures, quad_quality, Quality,
    QualityParams, HEX_FACES,
};
pub use stage::{boundary_fit, mesh_contour, BoundaryFit, ContourMesh, MeshParams};
pub use structured::{
    boundary_loop, structured_mesh, structured_sets, Smoother, StructuredMesh, StructuredParams,
    SLIDE_SWEEPS,
};
