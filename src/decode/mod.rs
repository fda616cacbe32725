//! Decode stage (post-processing): rotated bird's-eye-view boxes, their exact IoU, top-k and
//! rotated-box non-maximum suppression. The network heads (issue 4) feed this stage; the
//! evaluation (issue 5) reuses the same IoU for matching.

mod boxes;

pub use boxes::{BevBox, nms_rotated, polygon_area, rotated_iou, top_k};
