//! Parameter identification: Yeoh (Eq. 20-32), Prony series (Eq. 33-39),
//! wear law (Eq. 59-62).

mod error;
pub mod lstsq;
pub mod prony;
pub mod wear;
pub mod yeoh;

pub use error::IdentifyError;
pub use prony::{
    fit_prony, master_curve, noisy_master_curve, MasterPoint, PronyFit, PronyFitParams,
};
pub use wear::{fit_wear_law, ErrorMeasure, WearFit, WearLawForm, WearPoint};
pub use yeoh::{fit_yeoh, Mode, ModeStats, TestPoint, YeohFit, YeohFitParams};
