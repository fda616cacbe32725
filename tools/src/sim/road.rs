//! The road network of a scene: a grid of multi-lane two-way roads with four-way intersections,
//! bent by a smooth warp so that roads curve; lanes as centreline polylines with a direction,
//! turn connectors through the intersections, buildings and poles beside the roads, and the
//! map raster the runtime takes.
//!
//! Geometry is built in a straight "plan" frame and mapped to the world by
//! [`Warp::apply`]; lane arc length `s` is measured in the plan frame, so parallel lanes of a
//! road share `s` (which makes lane changes simple).
//!
//! Map raster channels (u8, 0 or 255): 0 drivable area (lanes and intersections), 1 lane
//! centrelines (0.3 m wide), 2 road boundaries (0.3 m wide).

use super::rng::Rng;

/// A 2D point or vector.
pub type V2 = [f64; 2];

/// `a + b·k`.
pub fn add(a: V2, b: V2, k: f64) -> V2 {
    [a[0] + b[0] * k, a[1] + b[1] * k]
}
/// `a − b`.
pub fn sub(a: V2, b: V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}
/// Euclidean norm.
pub fn norm(a: V2) -> f64 {
    a[0].hypot(a[1])
}

/// The smooth plan → world map that bends the straight grid into curving roads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Warp {
    /// Amplitude, m.
    pub amp: f64,
    /// Wavelength / 2π, m.
    pub len: f64,
    /// Phases.
    pub phase: [f64; 2],
}

impl Warp {
    /// Plan → world.
    pub fn apply(&self, p: V2) -> V2 {
        [
            p[0] + self.amp * (p[1] / self.len + self.phase[0]).sin(),
            p[1] + self.amp * (p[0] / self.len + self.phase[1]).sin(),
        ]
    }
    /// Jacobian (row-major 2×2) at a plan point.
    pub fn jacobian(&self, p: V2) -> [[f64; 2]; 2] {
        let a = self.amp / self.len;
        [[1.0, a * (p[1] / self.len + self.phase[0]).cos()], [a * (p[0] / self.len + self.phase[1]).cos(), 1.0]]
    }
    /// World direction of a plan direction at a plan point.
    pub fn dir(&self, p: V2, d: V2) -> V2 {
        let j = self.jacobian(p);
        [j[0][0] * d[0] + j[0][1] * d[1], j[1][0] * d[0] + j[1][1] * d[1]]
    }
}

/// What a lane is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LaneKind {
    /// A lane along a road between intersections (or the region edge).
    Road,
    /// A path through an intersection.
    Connector,
}

/// A lane: a directed polyline in the plan frame.
#[derive(Debug, Clone)]
pub struct Lane {
    /// Index in `RoadNetwork::lanes`.
    pub id: usize,
    /// Road or connector.
    pub kind: LaneKind,
    /// Plan-frame points, ~1 m apart, in driving direction.
    pub points: Vec<V2>,
    /// Cumulative arc length at each point.
    pub cum: Vec<f64>,
    /// Lanes that may follow this one.
    pub next: Vec<usize>,
    /// The parallel lane to the left (same direction), if any.
    pub left: Option<usize>,
    /// The parallel lane to the right (same direction), if any.
    pub right: Option<usize>,
    /// Which turn a connector makes: 0 straight, 1 left, −1 right (0 for road lanes).
    pub turn: i8,
}

impl Lane {
    fn new(id: usize, kind: LaneKind, points: Vec<V2>, turn: i8) -> Self {
        let mut cum = vec![0.0];
        for w in points.windows(2) {
            cum.push(cum.last().unwrap() + norm(sub(w[1], w[0])));
        }
        Lane { id, kind, points, cum, next: Vec::new(), left: None, right: None, turn }
    }
    /// Length, m (plan frame).
    pub fn length(&self) -> f64 {
        *self.cum.last().unwrap()
    }
    /// Plan point and unit plan tangent at arc length `s` (clamped to the lane).
    pub fn at(&self, s: f64) -> (V2, V2) {
        let s = s.clamp(0.0, self.length());
        let i = self.cum.partition_point(|&c| c <= s).clamp(1, self.points.len() - 1);
        let (a, b) = (self.points[i - 1], self.points[i]);
        let seg = self.cum[i] - self.cum[i - 1];
        let f = if seg > 0.0 { (s - self.cum[i - 1]) / seg } else { 0.0 };
        let d = sub(b, a);
        let dir = |i: usize| {
            let d = sub(self.points[i], self.points[i - 1]);
            let n = norm(d).max(1e-12);
            [d[0] / n, d[1] / n]
        };
        // The tangent turns smoothly through each vertex (the mean of the adjacent segment
        // directions at the vertex, blended linearly along the segment), so that heading and yaw
        // rate are continuous on curved connectors; straight lanes are unaffected.
        let here = dir(i);
        let prev = if i >= 2 { dir(i - 1) } else { here };
        let next = if i + 1 < self.points.len() { dir(i + 1) } else { here };
        let t0 = [prev[0] + here[0], prev[1] + here[1]];
        let t1 = [here[0] + next[0], here[1] + next[1]];
        let (n0, n1) = (norm(t0).max(1e-12), norm(t1).max(1e-12));
        let t = [t0[0] / n0 * (1.0 - f) + t1[0] / n1 * f, t0[1] / n0 * (1.0 - f) + t1[1] / n1 * f];
        let n = norm(t).max(1e-12);
        (add(a, d, f), [t[0] / n, t[1] / n])
    }
}

