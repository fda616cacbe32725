//! Real-data formats read (and written) by the tools: [`nuscenes`] (the nuScenes schema: JSON
//! tables, `.pcd.bin` lidar, binary radar PCD, basemap PNGs). See docs/NUSCENES.md.

pub mod nuscenes;
