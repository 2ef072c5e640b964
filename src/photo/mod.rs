//! Photo stage: side photo of a block -> sub-pixel contour (Section 2.5.1),
//! and photo-pair alignment.

pub mod align;
