//! Parameters of the robust photo -> contour chain.

/// Parameters of the robust chain (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct RobustParams {
    /// Longest side of the downsampled image used for detection, px.
    pub coarse_max_side: u32,
    /// Window radius of the local two-class threshold as a fraction of the
    /// block's smaller bounding-box side.
    pub window_frac: f64,
    /// Standard deviation of the smoothing before thresholding and edge
    /// placement, px.
    pub edge_sigma_px: f32,
    /// Region threshold as a fraction of the way from the local block level
    /// to the local background level (0.5 = isodata mid-level).
    pub region_level: f64,
    /// Half-width of the first (coarse) edge search along the normal, px.
    pub edge_search_px: f64,
    /// Half-width of the flat opening that removes bottom particles, as a
    /// fraction of the block's horizontal extent.
    pub particle_radius_frac: f64,
    /// Minimal height of a bump (px) to be treated as a particle.
    pub particle_min_height_px: f64,
    /// Standard deviation (in contour vertices, ~px) of the smoothing of the
    /// edge offsets along the contour.
    pub offset_smoothing_px: f64,
}

impl Default for RobustParams {
    fn default() -> Self {
        RobustParams {
            coarse_max_side: 640,
            window_frac: 0.35,
            edge_sigma_px: 1.0,
            region_level: 0.5,
            edge_search_px: 5.0,
            particle_radius_frac: 1.0 / 30.0,
            particle_min_height_px: 2.0,
            offset_smoothing_px: 1.5,
        }
    }
}
