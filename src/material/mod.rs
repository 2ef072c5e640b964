//! Rubber material: finite-strain Yeoh hyperelasticity and generalized Maxwell
//! viscoelasticity (Section 2.3).
//!
//! One trait serves the FE solver at every Gauss point. Tensors are 3x3 (plane
//! strain uses F33 = 1); Voigt order is (11, 22, 33, 12, 23, 13) with
//! engineering shear in the strain-like slots, so that for the tangent
//! `D = dS/dE = 2 dS/dC` the stress increment is `dS_voigt = D * dE_voigt`
//! with `dE_voigt = (dE11, dE22, dE33, 2dE12, 2dE23, 2dE13)`.

mod law;

pub use law::Material;
