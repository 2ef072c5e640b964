//! Closed contours in millimetres.

/// A closed polyline in mm, world frame (x along the block length / sliding
/// direction, y up, y = 0 at the top surface so the block lies at y < 0),
/// counter-clockwise, first point not repeated at the end.
#[derive(Debug, Clone, PartialEq)]
pub struct Contour {
    /// Vertices (x_mm, y_mm).
    pub points: Vec<[f64; 2]>,
}

impl Contour {
    /// Wrap points; makes the orientation counter-clockwise and drops a
    /// repeated closing point.
    pub fn new(mut points: Vec<[f64; 2]>) -> Self {
        if points.len() > 1 && points.first() == points.last() {
            points.pop();
        }
        let mut c = Contour { points };
        if c.signed_area() < 0.0 {
            c.points.reverse();
        }
        c
    }

    /// Signed area by the shoelace formula (positive for counter-clockwise).
    pub fn signed_area(&self) -> f64 {
        crate::polygon::signed_area(&self.points)
    }

    /// Enclosed area in mm^2.
    pub fn area(&self) -> f64 {
        self.signed_area().abs()
    }

    /// Perimeter length in mm.
    pub fn perimeter(&self) -> f64 {
        let n = self.points.len();
        (0..n)
            .map(|i| {
                let p = self.points[i];
                let q = self.points[(i + 1) % n];
                ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt()
            })
            .sum()
    }

    /// Axis-aligned bounding box `[xmin, ymin, xmax, ymax]`.
    pub fn bbox(&self) -> [f64; 4] {
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for p in &self.points {
            b[0] = b[0].min(p[0]);
            b[1] = b[1].min(p[1]);
            b[2] = b[2].max(p[0]);
            b[3] = b[3].max(p[1]);
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_square_area_orientation() {
        let c = Contour::new(vec![
            [0.0, 0.0],
            [0.0, 1.0],
            [1.0, 1.0],
            [1.0, 0.0],
            [0.0, 0.0],
        ]);
        assert_eq!(c.points.len(), 4);
        assert!(c.signed_area() > 0.0);
        assert!((c.area() - 1.0).abs() < 1e-15);
        assert!((c.perimeter() - 4.0).abs() < 1e-15);
    }
}