/// An oriented box standing on the ground (buildings, poles, parked-car slots).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticBox {
    /// Centre, world frame.
    pub centre: V2,
    /// Yaw.
    pub yaw: f64,
    /// Length (along yaw), width, height.
    pub size: [f64; 3],
}

/// The road network and the static world.
#[derive(Debug, Clone)]
pub struct RoadNetwork {
    /// All lanes (road lanes and connectors).
    pub lanes: Vec<Lane>,
    /// Plan → world.
    pub warp: Warp,
    /// Half the side of the square region, m (plan frame, centred on the origin).
    pub half_extent: f64,
    /// Lane width, m.
    pub lane_width: f64,
    /// Buildings and poles.
    pub statics: Vec<StaticBox>,
    /// Road-side parking spots: (plan point, plan heading), for parked vehicles.
    pub parking: Vec<(V2, f64)>,
    /// Road half widths per road: (axis 0 = along x at y = c / 1 = along y at x = c, c, half width).
    pub roads: Vec<(u8, f64, f64)>,
}

fn linspace(a: V2, b: V2, step: f64) -> Vec<V2> {
    let n = (norm(sub(b, a)) / step).ceil().max(1.0) as usize;
    (0..=n).map(|i| add(a, sub(b, a), i as f64 / n as f64)).collect()
}

fn bezier(p0: V2, p1: V2, p2: V2) -> Vec<V2> {
    let len = norm(sub(p1, p0)) + norm(sub(p2, p1));
    // 0.2 m chords: the polyline's direction then stays within 0.6° of the smooth tangent on the
    // tightest (~10 m) turns.
    let n = (len / 0.2).ceil().max(2.0) as usize;
    (0..=n)
        .map(|i| {
            let t = i as f64 / n as f64;
            let u = 1.0 - t;
            [u * u * p0[0] + 2.0 * u * t * p1[0] + t * t * p2[0], u * u * p0[1] + 2.0 * u * t * p1[1] + t * t * p2[1]]
        })
        .collect()
}

