//! Actors and their motion: cars, trucks and buses following lanes with an IDM car-following
//! controller, with events — hard braking and strong acceleration (|a| up to 6–8 m/s²), turns at
//! intersections, lane changes — plus parked and stopped vehicles. The ego (actor 0) drives too.
//!
//! The whole scene (plus the prediction horizon) is simulated up front at 100 Hz; sensors and
//! labels then sample the stored states at any time by interpolation.

use super::rng::Rng;
use super::road::{LaneKind, RoadNetwork, V2};

/// Simulation step, s.
pub const DT: f64 = 0.01;

/// Vehicle class.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// Passenger car.
    Car,
    /// Truck.
    Truck,
    /// Bus.
    Bus,
}

impl Class {
    /// Numeric id used on disk.
    pub fn id(self) -> u8 {
        match self {
            Class::Car => 0,
            Class::Truck => 1,
            Class::Bus => 2,
        }
    }
}

/// One actor's kinematic state at one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// World position of the box centre, m.
    pub pos: V2,
    /// Heading, rad.
    pub yaw: f64,
    /// Speed along the heading, m/s.
    pub speed: f64,
    /// Longitudinal acceleration, m/s².
    pub accel: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
    /// False before the actor appears or after it has left the region.
    pub alive: bool,
}

/// Static description of an actor.
#[derive(Debug, Clone)]
pub struct ActorInfo {
    /// Instance id (0 = ego).
    pub id: u32,
    /// Class.
    pub class: Class,
    /// Length, width, height, m.
    pub size: [f64; 3],
    /// Parked for the whole scene.
    pub parked: bool,
}

#[derive(Debug, Clone)]
enum Event {
    None,
    HardBrake { until: f64, decel: f64 },
    StrongAccel { until: f64, accel: f64 },
    Stop { until: f64 },
}

#[derive(Debug, Clone)]
struct Driver {
    lane: usize,
    s: f64,
    v: f64,
    a: f64,
    v0: f64,
    lateral: f64,
    lane_change: Option<(usize, f64, f64, f64)>, // (target lane, start time, duration, side ±1)
    event: Event,
    next_event: f64,
    gone: bool,
}

/// The simulated world: network, actors, their states at every step.
#[derive(Debug, Clone)]
pub struct World {
    /// Roads and statics.
    pub net: RoadNetwork,
    /// Actors (index = id; 0 is the ego).
    pub actors: Vec<ActorInfo>,
    /// `states[step][actor]`, step `k` at time `k·DT`.
    pub states: Vec<Vec<State>>,
}

/// Share of vehicles parked or stopped, and traffic density.
#[derive(Debug, Clone, Copy)]
pub struct TrafficConfig {
    /// Moving vehicles per km of lane.
    pub density_per_km: f64,
    /// Parked vehicles per parking spot.
    pub parked_share: f64,
    /// Probability per second that a moving vehicle starts an event.
    pub event_rate: f64,
}

impl Default for TrafficConfig {
    fn default() -> Self {
        TrafficConfig { density_per_km: 14.0, parked_share: 0.35, event_rate: 0.08 }
    }
}

fn size_of(class: Class, rng: &mut Rng) -> [f64; 3] {
    match class {
        Class::Car => [rng.range(4.2, 5.0), rng.range(1.75, 2.0), rng.range(1.45, 1.75)],
        Class::Truck => [rng.range(7.0, 10.0), rng.range(2.3, 2.55), rng.range(3.0, 3.8)],
        Class::Bus => [rng.range(11.0, 13.0), rng.range(2.5, 2.6), rng.range(3.0, 3.4)],
    }
}

