//! Rubber material: finite-strain Yeoh hyperelasticity and generalized Maxwell
//! viscoelasticity (Section 2.3).
//!
//! One trait serves the FE solver at every Gauss point. Tensors are 3x3 (plane
//! strain uses F33 = 1); Voigt order is (11, 22, 33, 12, 23, 13) with
//! engineering shear in the strain-like slots, so that for the tangent
//! `D = dS/dE = 2 dS/dC` the stress increment is `dS_voigt = D * dE_voigt`
//! with `dE_voigt = (dE11, dE22, dE33, 2dE12, 2dE23, 2dE13)`.
//!
//! * [`Yeoh`]: hyperelastic long-term response (Eq. 16-19), no history.
//! * [`Viscoelastic`]: Yeoh + generalized Maxwell (Eq. 10-14), with the
//!   γ normalisation stated on the type.
//! * [`NeoHooke`]: compressible neo-Hookean reference material for verification.
//! * [`FrictionMap`]: the friction characteristic μ_sp(p, v) (bilinear in p
//!   and ln v over the measured grid).
//!
//! The material file is read by `crate::config::MaterialFile`.

mod error;
mod friction;
mod law;
mod maxwell;
mod neo_hooke;
pub mod voigt;
mod volumetric;
mod yeoh;

pub use error::ParamError;
pub(crate) use error::{finite, positive};
pub use friction::{FrictionError, FrictionMap, Interpolated};
pub use law::{cauchy_stress, Hyperelastic, Material, TimeStep};
pub use maxwell::{Prony, Viscoelastic, PAPER_GAMMA, PAPER_TAU};
pub use neo_hooke::NeoHooke;
pub use volumetric::Volumetric;
pub use yeoh::{Yeoh, PAPER_C10, PAPER_C20, PAPER_C30, PAPER_NU};