impl RoadNetwork {
    /// Generates a network for `seed`: 2–3 roads in each direction 110–170 m apart, each with 1 or
    /// 2 lanes per direction, over a square of side `2·half_extent`.
    pub fn generate(seed: u64, half_extent: f64) -> Self {
        let mut rng = Rng::new(seed, 0x0A0D);
        let w = 3.5;
        let warp = Warp { amp: rng.range(4.0, 9.0), len: rng.range(55.0, 80.0), phase: [rng.range(0.0, 6.28), rng.range(0.0, 6.28)] };
        // Road positions along each axis, one road through the middle (the ego starts on it).
        let mut roads: Vec<(u8, f64, usize)> = Vec::new(); // (axis, coordinate, lanes per direction)
        for axis in 0..2u8 {
            let mut cs = vec![rng.range(-10.0, 10.0)];
            let mut c = cs[0];
            while c + 170.0 < half_extent - 40.0 {
                c += rng.range(110.0, 170.0);
                cs.push(c);
            }
            let mut c = cs[0];
            while c - 170.0 > -half_extent + 40.0 {
                c -= rng.range(110.0, 170.0);
                cs.push(c);
            }
            cs.sort_by(|a, b| a.partial_cmp(b).unwrap());
            for c in cs {
                roads.push((axis, c, 1 + rng.below(2)));
            }
        }
        let half_width = |n: usize| n as f64 * w;
        let mut lanes: Vec<Lane> = Vec::new();
        // For each road, the crossing coordinates (intersections) along it.
        // Entries/exits per intersection: (intersection key, incoming lanes, outgoing lanes).
        #[derive(Default, Clone)]
        struct Node {
            incoming: Vec<(usize, u8, i32, usize, usize)>, // (lane, axis, dir ±1, lane index k, lanes per dir)
            outgoing: Vec<(usize, u8, i32, usize, usize)>,
        }
        let mut nodes: std::collections::HashMap<(usize, usize), Node> = std::collections::HashMap::new();
        let road_ids: Vec<usize> = (0..roads.len()).collect();
        for &ri in &road_ids {
            let (axis, c, n) = roads[ri];
            // crossing roads, sorted along this road
            let mut cross: Vec<(f64, usize, usize)> = road_ids
                .iter()
                .filter(|&&rj| roads[rj].0 != axis)
                .map(|&rj| (roads[rj].1, rj, roads[rj].2))
                .collect();
            cross.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
            // stops along the road: region edges and intersection mouths
            let mut cuts: Vec<(f64, f64, Option<usize>)> = Vec::new(); // (start, end, node at end)
            let mut start = -half_extent;
            for &(cc, rj, nj) in &cross {
                let mouth = half_width(nj) + 2.0;
                cuts.push((start, cc - mouth, Some(rj)));
                start = cc + mouth;
            }
            cuts.push((start, half_extent, None));
            for dir in [1i32, -1] {
                for k in 0..n {
                    // Right-hand traffic: lane k (0 = innermost) at offset ∓(k + 0.5)·w.
                    let off = (k as f64 + 0.5) * w * if dir == 1 { -1.0 } else { 1.0 };
                    for (ci, &(a, b, _)) in cuts.iter().enumerate() {
                        let (from, to) = if dir == 1 { (a, b) } else { (b, a) };
                        let pt = |t: f64| -> V2 { if axis == 0 { [t, c + off * if axis == 0 { 1.0 } else { 1.0 }] } else { [c - off, t] } };
                        let id = lanes.len();
                        lanes.push(Lane::new(id, LaneKind::Road, linspace(pt(from), pt(to), 1.0), 0));
                        // node at the driving end / start
                        let end_cut = if dir == 1 { ci } else { ci.wrapping_sub(1) };
                        let start_cut = if dir == 1 { ci.wrapping_sub(1) } else { ci };
                        let node_of = |cut: usize| -> Option<usize> { cuts.get(cut).and_then(|x| x.2) };
                        if let Some(rj) = node_of(end_cut) {
                            let key = if axis == 0 { (ri, rj) } else { (rj, ri) };
                            nodes.entry(key).or_default().incoming.push((id, axis, dir, k, n));
                        }
                        if let Some(rj) = node_of(start_cut) {
                            let key = if axis == 0 { (ri, rj) } else { (rj, ri) };
                            nodes.entry(key).or_default().outgoing.push((id, axis, dir, k, n));
                        }
                    }
                }
            }
        }
        // Parallel neighbours: road lanes with equal endpoints' projection along the road.
        let nl = lanes.len();
        for i in 0..nl {
            for j in 0..nl {
                if i == j {
                    continue;
                }
                let (a, b) = (&lanes[i], &lanes[j]);
                let da = sub(*a.points.last().unwrap(), a.points[0]);
                let db = sub(*b.points.last().unwrap(), b.points[0]);
                let same_dir = da[0] * db[0] + da[1] * db[1] > 0.0;
                let off = sub(b.points[0], a.points[0]);
                let along = (off[0] * da[0] + off[1] * da[1]) / norm(da).max(1e-9);
                let across = (da[0] * off[1] - da[1] * off[0]) / norm(da).max(1e-9); // + = left
                if same_dir && along.abs() < 0.5 && (a.length() - b.length()).abs() < 0.5 && (across.abs() - w).abs() < 0.1 {
                    if across > 0.0 {
                        lanes[i].left = Some(j);
                    } else {
                        lanes[i].right = Some(j);
                    }
                }
            }
        }
        // Connectors through each intersection.
        let mut keys: Vec<_> = nodes.keys().copied().collect();
        keys.sort();
        for key in keys {
            let node = nodes[&key].clone();
            for &(li, ax_in, dir_in, k_in, n_in) in &node.incoming {
                for &(lo, ax_out, dir_out, k_out, n_out) in &node.outgoing {
                    let turn: i8 = if ax_in == ax_out {
                        if dir_in != dir_out || k_in != k_out {
                            continue;
                        }
                        0
                    } else {
                        // Heading in and out; left turn when the cross product is positive.
                        let hin: V2 = if ax_in == 0 { [dir_in as f64, 0.0] } else { [0.0, dir_in as f64] };
                        let hout: V2 = if ax_out == 0 { [dir_out as f64, 0.0] } else { [0.0, dir_out as f64] };
                        let cr = hin[0] * hout[1] - hin[1] * hout[0];
                        if cr > 0.0 {
                            // left turns from the innermost lane into the innermost lane
                            if k_in != 0 || k_out != 0 {
                                continue;
                            }
                            1
                        } else {
                            if k_in != n_in - 1 || k_out != n_out - 1 {
                                continue;
                            }
                            -1
                        }
                    };
                    let p0 = *lanes[li].points.last().unwrap();
                    let p2 = lanes[lo].points[0];
                    let pts = if turn == 0 {
                        linspace(p0, p2, 1.0)
                    } else {
                        // control point: where the incoming and outgoing lines meet
                        let p1 = if ax_in == 0 { [p2[0], p0[1]] } else { [p0[0], p2[1]] };
                        bezier(p0, p1, p2)
                    };
                    let id = lanes.len();
                    let mut lane = Lane::new(id, LaneKind::Connector, pts, turn);
                    lane.next.push(lo);
                    lanes.push(lane);
                    lanes[li].next.push(id);
                }
            }
        }
        // Statics: poles every ~25 m along both road sides, buildings set back in the blocks.
        let mut statics = Vec::new();
        let mut parking = Vec::new();
        for &(axis, c, n) in &roads {
            let hw = half_width(n);
            for side in [-1.0, 1.0] {
                let mut t = -half_extent + rng.range(0.0, 25.0);
                while t < half_extent {
                    let near_cross = roads.iter().any(|&(a2, c2, n2)| a2 != axis && (c2 - t).abs() < half_width(n2) + 6.0);
                    if !near_cross {
                        let p: V2 = if axis == 0 { [t, c + side * (hw + 1.5)] } else { [c + side * (hw + 1.5), t] };
                        let wp = warp.apply(p);
                        statics.push(StaticBox { centre: wp, yaw: 0.0, size: [0.3, 0.3, 5.0] });
                        // parking spot just inside the pole line, facing along traffic on that side
                        // (centre 1.0 m outside the road edge, so that a parked car stays clear of the lane
                        // and the traffic in it; the pole line is at 1.5 m, 6 m away along the road)
                        let q: V2 = if axis == 0 { [t + 6.0, c + side * (hw + 1.0)] } else { [c + side * (hw + 1.0), t + 6.0] };
                        let heading = match (axis, side > 0.0) {
                            (0, false) => 0.0,
                            (0, true) => std::f64::consts::PI,
                            (_, false) => std::f64::consts::FRAC_PI_2 + std::f64::consts::PI,
                            (_, true) => std::f64::consts::FRAC_PI_2,
                        };
                        parking.push((q, heading));
                    }
                    t += rng.range(18.0, 32.0);
                }
            }
        }
        // Buildings: on a coarse lattice, kept clear of every road by a 6 m sidewalk.
        let mut y = -half_extent;
        while y < half_extent {
            let mut x = -half_extent;
            let depth = rng.range(12.0, 30.0);
            while x < half_extent {
                let (bl, bw, bh) = (rng.range(10.0, 35.0), depth, rng.range(6.0, 25.0));
                let centre = [x + bl / 2.0, y + bw / 2.0];
                let clear = roads.iter().all(|&(axis, c, n)| {
                    let (lo, hi) = if axis == 0 { (centre[1] - bw / 2.0, centre[1] + bw / 2.0) } else { (centre[0] - bl / 2.0, centre[0] + bl / 2.0) };
                    let hw = half_width(n) + 6.0;
                    hi < c - hw || lo > c + hw
                });
                if clear && rng.chance(0.8) {
                    let j = warp.jacobian(centre);
                    let yaw = j[1][0].atan2(j[0][0]);
                    statics.push(StaticBox { centre: warp.apply(centre), yaw, size: [bl, bw, bh] });
                }
                x += bl + rng.range(2.0, 8.0);
            }
            y += depth + rng.range(3.0, 8.0);
        }
        let roads_out = roads.iter().map(|&(a, c, n)| (a, c, half_width(n))).collect();
        RoadNetwork { lanes, warp, half_extent, lane_width: w, statics, parking, roads: roads_out }
    }