impl World {
    /// Simulates `seconds` (plus `extra` for label futures) of traffic for `seed`.
    pub fn simulate(seed: u64, seconds: f64, extra: f64, traffic: TrafficConfig) -> Self {
        let net = RoadNetwork::generate(seed, 320.0);
        let mut rng = Rng::new(seed, 0xAC7);
        let mut actors = Vec::new();
        let mut drivers: Vec<Driver> = Vec::new();
        let mut parked_states: Vec<Option<State>> = Vec::new();
        // The ego: on the lane nearest the origin, heading along it, 8–14 m/s.
        let ego_lane = (0..net.lanes.len())
            .filter(|&i| net.lanes[i].kind == LaneKind::Road && net.lanes[i].length() > 80.0)
            .min_by(|&a, &b| {
                let da = super::road::norm(net.lanes[a].at(net.lanes[a].length() * 0.3).0);
                let db = super::road::norm(net.lanes[b].at(net.lanes[b].length() * 0.3).0);
                da.partial_cmp(&db).unwrap()
            })
            .expect("a road lane");
        let ego_s = {
            // start where the lane is closest to the origin
            let l = &net.lanes[ego_lane];
            let mut best = (f64::MAX, 0.0);
            let mut s = 0.0;
            while s < l.length() {
                let d = super::road::norm(l.at(s).0);
                if d < best.0 {
                    best = (d, s);
                }
                s += 1.0;
            }
            (best.1 - 20.0).max(0.0)
        };
        actors.push(ActorInfo { id: 0, class: Class::Car, size: [4.7, 1.9, 1.6], parked: false });
        let v0 = rng.range(8.0, 14.0);
        drivers.push(Driver { lane: ego_lane, s: ego_s, v: v0, a: 0.0, v0, lateral: 0.0, lane_change: None, event: Event::None, next_event: rng.range(2.0, 6.0), gone: false });
        parked_states.push(None);
        // Moving traffic on road lanes.
        for li in 0..net.lanes.len() {
            let lane = &net.lanes[li];
            if lane.kind != LaneKind::Road {
                continue;
            }
            let n = rng.poisson(lane.length() / 1000.0 * traffic.density_per_km);
            let mut ss: Vec<f64> = (0..n).map(|_| rng.range(0.0, lane.length())).collect();
            ss.sort_by(|a, b| a.partial_cmp(b).unwrap());
            let mut last = -100.0;
            for s in ss {
                if s - last < 14.0 || (li == ego_lane && (s - ego_s).abs() < 25.0) {
                    continue;
                }
                last = s;
                let class = match rng.f64() {
                    x if x < 0.82 => Class::Car,
                    x if x < 0.94 => Class::Truck,
                    _ => Class::Bus,
                };
                let size = size_of(class, &mut rng);
                let v0 = match class {
                    Class::Car => rng.range(7.0, 16.0),
                    _ => rng.range(6.0, 12.0),
                };
                actors.push(ActorInfo { id: actors.len() as u32, class, size, parked: false });
                drivers.push(Driver { lane: li, s, v: v0 * rng.range(0.5, 1.0), a: 0.0, v0, lateral: 0.0, lane_change: None, event: Event::None, next_event: rng.range(0.5, 1.0 / traffic.event_rate), gone: false });
                parked_states.push(None);
            }
        }
        // Parked vehicles.
        for &(p, heading) in &net.parking {
            if !rng.chance(traffic.parked_share) {
                continue;
            }
            let class = if rng.chance(0.9) { Class::Car } else { Class::Truck };
            let size = size_of(class, &mut rng);
            let (wp, yaw) = {
                let d = net.warp.dir(p, [heading.cos(), heading.sin()]);
                (net.warp.apply(p), d[1].atan2(d[0]))
            };
            actors.push(ActorInfo { id: actors.len() as u32, class, size, parked: true });
            drivers.push(Driver { lane: 0, s: 0.0, v: 0.0, a: 0.0, v0: 0.0, lateral: 0.0, lane_change: None, event: Event::None, next_event: f64::MAX, gone: false });
            parked_states.push(Some(State { pos: wp, yaw, speed: 0.0, accel: 0.0, yaw_rate: 0.0, alive: true }));
        }
        let steps = ((seconds + extra) / DT).ceil() as usize + 1;
        let mut states: Vec<Vec<State>> = Vec::with_capacity(steps);
        let mut prev_yaw: Vec<f64> = vec![0.0; actors.len()];
        for step in 0..steps {
            let t = step as f64 * DT;
            // Current world poses of moving drivers (for leader search).
            let poses: Vec<(V2, f64)> = drivers
                .iter()
                .enumerate()
                .map(|(i, d)| match parked_states[i] {
                    Some(s) => (s.pos, s.yaw),
                    None => net.world_pose(d.lane, d.s, d.lateral),
                })
                .collect();
            let mut row = Vec::with_capacity(actors.len());
            // Longitudinal control.
            let mut accels = vec![0.0; drivers.len()];
            for i in 0..drivers.len() {
                if parked_states[i].is_some() || drivers[i].gone {
                    continue;
                }
                let d = &drivers[i];
                // Leader: the nearest actor ahead within a ±2 m corridor along our heading.
                let (p, yaw) = poses[i];
                let (c, s) = (yaw.cos(), yaw.sin());
                let mut gap = f64::INFINITY;
                let mut lead_v = 0.0;
                for j in 0..drivers.len() {
                    if j == i || drivers[j].gone {
                        continue;
                    }
                    let q = poses[j].0;
                    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                    let along = dx * c + dy * s;
                    let across = -dx * s + dy * c;
                    if along > 0.0 && along < 80.0 && across.abs() < 2.2 {
                        let g = along - (actors[i].size[0] + actors[j].size[0]) / 2.0;
                        if g < gap {
                            gap = g;
                            lead_v = if parked_states[j].is_some() { 0.0 } else { drivers[j].v * (poses[j].1 - yaw).cos() };
                        }
                    }
                }
                // IDM.
                let (amax, bcomf, t_h, s0): (f64, f64, f64, f64) = (1.8, 2.5, 1.4, 2.5);
                let v0 = match d.event {
                    Event::Stop { .. } => 0.0,
                    _ => d.v0 * if net.lanes[d.lane].kind == LaneKind::Connector && net.lanes[d.lane].turn != 0 { 0.55 } else { 1.0 },
                };
                let free = if v0 > 0.1 { 1.0 - (d.v / v0).powi(4) } else { -1.0 };
                let inter = if gap.is_finite() {
                    let sstar = s0 + d.v * t_h + d.v * (d.v - lead_v) / (2.0 * (amax * bcomf).sqrt());
                    (sstar.max(0.0) / gap.max(0.1)).powi(2)
                } else {
                    0.0
                };
                let a_idm = amax * (free - inter);
                let mut a = a_idm;
                match d.event {
                    Event::HardBrake { decel, .. } => a = (-decel).min(a_idm),
                    // Floor it only with a clear road ahead; otherwise follow the leader.
                    Event::StrongAccel { accel, .. } if inter < 0.2 => a = accel,
                    _ => {}
                }
                // Never drive into the leader, whatever the event says.
                if gap < 4.0 + d.v * 0.5 {
                    a = a.min(-8.0 * (1.0 - gap.max(0.0) / (4.0 + d.v * 0.5)).max(0.5));
                }
                accels[i] = a.clamp(-8.0, 7.0);
            }
            for i in 0..drivers.len() {
                if let Some(s) = parked_states[i] {
                    row.push(s);
                    continue;
                }
                if drivers[i].gone {
                    row.push(State::default());
                    continue;
                }
                let (p, yaw) = poses[i];
                let d = &mut drivers[i];
                let a = if d.v <= 0.0 && accels[i] < 0.0 { 0.0 } else { accels[i] };
                let yaw_rate = if step == 0 { 0.0 } else { wrap(yaw - prev_yaw[i]) / DT };
                prev_yaw[i] = yaw;
                row.push(State { pos: p, yaw, speed: d.v, accel: a, yaw_rate, alive: true });
                // Integrate.
                d.a = a;
                d.v = (d.v + a * DT).max(0.0);
                d.s += d.v * DT;
                // Events.
                let done = match d.event {
                    Event::HardBrake { until, .. } | Event::StrongAccel { until, .. } | Event::Stop { until } => t >= until || (matches!(d.event, Event::HardBrake { .. }) && d.v <= 0.0),
                    Event::None => false,
                };
                if done {
                    d.event = Event::None;
                    d.next_event = t + rng.range(2.0, 2.0 / traffic.event_rate);
                }
                if matches!(d.event, Event::None) && t >= d.next_event {
                    let r = rng.f64();
                    d.event = if r < 0.35 && d.v > 6.0 {
                        Event::HardBrake { until: t + rng.range(0.8, 2.0), decel: rng.range(5.5, 8.0) }
                    } else if r < 0.65 && d.v < d.v0 {
                        Event::StrongAccel { until: t + rng.range(1.0, 2.0), accel: rng.range(4.5, 7.0) }
                    } else if r < 0.8 {
                        Event::Stop { until: t + rng.range(2.0, 6.0) }
                    } else {
                        // Lane change, if a parallel lane exists and the lane is long enough.
                        let lane = &net.lanes[d.lane];
                        let dur = rng.range(3.0, 5.0);
                        let target = if rng.chance(0.5) { lane.left.map(|l| (l, 1.0)) } else { lane.right.map(|l| (l, -1.0)) };
                        // Only into a free gap: nobody within 20 m of the target spot.
                        let spot_free = |side: f64| {
                            let target = [p[0] - side * net.lane_width * yaw.sin(), p[1] + side * net.lane_width * yaw.cos()];
                            poses.iter().enumerate().all(|(j, q)| j == i || (q.0[0] - target[0]).hypot(q.0[1] - target[1]) > 20.0)
                        };
                        if let Some((tl, side)) = target {
                            if d.lane_change.is_none() && lane.length() - d.s > d.v * dur + 10.0 && spot_free(side) {
                                d.lane_change = Some((tl, t, dur, side));
                            }
                        }
                        Event::None
                    };
                    if matches!(d.event, Event::None) {
                        d.next_event = t + rng.range(2.0, 2.0 / traffic.event_rate);
                    }
                }
                // Lane change: cosine lateral profile, then switch lanes.
                if let Some((tl, t0, dur, side)) = d.lane_change {
                    let f = ((t - t0) / dur).clamp(0.0, 1.0);
                    d.lateral = side * net.lane_width * (1.0 - (std::f64::consts::PI * f).cos()) / 2.0;
                    if f >= 1.0 {
                        d.lane = tl;
                        d.lateral = 0.0;
                        d.lane_change = None;
                    }
                }
                // Next lane at the end of this one.
                let len = net.lanes[d.lane].length();
                if d.s >= len {
                    if d.lane_change.is_some() {
                        d.lane_change = None;
                        d.lateral = 0.0;
                    }
                    let next = &net.lanes[d.lane].next;
                    if next.is_empty() {
                        d.gone = true;
                    } else {
                        // Ego: prefer straight; others: 60 % straight where possible.
                        let straight: Vec<usize> = next.iter().copied().filter(|&n| net.lanes[n].turn == 0).collect();
                        let pick = if !straight.is_empty() && (i == 0 && rng.chance(0.5) || rng.chance(0.6)) {
                            straight[rng.below(straight.len())]
                        } else {
                            next[rng.below(next.len())]
                        };
                        d.s -= len;
                        d.lane = pick;
                    }
                }
            }
            states.push(row);
        }
        World { net, actors, states }
    }

