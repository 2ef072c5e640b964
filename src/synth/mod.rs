//! Synthetic photos and lab data with known ground truth.