    /// World pose (x, y, yaw) of a point at arc length `s` on `lane`, shifted `lateral` metres to
    /// the left of the centreline (plan frame).
    pub fn world_pose(&self, lane: usize, s: f64, lateral: f64) -> (V2, f64) {
        let (p, t) = self.lanes[lane].at(s);
        let left = [-t[1], t[0]];
        let q = add(p, left, lateral);
        let d = self.warp.dir(q, t);
        (self.warp.apply(q), d[1].atan2(d[0]))
    }

    /// World position of the point at arc length `s` on `lane`, `lateral` metres left of the
    /// centreline, and the world derivative of that point along `s` when the lateral offset
    /// changes at `dlat_ds` per metre: `J(q)·(t + n·dlat_ds)` (t the plan tangent, n its left
    /// normal, J the warp's Jacobian). A car at lane speed `v` moves at `v` times this vector.
    pub fn world_pose_derivative(&self, lane: usize, s: f64, lateral: f64, dlat_ds: f64) -> (V2, V2) {
        let (p, t) = self.lanes[lane].at(s);
        let left = [-t[1], t[0]];
        let q = add(p, left, lateral);
        let d = self.warp.dir(q, add(t, left, dlat_ds));
        (self.warp.apply(q), d)
    }

    /// Rasterises the map: `[height, width, 3]` u8 HWC at `mpp` metres per pixel, covering the
    /// world bounding box of the region; returns (data, width, height, origin of pixel (0, 0)).
    pub fn rasterize(&self, mpp: f64) -> (Vec<u8>, usize, usize, V2) {
        let e = self.half_extent + 2.0 * self.warp.amp + 5.0;
        let (w, h) = ((2.0 * e / mpp).ceil() as usize, (2.0 * e / mpp).ceil() as usize);
        let origin = [-e, -e];
        let mut img = vec![0u8; w * h * 3];
        let stamp = |img: &mut Vec<u8>, p: V2, r: f64, ch: usize| stamp_disc(img, w, h, origin, mpp, p, r, ch);
        for lane in &self.lanes {
            let len = lane.length();
            let mut s = 0.0;
            while s <= len {
                let (p, t) = lane.at(s);
                stamp(&mut img, self.warp.apply(p), self.lane_width / 2.0 + 0.1, 0);
                stamp(&mut img, self.warp.apply(p), 0.15, 1);
                if lane.kind == LaneKind::Road {
                    // boundary on the outer side of outermost lanes and on the inner side of
                    // innermost lanes belongs to the median line: draw outer edges only
                    if lane.right.is_none() {
                        let q = add(p, [t[1], -t[0]], self.lane_width / 2.0);
                        stamp(&mut img, self.warp.apply(q), 0.15, 2);
                    }
                }
                s += mpp * 0.5;
            }
        }
        (img, w, h, origin)
    }
}