    /// Number of stored steps.
    pub fn steps(&self) -> usize {
        self.states.len()
    }

    /// State of actor `a` at time `t` (linear interpolation between steps; yaw along the short arc).
    pub fn state_at(&self, a: usize, t: f64) -> State {
        let x = (t / DT).clamp(0.0, (self.states.len() - 1) as f64);
        let k = (x.floor() as usize).min(self.states.len() - 2);
        let f = x - k as f64;
        let (s0, s1) = (self.states[k][a], self.states[k + 1][a]);
        if !s0.alive || !s1.alive {
            return if f < 0.5 { s0 } else { s1 };
        }
        State {
            pos: [s0.pos[0] + (s1.pos[0] - s0.pos[0]) * f, s0.pos[1] + (s1.pos[1] - s0.pos[1]) * f],
            yaw: s0.yaw + wrap(s1.yaw - s0.yaw) * f,
            speed: s0.speed + (s1.speed - s0.speed) * f,
            accel: s0.accel + (s1.accel - s0.accel) * f,
            yaw_rate: s0.yaw_rate + (s1.yaw_rate - s0.yaw_rate) * f,
            alive: true,
        }
    }

    /// World velocity of actor `a` at `t`.
    pub fn velocity_at(&self, a: usize, t: f64) -> V2 {
        let s = self.state_at(a, t);
        [s.speed * s.yaw.cos(), s.speed * s.yaw.sin()]
    }
}

