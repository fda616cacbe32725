//! Decode stage (post-processing): rotated bird's-eye-view boxes and their exact IoU, top-k and
//! rotated-box non-maximum suppression, and the decoding of the network's dense detection map and
//! trajectory header into detections with multi-modal trajectories in the reference frame, and the
//! late radar fusion of a detection's own radar acceleration ([`kinematics`]). The
//! evaluation reuses the same IoU for matching.

mod boxes;
mod detections;
pub mod kinematics;

pub use boxes::{BevBox, nms_rotated, polygon_area, rotated_iou, top_k};
pub use detections::{DecodeConfig, Detection, Mode, Waypoint, decode_boxes, decode_trajectories};