/// Sets channel `ch` of every pixel of an HWC 3-channel u8 raster (`w × h`, pixel (0, 0) centred
/// at `origin`, `mpp` m/px) whose centre lies within `r` metres of `p` (the map's line style: the
/// simulator's centrelines and boundaries, and the nuScenes reader's, are drawn with it).
#[allow(clippy::too_many_arguments)]
pub fn stamp_disc(img: &mut [u8], w: usize, h: usize, origin: V2, mpp: f64, p: V2, r: f64, ch: usize) {
    let (cx, cy) = ((p[0] - origin[0]) / mpp, (p[1] - origin[1]) / mpp);
    let rr = r / mpp;
    if !(cx + rr >= 0.0 && cy + rr >= 0.0 && cx - rr <= (w - 1) as f64 && cy - rr <= (h - 1) as f64) {
        return;
    }
    let (x0, x1) = ((cx - rr).floor().max(0.0) as usize, ((cx + rr).ceil() as usize).min(w - 1));
    let (y0, y1) = ((cy - rr).floor().max(0.0) as usize, ((cy + rr).ceil() as usize).min(h - 1));
    for yy in y0..=y1 {
        for xx in x0..=x1 {
            let (dx, dy) = (xx as f64 - cx, yy as f64 - cy);
            if dx * dx + dy * dy <= rr * rr {
                img[(yy * w + xx) * 3 + ch] = 255;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn network_is_connected_and_lanes_continue() {
        let net = RoadNetwork::generate(3, 300.0);
        assert!(net.lanes.len() > 20);
        let connectors = net.lanes.iter().filter(|l| l.kind == LaneKind::Connector).count();
        assert!(connectors > 8, "{connectors} connectors");
        assert!(net.lanes.iter().any(|l| l.turn == 1) && net.lanes.iter().any(|l| l.turn == -1));
        for l in &net.lanes {
            for &n in &l.next {
                // successors start where this lane ends
                let gap = norm(sub(net.lanes[n].points[0], *l.points.last().unwrap()));
                assert!(gap < 1e-6, "lane {} → {n} gap {gap}", l.id);
            }
        }
    }

    #[test]
    fn warp_is_smooth_and_invertible_enough() {
        let net = RoadNetwork::generate(9, 300.0);
        let a = net.warp.amp / net.warp.len;
        assert!(a < 0.2, "warp slope {a}");
    }
}