/// Wraps an angle to (−π, π].
pub fn wrap(a: f64) -> f64 {
    let mut a = a % std::f64::consts::TAU;
    if a > std::f64::consts::PI {
        a -= std::f64::consts::TAU;
    } else if a <= -std::f64::consts::PI {
        a += std::f64::consts::TAU;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn traffic_moves_turns_and_has_hard_events() {
        let w = World::simulate(11, 20.0, 3.0, TrafficConfig::default());
        assert!(w.actors.len() > 30, "{} actors", w.actors.len());
        let n = w.actors.len();
        let mut max_acc: f64 = 0.0;
        let mut max_dec: f64 = 0.0;
        let mut turning = 0;
        for a in 1..n {
            let mut turned = false;
            for row in &w.states {
                let s = row[a];
                if s.alive {
                    max_acc = max_acc.max(s.accel);
                    max_dec = max_dec.min(s.accel);
                    turned |= s.yaw_rate.abs() > 0.15;
                }
            }
            turning += turned as usize;
        }
        assert!(max_dec <= -5.5, "hardest braking {max_dec}");
        assert!(max_acc >= 4.5, "strongest acceleration {max_acc}");
        assert!(turning >= 2, "{turning} turning actors");
        // The ego moves.
        let (a, b) = (w.state_at(0, 0.0), w.state_at(0, 10.0));
        assert!(super::super::road::norm(super::super::road::sub(b.pos, a.pos)) > 40.0);
    }

    #[test]
    fn no_collisions_between_followers() {
        let w = World::simulate(4, 15.0, 0.0, TrafficConfig::default());
        // Moving actors keep their centres apart.
        for (k, row) in w.states.iter().enumerate().step_by(10) {
            for i in 0..w.actors.len() {
                for j in (i + 1)..w.actors.len() {
                    if !row[i].alive || !row[j].alive || (w.actors[i].parked && w.actors[j].parked) {
                        continue;
                    }
                    let d = super::super::road::norm(super::super::road::sub(row[i].pos, row[j].pos));
                    assert!(d > 1.0, "actors {i} and {j} overlap ({d:.2} m) at step {k}: {:?} {:?}", row[i], row[j]);
                }
            }
        }
    }
}
