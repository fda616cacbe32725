//! Feature stage: the BEV input tensors the network sees.
//!
//! - [`lidar`]: binary occupancy, one z-binned volume per sweep, `[L·Z, H, W]`.
//! - [`radar`]: the radar graph — for every radar-grid cell its K nearest points within d, per
//!   sweep, as index and feature tensors for the learned MLP (paper eq. 1).
//! - [`map`]: the HD-map raster resampled into the reference BEV grid, `[C, H, W]`.

pub mod lidar;
pub mod map;
pub mod radar;

/// A dense row-major tensor with its shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Tensor<T> {
    /// Dimensions, outermost first.
    pub shape: Vec<usize>,
    /// `shape.iter().product()` elements, row-major.
    pub data: Vec<T>,
}

impl<T: Clone + Default> Tensor<T> {
    /// A tensor filled with `T::default()`.
    pub fn zeros(shape: &[usize]) -> Self {
        Tensor { shape: shape.to_vec(), data: vec![T::default(); shape.iter().product()] }
    }
}

impl<T> Tensor<T> {
    /// Number of elements.
    pub fn len(&self) -> usize {
        self.data.len()
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
}
